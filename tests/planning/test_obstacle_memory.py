"""The depth obstacle memory: keeps what went out of view, forgets what the camera sees past."""

import math

import numpy as np
import pytest

from trolleybot.frames import Pose2
from trolleybot.planning.obstacle_memory import ObstacleMemory, ObstacleMemoryConfig


def _person(x: float, y: float) -> np.ndarray:
    """Depth points on the front of a person standing at (x, y), seen from the -x side."""
    return np.array([[x - 0.2, y + dy] for dy in np.linspace(-0.2, 0.2, 5)])


def _watch(mem: ObstacleMemory, t0: float, t1: float, pts: np.ndarray, cam: Pose2) -> None:
    """Frames every 0.1 s from t0 to t1 (s) that all show ``pts``."""
    for t in np.arange(t0, t1 + 1e-9, 0.1):
        mem.add(float(t), pts, cam)


def test_a_person_out_of_view_is_remembered_until_memory_s():
    mem = ObstacleMemory(ObstacleMemoryConfig(memory_s=10.0))
    cam = Pose2(0.0, 0.0, 0.0)
    _watch(mem, 0.0, 1.5, _person(2.0, 0.0), cam)  # standing there, seen for 1.5 s
    # the camera turns away: frames with nothing on them do not clear what is behind the camera
    away = Pose2(0.0, 0.0, math.pi)
    for t in np.arange(1.6, 11.0, 0.5):
        mem.add(float(t), np.zeros((0, 2)), away)
    pts = mem.points()
    assert len(pts) > 0 and np.all(np.abs(pts[:, 0] - 1.8) < 0.1)
    mem.add(12.0, np.zeros((0, 2)), away)
    assert len(mem) == 0


def test_a_walker_leaves_no_trail_but_whoever_stands_stays():
    mem = ObstacleMemory(ObstacleMemoryConfig(standing_s=1.0, passing_s=2.0, memory_s=30.0))
    cam = Pose2(0.0, 0.0, 0.0)
    _watch(mem, 0.0, 1.5, _person(3.0, 1.5), cam)  # standing
    for k, t in enumerate(np.arange(0.0, 1.5, 0.1)):  # walking across at 0.8 m/s
        mem.add(float(t), np.vstack((_person(3.0, 1.5), _person(2.0, -1.0 + 0.08 * k))), cam)
    away = Pose2(0.0, 0.0, math.pi)
    for t in np.arange(1.6, 5.0, 0.5):
        mem.add(float(t), np.zeros((0, 2)), away)
    pts = mem.points()
    assert len(pts) > 0 and np.all(np.abs(pts[:, 0] - 2.8) < 0.1)  # the walker's cells are gone


def test_looking_past_where_someone_stood_forgets_them():
    mem = ObstacleMemory()
    cam = Pose2(0.0, 0.0, 0.0)
    mem.add(0.0, _person(2.0, 0.0), cam)
    assert len(mem) > 0
    mem.add(1.0, np.array([[3.5, 0.0], [3.5, 0.3], [3.5, -0.3]]), cam)  # a wall farther on: seen past the spot
    assert np.all(mem.points()[:, 0] > 3.0)


def test_a_nearer_obstacle_on_the_same_bearing_does_not_clear_one_behind_it():
    mem = ObstacleMemory()
    cam = Pose2(0.0, 0.0, 0.0)
    mem.add(0.0, _person(3.0, 0.0), cam)
    mem.add(1.0, _person(1.5, 0.0), cam)  # someone steps in front: the first is hidden, not gone
    xs = mem.points()[:, 0]
    assert np.any(np.abs(xs - 2.8) < 0.1) and np.any(np.abs(xs - 1.3) < 0.1)


def test_cells_keep_their_latest_time_and_forget_near_drops_a_taken_trolley():
    mem = ObstacleMemory(ObstacleMemoryConfig(memory_s=5.0))
    cam = Pose2(0.0, 0.0, 0.0)
    _watch(mem, 0.0, 1.2, _person(2.0, 0.0), cam)
    cells = len(mem)
    _watch(mem, 2.5, 4.0, _person(2.0, 0.0), cam)  # seen again: its clock restarts
    assert len(mem) == cells
    mem.add(8.0, np.zeros((0, 2)), Pose2(0.0, 0.0, math.pi))
    assert len(mem) == cells
    mem.forget_near(np.array([[1.8, 0.0]]), 0.5)
    assert len(mem) == 0


def test_non_finite_points_are_refused():
    with pytest.raises(ValueError, match="finite"):
        ObstacleMemory().add(0.0, np.array([[np.nan, 1.0]]), Pose2(0.0, 0.0, 0.0))
