"""Grasp: reach to the grasp bar and close; the grasp switch says whether it holds."""

from __future__ import annotations

from enum import Enum

import numpy as np

from trolleybot.behaviour.executive_config import RobotCommand, RobotState
from trolleybot.behaviour.tasks.context import MissionContext, Outcome, Task
from trolleybot.behaviour.tasks.manipulator import JointMover


class GraspPhase(Enum):
    REFUSED = "refused"  # the bar is out of the gripper's reach: nothing to do
    REACH = "reach"
    CLOSE = "close"


class Grasp(Task):
    """Events: ``held``, ``grasp_refused`` (sets ``ctx.retry``: back off and dock again)."""

    def __init__(self) -> None:
        self.phase = GraspPhase.REACH
        self.mover = JointMover()
        self.open_at = (0.0, 0.0, 0.0)  # joint targets at the bar, gripper open (m)
        self.close_t = 0.0  # s, when closing began
        self.refusal = ""

    def enter(self, ctx: MissionContext, robot: RobotState) -> None:
        m = ctx.robot_cfg.manipulator
        self.mover.reset()
        bar = ctx.dock.grasp_reach(ctx.pose, ctx.target)
        if not bar.feasible:
            self.phase = GraspPhase.REFUSED
            self.refusal = f"grasp bar at {bar.ahead_m:.3f} m ahead, {bar.across_m * 1000:+.1f} mm across: out of the gripper's reach"
            return
        self.open_at = (float(np.clip(bar.lift_m, *m.lift_range_m)), float(bar.reach_m), m.gripper_open_m)
        self.phase = GraspPhase.REACH

    def step(self, ctx: MissionContext, robot: RobotState) -> Outcome:
        if self.phase is GraspPhase.REFUSED:
            ctx.retry = True
            return RobotCommand(joints=ctx.joints), ("grasp_refused", self.refusal)
        if self.phase is GraspPhase.REACH:
            joints, finished = self.mover.command(ctx, robot, self.open_at)
            if finished:
                self.phase, self.close_t = GraspPhase.CLOSE, robot.t
            return RobotCommand(joints=joints), None
        closed = (self.open_at[0], self.open_at[1], 0.0)
        joints, finished = self.mover.command(ctx, robot, closed)
        if robot.grasp == "holding":
            ctx.world.forget_trolley(ctx.target)  # it leaves with us: its tracks would stay where it stood
            ctx.blind_stagings.clear()  # and so do the staging poses refine found blind
            ctx.panel_ends.clear()  # and its fitted ends
            return RobotCommand(joints=joints), ("held", f"reach {closed[1] * 1000:.0f} mm")
        if robot.grasp == "refused" or (finished and robot.t - self.close_t > ctx.cfg.grasp_settle_s + self.mover.move.duration_s):
            ctx.retry = True
            return RobotCommand(joints=joints), ("grasp_refused", "the gripper closed on nothing")
        return RobotCommand(joints=joints), None
