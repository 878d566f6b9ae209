"""Refine: at the staging pose, average rear-plane fits of the target into its pose.

Before the first dock of a trolley the robot first turns a full circle matched to the map: the
transport leg after the grasp is driven blind (the held trolley fills the image), so it should
start from a map pose without the approach's odometry drift.
"""

from __future__ import annotations

import math
from enum import Enum

from trolleybot.behaviour.executive_config import RobotCommand, RobotState
from trolleybot.behaviour.tasks.context import EndSeen, MissionContext, Outcome, Scan, Task
from trolleybot.behaviour.tasks.dock import WayClock
from trolleybot.frames import Pose2
from trolleybot.perception.rear_plane import FACING_AWAY, NO_GRASP_BAR


def _beyond(off: Pose2, lateral_m: float, yaw_deg: float) -> bool:
    """Whether the robot's pose ``off`` in the staging pose's frame is more than ``lateral_m``
    aside of the trolley's axis or ``yaw_deg`` turned from it."""
    return abs(off.y) > lateral_m or abs(math.degrees(off.yaw)) > yaw_deg


class RefinePhase(Enum):
    SCAN = "scan"  # the staging scan first
    FACE = "face"  # then turning to face the target, when it stands off the image's centre
    FIT = "fit"  # facing the trolley, collecting fits


