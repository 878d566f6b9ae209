"""Viewpoints behind occluders: where to look from when a person hides the floor behind them."""

import math

import numpy as np

from trolleybot.frames import Pose2
from trolleybot.planning.viewpoints import ViewpointConfig, occluders, viewpoints
from trolleybot.planning.world import WorldMap
from trolleybot.settings import load_scene

WORLD = WorldMap(load_scene("one_trolley"))  # 20 x 14 m hall, pillars at (+-3, +-3)


def _person(x: float, y: float, toward: tuple[float, float]) -> np.ndarray:
    """Depth points on the side of a person at (x, y) that faces ``toward``."""
    d = np.array(toward) - (x, y)
    u = d / np.linalg.norm(d)
    n = np.array([-u[1], u[0]])
    return np.array([np.array([x, y]) + 0.2 * u + s * n for s in np.linspace(-0.2, 0.2, 5)])


def _segment_distance(a, b, p) -> float:
    a, b, p = map(np.asarray, (a, b, p))
    s = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0, 1)
    return float(np.linalg.norm(a + s * (b - a) - p))


def test_a_person_on_the_line_of_sight_gets_a_viewpoint_that_sees_past_them():
    robot = Pose2(-5.0, 0.0, 0.0)
    pts = _person(-2.5, 0.0, (-5.0, 0.0))
    occ = occluders(pts, robot)
    assert len(occ) == 1 and abs(occ[0].range_m - 2.3) < 0.05 and occ[0].half_width_m <= 0.21
    (view, which), *_ = viewpoints(robot, occ, WORLD, pts, [])
    assert which == occ[0]
    # a step aside, clear of the map, looking past the person: a trolley 2.5 m behind them is in plain sight
    assert abs(view.x - robot.x) < 1e-9 and 1.0 <= abs(view.y) <= 2.0
    assert WORLD.clearance(np.array([[view.x, view.y]]))[0] > 0.6
    assert _segment_distance((view.x, view.y), (0.0, 0.0), (-2.5, 0.0)) > 0.5
    to_trolley = math.degrees(math.atan2(0.0 - view.y, 0.0 - view.x) - view.yaw)
    assert abs(to_trolley) < 20.0  # within the image's half width


def test_viewpoints_already_used_are_not_offered_again_and_the_other_side_is():
    robot = Pose2(-5.0, 0.0, 0.0)
    pts = _person(-2.5, 0.0, (-5.0, 0.0))
    occ = occluders(pts, robot)
    first = viewpoints(robot, occ, WORLD, pts, [])[0][0]
    second = viewpoints(robot, occ, WORLD, pts, [first])[0][0]
    assert math.hypot(first.x - second.x, first.y - second.y) > 1.0 and np.sign(first.y) != np.sign(second.y)


def test_clusters_come_nearest_first_and_walls_or_far_points_are_no_occluders():
    robot = Pose2(0.0, -1.0, 0.0)
    near, far = _person(2.0, -1.0, (0.0, -1.0)), _person(0.0, 2.5, (0.0, -1.0))
    wall_like = np.column_stack((np.full(30, 3.5), np.linspace(-3.5, 0.5, 30)))  # 4 m long: not a person
    too_far = _person(7.5, -1.0, (0.0, -1.0))
    occ = occluders(np.vstack((far, wall_like, near, too_far)), robot)
    assert [round(o.range_m, 1) for o in occ] == [1.8, 3.3]


def test_no_viewpoint_when_behind_the_occluder_is_a_wall():
    robot = Pose2(6.0, 0.0, 0.0)
    pts = _person(8.6, 0.0, (6.0, 0.0))  # the hall's wall is at x = 10: nothing can stand behind
    occ = occluders(pts, robot, ViewpointConfig())
    assert len(occ) == 1 and viewpoints(robot, occ, WORLD, pts, []) == []


def test_a_pillar_hides_the_floor_behind_it_until_an_earlier_scan_saw_that_floor():
    from trolleybot.planning.viewpoints import pillar_occluders

    robot = Pose2(-5.5, 3.0, 0.0)  # the pillar at (-3, 3) 2.5 m ahead, a trolley could stand behind it
    (occ,) = pillar_occluders(WORLD, robot, [])
    assert occ.centre == (-3.0, 3.0) and abs(occ.range_m - 2.5) < 1e-9 and "pillar" in occ.what
    (view, which), *_ = viewpoints(robot, [occ], WORLD, np.zeros((0, 2)), [])
    assert which == occ and _segment_distance((view.x, view.y), (-1.15, 3.0), (-3.0, 3.0)) > 0.35 + 0.3  # sees past it
    # a scan made from where that floor was in plain sight: nothing is hidden any more
    assert pillar_occluders(WORLD, robot, [Pose2(-2.0, 0.0, 0.0)]) == []
    # one made behind the same pillar on the same line, or too far away, saw nothing of it
    assert len(pillar_occluders(WORLD, robot, [Pose2(-9.0, 3.0, 0.0)])) == 1
    assert len(pillar_occluders(WORLD, robot, [Pose2(9.5, -6.5, 0.0)])) == 1
    # beyond the occluder range a pillar is not an occluder at all
    assert pillar_occluders(WORLD, Pose2(-9.5, -6.5, 0.0), []) == []
