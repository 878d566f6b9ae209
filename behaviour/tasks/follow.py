"""Approach and transport: MPC tracking of the planned path; stop when depth shows something on
the path ahead, plan again when the target's estimate has moved."""

from __future__ import annotations

import math

from trolleybot.behaviour.executive_config import RobotCommand, RobotState
from trolleybot.behaviour.state_machine import State
from trolleybot.behaviour.tasks.context import Arrival, MissionContext, Outcome, Task
from trolleybot.frames import Pose2, wrap_angle


class Follow(Task):
    """Events: ``path_blocked``, ``target_moved`` (approach only), ``arrived``."""

    def __init__(self) -> None:
        self.arrival = Arrival()

    def enter(self, ctx: MissionContext, robot: RobotState) -> None:
        self.arrival.reset()

    def step(self, ctx: MissionContext, robot: RobotState) -> Outcome:
        pose = ctx.pose
        ctx.last_pose, ctx.last_t = pose, robot.t
        if ctx.path_blocked(pose):
            return ctx.halt(), ("path_blocked", "an obstacle in depth on the path ahead")
        if ctx.machine.state == State.APPROACH:
            moved = self._target_moved(ctx, pose)
            if moved:
                return ctx.halt(), ("target_moved", moved)
        cmd = ctx.controller.step(robot.t, (pose.x, pose.y, pose.yaw), robot.twist)
        err = self.arrival.check(ctx, robot, pose, ctx.cfg.arrive_tolerance_m, ctx.cfg.arrive_extra_s)
        if err is not None:
            ctx.trajectory = None
            return ctx.halt(), ("arrived", f"{err:.3f} m from the goal")
        return RobotCommand(cmd.v, cmd.omega), None

    @staticmethod
    def _target_moved(ctx: MissionContext, pose: Pose2) -> str:
        """Take the target's track as its estimate; why to plan again (its staging pose moved
        ``replan_shift_m`` or ``replan_turn_deg`` while the robot is still far), or ""."""
        tr = ctx.target_track()
        if tr is None:
            return ""
        ctx.target = ctx.keep_end(ctx.world.track_pose(tr), tr.method)  # the front/rear hypothesis of plan.py
        goal = ctx.dock.staging_pose(ctx.target, ctx.staging_m)
        shift = math.hypot(goal.x - ctx.plan_goal.x, goal.y - ctx.plan_goal.y)
        turn = abs(math.degrees(float(wrap_angle(goal.yaw - ctx.plan_goal.yaw))))
        far = math.hypot(pose.x - ctx.plan_goal.x, pose.y - ctx.plan_goal.y) > ctx.cfg.replan_min_distance_m
        if far and (shift > ctx.cfg.replan_shift_m or turn > ctx.cfg.replan_turn_deg):
            return f"staging pose moved {shift:.2f} m, {turn:.0f} deg ({tr.method})"
        return ""
