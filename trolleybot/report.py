"""What every benchmark and report records: the machine, the versions and the command."""

from __future__ import annotations

import contextlib
import json
import os
import platform
import sys
from importlib import metadata
from pathlib import Path
from typing import Any


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def machine_info() -> dict[str, Any]:
    """Host facts for a benchmark report."""
    mem = None
    with contextlib.suppress(ValueError, OSError, AttributeError):  # not every OS names these
        mem = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30
    return {
        "hostname": platform.node(),
        "os": platform.platform(),
        "cpu": _cpu_model(),
        "cpu_count": os.cpu_count(),
        "memory_gib": round(mem, 1) if mem else None,
    }


def versions(*packages: str) -> dict[str, str]:
    """Installed versions of ``packages`` (``"missing"`` where not installed), plus Python's."""
    out = {"python": sys.version.split()[0]}
    for name in ("trolleybot", *packages):
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "missing"
    return out


def command_line() -> str:
    """The command that is running, as typed."""
    return " ".join([Path(sys.argv[0]).name, *sys.argv[1:]])


@contextlib.contextmanager
def atomic_path(path: str | Path):
    """A temporary path beside ``path`` (same suffix, so writers that go by it still do) that
    replaces ``path`` once the ``with`` block has written it; removed if the block fails."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp{path.suffix}")
    try:
        yield tmp
        if not tmp.is_file():
            raise OSError(f"{path}: nothing was written")
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def write_image(path: str | Path, bgr, params: list[int] | None = None) -> Path:
    """Write a BGR image with OpenCV, whole or not at all (see :func:`atomic_path`)."""
    import cv2  # noqa: PLC0415 - report.py is imported by commands that never draw

    with atomic_path(path) as tmp:
        if not cv2.imwrite(str(tmp), bgr, params or []):
            raise OSError(f"{path}: OpenCV could not write the image")
    return Path(path)


def write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` to ``path`` whole or not at all: into a temporary file beside it, then
    renamed over it (a reader never sees half a report; an interrupted write leaves the old one)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        tmp.write_text(text)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path


def write_json(path: str | Path, data: dict[str, Any]) -> Path:
    """Write ``data`` as indented JSON (atomically, see :func:`write_text`), creating the parent folder."""
    return write_text(path, json.dumps(data, indent=2) + "\n")


def report_header(*packages: str) -> dict[str, Any]:
    """The head of every benchmark report: the command, the machine and the versions of ``packages``."""
    return {"command": command_line(), "machine": machine_info(), "versions": versions(*packages)}


def stats(values, *, scale: float = 1.0, suffix: str = "", which: tuple[str, ...] = ("median", "p90", "max", "n")) -> dict[str, float | int | None]:
    """Summary figures of ``values`` (times ``scale``), keyed by ``which`` plus ``suffix``:
    ``median``, ``mean``, ``max``, ``pNN`` (a percentile) and ``n`` (the count, never suffixed).
    With no values every figure is None (and ``n`` 0)."""
    import numpy as np  # noqa: PLC0415 - report.py is imported by commands that never need numpy

    a = np.asarray(list(values), np.float64) * scale
    out: dict[str, float | int | None] = {}
    for key in which:
        if key == "n":
            out["n"] = len(a)
            continue
        if not len(a):
            out[key + suffix] = None
        elif key == "median":
            out[key + suffix] = float(np.median(a))
        elif key == "mean":
            out[key + suffix] = float(a.mean())
        elif key == "max":
            out[key + suffix] = float(a.max())
        elif key.startswith("p") and key[1:].isdigit():
            out[key + suffix] = float(np.percentile(a, int(key[1:])))
        else:
            raise ValueError(f"unknown figure {key!r}: median, mean, max, pNN or n")
    return out
