"""``ros2msg`` schema text for ROS 2 message types, as Foxglove reads it from a bag or a bridge.

The schema of ``pkg/msg/Name`` is its ``.msg`` text followed by that of every type it refers to,
each after a ``MSG: pkg/Name`` separator (the rosbag2 MCAP and foxglove_bridge convention). The
standard types come from rosbags' Jazzy type store; others (``trolleybot_interfaces``) from
``share/<pkg>/msg/<Name>.msg`` under the install prefixes, where ``tools/build_ros_interfaces.sh``
puts them. Plain Python: no ROS needed to build one.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path


class SchemaError(LookupError):
    """A message type has no definition to build a schema from."""


def default_prefixes() -> list[Path]:
    """The Python prefix, then ``AMENT_PREFIX_PATH``'s entries."""
    return [Path(sys.prefix)] + [Path(p) for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]


class MessageDefinitions:
    """Schema text per message type, the unknown packages read from ``.msg`` files once each.

    Parameters
    ----------
    prefixes : install prefixes searched for ``share/<pkg>/msg`` (default: :func:`default_prefixes`)
    """

    def __init__(self, prefixes: list[Path] | None = None) -> None:
        from rosbags.typesys import Stores, get_typestore

        self.store = get_typestore(Stores.ROS2_JAZZY)
        self.prefixes = default_prefixes() if prefixes is None else list(prefixes)
        self._read: set[str] = set()

    def schema(self, type_name: str) -> str:
        """The concatenated definition of ``type_name`` (``pkg/msg/Name``), its own text first.

        Raises
        ------
        SchemaError
            Not a message type (a service or action name, say), or no definition found.
        """
        parts = type_name.split("/")
        if len(parts) != 3 or parts[1] != "msg" or not all(parts):
            raise SchemaError(f"{type_name!r} is not a message type pkg/msg/Name")
        if type_name not in self.store.fielddefs:
            self._read_package(parts[0], type_name)
        try:
            text, _md5 = self.store.generate_msgdef(type_name, ros_version=2)
        except Exception as e:  # noqa: BLE001 - rosbags raises its own error types for an unresolved reference
            raise SchemaError(f"{type_name}: {e}") from e
        return text

    def _read_package(self, pkg: str, type_name: str) -> None:
        """Register every ``.msg`` of ``pkg`` (references within a package then resolve)."""
        from rosbags.typesys import get_types_from_msg

        if pkg in self._read:
            raise SchemaError(f"{type_name}: package {pkg} has no such message")
        self._read.add(pkg)
        for prefix in self.prefixes:
            folder = prefix / "share" / pkg / "msg"
            if folder.is_dir():
                types = {}
                for f in sorted(folder.glob("*.msg")):
                    types.update(get_types_from_msg(f.read_text(), f"{pkg}/msg/{f.stem}"))
                self.store.register(types)
                if type_name not in self.store.fielddefs:
                    raise SchemaError(f"{type_name}: not in {folder}")
                return
        raise SchemaError(f"{type_name}: no share/{pkg}/msg under {', '.join(str(p) for p in self.prefixes)}")
