"""Colour image files read whole or refused: empty, truncated, unreadable or of the wrong size.

OpenCV decodes a JPEG cut short without a word, the missing rows grey; a model scored on it, or
a pose taken from it, would be wrong without anyone knowing. Every reader of image files
(``perceive``, ``evaluate``, training, the dataset tools) goes through :func:`read_colour`.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from trolleybot.perception.detector import ImageError


def colour_problem(data: bytes) -> str:
    """Why the bytes of an image file are not a whole image, or "" (format by signature)."""
    if not data:
        return "empty file"
    if data[:2] == b"\xff\xd8" and not data.rstrip(b"\x00").endswith(b"\xff\xd9"):
        return f"truncated JPEG ({len(data)} bytes, no end-of-image marker)"
    if data[:8] == b"\x89PNG\r\n\x1a\n" and b"IEND" not in data[-16:]:
        return f"truncated PNG ({len(data)} bytes, no IEND chunk)"
    return ""


def read_colour(path: str | Path, size: tuple[int, int] | None = None) -> np.ndarray:
    """The RGB ``(H, W, 3)`` uint8 image of ``path``; ``ImageError`` naming the file when it is
    missing, empty, truncated, not an image, or not ``size`` = (width, height) when given."""
    path = Path(path)
    if not path.is_file():
        raise ImageError(f"{path}: no such image file")
    data = path.read_bytes()
    why = colour_problem(data)
    if why:
        raise ImageError(f"{path}: {why}")
    bgr = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_COLOR)
    if bgr is None:
        raise ImageError(f"{path}: not a readable image (corrupt or unsupported format)")
    if size is not None and (bgr.shape[1], bgr.shape[0]) != tuple(size):
        raise ImageError(f"{path}: the image is {bgr.shape[1]}x{bgr.shape[0]} but its record says {size[0]}x{size[1]}")
    return cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
