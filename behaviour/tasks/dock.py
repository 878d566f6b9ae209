"""Dock: MPC docking onto the refined pose, refreshed by rear-plane fits while the panel is far
enough for depth, each fit carried through the odometry heading drift the fits show
(``dock_fits.py``) to the end of the dock; stop while depth shows someone on the way."""

from __future__ import annotations

import math

from trolleybot.behaviour.executive_config import RobotCommand, RobotState
from trolleybot.behaviour.tasks.context import MissionContext, Outcome, Task


class WayClock:
    """How long the way to the dock has been blocked; the clock restarts on a clear check."""

    def __init__(self) -> None:
        self.since_t: float | None = None

    def reset(self) -> None:
        self.since_t = None

    def blocked_for(self, t: float) -> float:
        """Seconds blocked, this check at ``t`` included."""
        if self.since_t is None:
            self.since_t = t
        return t - self.since_t


class Dock(Task):
    """Events: ``docked``, ``dock_out_of_tolerance`` (sets ``ctx.retry``), ``path_blocked``."""

    def __init__(self) -> None:
        self.settled_s = 0.0  # standing still this long
        self.way = WayClock()

    def enter(self, ctx: MissionContext, robot: RobotState) -> None:
        self.settled_s = 0.0
        self.way.reset()
        ctx.controller.stop()

    def step(self, ctx: MissionContext, robot: RobotState) -> Outcome:
        pose, cfg, dock, world = ctx.pose, ctx.cfg, ctx.dock, ctx.world
        drift = None
        if len(dock.fits):
            # the fits carried to where odometry will stand at the dock pose (one fixed-point step:
            # the dock pose moves by millimetres with the target)
            goal = dock.dock_pose(ctx.target)
            drift = dock.fits.estimate(ctx.odometry_m + pose.inverse().compose(goal).x, (goal.x, goal.y))
            ctx.target = drift.target
        goal = dock.dock_pose(ctx.target)
        if robot.t - world.obstacles_t <= cfg.obstacle_max_age_s and len(world.obstacles_map):
            why = dock.way_blocked(pose, ctx.target, world.obstacles_map, world, ctx.held_at())
            if why and self.way.blocked_for(robot.t) > cfg.dock_way_wait_s:
                return ctx.halt(), ("path_blocked", f"{why} for {cfg.dock_way_wait_s:.0f} s")
            if why:
                self.settled_s = 0.0
                return ctx.halt(), None
            self.way.reset()
        ctx.controller.dock((goal.x, goal.y, goal.yaw))
        cmd = ctx.controller.step(robot.t, (pose.x, pose.y, pose.yaw), robot.twist)
        still = abs(cmd.v) < cfg.dock_still_m_s and abs(cmd.omega) < cfg.dock_still_rad_s and abs(robot.twist[0]) < cfg.dock_still_m_s
        self.settled_s = self.settled_s + ctx.dt if still else 0.0
        if self.settled_s < cfg.dock_settle_s:
            return RobotCommand(cmd.v, cmd.omega), None
        err = goal.inverse().compose(pose)
        detail = f"{err.x * 1000:+.1f} mm along, {err.y * 1000:+.1f} mm across, {math.degrees(err.yaw):+.2f} deg (odometry)"
        if drift is not None and drift.turn_rad_per_m:
            detail += f"; odometry heading drift from {drift.fits} fits: {math.degrees(drift.turn_rad_per_m):+.2f} deg/m"
        ctx.controller.stop()
        ok = dock.docked(err)
        ctx.retry = not ok
        return RobotCommand(), ("docked" if ok else "dock_out_of_tolerance", detail)
