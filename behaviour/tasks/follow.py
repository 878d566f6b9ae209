"""Approach and transport: MPC tracking of the planned path; stop when depth shows something on
the path ahead, plan again when the target's estimate has moved."""

from __future__ import annotations

import math

from trolleybot.behaviour.executive_config import RobotCommand, RobotState
from trolleybot.behaviour.state_machine import State
from trolleybot.behaviour.tasks.context import Arrival, MissionContext, Outcome, Task
from trolleybot.frames import Pose2, wrap_angle


class Follow(Task):
    """Events: ``path_blocked``, ``target_moved`` or ``estimate_turned`` (approach only), ``arrived``."""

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
            moved = self._target_moved(ctx, pose, robot.t)
            if moved:
                return ctx.halt(), moved
        cmd = ctx.controller.step(robot.t, (pose.x, pose.y, pose.yaw), robot.twist)
        err = self.arrival.check(ctx, robot, pose, ctx.cfg.arrive_tolerance_m, ctx.cfg.arrive_extra_s)
        if err is not None:
            ctx.trajectory = None
            return ctx.halt(), ("arrived", f"{err:.3f} m from the goal")
        return RobotCommand(cmd.v, cmd.omega), None

    @staticmethod
    def _target_moved(ctx: MissionContext, pose: Pose2, t: float) -> tuple[str, str] | None:
        """Take the target's track as its estimate while the robot is still far (beyond
        ``replan_min_distance_m`` of the staging pose, and the camera beyond
        ``keypoint_min_range_m`` of the target's estimate) and the track was measured within
        ``track_fresh_s`` of ``t``; the event to plan again on (its staging pose moved
        ``replan_shift_m`` or ``replan_turn_deg``), or None.

        Both distances count, and the bearing: a restage's path may loop away from the staging
        pose while it passes close to the trolley or turns it to the image's edge, and there
        keypoint poses came 54-83 deg off and sent the robot to the trolley's side (paper_grid,
        generated under ``d435i``).

        A track not measured since brings no news of the trolley, and may be older than the
        estimate: a ghost of close-range keypoints (60-110 deg off) that took the target's track
        over, then went unseen, sent the robot back from a staging pose planned on rear-plane
        fits (paper_grid under ``d435i``).

        ``target_moved`` when the trolley's position moved ``replan_shift_m`` from the one
        planned for; else ``estimate_turned``: keypoint yaws from afar swing by 20-30 deg while a
        walker hides part of the trolley (occlusion/walking_along), and five such replans in ten
        seconds used to give the trolley up as "kept moving"."""
        tr = ctx.target_track()
        if tr is None or t - tr.last_t > ctx.cfg.track_fresh_s:
            return None
        seen = ctx.keep_end(ctx.world.track_pose(tr), tr.method)  # the front/rear hypothesis of plan.py
        planned = ctx.staged_for[0] if ctx.staged_for is not None else ctx.target
        moved = math.hypot(seen.x - planned.x, seen.y - planned.y)
        far = math.hypot(pose.x - ctx.plan_goal.x, pose.y - ctx.plan_goal.y) > ctx.cfg.replan_min_distance_m
        if not (far and Follow._in_full_view(ctx, pose)):
            # near the staging pose refine fits the panel where the target's estimate puts it (the
            # cue), and close in, or at the image's edge, the trolley is cut and gives keypoint
            # yaws 40-110 deg off: the estimate from afar stands until the fits correct it
            if moved > ctx.cfg.replan_shift_m:
                # the target's track jumped: close in the network loses the target (its handle
                # leaves the image) while it finds a neighbour at the image's edge, whose keypoint
                # pose can pull the unseen target's track aside and merge it with the neighbour's
                # (clutter/row_of_three, 0.75 m apart). Refine looks where the plan said.
                ctx.let_go_of_target_track()
            return None
        ctx.target = seen
        goal = ctx.dock.staging_pose(ctx.target, ctx.staging_m)
        shift = math.hypot(goal.x - ctx.plan_goal.x, goal.y - ctx.plan_goal.y)
        turn = abs(math.degrees(float(wrap_angle(goal.yaw - ctx.plan_goal.yaw))))
        if shift <= ctx.cfg.replan_shift_m and turn <= ctx.cfg.replan_turn_deg:
            return None
        detail = f"staging pose moved {shift:.2f} m, {turn:.0f} deg ({tr.method}); the trolley {moved:.2f} m"
        return ("target_moved" if moved > ctx.cfg.replan_shift_m else "estimate_turned"), detail

    @staticmethod
    def _in_full_view(ctx: MissionContext, pose: Pose2) -> bool:
        """Whether the target's estimate stands where the network sees the trolley whole: beyond
        ``keypoint_min_range_m`` of the camera, and its far edge (the bearing of its centre plus
        its angular half extent) within ``keypoint_max_bearing_deg`` of the camera's axis (the
        robot at ``pose``, map). Nearer, or at the image's edge, the trolley is cut and its
        keypoint yaws come 40-110 deg off."""
        if ctx.target is None:
            return True
        d, bearing = ctx.sight(ctx.target.x, ctx.target.y, pose)
        # the trolley's angular half extent: its half diagonal seen from d (3 deg at 9 m, 10 at 2.7)
        extent = math.degrees(math.atan2(math.hypot(ctx.trolley_cfg.length_m, ctx.trolley_cfg.width_m) / 2, d))
        return d > ctx.cfg.keypoint_min_range_m and abs(math.degrees(bearing)) + extent <= ctx.cfg.keypoint_max_bearing_deg
