"""Plan: an OMPL path to the staging pose behind the target (or, holding a trolley, to a free
corral slot), time-parameterised by Ruckig, around the map, the tracked trolleys and the depth
obstacles of the last seconds (``planning/obstacle_memory.py``: what stood beside the robot is
out of view when it plans)."""

from __future__ import annotations

import math

import numpy as np

from trolleybot.behaviour.executive_config import RobotCommand, RobotState
from trolleybot.behaviour.tasks.context import EndSeen, MissionContext, Outcome, Task, flipped
from trolleybot.frames import Pose2
from trolleybot.planning.footprint import robot_footprint, transport_footprint
from trolleybot.planning.planner import GoalOccupied, Planner, PlanningError, StartOccupied
from trolleybot.planning.poses import corral_entry, release_pose
from trolleybot.planning.profile import Trajectory, time_parameterise
from trolleybot.planning.world import Rect, WorldMap


class Plan(Task):
    """Events: ``planned``, ``no_path`` (with what to look at or step away from while waiting)."""

    def step(self, ctx: MissionContext, robot: RobotState) -> Outcome:
        pose = ctx.pose
        ctx.last_pose = pose
        try:
            trajectory, goal = self._make_plan(ctx, pose)
        except PlanningError as e:
            ctx.look_at = self._blocker_near_goal(ctx, e.at if isinstance(e, GoalOccupied) else None)
            ctx.step_away_from = self._track_over_robot(ctx, pose) if isinstance(e, StartOccupied) else None
            return ctx.halt(), ("no_path", str(e))
        ctx.follow(trajectory, goal, robot.t)
        return RobotCommand(), ("planned", f"{'transport' if ctx.carrying else 'approach'} to ({goal.x:.2f}, {goal.y:.2f}) m, {trajectory.duration_s:.1f} s")

    def _make_plan(self, ctx: MissionContext, pose: Pose2) -> tuple[Trajectory, Pose2]:
        if ctx.carrying:
            if ctx.slots_used >= len(ctx.slots):
                raise PlanningError(f"the corral is full ({len(ctx.slots)} slots)")
            slot = ctx.slots[ctx.slots_used]
            goal = release_pose(slot, ctx.robot_cfg, ctx.trolley_cfg, ctx.plan_cfg)
            finish = slot.inverse().compose(corral_entry(ctx.scene)).x * -1 + ctx.cfg.corral_run_in_m
            footprint = transport_footprint(ctx.robot_cfg, ctx.trolley_cfg, ctx.plan_cfg.dock_gap_m)
            planner = ctx.planner(ctx.world.planning_map(ctx.target_id, False, ctx.held_at(), footprint.in_map(pose), ctx.track_clear_m))
            path = planner.plan(pose, goal, footprint, straight_finish_m=finish, turning_radius_m=ctx.cfg.transport_turning_radius_m)
            return time_parameterise(path.poses, ctx.cfg.transport_limits, ctx.dt), goal
        # no trolley stands where the robot stands: the tracks' uncertainty boxes stop short of it
        planner = ctx.planner(ctx.world.planning_map(ctx.target_id, True, ctx.held_at(), robot_footprint(ctx.robot_cfg).in_map(pose), ctx.track_clear_m))
        try:
            path, goal, ctx.staged_for = self._plan_to_staging(ctx, planner, pose, ctx.target)
        except GoalOccupied as e:
            if self._rear_known(ctx):
                raise  # the panel was seen: this is the rear, and something stands behind it
            at = e.at if e.at is not None else ctx.dock.staging_pose(ctx.target)
            fixed = ctx.planner(WorldMap(ctx.scene, ctx.world.trolley_obstacles(ctx.target_id, True, ctx.held_at())[0]))
            if fixed.is_free(at, robot_footprint(ctx.robot_cfg)):
                raise  # only depth points (people) are in the way: wait for them; the side is not in doubt
            if self._unchecked_tracks_near(ctx, at):
                raise  # look at the tracked trolleys there first (below)
            # the network mistakes a trolley's front for its rear now and then: a staging pose
            # inside furniture says so; the rear panel will tell at the other side
            path, goal, ctx.staged_for = self._plan_to_staging(ctx, planner, pose, flipped(ctx.target))
        ctx.target = ctx.staged_for[0]  # the end planned for is the hypothesis kept (see follow.py)
        return time_parameterise(path.poses, ctx.cfg.approach_limits, ctx.dt), goal

    @staticmethod
    def _unchecked_tracks_near(ctx: MissionContext, at: Pose2) -> bool:
        """Whether tracked trolleys other than the target stand within ``blocker_search_m`` of the
        staging pose ``at`` (map) that were not looked at for this before; they are marked looked
        at now. A track is no furniture: one pulled off its trolley by a bad detection (it had
        grown loose out of view) took the rear's staging pose of that trolley, and the plan
        went to the front, 50 s of a 180 s scenario (occlusion/crowd_of_three_yaw240, d435i).
        The no-path wait turns to it, and a track the frames do not bear out is dropped; one
        still there sends the plan to the other end."""
        near = [
            tr.id
            for tr, p in ctx.world.other_trolleys(ctx.target_id)
            if tr.id not in ctx.tracks_looked_at and math.hypot(p.x - at.x, p.y - at.y) < ctx.cfg.blocker_search_m
        ]
        ctx.tracks_looked_at |= set(near)
        return bool(near)

    @staticmethod
    def _rear_known(ctx: MissionContext) -> bool:
        """Whether the target's rear is known from rear-plane fits: refine's own (kept for the
        trolley across searches, ``MissionContext.panel_end``), or its track's while no staging
        pose of it was found blind (a flat face of luggage on the basket passes
        for a panel when the keypoint yaw takes the front for the rear; refine's fits at the
        staging pose are the ones to trust then)."""
        tr = ctx.target_track()
        return ctx.rear_from_panel(ctx.target) or (tr is not None and tr.method == "rear_plane" and not ctx.is_blind(ctx.target, either_end=True))

    @classmethod
    def _plan_to_staging(cls, ctx: MissionContext, planner: Planner, pose: Pose2, trolley: Pose2):
        """A path to the first free staging pose behind ``trolley``: the configured distance, then
        ``staging_fallbacks_m`` in order. Staging poses from which refine got no fit before are
        passed over, and once one of them was, the trolley's other end is tried too, unless its
        rear is known from the panel: instead of this end's distances when refine saw the front
        here, right after the same distance on this end when the keypoints named the other end,
        right after this end's farthest distance when it detected nothing, else after this end's
        (``EndSeen``).

        Returns ``(path, goal, (trolley hypothesis, distance m))``; GoalOccupied for the first
        candidate when none is free. When every candidate was found blind, the record of them
        is dropped and the configured order starts again (people move on)."""
        fp = robot_footprint(ctx.robot_cfg)
        distances = (ctx.plan_cfg.staging_distance_m, *ctx.cfg.staging_fallbacks_m)
        candidates = [(trolley, d) for d in distances]
        if any(ctx.is_blind(t, d) for t, d in candidates) and not cls._rear_known(ctx):
            other = [(flipped(trolley), d) for d in distances]
            if ctx.is_blind(trolley, seen=EndSeen.FRONT):
                # the front was seen at this end: its other distances would show the front again,
                # so the other end's are the only ones; none free is a wait for whoever stands
                # there (a track of a person or a ghost beside the rear must not send the robot
                # back to the front)
                candidates = other
            elif ctx.is_blind(trolley, seen=EndSeen.DOUBT):
                candidates = [candidates[0], other[0], *candidates[1:], *other[1:]]
            elif ctx.is_blind(trolley, seen=EndSeen.NOTHING):
                # the network detected nothing: the trolley too near (an estimate 0.27 m far),
                # half out of view beside the robot, or seen at an angle. 5 of the 6 such refines
                # in c1968ed's rerun stood behind the rear (the sixth staged for a wrong track);
                # each next plan took the front, and 3 of the 5 missions ran out of time. This
                # end from farthest first, the whole trolley in view, then the other end
                far = max(candidates, key=lambda c: c[1])
                candidates = [far, candidates[0], other[0], *(c for c in candidates[1:] if c != far), *other[1:]]
            else:
                # a panel-like face was seen, more likely hidden in part than the wrong end, so
                # this end's distances come first
                candidates = [*candidates, *other]
        seen = [c for c in candidates if not ctx.is_blind(*c)]
        if not seen:
            ctx.blind_stagings = [b for b in ctx.blind_stagings if math.hypot(b[0].x - trolley.x, b[0].y - trolley.y) >= ctx.cfg.same_trolley_m]
            seen = [(trolley, d) for d in distances]
        goals = [(ctx.dock.staging_pose(t, distance_m=d), (t, d)) for t, d in seen]
        goal, staged = next(((g, c) for g, c in goals if planner.is_free(g, fp)), goals[0])
        return planner.plan(pose, goal, fp), goal, staged

    @staticmethod
    def _track_over_robot(ctx: MissionContext, pose: Pose2) -> Pose2 | None:
        """The tracked trolley (map) whose uncertainty-grown box takes in the robot at ``pose``.

        The robot stands there, so that estimate is off, as keypoint poses from close by often
        are (0.7-1.7 m, or half a turn, with the wheels out of view): plans cannot leave a start
        inside it, and a better view needs distance."""
        if ctx.carrying:
            return None
        pts = robot_footprint(ctx.robot_cfg).in_map(pose)
        for ob, p in zip(*ctx.world.trolley_obstacles(ctx.target_id, True, ctx.held_at()), strict=True):
            if isinstance(ob, Rect) and ob.label.startswith("tracked trolley") and float(ob.distance(pts).min()) <= ctx.plan_cfg.clearance_margin_m:
                return p
        return None

    @staticmethod
    def _blocker_near_goal(ctx: MissionContext, at: Pose2 | None) -> np.ndarray | None:
        """What stands nearest the pose found taken ``at`` (map; None: the target's staging pose),
        within ``blocker_search_m``: a remembered depth point, or the centre of a tracked trolley
        other than the target (not one left in the corral). What to look at while waiting, so
        that the memory learns whether they are still there, and a track with nothing in its box
        is seen through and dropped (a false detection beside a walker, out of view behind the
        robot, otherwise keeps the staging pose taken)."""
        if ctx.carrying or ctx.target is None:
            return None
        goal = ctx.dock.staging_pose(ctx.target, ctx.staging_m) if at is None else at
        tracks = [p for _, p in ctx.world.other_trolleys(ctx.target_id)]
        pts = np.vstack([ctx.people_points(), np.array([[p.x, p.y] for p in tracks]).reshape(-1, 2)])
        if not len(pts):
            return None
        d = np.hypot(pts[:, 0] - goal.x, pts[:, 1] - goal.y)
        return pts[int(np.argmin(d))] if d.min() < ctx.cfg.blocker_search_m else None
