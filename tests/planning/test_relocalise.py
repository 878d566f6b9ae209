"""Matching a scan's depth points to the map corrects odometry drift."""

import math

import numpy as np
import pytest

from trolleybot.frames import Pose2
from trolleybot.planning.relocalise import match_scan
from trolleybot.planning.world import WorldMap
from trolleybot.settings import load_scene


def _structure_points(world: WorldMap, near: np.ndarray, radius: float, n: int, rng) -> np.ndarray:
    """Points on the surfaces of the map's obstacles within ``radius`` of ``near`` (map frame)."""
    r = world.cfg.resolution_m
    rows, cols = np.nonzero((world.distance > 0) & (world.distance <= r))
    xy = np.column_stack((cols + 0.5, rows + 0.5)) * r + world.origin
    xy = xy[np.hypot(*(xy - near).T) < radius]
    return xy[rng.choice(len(xy), n)] + rng.normal(0, 0.01, (n, 2))


@pytest.mark.parametrize("drift", [Pose2(0.25, -0.15, math.radians(4.0)), Pose2(-0.1, 0.3, math.radians(-5.0))])
def test_a_drifted_odometry_is_put_back_on_the_map(drift):
    rng = np.random.default_rng(0)
    world = WorldMap(load_scene("default"))
    truth = Pose2(5.0, -2.0, 0.3)  # map <- odom as it really is
    pts_map = _structure_points(world, np.array([6.5, -3.5]), 4.5, 1500, rng)
    pts_odom = truth.inverse().transform_points(pts_map)
    believed = drift.compose(truth)  # what the drifted odometry says
    r = match_scan(world, pts_odom, believed)
    assert r.accepted, r.describe()
    err = truth.inverse().compose(r.map_from_odom)
    assert math.hypot(err.x, err.y) < 0.05 and abs(math.degrees(err.yaw)) < 0.5
    assert r.inliers_after > r.inliers_before


def test_too_few_points_change_nothing():
    world = WorldMap(load_scene("default"))
    start = Pose2(1.0, 2.0, 0.1)
    r = match_scan(world, np.zeros((10, 2)), start)
    assert not r.accepted and r.map_from_odom == start


def test_a_scan_that_already_fits_is_left_alone():
    rng = np.random.default_rng(1)
    world = WorldMap(load_scene("default"))
    truth = Pose2(-7.5, 0.0, 0.0)  # the start: the west wall 2.5 m away, points along it
    pts_map = _structure_points(world, np.array([-7.5, 0.0]), 4.0, 1500, rng)
    r = match_scan(world, truth.inverse().transform_points(pts_map), truth)
    err = truth.inverse().compose(r.map_from_odom)
    assert math.hypot(err.x, err.y) < 0.03 and abs(math.degrees(err.yaw)) < 0.3
