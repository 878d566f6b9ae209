"""Depth obstacle points: what stands on the floor is kept, the floor and far returns are not."""

from __future__ import annotations

import numpy as np
import pytest

from trolleybot.perception.detector import ImageError
from trolleybot.perception.obstacles import ObstacleConfig, depth_obstacles
from trolleybot.perception.perceive import default_camera


def _floor(cam) -> np.ndarray:
    """Depth (m) of a level floor seen by ``cam``; NaN above the horizon."""
    h = cam.height_above_floor
    rows = np.arange(cam.height, dtype=np.float64)[:, None] - cam.K[1, 2] + 0.5
    z = np.where(rows > 0, h * cam.K[1, 1] / np.maximum(rows, 1e-9), np.nan)
    return np.broadcast_to(z, (cam.height, cam.width)).astype(np.float32).copy()


def test_a_box_ahead_is_found_and_the_floor_is_not():
    cam = default_camera()
    depth = _floor(cam)
    assert len(depth_obstacles(depth, cam)) == 0
    depth[100:300, 280:360] = 2.0  # a 2 m-away face, 0.37-1.02 m above the floor
    pts = depth_obstacles(depth, cam)
    assert len(pts) > 50
    assert np.allclose(pts[:, 0], cam.optical2base[0, 3] + 2.0, atol=1e-3)
    assert np.abs(pts[:, 1]).max() < 2.0 * 40 / cam.K[0, 0] + 0.01


def test_returns_beyond_the_range_and_nan_are_ignored():
    cam = default_camera()
    depth = np.full((cam.height, cam.width), np.nan, np.float32)
    depth[100:300, :] = ObstacleConfig().max_range_m + 1.0
    assert len(depth_obstacles(depth, cam)) == 0


def test_depth_of_the_wrong_kind_is_an_error():
    cam = default_camera()
    with pytest.raises(ImageError):
        depth_obstacles(np.zeros((cam.height, cam.width), np.uint16), cam)
    with pytest.raises(ImageError):
        depth_obstacles(np.zeros((10, 10), np.float32), cam)


def test_flying_pixels_between_a_near_face_and_the_wall_behind_it_are_not_obstacles():
    """A stereo matcher's edge pixels take depths between the two surfaces: free space, where
    nothing stands. Samples on either surface stay; the smear between them goes."""
    cam = default_camera()
    depth = _floor(cam)
    depth[60:340, :] = 3.5  # a wall
    depth[100:300, 280:360] = 2.0  # a face in front of it
    rng = np.random.default_rng(0)
    for c0 in (278, 279, 280, 281, 358, 359, 360, 361):  # two pixels each side of both edges
        depth[100:300, c0] = 2.0 + rng.random(200) * 1.5
    pts = depth_obstacles(depth, cam)
    x = pts[:, 0] - cam.optical2base[0, 3]
    cfg = ObstacleConfig()
    near, far = (np.abs(x - d) <= cfg.agree_rel * d + cfg.agree_abs_m for d in (2.0, 3.5))  # on a surface, within the noise allowed
    assert near.sum() > 50 and far.sum() > 50
    assert not np.any(~near & ~far), f"points in free space at {np.unique(np.round(x[~near & ~far], 2))} m"
