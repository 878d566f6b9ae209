"""Wait: stand for ``wait_s``, then plan again.

Blocked on the way to the dock, first back up ``make_room_m``: a person who stops for the robot
there would otherwise wait for it while it waits for them. With no path because a trolley
estimate takes in the robot's start, first step away from it; with no path because someone
stands near the goal, first turn to face them, so the obstacle memory learns whether they are
still there (out of view, it can only time them out), and when they stand within
``make_room_near_m`` of the robot, then back away from them ``make_room_m``: a walker who stopped
for the robot beside the staging pose waits as long as the robot waits for them.
"""

from __future__ import annotations

import math
from enum import Enum

import numpy as np

from trolleybot.behaviour.executive_config import RobotCommand, RobotState
from trolleybot.behaviour.state_machine import State
from trolleybot.behaviour.tasks.context import MissionContext, Outcome, Task
from trolleybot.control.collision import straight_line
from trolleybot.frames import Pose2
from trolleybot.planning.footprint import robot_footprint


class WaitPhase(Enum):
    WAIT = "wait"
    MAKE_ROOM = "make_room"  # a straight drive back (or ahead) first
    LOOK = "look"  # turning to face what blocks the goal first


class Wait(Task):
    """Event: ``wait_over``."""

    def __init__(self) -> None:
        self.phase = WaitPhase.WAIT
        self.since_t = 0.0  # s, the wait's clock
        self.room_from: np.ndarray | None = None  # (2,) map: after looking, back away from this

    def enter(self, ctx: MissionContext, robot: RobotState) -> None:
        self.phase, self.room_from = WaitPhase.WAIT, None
        ctx.controller.stop()
        self.since_t = robot.t
        pose, last = ctx.pose, ctx.machine.events[-1]
        if last.event == "path_blocked" and last.source in (State.REFINE, State.DOCK) and not ctx.carrying:
            self._drive_if_clear(ctx, robot, straight_line(pose, -ctx.cfg.make_room_m), ctx.people_points())
        elif last.event == "no_path" and ctx.step_away_from is not None:
            self._step_away(ctx, robot)
        elif last.event == "no_path" and ctx.look_at is not None:
            self.phase = WaitPhase.LOOK
            if math.hypot(ctx.look_at[0] - pose.x, ctx.look_at[1] - pose.y) < ctx.cfg.make_room_near_m and not ctx.carrying:
                self.room_from = np.array(ctx.look_at, dtype=float)

    def step(self, ctx: MissionContext, robot: RobotState) -> Outcome:
        pose = ctx.pose
        if self.phase is WaitPhase.MAKE_ROOM:
            cmd = ctx.controller.step(robot.t, (pose.x, pose.y, pose.yaw), robot.twist)
            if not ctx.controller.tracking_done(robot.t):
                return RobotCommand(cmd.v, cmd.omega), None
            ctx.controller.stop()
            self.phase, self.since_t = WaitPhase.WAIT, robot.t
        if self.phase is WaitPhase.LOOK:
            turn = ctx.look_turn(float(ctx.look_at[0]), float(ctx.look_at[1]))
            if turn is not None and robot.t - ctx.machine.entered_t < ctx.cfg.look_turn_s:
                return turn, None
            self.phase, self.since_t, ctx.look_at = WaitPhase.WAIT, robot.t, None
            if self.room_from is not None:
                self._make_room_from(ctx, robot, self.room_from)
                self.room_from = None
        if robot.t - self.since_t >= ctx.cfg.wait_s:
            return RobotCommand(), ("wait_over", "")
        return RobotCommand(), None

    def _step_away(self, ctx: MissionContext, robot: RobotState) -> None:
        """Drive ``make_room_m`` straight ahead or back, whichever leaves the trolley estimate
        that takes in the robot, when the map and the remembered depth points allow: the view
        from there is farther, and the next plan starts outside that estimate's box."""
        c, pose = ctx.step_away_from, ctx.pose
        ahead = math.cos(pose.yaw) * (pose.x - c.x) + math.sin(pose.yaw) * (pose.y - c.y) >= 0.0
        # every remembered point counts here, the trolley's own too: the estimate is off
        self._drive_if_clear(ctx, robot, straight_line(pose, ctx.cfg.make_room_m if ahead else -ctx.cfg.make_room_m), ctx.world.remembered_points(), first=1)
        ctx.step_away_from = None

    def _make_room_from(self, ctx: MissionContext, robot: RobotState, blocker: np.ndarray) -> None:
        """Drive ``make_room_m`` straight back or ahead, whichever ends farther from ``blocker``
        (2,) (map), when the tracked trolleys (the target too), the remembered depth points and
        the map leave room: turned to face them, that is straight away from them."""
        pose = ctx.pose
        lines = [straight_line(pose, s * ctx.cfg.make_room_m) for s in (-1.0, 1.0)]
        line = max(lines, key=lambda ln: math.hypot(ln[-1, 0] - blocker[0], ln[-1, 1] - blocker[1]))
        fp = robot_footprint(ctx.robot_cfg)
        trolleys = ctx.planner(ctx.world.planning_map(ctx.target_id, True, ctx.held_at(), fp.in_map(pose), ctx.track_clear_m))
        if trolleys.is_free(Pose2(*line[-1]), fp):
            self._drive_if_clear(ctx, robot, line, ctx.world.remembered_points(), first=1)

    def _drive_if_clear(self, ctx: MissionContext, robot: RobotState, line: np.ndarray, pts: np.ndarray, first: int = 0) -> None:
        """Follow the straight ``line (K, 3)`` (map) at back-off limits (phase ``MAKE_ROOM``) when
        the depth points ``pts (N, 2)`` clear its poses from ``first`` on and the map its end."""
        clear = ctx.checker.sweep_hit(pts, line[first:], ctx.cfg.block_margin_m, ctx.carrying) is None
        if clear and ctx.planner(ctx.world.static_map).is_free(Pose2(*line[-1]), robot_footprint(ctx.robot_cfg)):
            ctx.follow_line(line, robot.t)
            self.phase = WaitPhase.MAKE_ROOM
