"""Depth obstacle points: what stands on the floor is kept, the floor and far returns are not."""

from __future__ import annotations

import numpy as np
import pytest

from trolleybot.perception import obstacles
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


def _floor_from(cam, optical2base: np.ndarray) -> np.ndarray:
    """Depth (m) of the floor (z = 0) seen through ``cam``'s intrinsics by a camera truly at
    ``optical2base``; NaN where a ray does not meet the floor."""
    v, u = np.mgrid[0 : cam.height, 0 : cam.width].astype(np.float64) + 0.5
    rays = np.stack(((u - cam.K[0, 2]) / cam.K[0, 0], (v - cam.K[1, 2]) / cam.K[1, 1], np.ones_like(u)), axis=-1)
    down = rays @ optical2base[2, :3]  # each ray's z in base_link per unit of optical depth
    with np.errstate(divide="ignore", invalid="ignore"):
        z = np.where(down < -1e-6, -optical2base[2, 3] / down, np.nan)
    return z.astype(np.float32)


def _mounted(cam, pitch_deg: float, drop_m: float) -> np.ndarray:
    """``cam``'s optical2base pitched up by ``pitch_deg`` about its optical x axis and ``drop_m`` lower."""
    a = np.radians(pitch_deg)
    rx = np.array([[1.0, 0.0, 0.0], [0.0, np.cos(a), np.sin(a)], [0.0, -np.sin(a), np.cos(a)]])
    true = cam.optical2base.copy()
    true[:3, :3] = cam.optical2base[:3, :3] @ rx
    true[2, 3] -= drop_m
    return true


def test_a_camera_tilted_from_its_mounting_does_not_see_the_far_floor_as_obstacles():
    """The d435i profile's mounting error (up to 0.5 deg, 1 cm, unknown to the robot) and a
    chassis on its casters lift the far floor: 1.2 deg up and 1 cm lower puts the floor 9 cm
    above the nominal one at 4 m, where the depth noise takes it past min_height_m. Heights are
    measured from the floor the frame shows, and a box on it is still found."""
    cam = default_camera()
    true = _mounted(cam, 1.2, 0.01)
    rng = np.random.default_rng(1)
    depth = _floor_from(cam, true)
    depth *= 1.0 + rng.normal(0.0, 0.005, depth.shape).astype(np.float32)
    # without the fit the floor's far band would be obstacles: check the premise
    nominal = ObstacleConfig(floor_min_samples=10**9)  # never enough floor: the nominal one
    assert len(obstacles.depth_obstacles(depth, cam, nominal)) > 20
    assert len(depth_obstacles(depth, cam)) == 0
    depth[150:300, 280:360] = 2.5  # a face 2.5 m away
    pts = depth_obstacles(depth, cam)
    assert len(pts) > 30 and np.allclose(pts[:, 0], cam.optical2base[0, 3] + 2.5, atol=0.05)
    a, b, c = obstacles.floor_plane(obstacles.sample_points(depth, cam))
    assert abs(abs(np.degrees(np.arctan(b))) - 1.2) < 0.15 and abs(c) < 0.002 and abs(a - (0.01 - cam.optical2base[0, 3] * b)) < 0.005  # the tilt about the camera, recovered


def test_a_frame_with_too_little_floor_keeps_the_nominal_one():
    cam = default_camera()
    depth = np.full((cam.height, cam.width), 1.5, np.float32)  # a wall 1.5 m ahead fills the view
    assert obstacles.floor_plane(obstacles.sample_points(depth, cam)) == (0.0, 0.0, 0.0)
    pts = depth_obstacles(depth, cam)
    z = obstacles.sample_points(depth, cam)[:, 2]
    assert len(pts) == int(np.sum((z > ObstacleConfig().min_height_m) & (z < ObstacleConfig().max_height_m)))