class Refine(Task):
    """Events: ``refined``, ``target_moved`` (stage again: the robot is off the refined axis,
    or no fit came and a fresh keypoint pose is there), ``target_lost``, ``path_blocked``."""

    def __init__(self) -> None:
        self.phase = RefinePhase.FIT
        self.scan = Scan(0.0)
        self.fit_t0 = -math.inf  # s, when the fits' clock could start (facing the trolley)
        self.face_t0 = -math.inf  # s, when the turn to face the target began
        self.arrival_checked = False  # the staging pose checked against the target's estimate
        self.way = WayClock()

    def enter(self, ctx: MissionContext, robot: RobotState) -> None:
        self.phase, self.fit_t0 = RefinePhase.FACE, -math.inf
        self.face_t0, self.arrival_checked = robot.t, False
        self.way.reset()
        ctx.controller.stop()
        ctx.dock.start_refine(ctx.target)
        if ctx.cfg.scan_at_staging and not ctx.staging_scanned:
            ctx.staging_scanned = True
            self.phase, self.scan = RefinePhase.SCAN, Scan(robot.t)
            ctx.world.start_scan()

    def step(self, ctx: MissionContext, robot: RobotState) -> Outcome:
        pose, cfg, dock = ctx.pose, ctx.cfg, ctx.dock
        if self.phase is RefinePhase.SCAN:
            if not self.scan.advance(pose.yaw):
                return RobotCommand(0.0, cfg.scan_rate_rad_s), None
            ctx.relocalise(robot.t)
            self.phase, self.face_t0 = RefinePhase.FACE, robot.t
            ctx.controller.stop()
            return RobotCommand(), None
        if self.phase is RefinePhase.FACE:
            if not self.arrival_checked and not len(dock.fits):
                # not counted against max_restages, which is the budget of the fits' restages:
                # two arrival restages once used it up, and the robot docked from 52 cm off the
                # refined axis (generated under d435i). The machine's max_replans bounds these
                goal = dock.staging_pose(ctx.target, ctx.staging_m)
                off = math.hypot(goal.x - pose.x, goal.y - pose.y)
                self.arrival_checked = True
                if off > cfg.arrival_restage_m:
                    return RobotCommand(), ("target_moved", f"the estimate puts the staging pose {off:.2f} m from here: stage again")
            turn = self._face(ctx, robot)
            if turn is not None:
                return turn, None
            self.phase, self.fit_t0 = RefinePhase.FIT, robot.t
        if len(dock.fits) >= cfg.refine_samples:
            ctx.target = dock.fits.estimate(ctx.odometry_m, (pose.x, pose.y)).target  # standing: the average
            ctx.note_panel()
            off = dock.staging_pose(ctx.target, ctx.staging_m).inverse().compose(pose)
            where = f"trolley at ({ctx.target.x:.3f}, {ctx.target.y:.3f}) m, {math.degrees(ctx.target.yaw):.1f} deg; robot {off.y * 100:+.1f} cm, {math.degrees(off.yaw):+.1f} deg off its axis"
            wide = _beyond(off, cfg.restage_lateral_m, cfg.restage_yaw_deg)
            if (wide and ctx.restages < cfg.max_restages) or _beyond(off, cfg.dock_capture_lateral_m, cfg.dock_capture_yaw_deg):
                ctx.restages += 1
                return RobotCommand(), ("target_moved", f"refined: {where}: stage again")
            held, event = self._way_held(ctx, robot)
            if held:
                return RobotCommand(), event
            return RobotCommand(), ("refined", f"{len(dock.fits)} rear-plane fits, {where}")
        # someone between the robot and the trolley hides it (a walker stops for the robot
        # there): that is a blocked way, not a lost trolley; wait, and make room for them to pass
        # once they stand (checked from the first step: the fits' clock is no measure of it)
        held, event = self._way_held(ctx, robot)
        if held:
            return RobotCommand(), event
        # the clock runs from the last fit taken: a panel half hidden (someone beside the line of
        # sight) gives a fit now and then, and those are worth waiting for
        t_fit = max(ctx.machine.entered_t, self.fit_t0, dock.fit_t)
        if robot.t - t_fit > cfg.refine_restage_s:
            if len(dock.fits):
                # a few fits, then none (someone stepped in): they place the trolley better than
                # any keypoint pose, and say which end this is
                ctx.target = dock.fits.estimate(ctx.odometry_m, (pose.x, pose.y)).target
                ctx.note_panel()
                ctx.mark_blind(EndSeen.REAR)
                why = f"{len(dock.fits)} rear-plane fits, then none for {cfg.refine_restage_s:.0f} s (frames: {dock.outcomes_text()})"
                return RobotCommand(), ("target_moved", f"{why}: new staging pose from the fits")
            # the next staging pose for this trolley is another (plan.py); the end planned for is in
            # doubt unless the target was seen here, its keypoints naming this end, its panel not
            # facing away and a face fitted here not lacking the grasp bar (a suitcase's face at
            # the trolley's front)
            lost = robot.t - dock.seen_t > cfg.refine_seen_s
            seen = ctx.keep_end(dock.seen_pose, "keypoints")
            front = dock.rear_reason == FACING_AWAY or dock.rear_reason.startswith(NO_GRASP_BAR)
            ctx.mark_blind(EndSeen.FRONT if front else EndSeen.NOTHING if lost else EndSeen.DOUBT if seen != dock.seen_pose else EndSeen.REAR)
            if lost:
                return RobotCommand(), ("target_lost", f"no detection of the target at the staging pose (frames: {dock.outcomes_text()})")
            ctx.target = seen
            return RobotCommand(), ("target_moved", f"no rear-plane fit from here ({dock.rear_reason}; frames: {dock.outcomes_text()}): new staging pose from the last sighting")
        return RobotCommand(), None

    def _face(self, ctx: MissionContext, robot: RobotState) -> RobotCommand | None:
        """The turn in place that puts the target's estimate on the camera's axis, or None once
        it is within ``look_aligned_deg`` (or after ``look_turn_s``, or once a fit came).

        The staging pose was planned for an earlier estimate of the target (and the staging scan
        ends a few degrees off): 15-20 deg off the axis at 1.2 m, the trolley runs out of the
        image, and the network, which needs most of it in view, found nothing there for the
        fits' whole wait (paper_grid under ``d435i``)."""
        if len(ctx.dock.fits) or robot.t - self.face_t0 > ctx.cfg.look_turn_s:
            return None
        return ctx.look_turn(ctx.target.x, ctx.target.y)

    def _way_held(self, ctx: MissionContext, robot: RobotState):
        """``(hold, event)``: hold while remembered points block the drive to the dock pose, for
        ``dock_way_wait_s`` or while they stand still ``dock_way_still_s`` (``WayClock``); then
        the event ``path_blocked``. The target's points are those at
        its estimate and at its last sighting here: with no fit yet, a staging pose planned from
        a keypoint estimate 30-40 cm off leaves the trolley's own points beside the estimate."""
        hit = ctx.dock.way_hit(ctx.pose, ctx.target, ctx.world.remembered_points(), ctx.world, ctx.held_at(), (ctx.dock.seen_pose,))
        was_blocked = self.way.blocked
        self.way.update(robot.t, hit, ctx.cfg.dock_way_still_m)
        if not self.way.blocked:
            if was_blocked:
                self.fit_t0 = robot.t  # clear again: the fits' clock starts afresh (whoever stood there hid the panel)
            return False, None
        why = self.way.over(robot.t, ctx.cfg)
        if why:
            return True, ("path_blocked", why)
        return True, None  # someone passing, most likely: wait here for the way to clear
