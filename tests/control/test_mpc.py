"""The MPC on the kinematic unicycle: docking converges from many starts, paths are tracked,
and failures give zero velocity, not a crash."""

from __future__ import annotations

import math

import numpy as np
import pytest

from trolleybot.control.controller import ZERO, MotionController
from trolleybot.control.mpc import MpcError, UnicycleMpc, load_control, wheel_speeds
from trolleybot.planning.profile import ProfileLimits, time_parameterise


def _simulate(ctrl: MotionController, pose, steps: int, dt: float = 0.05):
    """Kinematic unicycle driven by the controller's twists at ``dt``."""
    x, y, yaw = pose
    v = w = 0.0
    for k in range(steps):
        tw = ctrl.step(k * dt, (x, y, yaw), (v, w))
        v, w = tw.v, tw.omega
        x += v * math.cos(yaw) * dt
        y += v * math.sin(yaw) * dt
        yaw += w * dt
    return x, y, yaw, v


@pytest.mark.parametrize("lateral", [-0.3, -0.1, 0.0, 0.15, 0.3])
@pytest.mark.parametrize("yaw_deg", [-20.0, 0.0, 20.0])
def test_docking_converges_from_staging_offsets(lateral, yaw_deg):
    ctrl = MotionController()
    dock = (1.0, 2.0, math.radians(30.0))
    c, s = math.cos(dock[2]), math.sin(dock[2])
    start = (dock[0] - 0.75 * c - lateral * s, dock[1] - 0.75 * s + lateral * c, dock[2] + math.radians(yaw_deg))
    ctrl.dock(dock)
    x, y, yaw, v = _simulate(ctrl, start, 300)
    dx, dy = x - dock[0], y - dock[1]
    assert abs(c * dx + s * dy) < 0.005  # longitudinal
    assert abs(-s * dx + c * dy) < 0.005  # lateral
    assert abs(math.degrees(yaw - dock[2])) < 0.3
    assert abs(v) < 0.01
    assert ctrl.last_error is None


def test_a_planned_path_is_tracked_closely():
    xs = np.linspace(0, 3, 61)
    path = np.column_stack((xs, 0.5 * np.sin(xs), np.arctan(0.5 * np.cos(xs))))
    tr = time_parameterise(path, ProfileLimits(0.5, 0.4, 2.0, 1.0, 2.0, 8.0), 0.05)
    ctrl = MotionController()
    ctrl.follow(tr, 0.0)
    x, y, yaw = path[0]
    v = w = 0.0
    worst = 0.0
    for k in range(int(tr.duration_s / 0.05) + 40):
        t = k * 0.05
        tw = ctrl.step(t, (x, y, yaw), (v, w))
        v, w = tw.v, tw.omega
        x, y, yaw = x + v * math.cos(yaw) * 0.05, y + v * math.sin(yaw) * 0.05, yaw + w * 0.05
        # the pose reached after this step against the reference at that time
        rx, ry = np.interp(t + 0.05, tr.t, tr.poses[:, 0]), np.interp(t + 0.05, tr.t, tr.poses[:, 1])
        worst = max(worst, math.hypot(x - rx, y - ry))
    assert worst < 0.03
    assert math.hypot(x - 3.0, y - 0.5 * math.sin(3.0)) < 0.01
    assert ctrl.tracking_done(k * 0.05)


def test_an_infeasible_problem_is_an_error_and_the_controller_stands_still():
    mpc = UnicycleMpc(load_control().mpc)
    # 3 m/s now, but the speed bound is 0.6 m/s from the next step on with 0.5 m/s^2: infeasible
    with pytest.raises(MpcError, match="every solver"):
        mpc.solve(np.array([0.0, 0.0, 0.0, 3.0, 0.0]), mpc.dock_reference(np.zeros(5), (1.0, 0.0, 0.0)), mpc.dock_weights())
    ctrl = MotionController()
    ctrl.dock((1.0, 0.0, 0.0))
    assert ctrl.step(0.0, (0.0, 0.0, 0.0), (3.0, 0.0)) == ZERO
    assert "MpcError" in ctrl.last_error
    assert ctrl.step(0.0, (float("nan"), 0.0, 0.0), (0.0, 0.0)) == ZERO
    assert "finite" in ctrl.last_error


def test_wheel_speeds_of_a_twist():
    left, right = wheel_speeds(0.4, 1.0, 0.34, 0.08)
    assert left == pytest.approx((0.4 - 0.17) / 0.08) and right == pytest.approx((0.4 + 0.17) / 0.08)
    with pytest.raises(ValueError, match="finite"):
        wheel_speeds(float("nan"), 0.0, 0.34, 0.08)


def test_bench_plan_counts_a_timed_out_plan_instead_of_stopping(monkeypatch):
    from trolleybot.control import bench
    from trolleybot.planning.planner import Planner, PlannerTimedOut

    def timed_out(self, *args, **kwargs):
        raise PlannerTimedOut("no path within 1.0 s")

    monkeypatch.setattr(Planner, "plan", timed_out)
    out = bench.bench_plan(load_control().follow_limits, repeats=1, grid_step=200)  # paper_grid placements 0, 200 and 400
    for figures in out.values():
        assert figures["approach_timeouts"] > 0 and figures["transport_timeouts"] == figures["approach_timeouts"]
        assert figures["approach_ms"]["n"] == 0 and figures["approach_ms"]["median"] is None and figures["approach_length_m_median"] is None
        assert figures["approach_drive_timeouts"] == 3 and figures["approach_drive_s"]["n"] == 0
