"""Manipulator moves through Ruckig: synchronised, within limits, rejecting bad targets."""

import numpy as np
import pytest

from trolleybot.control.manipulator import ManipulatorError, plan_move, sample
from trolleybot.settings import load_robot

CFG = load_robot().manipulator


def test_a_move_arrives_together_within_the_limits():
    move = plan_move((0.15, 0.0, 0.06), (0.30, 0.04, 0.0), CFG)
    p = sample(move, 0.01)
    assert np.allclose(p[0], (0.15, 0.0, 0.06)) and np.allclose(p[-1], (0.30, 0.04, 0.0))
    v = np.diff(p, axis=0) / 0.01
    assert np.all(np.abs(v) <= np.array([CFG.lift_speed_m_s, CFG.reach_speed_m_s, CFG.gripper_speed_m_s]) + 1e-6)
    # synchronised: every joint still moves in the last tenth of the move
    tail = p[int(0.9 * len(p)) :]
    assert np.all(np.ptp(tail, axis=0) > 0)
    assert move.at(move.duration_s + 5.0) == (0.30, 0.04, 0.0)


@pytest.mark.parametrize("target, match", [((0.9, 0.0, 0.0), "lift"), ((0.3, -0.1, 0.0), "reach"), ((0.3, 0.0, 0.2), "gripper"), ((float("nan"), 0.0, 0.0), "finite")])
def test_targets_outside_the_joints_are_rejected(target, match):
    with pytest.raises(ManipulatorError, match=match):
        plan_move((0.3, 0.0, 0.06), target, CFG)
