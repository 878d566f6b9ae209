"""Load the YAML files in ``config/`` into frozen dataclasses.

Every config component is a frozen dataclass whose fields are declared with :func:`quantity`
(a number with a unit and a valid range) or with a plain type (str, bool, Literal, tuples,
string-keyed dicts, nested dataclasses). :func:`load` reads a YAML file with ``yaml.safe_load`` and builds the
dataclass, rejecting unknown keys, missing keys, wrong types and out-of-range values with a
:class:`ConfigError` (a ``ValueError``) that names the file, the dotted key and the value.

The dataclasses that describe the robot, camera, trolley, scenes and mission are shared by the
twin, perception, planning and control, so they live together in :mod:`trolleybot.settings`;
this module only knows how to turn YAML into any dataclass.
"""

from __future__ import annotations

import dataclasses
import math
import types
import typing
from importlib import resources
from pathlib import Path
from typing import Any, Literal, TypeVar, get_args, get_origin, get_type_hints

import yaml

T = TypeVar("T")

__all__ = [
    "ConfigError",
    "config_path",
    "from_mapping",
    "load",
    "quantity",
]


class ConfigError(ValueError):
    """A config file or mapping that does not match its dataclass.

    Parameters
    ----------
    reason
        What is wrong, in words.
    key
        Dotted path of the offending key (``"wheels.radius_m"``), or ``""`` for the whole file.
    value
        The value received (``None`` when the key is missing).
    file
        The file it came from, or ``"<mapping>"`` when built from a dict.
    """

    def __init__(self, reason: str, *, key: str = "", value: Any = None, file: str = "<mapping>"):
        self.reason = reason
        self.key = key
        self.value = value
        self.file = file
        where = f"{file}: key '{key}'" if key else file
        super().__init__(f"{where}: {reason} (got {value!r})")

    def in_file(self, file: str | Path, prefix: str = "") -> ConfigError:
        """Return the same error located in ``file``, with ``prefix`` before its key."""
        key = f"{prefix}.{self.key}" if prefix and self.key else (prefix or self.key)
        return ConfigError(self.reason, key=key, value=self.value, file=str(file))


def quantity(
    unit: str,
    *,
    default: Any = dataclasses.MISSING,
    ge: float | None = None,
    gt: float | None = None,
    le: float | None = None,
    lt: float | None = None,
) -> Any:
    """Declare a numeric config field with its unit and valid range.

    The bounds apply to the value, or to every element when the field is a tuple of numbers.
    """
    meta = {"unit": unit, "ge": ge, "gt": gt, "le": le, "lt": lt}
    if default is dataclasses.MISSING:
        return dataclasses.field(metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def unit_of(cls: type, name: str) -> str:
    """Unit string declared for field ``name`` of dataclass ``cls`` (``""`` if none)."""
    for f in dataclasses.fields(cls):
        if f.name == name:
            return f.metadata.get("unit", "")
    raise KeyError(name)


def _check_range(value: float, meta: typing.Mapping[str, Any], key: str) -> None:
    bounds = (
        ("ge", lambda v, b: v >= b, ">="),
        ("gt", lambda v, b: v > b, ">"),
        ("le", lambda v, b: v <= b, "<="),
        ("lt", lambda v, b: v < b, "<"),
    )
    for name, ok, sym in bounds:
        b = meta.get(name)
        if b is not None and not ok(value, b):
            unit = meta.get("unit", "")
            raise ConfigError(f"out of range: must be {sym} {b} {unit}".rstrip(), key=key, value=value)


def _convert(tp: Any, value: Any, key: str, meta: typing.Mapping[str, Any]) -> Any:
    """Convert ``value`` to type ``tp`` or raise ConfigError naming ``key``."""
    origin = get_origin(tp)
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError("wrong type: expected a number", key=key, value=value)
        try:
            number = float(value)
        except OverflowError:
            number = math.inf
        if not math.isfinite(number):
            raise ConfigError("not a finite number", key=key, value=value)
        value = number
        _check_range(value, meta, key)
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError("wrong type: expected an integer", key=key, value=value)
        _check_range(value, meta, key)
        return value
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError("wrong type: expected true or false", key=key, value=value)
        return value
    if tp is str:
        if not isinstance(value, str):
            raise ConfigError("wrong type: expected a string", key=key, value=value)
        return value
    if origin is Literal:
        allowed = get_args(tp)
        if value not in allowed:
            raise ConfigError(f"must be one of {list(allowed)}", key=key, value=value)
        return value
    if origin is tuple:
        args = get_args(tp)
        if not isinstance(value, (list, tuple)):
            raise ConfigError("wrong type: expected a list", key=key, value=value)
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_convert(args[0], v, f"{key}[{i}]", meta) for i, v in enumerate(value))
        if len(value) != len(args):
            raise ConfigError(f"expected a list of {len(args)} items", key=key, value=value)
        return tuple(_convert(a, v, f"{key}[{i}]", meta) for i, (a, v) in enumerate(zip(args, value, strict=True)))
    if origin is dict:
        key_type, value_type = get_args(tp)
        if not isinstance(value, dict):
            raise ConfigError("wrong type: expected a mapping", key=key, value=value)
        return {_convert(key_type, k, key, {}): _convert(value_type, v, f"{key}.{k}", meta) for k, v in value.items()}
    if origin in (typing.Union, types.UnionType):
        args = [a for a in get_args(tp) if a is not type(None)]
        if value is None and len(args) < len(get_args(tp)):
            return None
        return _convert(args[0], value, key, meta)
    if dataclasses.is_dataclass(tp):
        return from_mapping(tp, value, prefix=key)
    raise TypeError(f"config field type {tp!r} is not supported (key {key})")


