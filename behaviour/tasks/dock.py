"""Dock: MPC docking onto the refined pose, refreshed by rear-plane fits while the panel is far
enough for depth, each fit carried through the odometry heading drift the fits show
(``dock_fits.py``) to the end of the dock; stop while depth shows someone on the way."""

from __future__ import annotations

import math

import numpy as np

from trolleybot.behaviour.executive_config import ExecutiveConfig, RobotCommand, RobotState
from trolleybot.behaviour.tasks.context import MissionContext, Outcome, Task


class WayClock:
    """How long the way to the dock has been blocked, and how long what blocks it has stood still.

    Someone crossing the way clears it in a second or two. Someone who stopped for the robot (a
    walker yields short of it, as people and the twin's walkers do) stands as long as the robot
    does: waiting ``dock_way_wait_s`` for them made the robot the other half of a standoff that
    ran a walker scenario out of time (occlusion/walking_along_yaw240 under d435i: three 8 s
    waits and as many replans). So a blocker whose nearest point on the way stays within
    ``dock_way_still_m`` for ``dock_way_still_s`` ends the wait then, and the robot makes room
    (``wait.py``).
    """

    def __init__(self) -> None:
        self.since_t: float | None = None  # s, blocked since
        self.still_t = 0.0  # s, the blocking point within dock_way_still_m of still_at since
        self.still_at: np.ndarray | None = None  # (2,) map

    def reset(self) -> None:
        self.since_t, self.still_at = None, None

    def update(self, t: float, hit: np.ndarray | None, still_m: float) -> None:
        """Record the check at ``t`` (s) that found ``hit`` ((2,) map: the point blocking the
        way, see ``TrolleyDock.way_hit``; None: the way is clear)."""
        if hit is None:
            self.reset()
            return
        if self.since_t is None:
            self.since_t = t
        if self.still_at is None or math.hypot(hit[0] - self.still_at[0], hit[1] - self.still_at[1]) > still_m:
            self.still_at, self.still_t = np.array(hit, dtype=float), t

    @property
    def blocked(self) -> bool:
        """Whether the last check found the way blocked."""
        return self.since_t is not None

    def over(self, t: float, cfg: ExecutiveConfig) -> str:
        """Why to stop waiting for the way at ``t`` (the detail of a ``path_blocked``), or "" to
        wait on (or go: the way is clear)."""
        if not self.blocked:
            return ""
        at = f"depth points at ({self.still_at[0]:.2f}, {self.still_at[1]:.2f}) m on the way to the dock pose"
        if t - self.still_t >= cfg.dock_way_still_s:
            return f"{at}, standing there {cfg.dock_way_still_s:.0f} s: make room"
        if t - self.since_t > cfg.dock_way_wait_s:
            return f"{at} for {cfg.dock_way_wait_s:.0f} s"
        return ""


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
            self.way.update(robot.t, dock.way_hit(pose, ctx.target, world.obstacles_map, world, ctx.held_at()), cfg.dock_way_still_m)
            why = self.way.over(robot.t, cfg)
            if why:
                return ctx.halt(), ("path_blocked", why)
            if self.way.blocked:
                self.settled_s = 0.0
                return ctx.halt(), None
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
