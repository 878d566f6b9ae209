"""Images over the wire: round trips and every malformed case named."""

from __future__ import annotations

import numpy as np
import pytest

from trolleybot.perception.detector import ImageError
from trolleybot.perception.image_wire import decode_colour, decode_depth, encode_colour, encode_depth


def test_colour_and_depth_round_trip():
    rng = np.random.default_rng(0)
    rgb = rng.integers(0, 256, (48, 64, 3), dtype=np.uint8)
    assert np.array_equal(decode_colour(*encode_colour(rgb)), rgb)
    depth = rng.uniform(0.3, 10.0, (48, 64)).astype(np.float32)
    depth[3, 4] = np.nan
    back = decode_depth(*encode_depth(depth))
    assert back.dtype == np.float32 and np.array_equal(back, depth, equal_nan=True)


def test_bgr_is_swapped_and_padded_rows_are_cut():
    rgb = np.arange(2 * 3 * 3, dtype=np.uint8).reshape(2, 3, 3)
    step = 3 * 3 + 3  # each row padded by 3 bytes
    data = b"".join(rgb[r, :, ::-1].tobytes() + b"\0\0\0" for r in range(2))
    assert np.array_equal(decode_colour("bgr8", 2, 3, step, data), rgb)


def test_16_bit_millimetres_become_metres_with_zero_as_no_return():
    mm = np.array([[0, 1000], [2500, 65535]], dtype="<u2")
    d = decode_depth("16UC1", 2, 2, 4, mm.tobytes())
    assert np.isnan(d[0, 0]) and d[0, 1] == 1.0 and d[1, 0] == 2.5
    big = decode_depth("16UC1", 2, 2, 4, mm.astype(">u2").tobytes(), is_bigendian=True)
    assert np.array_equal(big, d, equal_nan=True)


@pytest.mark.parametrize(
    "args, match",
    [
        (("mono8", 2, 2, 2, bytes(4)), "encoding 'mono8' is not supported"),
        (("rgb8", 2, 2, 6, bytes(10)), "expected 12 bytes, got 10"),
        (("rgb8", 2, 2, 4, bytes(8)), "step 4 is shorter than a row of 6 bytes"),
        (("rgb8", 0, 2, 6, b""), "empty"),
    ],
)
def test_malformed_colour_images_name_the_fault(args, match):
    with pytest.raises(ImageError, match=match):
        decode_colour(*args)


def test_malformed_depth_images_name_the_fault():
    with pytest.raises(ImageError, match="depth image encoding 'rgb8'"):
        decode_depth("rgb8", 2, 2, 6, bytes(12))
    with pytest.raises(ImageError, match="expected 16 bytes"):
        decode_depth("32FC1", 2, 2, 8, bytes(12))
    with pytest.raises(ImageError, match="uint8 RGB"):
        encode_colour(np.zeros((2, 2), np.uint8))
