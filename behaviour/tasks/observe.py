"""Observe and search: stand, turn a full circle while the tracker collects trolleys, then decide.

The circle's depth points are matched to the map (``planning/relocalise.py``) to correct
odometry drift. A circle that found no trolley but saw something the map does not explain (a
person, mostly), or stood near a pillar whose far side no earlier circle saw, looks again from a
step aside before it concludes that none is left (``planning/viewpoints.py``): search drives to
that viewpoint first.

A search keeps within its state's time limit. The drive to a viewpoint gets what the limit leaves
once the full turn there is set aside; a viewpoint farther than that (its path's duration plus the
time to catch up with the reference's end) is not driven to, and the robot turns where it stands
instead. So a look from aside that cannot be made ends the search with its usual event
(``none_left``, ``nothing_seen``) rather than the mission with a timeout.
"""

from __future__ import annotations

import math
from enum import Enum

from trolleybot.behaviour.executive_config import RobotCommand, RobotState
from trolleybot.behaviour.state_machine import State
from trolleybot.behaviour.tasks.context import Arrival, MissionContext, Outcome, Scan, Task
from trolleybot.frames import Pose2
from trolleybot.planning.footprint import robot_footprint
from trolleybot.planning.planner import PlanningError
from trolleybot.planning.profile import time_parameterise
from trolleybot.planning.viewpoints import Occluder, occluders, pillar_occluders, viewpoints


class ObservePhase(Enum):
    LOOK = "look"  # stand, then turn a full circle
    GO = "go"  # drive to the viewpoint first (search)


