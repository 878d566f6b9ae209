"""Manipulator moves shared by grasp, release and back-off: Ruckig joint moves as position targets."""

from __future__ import annotations

from trolleybot.behaviour.executive_config import RobotState
from trolleybot.behaviour.tasks.context import MissionContext
from trolleybot.control.manipulator import JointMove, plan_move


class JointMover:
    """Position targets along a Ruckig move to a target; a new target plans a new move."""

    def __init__(self) -> None:
        self.move: JointMove | None = None
        self.t0 = 0.0  # s, the move's start

    def reset(self) -> None:
        self.move = None

    def command(self, ctx: MissionContext, robot: RobotState, target: tuple[float, float, float], reach_speed_m_s: float | None = None) -> tuple[tuple[float, float, float], bool]:
        """This period's targets (lift, reach, gripper; m) towards ``target`` (also kept in
        ``ctx.joints``), the reach no faster than ``reach_speed_m_s`` (m/s) when given, and True
        once the move has ended."""
        if self.move is None or self.move.target != target:
            self.move, self.t0 = plan_move(robot.joints, target, ctx.robot_cfg.manipulator, reach_speed_m_s), robot.t
        ctx.joints = self.move.at(robot.t - self.t0)
        return ctx.joints, robot.t - self.t0 >= self.move.duration_s


def opened(ctx: MissionContext) -> tuple[float, float, float]:
    """The gripper open and the reach retracted, at the lift it has now."""
    m = ctx.robot_cfg.manipulator
    return (float(ctx.joints[0]), m.reach_range_m[0], m.gripper_open_m)
