"""Free space from depth: rays through a track's box, and the tracks dropped for it."""

from __future__ import annotations

import math

import numpy as np

from trolleybot.behaviour.executive import MissionExecutive
from trolleybot.frames import Pose2
from trolleybot.perception.localise import TrolleyPose
from trolleybot.perception.pipeline import Percept
from trolleybot.planning.seen_through import rays_through_box
from trolleybot.settings import load_planning, load_robot, load_scene, load_trolley

ROBOT, TROLLEY, PLANNING = load_robot(), load_trolley(), load_planning()
HALF = (TROLLEY.length_m / 2, TROLLEY.width_m / 2)


def _wall(x: float, y0: float, y1: float, n: int = 200) -> np.ndarray:
    return np.column_stack((np.full(n, x), np.linspace(y0, y1, n)))


def test_rays_to_a_wall_behind_an_empty_box_pass_through_it_and_those_beside_it_do_not():
    box = np.array([1.5, 0.0])
    inside, through = rays_through_box(_wall(4.0, -2.0, 2.0), np.zeros(2), box, 0.0, HALF, 0.3)
    # the box (0.52 m wide at 1.5 m) shadows |y| <= 0.26 * 4 / 1.5 of the wall, give or take its depth
    expect = np.sum(np.abs(np.linspace(-2.0, 2.0, 200)) <= HALF[1] * 4.0 / (1.5 - HALF[0]))
    assert inside == 0 and 0.6 * expect <= through <= expect
    assert rays_through_box(_wall(4.0, 1.5, 2.0), np.zeros(2), box, 0.0, HALF, 0.3) == (0, 0)  # rays that miss it


def test_rays_ending_on_the_box_or_just_past_it_are_not_through():
    box = np.array([1.5, 0.0])
    face = _wall(1.5 - HALF[0] + 0.01, -0.2, 0.2)  # the near face of a trolley standing there
    assert rays_through_box(face, np.zeros(2), box, 0.0, HALF, 0.3) == (len(face), 0)
    just_past = _wall(1.5 + HALF[0] + 0.2, -0.2, 0.2)  # the trolley itself, placed 0.2 m off
    assert rays_through_box(just_past, np.zeros(2), box, 0.0, HALF, 0.3) == (0, 0)
    assert rays_through_box(just_past, np.zeros(2), box, 0.0, HALF, 0.1)[1] == len(just_past)


def test_the_box_turned_and_rays_along_its_axes():
    box = np.array([2.0, 1.0])
    turned = rays_through_box(np.array([[4.0, 2.0]]), np.zeros(2), box, math.atan2(1.0, 2.0), HALF, 0.3)
    assert turned == (0, 1)  # along the box's long axis, through both ends
    # a ray passing 0.35 m beside the centre of a box across it (its long side, 0.79 m, facing the
    # camera) goes through it, and past it when the box stands along the ray (0.52 m wide)
    ray_end = np.array([[4.0, 0.7]])
    assert rays_through_box(ray_end, np.zeros(2), np.array([2.0, 0.0]), math.pi / 2, HALF, 0.3) == (0, 1)
    assert rays_through_box(ray_end, np.zeros(2), np.array([2.0, 0.0]), 0.0, HALF, 0.3) == (0, 0)
    # rays parallel to the box's x axis: through it along its centre line, past it outside its slab
    assert rays_through_box(np.array([[4.0, 1.0]]), np.array([0.0, 1.0]), box, 0.0, HALF, 0.3) == (0, 1)
    assert rays_through_box(np.array([[4.0, 1.5]]), np.array([0.0, 1.5]), box, 0.0, HALF, 0.3) == (0, 0)
    assert rays_through_box(np.array([[4.0, 0.0]]), np.array([0.0, 1.0]), box, 0.0, HALF, 0.3) == (0, 0)  # slants under it
    assert rays_through_box(np.zeros((0, 2)), np.zeros(2), box, 0.0, HALF, 0.3) == (0, 0)


def _world_with_track(at_base: Pose2):
    """A world model with a confirmed track at ``at_base`` (base_link of the start pose), last
    detected at t = 0.2 s."""
    start = Pose2(-4.0, 0.0, 0.0)
    world = MissionExecutive(load_scene("one_trolley"), start, ROBOT, TROLLEY, PLANNING, 0.05).ctx.world
    pose = TrolleyPose(at_base.x, at_base.y, at_base.yaw, np.diag([0.05**2, 0.05**2, 0.01]), "umcp", 6, 0.9)
    odom = world.start.inverse().compose(start)
    for k in range(3):
        world.tracker.update(0.1 * k, [pose], odom)
    assert len(world.tracker.confirmed()) == 1
    return world, odom


def _percept(t: float, obstacles: np.ndarray) -> Percept:
    return Percept(t, (), (), obstacles)


def test_a_close_track_that_depth_sees_through_is_dropped_once_undetected():
    """Nearer than "plain view" (where a whole trolley is not in the image) a track stayed
    whatever the camera saw; now depth seeing through its box drops it."""
    cam = ROBOT.camera_mount
    world, odom = _world_with_track(Pose2(cam.x_m + 0.8, 0.0, 0.0))
    behind = _wall(cam.x_m + 2.5, -1.0, 1.0)
    world.track(1.0, _percept(1.0, behind), [], odom)
    assert len(world.tracker.confirmed()) == 1  # undetected 0.8 s: not yet
    world.track(2.0, _percept(2.0, behind), [], odom)
    assert world.tracker.confirmed() == []


def test_a_close_track_whose_box_stops_the_rays_stays():
    cam = ROBOT.camera_mount
    world, odom = _world_with_track(Pose2(cam.x_m + 0.8, 0.0, 0.0))
    panel = _wall(cam.x_m + 0.8 - HALF[0] + 0.02, -0.25, 0.25)  # its rear panel
    behind = _wall(cam.x_m + 2.5, -1.0, 1.0)
    world.track(2.0, _percept(2.0, np.vstack((panel, behind))), [], odom)
    assert len(world.tracker.confirmed()) == 1
    world.track(2.1, _percept(2.1, np.zeros((0, 2))), [], odom)  # nothing seen: no evidence either way
    assert len(world.tracker.confirmed()) == 1