class Observe(Task):
    """Observe and search. Events: ``trolley_found``, ``nothing_seen`` (searching for a lost
    target), ``view_blocked`` (look again from aside), ``none_left``."""

    def __init__(self) -> None:
        self.phase = ObservePhase.LOOK
        self.scan = Scan(0.0)
        self.arrival = Arrival()

    def enter(self, ctx: MissionContext, robot: RobotState) -> None:
        self.phase = ObservePhase.LOOK
        self.arrival.reset()
        self.scan = Scan(robot.t)
        ctx.world.start_scan()
        ctx.controller.stop()
        if ctx.machine.state == State.SEARCH and ctx.viewpoint is not None:
            self._start_go(ctx, robot)

    def step(self, ctx: MissionContext, robot: RobotState) -> Outcome:
        pose = ctx.pose
        if ctx.wanted is not None and len(ctx.world.delivered) >= ctx.wanted:
            return RobotCommand(), ("none_left", f"{len(ctx.world.delivered)} delivered, as many as the mission asked for")
        if self.phase is ObservePhase.GO:
            cmd = self._go(ctx, robot)
            if cmd is not None:
                return cmd, None
            self.phase, self.scan = ObservePhase.LOOK, Scan(robot.t)
            ctx.world.start_scan()
            ctx.controller.stop()
        if robot.t - self.scan.t0 < ctx.cfg.observe_still_s:
            return RobotCommand(), None
        if not self.scan.advance(pose.yaw):
            return RobotCommand(0.0, ctx.cfg.scan_rate_rad_s), None
        ctx.relocalise(robot.t)
        ctx.scan_spots.append(ctx.pose)
        found = ctx.world.candidates()
        if found:
            # the nearest, a trolley given up before (a person stood in the way) only when no other is left
            tid, p = min(found, key=lambda c: (ctx.world.give_ups(c[1]), math.hypot(c[1].x - pose.x, c[1].y - pose.y)))
            # a trolley refine fitted before (then lost it) keeps the end its panel named
            ctx.target_id, ctx.target = tid, ctx.oriented(p)
            ctx.restages, ctx.staging_scanned, ctx.staged_for = 0, False, None
            ctx.viewpoint, ctx.viewpoints_used = None, []
            return RobotCommand(), ("trolley_found", f"track {tid} at ({p.x:.2f}, {p.y:.2f}) m, yaw {math.degrees(ctx.target.yaw):.0f} deg")
        view = self._next_viewpoint(ctx, pose)
        ctx.viewpoint = view[0] if view is not None else None
        if ctx.target is not None:  # searching for a target we lost: the machine counts the tries
            where = f"; next look from ({view[0].x:.2f}, {view[0].y:.2f}) m" if view is not None else ""
            return RobotCommand(), ("nothing_seen", f"full turn without a trolley{where}")
        if view is not None and len(ctx.viewpoints_used) < ctx.cfg.max_viewpoints:
            v, occ = view
            ctx.viewpoints_used.append(v)
            return RobotCommand(), ("view_blocked", f"{occ.what} {occ.range_m:.1f} m away at ({occ.centre[0]:.2f}, {occ.centre[1]:.2f}) m may hide a trolley: look from ({v.x:.2f}, {v.y:.2f}) m")
        ctx.viewpoint = None
        return RobotCommand(), ("none_left", f"{len(ctx.world.delivered)} delivered, {len(ctx.viewpoints_used)} looks from aside")

    def _next_viewpoint(self, ctx: MissionContext, pose: Pose2) -> tuple[Pose2, Occluder] | None:
        """A viewpoint behind the nearest occluder of the scan just done (people and the like, or a
        pillar whose far side no earlier scan saw), or None."""
        cfg = ctx.cfg.viewpoint
        pts = ctx.people_points(also=ctx.world.given_up)
        occ = occluders(pts, pose, cfg) if len(pts) else []
        occ = sorted(occ + pillar_occluders(ctx.world.static_map, pose, ctx.scan_spots[:-1], cfg), key=lambda o: o.range_m)
        found = viewpoints(pose, occ, ctx.world.static_map, pts, ctx.viewpoints_used, cfg) if occ else []
        return found[0] if found else None

    def _drive_budget_s(self, ctx: MissionContext) -> float:
        """Seconds of the state's time limit (if it has one) left for driving once the full turn
        (standing still, one circle at the scan rate, and as long again for slow starts) is set aside."""
        limit = ctx.machine.cfg.timeouts_s.get(ctx.machine.state.value)
        if limit is None:
            return math.inf
        return limit - 2.0 * (ctx.cfg.observe_still_s + 2.0 * math.pi / ctx.cfg.scan_rate_rad_s)

    def _start_go(self, ctx: MissionContext, robot: RobotState) -> None:
        """Plan a path to the viewpoint and follow it (phase ``GO``); if none, or if it cannot be
        driven within the drive budget, scan from here."""
        goal, ctx.viewpoint = ctx.viewpoint, None
        try:
            path = ctx.planner(ctx.world.planning_map(ctx.target_id, True, ctx.held_at())).plan(ctx.pose, goal, robot_footprint(ctx.robot_cfg))
        except PlanningError:
            return  # the place to look from is out of reach: look from here
        traj = time_parameterise(path.poses, ctx.cfg.approach_limits, ctx.dt)
        if traj.duration_s + ctx.cfg.arrive_extra_s > self._drive_budget_s(ctx):
            return  # too far to drive there and still turn within the time limit: look from here
        ctx.follow(traj, goal, robot.t)
        ctx.last_pose, ctx.last_t = ctx.pose, robot.t
        self.phase = ObservePhase.GO

    def _go(self, ctx: MissionContext, robot: RobotState) -> RobotCommand | None:
        """A step towards the viewpoint; None once there (or ``arrive_extra_s`` after the
        reference ended), blocked, or a trolley came into view."""
        pose = ctx.pose
        ctx.last_pose, ctx.last_t = pose, robot.t
        if ctx.path_blocked(pose) or ctx.world.candidates():
            return None
        cmd = ctx.controller.step(robot.t, (pose.x, pose.y, pose.yaw), robot.twist)
        if self.arrival.check(ctx, robot, pose, ctx.cfg.arrive_tolerance_m, ctx.cfg.arrive_extra_s) is not None:
            return None
        return RobotCommand(cmd.v, cmd.omega)
