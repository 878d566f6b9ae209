"""Camera images as they arrive over the wire (sensor_msgs/Image fields), checked and decoded.

Plain numpy, no ROS: ``perception/node.py`` passes a message's fields in, so a malformed image
(an encoding we do not take, a size or row step that does not match its data) is an
``ImageError`` that names what was wrong, tested without ROS installed.

Colour: ``rgb8`` or ``bgr8``. Depth: ``32FC1`` (metres, NaN = no return) or ``16UC1``
(millimetres, 0 = no return), the RealSense driver's default.
"""

from __future__ import annotations

import numpy as np

from trolleybot.perception.detector import ImageError

COLOUR_ENCODINGS = ("rgb8", "bgr8")
DEPTH_ENCODINGS = ("32FC1", "16UC1")
_CHANNELS = {"rgb8": 3, "bgr8": 3, "32FC1": 1, "16UC1": 1}
_DTYPE = {"rgb8": np.uint8, "bgr8": np.uint8, "32FC1": np.float32, "16UC1": np.uint16}


def _rows(encoding: str, height: int, width: int, step: int, data: bytes, is_bigendian: bool) -> np.ndarray:
    if height <= 0 or width <= 0:
        raise ImageError(f"{encoding} image of size {width}x{height}: empty")
    dtype = np.dtype(_DTYPE[encoding]).newbyteorder(">" if is_bigendian else "<")
    row = width * _CHANNELS[encoding] * dtype.itemsize
    if step < row:
        raise ImageError(f"{encoding} image {width}x{height}: step {step} is shorter than a row of {row} bytes")
    if len(data) != step * height:
        raise ImageError(f"{encoding} image {width}x{height} with step {step}: expected {step * height} bytes, got {len(data)}")
    buf = np.frombuffer(data, np.uint8).reshape(height, step)[:, :row]
    out = np.ascontiguousarray(buf).view(dtype).reshape(height, width, _CHANNELS[encoding])
    return out.astype(dtype.newbyteorder("="), copy=False)


def decode_colour(encoding: str, height: int, width: int, step: int, data: bytes, is_bigendian: bool = False) -> np.ndarray:
    """``(H, W, 3)`` uint8 RGB from an Image's fields; ``ImageError`` if they do not add up."""
    if encoding not in COLOUR_ENCODINGS:
        raise ImageError(f"colour image encoding '{encoding}' is not supported; expected one of {list(COLOUR_ENCODINGS)}")
    img = _rows(encoding, height, width, step, data, is_bigendian)
    return img[:, :, ::-1].copy() if encoding == "bgr8" else img


def decode_depth(encoding: str, height: int, width: int, step: int, data: bytes, is_bigendian: bool = False) -> np.ndarray:
    """``(H, W)`` float32 metres (NaN = no return) from an Image's fields."""
    if encoding not in DEPTH_ENCODINGS:
        raise ImageError(f"depth image encoding '{encoding}' is not supported; expected one of {list(DEPTH_ENCODINGS)}")
    d = _rows(encoding, height, width, step, data, is_bigendian)[:, :, 0]
    if encoding == "16UC1":
        m = d.astype(np.float32) / 1000.0
        m[d == 0] = np.nan
        return m
    return d.astype(np.float32, copy=True)


def encode_colour(rgb: np.ndarray) -> tuple[str, int, int, int, bytes]:
    """(encoding, height, width, step, data) of an ``(H, W, 3)`` uint8 RGB image."""
    if rgb.dtype != np.uint8 or rgb.ndim != 3 or rgb.shape[2] != 3:
        raise ImageError(f"expected (H, W, 3) uint8 RGB, got {rgb.dtype} of shape {rgb.shape}")
    h, w = rgb.shape[:2]
    return "rgb8", h, w, w * 3, np.ascontiguousarray(rgb).tobytes()


def encode_depth(depth: np.ndarray) -> tuple[str, int, int, int, bytes]:
    """(encoding, height, width, step, data) of an ``(H, W)`` float depth map in metres."""
    if depth.dtype.kind != "f" or depth.ndim != 2:
        raise ImageError(f"expected (H, W) float depth in metres, got {depth.dtype} of shape {depth.shape}")
    h, w = depth.shape
    return "32FC1", h, w, w * 4, np.ascontiguousarray(depth, dtype="<f4").tobytes()
