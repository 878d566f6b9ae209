"""Grasp: reach to the grasp bar, find it with the jaw beam, close; the grasp switch says whether it holds.

The bar's estimate (the refined trolley pose) carries the camera's unknown mounting error and the
fits' error, about as wide as the jaws' window (fingertips from a tube radius short of the bar's
axis to about as far past it, where the arm meets the bar). So the arm does not go to the
estimate: it reaches fast to ``grasp_search_m`` short of it, then slowly on until the beam across
the jaws' tips breaks on the bar's near side, and seats the tips a tube radius further, on the axis.
"""

from __future__ import annotations

from enum import Enum

import numpy as np

from trolleybot.behaviour.executive_config import RobotCommand, RobotState
from trolleybot.behaviour.tasks.context import MissionContext, Outcome, Task
from trolleybot.behaviour.tasks.manipulator import JointMover


class GraspPhase(Enum):
    REFUSED = "refused"  # the bar is out of the gripper's reach: nothing to do
    REACH = "reach"  # fast, to the search's start
    SEARCH = "search"  # slowly on, until the jaw beam breaks
    SEAT = "seat"  # the tips a tube radius past where the beam broke
    CLOSE = "close"


class Grasp(Task):
    """Events: ``held``, ``grasp_refused`` (sets ``ctx.retry``: back off and dock again)."""

    def __init__(self) -> None:
        self.phase = GraspPhase.REACH
        self.mover = JointMover()
        self.lift_m = 0.0
        self.estimate_m = 0.0  # reach that puts the fingertips on the bar's estimated axis
        self.search_m = (0.0, 0.0)  # reach where the search starts and where it gives up
        self.seat_m = 0.0  # reach that puts the fingertips on the axis the beam found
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
        lo, hi = m.reach_range_m
        self.lift_m = float(np.clip(bar.lift_m, *m.lift_range_m))
        self.estimate_m = float(bar.reach_m)
        self.search_m = (max(lo, bar.reach_m - ctx.cfg.grasp_search_m), min(hi, bar.reach_m + ctx.cfg.grasp_search_m))
        self.phase = GraspPhase.REACH

    def _found(self, ctx: MissionContext, robot: RobotState) -> None:
        """The beam broke at the measured reach: the tips are the beam's inset past the bar's near
        side; seat them on its axis, a tube radius past that side."""
        m = ctx.robot_cfg.manipulator
        self.seat_m = float(np.clip(robot.joints[1] + ctx.trolley_cfg.tube_radius_m - m.jaw_beam_inset_m, *m.reach_range_m))
        self.phase = GraspPhase.SEAT

    def step(self, ctx: MissionContext, robot: RobotState) -> Outcome:
        m = ctx.robot_cfg.manipulator
        if self.phase is GraspPhase.REFUSED:
            ctx.retry = True
            return RobotCommand(joints=ctx.joints), ("grasp_refused", self.refusal)
        if self.phase in (GraspPhase.REACH, GraspPhase.SEARCH) and robot.grasp == "in_jaws":
            self._found(ctx, robot)
        if self.phase is GraspPhase.REACH:
            joints, finished = self.mover.command(ctx, robot, (self.lift_m, self.search_m[0], m.gripper_open_m))
            if finished:
                self.phase = GraspPhase.SEARCH
            return RobotCommand(joints=joints), None
        if self.phase is GraspPhase.SEARCH:
            joints, finished = self.mover.command(ctx, robot, (self.lift_m, self.search_m[1], m.gripper_open_m), ctx.cfg.grasp_search_speed_m_s)
            if finished:
                ctx.retry = True
                lo, hi = (1000 * (s - self.estimate_m) for s in self.search_m)
                return RobotCommand(joints=joints), ("grasp_refused", f"the jaw beam did not break from {lo:+.0f} to {hi:+.0f} mm of the bar's estimate")
            return RobotCommand(joints=joints), None
        if self.phase is GraspPhase.SEAT:
            joints, finished = self.mover.command(ctx, robot, (self.lift_m, self.seat_m, m.gripper_open_m), ctx.cfg.grasp_search_speed_m_s)
            if finished:
                self.phase, self.close_t = GraspPhase.CLOSE, robot.t
            return RobotCommand(joints=joints), None
        joints, finished = self.mover.command(ctx, robot, (self.lift_m, self.seat_m, 0.0))
        if robot.grasp == "holding":
            ctx.world.forget_trolley(ctx.target)  # it leaves with us: its tracks would stay where it stood
            ctx.blind_stagings.clear()  # and so do the staging poses refine found blind
            ctx.panel_ends.clear()  # and its fitted ends
            found = 1000 * (self.seat_m - self.estimate_m)
            return RobotCommand(joints=joints), ("held", f"reach {self.seat_m * 1000:.0f} mm, the bar {found:+.1f} mm from its estimate")
        if robot.grasp == "refused" or (finished and robot.t - self.close_t > ctx.cfg.grasp_settle_s + self.mover.move.duration_s):
            ctx.retry = True
            return RobotCommand(joints=joints), ("grasp_refused", "the gripper closed on nothing")
        return RobotCommand(joints=joints), None
