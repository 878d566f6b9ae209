"""Latency in sim time: a percept reaches the executive late and carried to the present; a
command reaches the motors a control period later."""

from __future__ import annotations

import math

import numpy as np
import pytest

from trolleybot.frames import Pose2
from trolleybot.perception.localise import TrolleyPose
from trolleybot.perception.pipeline import Percept
from trolleybot.sim.missions.delay import CommandQueue, PerceptQueue


def _percept(t: float) -> Percept:
    pose = TrolleyPose(3.0, 0.0, 0.0, np.diag([0.01, 0.01, 0.001]), "umcp", 6, 0.9)
    return Percept(t, (pose,), (), np.array([[2.0, 0.5]]), (), True)


def test_a_percept_is_handed_over_after_the_latency_carried_to_where_the_robot_is_then():
    q = PerceptQueue(0.1)
    odom_then = Pose2(0.0, 0.0, 0.0)
    q.push(_percept(1.0), odom_then)
    assert q.pop(1.05, Pose2(0.02, 0.0, 0.0)) is None  # still in flight
    now = Pose2(0.04, 0.0, math.radians(2.0))  # the robot drove 4 cm and turned 2 deg meanwhile
    p = q.pop(1.10, now)
    assert p is not None and p.t == 1.0  # the frame's time stays the frame's
    seen = now.inverse().compose(odom_then).compose(Pose2(3.0, 0.0, 0.0))
    assert (p.poses[0].x_m, p.poses[0].y_m, p.poses[0].yaw_rad) == pytest.approx((seen.x, seen.y, seen.yaw))
    assert p.obstacles[0] == pytest.approx(now.inverse().compose(odom_then).transform_points(np.array([[2.0, 0.5]]))[0])
    assert len(q) == 0 and q.pop(2.0, now) is None


def test_without_latency_a_percept_is_handed_over_at_once_unchanged():
    q = PerceptQueue(0.0)
    p = _percept(1.0)
    q.push(p, Pose2(0.0, 0.0, 0.0))
    assert q.pop(1.0, Pose2(1.0, 2.0, 0.3)) is p


def test_of_two_percepts_due_at_once_the_newer_is_handed_over():
    q = PerceptQueue(0.1)
    q.push(_percept(1.0), Pose2(0.0, 0.0, 0.0))
    q.push(_percept(1.05), Pose2(0.0, 0.0, 0.0))
    assert q.pop(1.2, Pose2(0.0, 0.0, 0.0)).t == 1.05


def test_commands_reach_the_motors_a_period_late_and_bad_latencies_are_refused():
    q = CommandQueue(1, "stop")
    assert [q.pass_on(c) for c in ("a", "b", "c")] == ["stop", "a", "b"]
    assert CommandQueue(0, "stop").pass_on("a") == "a"
    with pytest.raises(ValueError, match="latency"):
        PerceptQueue(float("nan"))
    with pytest.raises(ValueError, match="latency"):
        CommandQueue(-1, "stop")