def from_mapping(cls: type[T], data: Any, *, prefix: str = "") -> T:
    """Build dataclass ``cls`` from a mapping, validating every key.

    Parameters
    ----------
    cls
        A (frozen) dataclass type.
    data
        The mapping read from YAML.
    prefix
        Dotted key of ``data`` inside its file, used in error messages.

    Raises
    ------
    ConfigError
        On an unknown key, a missing key, a wrong type or a value out of range, or when the
        dataclass's own ``__post_init__`` rejects a combination of values.
    """
    if not isinstance(data, dict):
        raise ConfigError("wrong type: expected a mapping", key=prefix, value=data)
    hints = get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
    for k in data:
        if k not in fields:
            key = f"{prefix}.{k}" if prefix else str(k)
            raise ConfigError(f"unknown key; expected one of {sorted(fields)}", key=key, value=data[k])
    kwargs = {}
    for name, f in fields.items():
        key = f"{prefix}.{name}" if prefix else name
        if name not in data:
            if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
                raise ConfigError("missing key", key=key, value=None)
            continue
        kwargs[name] = _convert(hints[name], data[name], key, f.metadata)
    try:
        return cls(**kwargs)
    except ConfigError as e:
        raise (e.in_file(e.file, prefix) if prefix else e) from None


def config_path(name: str) -> Path:
    """Path of a YAML file shipped with the package, e.g. ``"robot.yaml"``, ``"scenes/default.yaml"``.

    Works for editable and non-editable installs because ``config/`` is packaged as
    ``trolleybot.config_files``.
    """
    path = Path(str(resources.files("trolleybot.config_files").joinpath(name)))
    return path


class _UniqueKeyLoader(yaml.SafeLoader):
    """``yaml.SafeLoader`` that refuses a mapping with a key twice (plain YAML keeps the last,
    silently: a setting written twice would be the second without a word)."""


def _unique_mapping(loader: _UniqueKeyLoader, node: yaml.MappingNode, deep: bool = False) -> dict:
    seen = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        try:
            repeated = key in seen
        except TypeError:  # an unhashable key: the constructor below says so
            break
        if repeated:
            raise yaml.constructor.ConstructorError(None, None, f"key {key!r} appears twice", key_node.start_mark)
        seen.add(key)
    return yaml.SafeLoader.construct_mapping(loader, node, deep=deep)


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _unique_mapping)


def load_yaml(text: str):
    """YAML text as Python data, refusing repeated keys (``yaml.YAMLError`` when it is not YAML)."""
    return yaml.load(text, Loader=_UniqueKeyLoader)  # noqa: S506 - a SafeLoader subclass


def load(cls: type[T], path: str | Path) -> T:
    """Read YAML file ``path`` into dataclass ``cls``.

    Raises
    ------
    ConfigError
        When the file is missing, is not valid YAML, or does not match ``cls``; the message
        names the file, the key and the value.
    """
    path = Path(path)
    if not path.is_file():
        raise ConfigError("file not found", value=str(path), file=str(path))
    try:
        data = load_yaml(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError as e:
        raise ConfigError(f"not UTF-8 text: {e}", value=None, file=str(path)) from None
    except yaml.YAMLError as e:
        raise ConfigError(f"not valid YAML: {e}".replace("\n", " "), value=None, file=str(path)) from None
    try:
        return from_mapping(cls, data)
    except ConfigError as e:
        raise e.in_file(path) from None
