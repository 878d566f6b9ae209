"""Each task alone, on a context with no twin and no network: what it reports, and what it leaves.

The context is the executive's own (real world model, dock, controller and planner over the
one_trolley hall); the robot is moved by integrating the commands (a perfect drive), and the
manipulator follows its targets exactly.
"""

from __future__ import annotations

import math
import re
from dataclasses import replace

import numpy as np
import pytest

from trolleybot.behaviour.executive import MissionExecutive, RobotCommand, RobotState
from trolleybot.behaviour.state_machine import State
from trolleybot.behaviour.tasks.back_off import BackOff
from trolleybot.behaviour.tasks.context import EndSeen, MissionContext, TrolleyOutcome
from trolleybot.behaviour.tasks.dock import Dock
from trolleybot.behaviour.tasks.follow import Follow
from trolleybot.behaviour.tasks.grasp import Grasp, GraspPhase
from trolleybot.behaviour.tasks.observe import Observe
from trolleybot.behaviour.tasks.plan import Plan
from trolleybot.behaviour.tasks.refine import Refine, RefinePhase
from trolleybot.behaviour.tasks.release import Release
from trolleybot.frames import Pose2
from trolleybot.perception.localise import TrolleyPose
from trolleybot.perception.pipeline import Percept
from trolleybot.perception.rear_plane import FACING_AWAY, NO_GRASP_BAR, RearPlaneResult
from trolleybot.planning.footprint import robot_footprint
from trolleybot.settings import load_planning, load_robot, load_scene, load_trolley

ROBOT, TROLLEY, PLANNING = load_robot(), load_trolley(), load_planning()
START = Pose2(-4.0, 0.0, 0.0)
TROLLEY_AT = Pose2(0.0, 0.0, 0.0)
DT = 0.05


def _context(state: State = State.OBSERVE) -> MissionContext:
    ctx = MissionExecutive(load_scene("one_trolley"), START, ROBOT, TROLLEY, PLANNING, DT).ctx
    ctx.machine.state = state
    ctx.pose = START
    return ctx


class _Robot:
    """A perfect drive and manipulator: odometry integrates the commands."""

    def __init__(self, ctx: MissionContext, at: Pose2, t: float = 0.0, grasp: str = "open") -> None:
        self.ctx, self.odom, self.t, self.grasp = ctx, ctx.world.start.inverse().compose(at), t, grasp
        self.twist, self.joints = (0.0, 0.0), ctx.joints
        ctx.pose = at

    def state(self) -> RobotState:
        return RobotState(self.t, self.odom, self.twist, self.joints, self.grasp)

    def run(self, task, steps: int, enter: bool = True) -> list[tuple[float, str, str]]:
        """Step ``task`` (entering it first) up to ``steps`` periods or its first event."""
        if enter:
            task.enter(self.ctx, self.state())
        for _ in range(steps):
            cmd, event = task.step(self.ctx, self.state())
            if event is not None:
                return [(self.t, *event)]
            self.apply(cmd)
        return []

    def apply(self, cmd: RobotCommand) -> None:
        self.odom = self.odom.compose(Pose2(cmd.v * DT, 0.0, cmd.omega * DT))
        self.twist = (cmd.v, cmd.omega)
        if cmd.joints is not None:
            self.joints = cmd.joints
        self.t += DT
        self.ctx.pose = self.ctx.world.pose_in_map(self.odom)


def _confirmed_trolleys(ctx: MissionContext, trolleys: list[tuple[Pose2, float]]) -> None:
    """Tracks of trolleys at these poses (map) with these scores, seen three times from the start pose."""
    poses = []
    for at, score in trolleys:
        seen = START.inverse().compose(at)
        poses.append(TrolleyPose(seen.x, seen.y, seen.yaw, np.diag([0.05**2, 0.05**2, 0.01]), "umcp", 6, score))
    for k in range(3):
        ctx.world.tracker.update(0.1 * k, poses, ctx.world.start.inverse().compose(START))


# -- plan --------------------------------------------------------------------------------------


def _loose_neighbour(ctx: MissionContext, at: Pose2) -> None:
    """The target at ``TROLLEY_AT`` tracked tightly, and a trolley at ``at`` (map) whose track is
    loose (keypoint poses +- 0.4 m, as from close by with the wheels out of view)."""
    tight, loose = np.diag([0.05**2, 0.05**2, 0.01]), np.diag([0.4**2, 0.4**2, 0.05])
    poses = [TrolleyPose(*START.inverse().compose(p).as_array(), cov, "umcp", 6, 0.9) for p, cov in ((TROLLEY_AT, tight), (at, loose))]
    for k in range(3):
        ctx.world.tracker.update(0.1 * k, poses, ctx.world.start.inverse().compose(START))
    ctx.target = TROLLEY_AT
    ctx.target_track()


def _row_of_three(ctx: MissionContext, t0: float = 0.0) -> list[Pose2]:
    """Three trolleys side by side 0.75 m apart (clutter/row_of_three), tracked from the start."""
    row = [Pose2(TROLLEY_AT.x, TROLLEY_AT.y + dy, TROLLEY_AT.yaw) for dy in (-0.75, 0.0, 0.75)]
    _see(ctx, row, t0)
    return row


def _see(ctx: MissionContext, trolleys: list[Pose2], t0: float, frames: int = 3) -> None:
    poses = [TrolleyPose(*START.inverse().compose(p).as_array(), np.diag([0.05**2, 0.05**2, 0.01]), "umcp", 6, 0.9) for p in trolleys]
    for k in range(frames):
        ctx.world.tracker.update(t0 + 0.1 * k, poses, ctx.world.start.inverse().compose(START))


def test_the_target_s_track_gone_a_trolley_tracked_beside_it_is_not_taken_for_it_a_new_track_is():
    """Docking close in, the network loses the target (its handle out of view) and its track ages
    out, while a neighbour 0.75 m away, seen at the image's edge, is still tracked: it is within
    ``target_match_m`` but another trolley. A track started later near the target is the target's."""
    ctx = _context(State.APPROACH)
    row = _row_of_three(ctx)
    ctx.target = row[1]
    first = ctx.target_track()
    assert first is not None and math.hypot(ctx.world.track_pose(first).y - row[1].y, 0) < 0.05
    # the target unseen for longer than the tracker's max age; the neighbours still seen
    _see(ctx, [row[0], row[2]], 1.0 + ctx.world.tracker.cfg.max_age_s, frames=3)
    assert all(tr.id != first.id for tr in ctx.world.tracker.tracks)
    ctx.target = Pose2(row[1].x, row[1].y - 0.3, row[1].yaw)  # the estimate a little off, nearer a neighbour
    assert ctx.target_track() is None and ctx.target_id == first.id
    # seen again: a new track, which is the target's
    _see(ctx, [row[0], row[1], row[2]], 2.0 + ctx.world.tracker.cfg.max_age_s)
    again = ctx.target_track()
    assert again is not None and again.id > first.id and abs(ctx.world.track_pose(again).y - row[1].y) < 0.05


def test_near_the_staging_pose_a_target_track_that_jumped_to_a_neighbour_is_let_go():
    """clutter/row_of_three: close in, the target's track was pulled onto the neighbour 0.75 m
    away; the approach keeps the estimate it planned for and takes the track nearest it next."""
    ctx = _context(State.PLAN)
    row = _row_of_three(ctx)
    ctx.target = row[1]
    ctx.target_track()  # chosen from its track (observe does this)
    goal = _plan_from(ctx, START)
    ctx.machine.state = State.APPROACH
    near = goal.compose(Pose2(-0.5, 0.0, 0.0))  # 0.5 m short of the staging pose
    own = next(tr for tr in ctx.world.tracker.tracks if tr.id == ctx.target_id)
    own.mean = ctx.world.start.inverse().compose(row[0]).as_array()  # now on the neighbour
    assert Follow._target_moved(ctx, near, _now(ctx)) is None
    assert _close(ctx.target, ctx.staged_for[0]) and ctx.target_id is None
    own.mean = ctx.world.start.inverse().compose(Pose2(row[1].x, row[1].y - 0.3, 0.0)).as_array()  # nearest the estimate again
    assert ctx.target_track() is None  # but it stood there when it was let go: not taken back
    own.mean = ctx.world.start.inverse().compose(row[0]).as_array()
    _see(ctx, [row[1]], 1.0)  # the target seen again: a track of its own
    assert Follow._target_moved(ctx, near, _now(ctx)) is None
    assert ctx.target_id is not None and ctx.target_id != own.id and math.hypot(ctx.target.x - row[1].x, ctx.target.y - row[1].y) < 0.05


def test_a_merged_target_track_is_followed_into_the_track_it_merged_with():
    ctx = _context(State.APPROACH)
    _see(ctx, [TROLLEY_AT], 0.0)
    ctx.target = TROLLEY_AT
    first_id = ctx.target_track().id
    survivor = ctx.world.tracker.tracks[0]
    survivor.id, survivor.absorbed = first_id + 5, {first_id}  # as ``Tracker._merge`` leaves it when the older track was another's
    assert ctx.target_track() is survivor and ctx.target_id == first_id + 5


def test_refine_takes_the_detection_nearest_the_target_not_a_neighbour_within_reach():
    ctx, robot = _at_staging()
    Refine().enter(ctx, robot.state())
    neighbour = Pose2(ctx.target.x, ctx.target.y - 0.75, ctx.target.yaw)
    percept = _fit_percept(ctx, robot.t, ctx.target, used=False, reason="inlier ratio 0.5 below 0.6")
    other = _fit_percept(ctx, robot.t, neighbour, used=False, reason="the neighbour's")
    both = replace(percept, poses=percept.poses + other.poses, rear_plane=percept.rear_plane + other.rear_plane)  # the neighbour last
    ctx.dock.take_fits(robot.t, both, [0, 1], ctx.pose, ctx.target, ctx.odometry_m)
    assert _close(ctx.dock.seen_pose, ctx.target) and ctx.dock.rear_reason == "inlier ratio 0.5 below 0.6"


@pytest.mark.parametrize("gap_m, planned", [(0.2, True), (0.05, False)])
def test_a_start_inside_only_a_loose_estimate_s_growth_is_planned_from_one_on_its_box_is_not(gap_m, planned):
    """The robot stands ``gap_m`` beside a neighbour whose track grows it by up to 0.45 m: the
    robot's own body says the trolley is not there, so the growth stops short of the robot; closer
    than the planning margin (0.12 m) to the box itself, the estimate is off: step away instead."""
    neighbour = Pose2(-2.0, 1.5, 0.0)
    robot = Pose2(-2.0, neighbour.y - TROLLEY.width_m / 2 - gap_m - ROBOT.base.width_m / 2, 0.0)
    ctx = _context(State.PLAN)
    _loose_neighbour(ctx, neighbour)
    fp = robot_footprint(ROBOT)
    grown = ctx.planner(ctx.world.planning_map(ctx.target_id, True, None))
    assert not grown.is_free(robot, fp)  # the full growth takes in the robot (what used to stop every plan)
    events = _Robot(ctx, robot).run(Plan(), 1)
    if planned:
        assert [e[1] for e in events] == ["planned"], events
        cut = ctx.planner(ctx.world.planning_map(ctx.target_id, True, None, fp.in_map(robot), ctx.track_clear_m))
        # the growth is cut on the robot's account only: the box still covers the neighbour's own footprint and more
        assert cut.is_free(robot, fp) and not cut.is_free(neighbour.compose(Pose2(0.0, -TROLLEY.width_m / 2 - 0.1, 0.0)), fp)
    else:
        assert [e[1] for e in events] == ["no_path"] and "start" in events[0][2]
        assert ctx.step_away_from is not None


def _plan_from(ctx: MissionContext, at: Pose2) -> Pose2:
    """Plan to the target from ``at``; the goal planned for."""
    events = _Robot(ctx, at).run(Plan(), 1)
    assert [e[1] for e in events] == ["planned"], events
    return ctx.plan_goal


def _drop_all_but_the_target(ctx: MissionContext) -> None:
    """The frames dropped every track but the target's (a ghost seen through, a walker gone)."""
    ctx.world.tracker.tracks[:] = [tr for tr in ctx.world.tracker.tracks if tr.id == ctx.target_id]


def _blind_refine(ctx: MissionContext) -> None:
    """A refine at the planned staging pose that sees nothing: target lost."""
    ctx.staging_scanned = True
    robot = _Robot(ctx, ctx.plan_goal, t=10.0)
    ctx.machine.state, ctx.machine.entered_t = State.REFINE, robot.t
    events = robot.run(Refine(), int((ctx.cfg.refine_restage_s + 0.5) / DT))
    assert [e[1] for e in events] == ["target_lost"]


def _now(ctx: MissionContext) -> float:
    """The time of the tracker's newest measurement, s."""
    return max(tr.last_t for tr in ctx.world.tracker.tracks)


def _close(a: Pose2, b: Pose2) -> bool:
    return math.hypot(a.x - b.x, a.y - b.y) < 1e-6 and abs(math.remainder(a.yaw - b.yaw, 2 * math.pi)) < 1e-6


def test_a_staging_pose_where_refine_detected_nothing_is_tried_from_farther_then_the_other_end():
    """Refine at the staging pose detected nothing: the trolley too near (an estimate 0.27 m
    far), half out of view, or seen at an angle (paper_grid/dir030_d03.0_yaw210, dir015_d07.5_yaw150
    on c1968ed: both at the rear, and the front next cost them the time). The next plan for that
    trolley (an estimate scattered by tens of cm) is this end from its farthest distance, then the
    other end, then the other distances."""
    ctx = _context(State.PLAN)
    _confirmed_trolleys(ctx, [(TROLLEY_AT, 0.9)])
    ctx.target = TROLLEY_AT
    flipped = Pose2(TROLLEY_AT.x, TROLLEY_AT.y, math.pi)
    far = max(ctx.cfg.staging_fallbacks_m)
    assert _close(_plan_from(ctx, START), ctx.dock.staging_pose(TROLLEY_AT)) and ctx.staged_for == (TROLLEY_AT, PLANNING.staging_distance_m)
    _blind_refine(ctx)
    assert ctx.blind_stagings[-1][2] is EndSeen.NOTHING
    found = Pose2(0.2, -0.1, 0.05)  # found again by a search, a little elsewhere
    ctx.target, ctx.machine.state = found, State.PLAN
    assert _close(_plan_from(ctx, ctx.pose), ctx.dock.staging_pose(found, far)) and ctx.staged_for == (found, far)
    _blind_refine(ctx)
    ctx.target, ctx.machine.state = found, State.PLAN
    goal = _plan_from(ctx, ctx.pose)
    assert _close(goal, ctx.dock.staging_pose(Pose2(0.2, -0.1, 0.05 + math.pi)))
    assert abs(math.remainder(ctx.target.yaw - (0.05 + math.pi), 2 * math.pi)) < 1e-9  # the end planned for is the hypothesis now
    _blind_refine(ctx)
    ctx.target, ctx.machine.state = TROLLEY_AT, State.PLAN
    # this end blind at the configured and the farthest distance, the other at the configured: this end's first fallback
    assert _close(_plan_from(ctx, ctx.pose), ctx.dock.staging_pose(TROLLEY_AT, ctx.cfg.staging_fallbacks_m[0]))
    # every candidate blind: the record of this trolley goes and the configured order starts again
    ctx.blind_stagings = [(t, d, EndSeen.DOUBT) for t in (TROLLEY_AT, flipped) for d in (PLANNING.staging_distance_m, *ctx.cfg.staging_fallbacks_m)]
    ctx.blind_stagings.append((Pose2(5.0, 3.0, 0.0), PLANNING.staging_distance_m, EndSeen.DOUBT))  # another trolley's
    ctx.target, ctx.machine.state = TROLLEY_AT, State.PLAN
    assert _close(_plan_from(ctx, START), ctx.dock.staging_pose(TROLLEY_AT))
    assert ctx.blind_stagings == [(Pose2(5.0, 3.0, 0.0), PLANNING.staging_distance_m, EndSeen.DOUBT)]


def test_a_staging_pose_where_the_keypoints_named_the_other_end_sends_the_next_plan_there():
    """From its front a loaded trolley can show nothing but luggage and its keypoints, half a turn
    off, name the far end: the next plan is the other end at the same distance."""
    ctx = _context(State.PLAN)
    _confirmed_trolleys(ctx, [(TROLLEY_AT, 0.9)])
    ctx.target = TROLLEY_AT
    ctx.blind_stagings = [(TROLLEY_AT, PLANNING.staging_distance_m, EndSeen.DOUBT)]
    assert _close(_plan_from(ctx, START), ctx.dock.staging_pose(Pose2(TROLLEY_AT.x, TROLLEY_AT.y, math.pi)))


@pytest.mark.parametrize("turned_deg, same_view", [(20.0, True), (-25.0, True), (40.0, False), (71.0, False), (-75.0, False)])
def test_a_staging_pose_found_blind_counts_for_estimates_that_see_the_trolley_from_there_only(turned_deg, same_view):
    """paper_grid/dir030_d03.0_yaw210 under ideal: the first estimate was 71 deg off, so its
    staging pose stood 1.6 m beside the rear's, and refine saw nothing there. Found again with the
    right yaw, the rear counted as blind (the same end: within 90 deg), the robot went to the
    front, and the mission ran out of time. A record counts for estimates within
    ``same_view_deg`` of its yaw (this end from farther next); beyond, this end's staging pose at
    the configured distance is planned."""
    ctx = _context(State.PLAN)
    _confirmed_trolleys(ctx, [(TROLLEY_AT, 0.9)])
    ctx.target = TROLLEY_AT
    _plan_from(ctx, START)
    _blind_refine(ctx)
    found = Pose2(0.2, -0.1, TROLLEY_AT.yaw + math.radians(turned_deg))  # found again by a search
    ctx.target, ctx.machine.state = found, State.PLAN
    goal = _plan_from(ctx, ctx.pose)
    want = ctx.dock.staging_pose(found, max(ctx.cfg.staging_fallbacks_m) if same_view else PLANNING.staging_distance_m)
    assert _close(goal, want), (goal, want)


@pytest.mark.parametrize("from_panel", [True, False])
def test_a_staging_pose_found_blind_with_the_end_not_in_doubt_or_known_moves_along_the_axis_first(from_panel):
    """The panel known from refine's fits, or a refine that saw the target name this end with no
    fit (a panel-like face hidden in part): the next staging pose is this end's next distance."""
    ctx = _context(State.PLAN)
    _confirmed_trolleys(ctx, [(TROLLEY_AT, 0.9)])
    ctx.target = TROLLEY_AT
    if from_panel:
        ctx.note_panel()
    ctx.blind_stagings = [(TROLLEY_AT, PLANNING.staging_distance_m, EndSeen.DOUBT if from_panel else EndSeen.REAR)]
    assert _close(_plan_from(ctx, START), ctx.dock.staging_pose(TROLLEY_AT, ctx.cfg.staging_fallbacks_m[0]))
    assert _close(ctx.target, TROLLEY_AT)


def test_a_refine_that_saw_the_trolley_s_front_sends_the_next_staging_pose_to_the_other_end():
    """The rear's staging pose found blind with the keypoints naming the other end there (the end
    in doubt), so the front was tried next; there the panel faced away from the camera (the
    keypoints name the far end, and no panel fits at this one). The front's other distances would
    show the front again: the next staging pose is the rear at its next distance."""
    ctx = _context(State.PLAN)
    _confirmed_trolleys(ctx, [(TROLLEY_AT, 0.9)])
    ctx.target = TROLLEY_AT
    _plan_from(ctx, START)
    ctx.mark_blind(EndSeen.DOUBT)
    ctx.staging_scanned = True
    ctx.machine.state = State.PLAN
    front = Pose2(TROLLEY_AT.x, TROLLEY_AT.y, math.pi)
    assert _close(_plan_from(ctx, ctx.pose), ctx.dock.staging_pose(front))
    robot = _Robot(ctx, ctx.plan_goal, t=30.0)
    ctx.machine.state, ctx.machine.entered_t = State.REFINE, robot.t
    task = Refine()
    task.enter(ctx, robot.state())
    ctx.dock.take_fits(robot.t, _fit_percept(ctx, robot.t, TROLLEY_AT, used=False, reason=FACING_AWAY), [0], ctx.pose, ctx.target, ctx.odometry_m)
    ctx.dock.seen_t = robot.t + ctx.cfg.refine_restage_s
    events = robot.run(task, int((ctx.cfg.refine_restage_s + 0.5) / DT), enter=False)
    assert [e[1] for e in events] == ["target_moved"] and FACING_AWAY in events[0][2]
    assert ctx.blind_stagings[-1][2] is EndSeen.FRONT
    ctx.machine.state = State.PLAN
    assert _close(_plan_from(ctx, ctx.pose), ctx.dock.staging_pose(TROLLEY_AT, ctx.cfg.staging_fallbacks_m[0]))


def test_after_refine_saw_the_front_a_rear_with_no_free_staging_pose_is_waited_for_not_left_for_the_front():
    """occlusion/crowd_of_three_yaw240 under d435i: at the front the panel faced away, so the rear
    was planned; there a walker stood in its staging poses, with a track of a trolley beside them
    (a ghost). The front's next distance was planned instead, showed the front again, and the
    mission ran out of time. The rear's staging poses all taken, the plan waits (``no_path``),
    looking at the track that takes them (depth sees through a false one, which drops it); once
    the rear is free again it is planned."""
    ctx = _context(State.PLAN)
    front = Pose2(TROLLEY_AT.x, TROLLEY_AT.y, math.pi)
    rear_staging = ctx.dock.staging_pose(TROLLEY_AT)
    ghost = rear_staging.compose(Pose2(-0.3, 0.0, math.pi / 2))  # across every staging distance
    _confirmed_trolleys(ctx, [(TROLLEY_AT, 0.9), (ghost, 0.6)])
    ctx.target = TROLLEY_AT  # the end planned for after the front was seen
    ctx.target_track()
    ctx.blind_stagings = [(front, PLANNING.staging_distance_m, EndSeen.FRONT)]
    at_front = ctx.dock.staging_pose(front)
    events = _Robot(ctx, at_front).run(Plan(), 1)
    assert [e[1] for e in events] == ["no_path"], events
    assert ctx.look_at is not None and math.hypot(ctx.look_at[0] - ghost.x, ctx.look_at[1] - ghost.y) < 0.05
    _drop_all_but_the_target(ctx)
    assert _close(_plan_from(ctx, at_front), rear_staging)


@pytest.mark.parametrize("still_there", [True, False])
def test_a_tracked_trolley_on_the_staging_poses_is_looked_at_once_before_the_plan_takes_the_other_end(still_there):
    """A track of another trolley over every staging pose of the target's rear: the keypoint yaw
    may name the wrong end, or the track may be one a bad detection pulled off its trolley
    (occlusion/crowd_of_three_yaw240, d435i). The plan waits first, looking at it; if the frames
    drop it the rear is planned, if it is still there the front."""
    ctx = _context(State.PLAN)
    behind = Pose2(TROLLEY_AT.x - 1.55, TROLLEY_AT.y, 0.0)  # its box across the rear's staging distances 0.65-1.2 m
    _confirmed_trolleys(ctx, [(TROLLEY_AT, 0.9), (behind, 0.9)])
    ctx.target = TROLLEY_AT
    ctx.target_track()
    events = _Robot(ctx, START).run(Plan(), 1)
    assert [e[1] for e in events] == ["no_path"], events
    assert ctx.look_at is not None and math.hypot(ctx.look_at[0] - behind.x, ctx.look_at[1] - behind.y) < 0.05
    if not still_there:
        _drop_all_but_the_target(ctx)
    want = Pose2(TROLLEY_AT.x, TROLLEY_AT.y, math.pi) if still_there else TROLLEY_AT
    assert _close(_plan_from(ctx, START), ctx.dock.staging_pose(want))


def test_someone_standing_behind_the_nearer_staging_poses_leaves_room_nearer_still():
    # occlusion/standing_beside_line_yaw000 (d435i): a person 0.45 m off the axis about 0.6 m
    # behind the staging pose, their remembered depth (each seen point with the body behind it)
    # within the margin of the 0.8 m and the 0.65 m poses' footprints with the keypoint estimate
    # 7 cm near; the farther distances are nearer the person still. The robot waited at its start
    # until it gave the trolley up; from 0.5 m it docks.
    ctx = _context(State.PLAN)
    _confirmed_trolleys(ctx, [(TROLLEY_AT, 0.9)])
    ctx.target = TROLLEY_AT
    d65 = ctx.cfg.staging_fallbacks_m[0]
    # the remembered body (points seen, and each one body_depth_m on along its ray) reaches to
    # 10 cm behind the 0.65 m pose's footprint, within its margin and the distance field's cell
    behind = ctx.dock.staging_pose(TROLLEY_AT, d65).compose(Pose2(-ROBOT.base.length_m / 2 - 0.10, 0.0, 0.0))
    person = np.array([behind.compose(Pose2(0.0, y, 0.0)).as_array()[:2] for y in np.linspace(-0.15, 0.15, 7)])
    odom = ctx.world.start.inverse()
    for dt in np.arange(0.0, 1.0, 0.1):
        ctx.world.memory.add(dt, odom.transform_points(person), odom.compose(START))
    planner = ctx.planner(ctx.world.planning_map(ctx.target_id, False, None))
    taken = [PLANNING.staging_distance_m, *(d for d in ctx.cfg.staging_fallbacks_m if d >= d65)]
    assert not any(planner.is_free(ctx.dock.staging_pose(TROLLEY_AT, d), robot_footprint(ROBOT)) for d in taken), "the premise"
    nearer = [d for d in ctx.cfg.staging_fallbacks_m if d < d65]
    assert nearer, "a fallback nearer than the first one"
    assert _close(_plan_from(ctx, START), ctx.dock.staging_pose(TROLLEY_AT, nearer[0]))


@pytest.mark.parametrize("found_yaw", [0.03, math.pi - 0.03])
def test_a_trolley_whose_panel_refine_fitted_keeps_that_end_when_a_search_finds_it_again(found_yaw):
    """Someone beside the line of sight: one fit, then none, so refine stages again from the fit,
    and from there the network sees nothing, so a search finds the trolley again by keypoints
    (whose yaw may name either end). The panel said which end is the rear: the next staging pose
    is that end's next distance, not the other end."""
    ctx = _context(State.PLAN)
    _confirmed_trolleys(ctx, [(TROLLEY_AT, 0.9)])
    ctx.target = TROLLEY_AT
    _plan_from(ctx, START)
    ctx.staging_scanned = True
    robot = _Robot(ctx, ctx.plan_goal, t=10.0)
    ctx.machine.state, ctx.machine.entered_t = State.REFINE, robot.t
    task = Refine()
    task.enter(ctx, robot.state())
    fitted = Pose2(0.02, -0.01, 0.01)
    ctx.dock.take_fits(robot.t, _fit_percept(ctx, robot.t, fitted), [0], ctx.pose, ctx.target, ctx.odometry_m)
    events = robot.run(task, int((ctx.cfg.refine_restage_s + 0.5) / DT), enter=False)
    assert [e[1] for e in events] == ["target_moved"] and "new staging pose from the fits" in events[0][2]
    ctx.machine.state = State.PLAN
    assert _close(_plan_from(ctx, ctx.pose), ctx.dock.staging_pose(fitted, ctx.cfg.staging_fallbacks_m[0]))  # nearer on the axis
    _blind_refine(ctx)  # there: no detection of the target
    found = Pose2(0.1, 0.05, found_yaw)
    ctx.world.candidates = lambda: [(7, found)]
    ctx.machine.state = State.OBSERVE
    events = _Robot(ctx, ctx.pose, t=20.0).run(Observe(), 400)
    assert [e[1] for e in events] == ["trolley_found"]
    assert math.cos(ctx.target.yaw) > 0.99 and abs(ctx.target.yaw) == pytest.approx(0.03)  # the panel's end
    ctx.machine.state = State.PLAN
    assert _close(_plan_from(ctx, ctx.pose), ctx.dock.staging_pose(ctx.target, ctx.cfg.staging_fallbacks_m[1]))
    # a neighbour 0.75 m aside, tracked, is nearer to the record than the trolley asked about is
    _see(ctx, [TROLLEY_AT, Pose2(0.0, 0.75, math.pi)], 30.0)
    assert ctx.panel_end(Pose2(0.1, 0.7, math.pi)) is None and ctx.panel_end(found) is not None


def test_a_refine_whose_keypoints_take_the_front_for_the_rear_keeps_the_end_and_leaves_it_in_doubt():
    ctx, robot = _at_staging()
    ctx.staged_for = (TROLLEY_AT, PLANNING.staging_distance_m)
    task = Refine()
    task.enter(ctx, robot.state())
    turned = Pose2(0.05, 0.0, math.pi - 0.1)  # the close-range keypoint yaw, half a turn off
    ctx.dock.take_fits(robot.t, _fit_percept(ctx, robot.t, turned, used=False, reason="inlier ratio 0.5 below 0.6"), [0], ctx.pose, ctx.target, ctx.odometry_m)
    ctx.machine.entered_t = robot.t
    ctx.dock.seen_t = robot.t + ctx.cfg.refine_restage_s
    events = robot.run(task, int((ctx.cfg.refine_restage_s + 0.5) / DT), enter=False)
    assert [e[1] for e in events] == ["target_moved"]
    assert _close(ctx.target, Pose2(0.05, 0.0, -0.1))  # this end kept, the keypoints' position taken
    assert ctx.blind_stagings == [(TROLLEY_AT, PLANNING.staging_distance_m, EndSeen.DOUBT)]


@pytest.mark.parametrize(
    "reason, seen",
    [(f"{NO_GRASP_BAR} (0% of the band on the bar, 96% flush with the face)", EndSeen.FRONT), (FACING_AWAY, EndSeen.FRONT), ("inlier ratio 0.5 below 0.6", EndSeen.REAR)],
)
def test_a_refine_whose_fits_were_refused_as_the_trolley_s_front_says_it_saw_the_front(reason, seen):
    """A face with no grasp bar below it (a suitcase at a loaded trolley's front) or a panel facing
    away says the other end is the rear: that end is tried next; a fit refused for a weak plane
    says nothing of the end."""
    ctx, robot = _at_staging()
    ctx.staged_for = (TROLLEY_AT, PLANNING.staging_distance_m)
    task = Refine()
    task.enter(ctx, robot.state())
    ctx.dock.take_fits(robot.t, _fit_percept(ctx, robot.t, Pose2(0.02, 0.0, 0.0), used=False, reason=reason), [0], ctx.pose, ctx.target, ctx.odometry_m)
    ctx.machine.entered_t = robot.t
    ctx.dock.seen_t = robot.t + ctx.cfg.refine_restage_s
    events = robot.run(task, int((ctx.cfg.refine_restage_s + 0.5) / DT), enter=False)
    assert [e[1] for e in events] == ["target_moved"] and reason in events[0][2]
    assert ctx.blind_stagings == [(TROLLEY_AT, PLANNING.staging_distance_m, seen)]
    kind = re.sub(r"[-+]?\d+(\.\d+)?", "#", reason)
    assert f"frames: {kind} x1" in events[0][2]  # numbers left out, so that frames of one kind count together


@pytest.mark.parametrize("seen, event", [(Pose2(0.05, 0.0, math.radians(35.0)), "estimate_turned"), (Pose2(0.0, 0.7, 0.0), "target_moved"), (Pose2(0.05, 0.05, 0.05), None)])
def test_the_approach_plans_again_on_a_moved_estimate_counted_only_when_the_trolley_moved(seen, event):
    """Far from the staging pose a yaw that swung 35 deg moves the staging pose 0.8 m: plan again,
    but the trolley stands where it was; moved 0.7 m, it has been moved; a few cm: go on."""
    ctx = _context(State.PLAN)
    _confirmed_trolleys(ctx, [(TROLLEY_AT, 0.9)])
    ctx.target = TROLLEY_AT
    _plan_from(ctx, START)
    ctx.machine.state = State.APPROACH
    seen_from_start = START.inverse().compose(seen)
    pose = TrolleyPose(*seen_from_start.as_array(), np.diag([0.05**2, 0.05**2, 0.01]), "umcp", 6, 0.9)
    ctx.world.tracker.tracks.clear()  # the target's track now: the new estimate's
    for k in range(3):
        ctx.world.tracker.update(1.0 + 0.1 * k, [pose], ctx.world.start.inverse().compose(START))
    got = Follow._target_moved(ctx, START, 1.2)
    assert (got[0] if got else None) == event, got
    # the same track with no measurement for longer than track_fresh_s brings no news
    assert Follow._target_moved(ctx, START, 1.2 + ctx.cfg.track_fresh_s + 0.1) is None


def test_a_stale_target_track_does_not_pull_an_estimate_from_rear_plane_fits_back():
    """paper_grid/dir000_d04.5_yaw300 under d435i: a ghost of close-range keypoints (its yaw 100
    deg off, 0.5 m aside) took the target's track over and then went unseen; refine's fits placed
    the trolley and the robot staged again, and the approach took the stale track back, twice."""
    ctx = _context(State.PLAN)
    ghost = Pose2(-0.4, 0.3, math.radians(100.0))
    _confirmed_trolleys(ctx, [(ghost, 0.9)])  # measured at 0.0-0.2 s
    ctx.target = TROLLEY_AT  # from rear-plane fits, at 30 s
    ctx.target_track()
    _plan_from(ctx, START)
    ctx.machine.state = State.APPROACH
    assert Follow._target_moved(ctx, START, 30.0) is None and _close(ctx.target, TROLLEY_AT)
    assert Follow._target_moved(ctx, START, 0.2) is not None  # measured just now, it would be taken


def test_near_the_staging_pose_the_estimate_from_afar_stands_against_close_keypoint_yaws():
    """dir015_d06.0_yaw210 (paper_grid): a metre from the staging pose the trolley runs out of the
    image and its track's yaw swings 40-60 deg, 20 cm aside; refine fits the panel where the
    estimate says it stands, so the estimate the approach planned for stays, and the track's
    swing neither turns it nor plans again."""
    ctx = _context(State.PLAN)
    _confirmed_trolleys(ctx, [(TROLLEY_AT, 0.9)])
    ctx.target = TROLLEY_AT
    goal = _plan_from(ctx, START)
    ctx.machine.state = State.APPROACH
    near = goal.compose(Pose2(-0.8, 0.0, 0.0))
    swung = Pose2(0.1, -0.2, math.radians(-50.0))
    pose = TrolleyPose(*near.inverse().compose(swung).as_array(), np.diag([0.05**2, 0.05**2, 0.01]), "umcp", 1, 0.8)
    for k in range(3):
        ctx.world.tracker.update(1.0 + 0.1 * k, [pose], ctx.world.start.inverse().compose(near))
    assert Follow._target_moved(ctx, near, _now(ctx)) is None
    assert _close(ctx.target, TROLLEY_AT), ctx.target
    far = goal.compose(Pose2(-3.0, 0.0, 0.0))  # the same swing from afar moves the estimate
    assert Follow._target_moved(ctx, far, _now(ctx)) is not None and not _close(ctx.target, TROLLEY_AT)


# -- observe -----------------------------------------------------------------------------------


def test_observe_stands_turns_a_full_circle_then_takes_the_trolley_it_found():
    ctx = _context()
    _confirmed_trolleys(ctx, [(TROLLEY_AT, 0.9)])
    robot = _Robot(ctx, START)
    events = robot.run(Observe(), 400)
    assert [e[1] for e in events] == ["trolley_found"]
    t = events[0][0]
    turn_s = 2 * math.pi / ctx.cfg.scan_rate_rad_s
    assert ctx.cfg.observe_still_s + turn_s - 0.2 < t < ctx.cfg.observe_still_s + turn_s + 0.3  # stood, then one full turn
    assert ctx.target_id is not None and math.hypot(ctx.target.x - TROLLEY_AT.x, ctx.target.y - TROLLEY_AT.y) < 0.05


def test_observe_with_nothing_in_view_says_none_left():
    ctx = _context()
    events = _Robot(ctx, START).run(Observe(), 400)
    assert [e[1] for e in events] == ["none_left"] and ctx.target is None and ctx.viewpoint is None


def test_observe_passes_over_a_weak_track_and_one_in_the_corral():
    ctx = _context()
    c = ctx.scene.corral
    _confirmed_trolleys(ctx, [(TROLLEY_AT, 0.3), (Pose2(c.pose.xy_m[0], c.pose.xy_m[1], c.pose.yaw), 0.9)])  # weak; in the corral
    assert len(ctx.world.tracker.confirmed()) == 2
    events = _Robot(ctx, START).run(Observe(), 400)
    assert [e[1] for e in events] == ["none_left"]


def test_observe_with_as_many_delivered_as_wanted_says_none_left_without_a_scan():
    ctx = MissionExecutive(load_scene("one_trolley"), START, ROBOT, TROLLEY, PLANNING, DT, wanted=1).ctx
    ctx.pose = START
    _confirmed_trolleys(ctx, [(TROLLEY_AT, 0.9)])
    ctx.world.delivered.append(ctx.slots[0])
    events = _Robot(ctx, START).run(Observe(), 5)
    assert [e[1] for e in events] == ["none_left"] and "as many as the mission asked for" in events[0][2]
    assert events[0][0] == 0.0  # no scan: nothing more is wanted


def test_the_other_trolleys_leave_out_the_target_and_the_ones_left_in_the_corral():
    ctx = _context()
    slot = ctx.slots[0]
    beside = TROLLEY_AT.compose(Pose2(0.0, 1.5, 0.0))
    _confirmed_trolleys(ctx, [(TROLLEY_AT, 0.9), (beside, 0.9), (slot, 0.9)])
    ctx.target_id = ctx.world.target_track(None, TROLLEY_AT).id
    before = ctx.world.other_trolleys(ctx.target_id)
    ctx.world.delivered.append(slot)
    after = ctx.world.other_trolleys(ctx.target_id)
    near = lambda found, at: [p for _, p in found if math.hypot(p.x - at.x, p.y - at.y) < 0.1]  # noqa: E731
    assert len(before) == 2 and near(before, beside) and near(before, slot)
    assert len(after) == 1 and near(after, beside) and not near(after, TROLLEY_AT)


def test_release_records_the_delivered_trolley_and_its_slot():
    ctx = _context(State.RELEASE)
    ctx.target_id, ctx.target = 7, TROLLEY_AT
    events = _Robot(ctx, ctx.slots[0], grasp="open").run(Release(), 200)
    assert [e[1] for e in events] == ["released"]
    assert ctx.outcomes == [TrolleyOutcome(7, "delivered", slot=ctx.slots[0])] and ctx.target_id is None


# -- refine ------------------------------------------------------------------------------------


def _at_staging(state: State = State.REFINE) -> tuple[MissionContext, _Robot]:
    ctx = _context(state)
    ctx.target, ctx.staging_scanned = TROLLEY_AT, True  # no staging scan: straight to the fits
    return ctx, _Robot(ctx, ctx.dock.staging_pose(TROLLEY_AT), t=10.0)


def _fit_percept(ctx: MissionContext, t: float, trolley: Pose2, used: bool = True, reason: str = "") -> Percept:
    """A network percept of ``trolley`` (map) with a rear-plane fit, from the robot at ``ctx.pose``."""
    seen = ctx.pose.inverse().compose(trolley)
    pose = TrolleyPose(seen.x, seen.y, seen.yaw, np.diag([0.01**2, 0.01**2, 1e-4]), "rear_plane" if used else "umcp", 6, 0.95)
    fit = RearPlaneResult(pose, used, reason, 0.9 if used else 0.0, 400 if used else 0, lateral_from_plane=used)
    return Percept(t, (pose,), (), np.zeros((0, 2)), (fit,), True)


def test_refine_averages_the_fits_and_reports_the_refined_pose():
    ctx, robot = _at_staging()
    task = Refine()
    task.enter(ctx, robot.state())
    for k in range(ctx.cfg.refine_samples):
        ctx.dock.take_fits(robot.t, _fit_percept(ctx, robot.t, Pose2(0.003 * (-1) ** k, 0.0, 0.0)), [0], ctx.pose, ctx.target, ctx.odometry_m)
    events = robot.run(task, 5, enter=False)
    assert [e[1] for e in events] == ["refined"]
    assert ctx.rear_from_panel(ctx.target) and abs(ctx.target.x) < 0.003 and abs(ctx.target.y) < 1e-9


def test_refine_waits_while_fits_keep_coming_and_once_none_came_for_the_restage_time_stages_again_from_them():
    ctx, robot = _at_staging()
    task = Refine()
    task.enter(ctx, robot.state())
    ctx.machine.entered_t = robot.t
    gap = 0.7 * ctx.cfg.refine_restage_s  # a half-hidden panel: a fit now and then, never a burst
    events = []
    for _ in range(ctx.cfg.refine_samples):
        events += robot.run(task, int(gap / DT), enter=False)
        ctx.dock.take_fits(robot.t, _fit_percept(ctx, robot.t, TROLLEY_AT), [0], ctx.pose, ctx.target, ctx.odometry_m)
        ctx.dock.seen_t = robot.t
    assert robot.t - ctx.machine.entered_t > ctx.cfg.refine_restage_s  # the old clock would have run out
    events += robot.run(task, 5, enter=False)
    assert [e[1] for e in events] == ["refined"]
    ctx2, robot2 = _at_staging()
    ctx2.staged_for = (TROLLEY_AT, PLANNING.staging_distance_m)
    task2 = Refine()
    task2.enter(ctx2, robot2.state())
    ctx2.machine.entered_t = robot2.t
    fitted = Pose2(TROLLEY_AT.x + 0.03, TROLLEY_AT.y - 0.02, TROLLEY_AT.yaw + 0.01)
    ctx2.dock.take_fits(robot2.t, _fit_percept(ctx2, robot2.t, fitted), [0], ctx2.pose, ctx2.target, ctx2.odometry_m)
    events = robot2.run(task2, int((ctx2.cfg.refine_restage_s - 0.2) / DT), enter=False)
    assert events == []  # the clock started again at the fit
    ctx2.dock.take_fits(robot2.t, _fit_percept(ctx2, robot2.t, Pose2(0.4, 0.3, 0.5), used=False, reason="one panel edge out of view"), [0], ctx2.pose, ctx2.target, ctx2.odometry_m)
    events = robot2.run(task2, int(0.5 / DT), enter=False)
    assert [e[1] for e in events] == ["target_moved"] and "1 rear-plane fits, then none" in events[0][2] and "fit x1" in events[0][2]
    # the fit places the trolley, not the keypoint pose seen since; the end is not in doubt
    assert math.hypot(ctx2.target.x - fitted.x, ctx2.target.y - fitted.y) < 1e-6 and ctx2.rear_from_panel(ctx2.target)
    assert ctx2.is_blind(TROLLEY_AT, PLANNING.staging_distance_m) and not ctx2.is_blind(TROLLEY_AT, seen=EndSeen.DOUBT)


def test_refine_refuses_fits_from_too_close_and_fits_of_another_trolley():
    ctx, robot = _at_staging()
    Refine().enter(ctx, robot.state())
    other = Pose2(0.0, 0.8, 0.0)  # beyond refine_match_m of the target
    ctx.dock.take_fits(robot.t, _fit_percept(ctx, robot.t, other), [0], ctx.pose, ctx.target, ctx.odometry_m)
    assert len(ctx.dock.fits) == 0
    ctx.dock.take_fits(robot.t, _fit_percept(ctx, robot.t, TROLLEY_AT), [0], ctx.pose, ctx.target, ctx.odometry_m)
    assert len(ctx.dock.fits) == 1  # the target, from the staging pose: taken
    ctx.pose = ctx.dock.dock_pose(TROLLEY_AT)  # the panel a few cm from the lens: depth is too near
    ctx.dock.take_fits(robot.t, _fit_percept(ctx, robot.t, TROLLEY_AT), [0], ctx.pose, ctx.target, ctx.odometry_m)
    assert len(ctx.dock.fits) == 1


def test_with_no_detection_the_cued_panel_fit_stands_in_down_to_the_depth_limit():
    ctx, robot = _at_staging()
    Refine().enter(ctx, robot.state())
    empty = Percept(robot.t, (), (), np.zeros((0, 2)), (), True)

    def cued(at: Pose2, pose: Pose2) -> Percept:
        seen = pose.inverse().compose(at)
        fit_pose = TrolleyPose(seen.x, seen.y, seen.yaw, np.diag([0.003**2, 0.005**2, 1e-5]), "rear_plane_cue", 0, 0.0)
        return replace(empty, cue_fit=RearPlaneResult(fit_pose, True, "", 0.9, 800, lateral_from_plane=True))

    ctx.dock.take_fits(robot.t, empty, [], ctx.pose, ctx.target, ctx.odometry_m)
    assert len(ctx.dock.fits) == 0
    seen_t = ctx.dock.seen_t
    ctx.dock.take_fits(robot.t + 0.1, cued(TROLLEY_AT, ctx.pose), [], ctx.pose, ctx.target, ctx.odometry_m)
    assert len(ctx.dock.fits) == 1 and ctx.dock.seen_t == robot.t + 0.1 > seen_t  # a fit and a sighting
    ctx.dock.take_fits(robot.t, cued(Pose2(0.0, 0.8, 0.0), ctx.pose), [], ctx.pose, ctx.target, ctx.odometry_m)
    assert len(ctx.dock.fits) == 1  # a panel beyond refine_match_m of the target is another's
    both = replace(_fit_percept(ctx, robot.t, TROLLEY_AT), cue_fit=cued(TROLLEY_AT, ctx.pose).cue_fit)
    ctx.dock.take_fits(robot.t, both, [0], ctx.pose, ctx.target, ctx.odometry_m)
    assert len(ctx.dock.fits) == 2  # the detection's fit; the cued one is not taken twice
    ctx.pose = ctx.dock.dock_pose(TROLLEY_AT)  # docked: the panel too near for depth
    ctx.dock.take_fits(robot.t, cued(TROLLEY_AT, ctx.pose), [], ctx.pose, ctx.target, ctx.odometry_m)
    assert len(ctx.dock.fits) == 2


def test_refine_without_fits_stages_again_from_the_keypoint_pose_or_reports_the_target_lost():
    ctx, robot = _at_staging()
    task = Refine()
    task.enter(ctx, robot.state())
    moved = Pose2(0.1, 0.05, 0.02)
    ctx.dock.take_fits(robot.t, _fit_percept(ctx, robot.t, moved, used=False, reason="one panel edge out of view"), [0], ctx.pose, ctx.target, ctx.odometry_m)
    steps = int((ctx.cfg.refine_restage_s + 0.5) / DT)
    ctx.machine.entered_t = robot.t
    ctx.dock.seen_t = robot.t + ctx.cfg.refine_restage_s  # still in view when the clock runs out
    events = robot.run(task, steps, enter=False)
    assert [e[1] for e in events] == ["target_moved"] and "one panel edge out of view" in events[0][2]
    assert "frames: one panel edge out of view x1" in events[0][2]  # what the refine saw, counted
    assert math.hypot(ctx.target.x - moved.x, ctx.target.y - moved.y) < 1e-9 and abs(ctx.target.yaw - moved.yaw) < 1e-9
    ctx2, robot2 = _at_staging()
    ctx2.machine.entered_t = robot2.t
    events = robot2.run(Refine(), steps)  # nothing seen at all
    assert [e[1] for e in events] == ["target_lost"]


def test_refine_staged_off_a_keypoint_estimate_40_cm_out_stages_again_from_the_sighting_not_waiting_on_the_trolley():
    # the approach's keypoint estimate put the trolley 40 cm out (35 cm aside, 20 cm too far) and
    # 12 deg round from where it stands; in refine the network sees it (a partial fit, the panel running out of the image).
    # The depth of the trolley's near side crosses the drive to the estimate's dock pose: it is
    # the trolley's, not someone in the way to wait for, and the robot stages again from the sighting
    ctx, robot = _at_staging()
    task = Refine()
    task.enter(ctx, robot.state())
    truth = Pose2(-0.2, -0.35, math.radians(-12.0))
    hx, hy = TROLLEY.length_m / 2, TROLLEY.width_m / 2
    outline = [(-hx, y) for y in np.linspace(-hy, hy, 12)] + [(x, hy) for x in np.linspace(-hx, hx, 18)]  # rear and near side
    points = truth.transform_points(np.array(outline))
    odom = ctx.world.start.inverse()
    for dt in np.arange(0.0, 1.0, 0.1):
        ctx.world.memory.add(robot.t - 1.0 + dt, odom.transform_points(points), odom.compose(ctx.pose))
    remembered = ctx.world.remembered_points()
    assert ctx.dock.way_hit(ctx.pose, ctx.target, remembered, ctx.world, None) is not None, "the premise: the estimate alone leaves the trolley's points in the way"
    assert ctx.dock.way_hit(ctx.pose, ctx.target, remembered, ctx.world, None, (truth,)) is None
    ctx.dock.take_fits(robot.t, _fit_percept(ctx, robot.t, truth, used=False, reason="the panel's edges were not both seen"), [0], ctx.pose, ctx.target, ctx.odometry_m)
    ctx.machine.entered_t = robot.t
    ctx.dock.seen_t = robot.t + ctx.cfg.refine_restage_s  # still in view when the clock runs out
    events = robot.run(task, int((ctx.cfg.refine_restage_s + 0.5) / DT), enter=False)
    assert [e[1] for e in events] == ["target_moved"] and "from the last sighting" in events[0][2], events
    assert math.hypot(ctx.target.x - truth.x, ctx.target.y - truth.y) < 1e-9 and abs(ctx.target.yaw - truth.yaw) < 1e-9


# -- dock --------------------------------------------------------------------------------------


def test_dock_standing_at_the_dock_pose_reports_docked():
    ctx = _context(State.DOCK)
    ctx.target = TROLLEY_AT
    robot = _Robot(ctx, ctx.dock.dock_pose(TROLLEY_AT), t=20.0)
    events = robot.run(Dock(), 100)
    assert [e[1] for e in events] == ["docked"] and not ctx.retry
    assert events[0][0] - 20.0 >= ctx.cfg.dock_settle_s - 1e-9


def test_dock_settled_out_of_tolerance_asks_for_a_retry():
    ctx = _context(State.DOCK)
    ctx.target = TROLLEY_AT
    robot = _Robot(ctx, ctx.dock.dock_pose(TROLLEY_AT), t=20.0)
    # odometry sees the robot 3 cm to the side of the dock pose, and the controller cannot
    # turn it back there in place (a settled MPC never reaches it): the dock reports it
    ctx.controller.step = lambda t, pose, twist: type("Twist", (), {"v": 0.0, "omega": 0.0})()  # noqa: ARG005 - stands still
    robot.odom = robot.odom.compose(Pose2(0.0, 0.03, 0.0))
    robot.ctx.pose = ctx.world.pose_in_map(robot.odom)
    events = robot.run(Dock(), 100)
    assert [e[1] for e in events] == ["dock_out_of_tolerance"] and ctx.retry
    assert "+30.0 mm across" in events[0][2]


def _person(x: float, y: float, rng: np.random.Generator | None = None) -> np.ndarray:
    """Depth points (map) of a person at ``(x, y)``: a ring of 0.2 m radius (+- 2 cm of noise with ``rng``)."""
    a = np.linspace(0.0, 2 * math.pi, 24, endpoint=False)
    pts = np.c_[x + 0.2 * np.cos(a), y + 0.2 * np.sin(a)]
    return pts if rng is None else pts + rng.normal(0.0, 0.02, pts.shape)


def _dock_beside(person_at, seconds: float) -> tuple[list[tuple[float, str, str]], float, MissionContext, _Robot]:
    """Dock from the staging pose of ``TROLLEY_AT`` while depth sees a person at ``person_at(t)``
    (map, or None: no one) each period, for up to ``seconds``; the events, the start time, the
    context and the robot."""
    ctx = _context(State.DOCK)
    ctx.target = TROLLEY_AT
    robot = _Robot(ctx, ctx.dock.staging_pose(TROLLEY_AT), t=20.0)
    t0, task = robot.t, Dock()
    task.enter(ctx, robot.state())
    for _ in range(int(seconds / DT)):
        at = person_at(robot.t - t0)
        ctx.world.obstacles_map, ctx.world.obstacles_t = (np.zeros((0, 2)) if at is None else at), robot.t
        cmd, event = task.step(ctx, robot.state())
        if event is not None:
            return [(robot.t, *event)], t0, ctx, robot
        robot.apply(cmd)
    return [], t0, ctx, robot


def test_someone_standing_still_on_the_way_to_the_dock_ends_the_wait_after_the_still_time_not_the_full_wait():
    """A walker who stopped for the robot (occlusion/walking_along, d435i) stands as long as the
    robot does: the dock ends its wait after ``dock_way_still_s`` and the robot makes room, rather
    than after ``dock_way_wait_s``. Their depth points jitter by centimetres; that is standing."""
    staging, dock = (p := _context()).dock.staging_pose(TROLLEY_AT), p.dock.dock_pose(TROLLEY_AT)
    mid = ((staging.x + dock.x) / 2, (staging.y + dock.y) / 2)
    rng = np.random.default_rng(3)
    events, t0, ctx, _ = _dock_beside(lambda t: _person(*mid, rng), 12.0)
    assert ctx.cfg.dock_way_still_s + 1.0 < ctx.cfg.dock_way_wait_s  # the premise: the two differ
    assert [e[1] for e in events] == ["path_blocked"] and "standing there" in events[0][2], events
    assert ctx.cfg.dock_way_still_s - DT <= events[0][0] - t0 <= ctx.cfg.dock_way_still_s + 3 * DT


def test_someone_crossing_the_way_to_the_dock_is_waited_for_and_the_dock_goes_on():
    staging = _context().dock.staging_pose(TROLLEY_AT)
    across = staging.compose(Pose2(0.6, 0.0, 0.0))  # 0.6 m ahead of the robot, on the way
    speed = 0.5  # m/s: a slow walker, crossing from 1.2 m to one side to 1.2 m to the other
    seen: list[bool] = []

    def walker(t: float) -> np.ndarray | None:
        side = -1.2 + speed * t
        if side > 1.2:
            return None
        seen.append(True)
        return _person(*across.compose(Pose2(0.0, side, 0.0)).as_array()[:2])

    events, _, ctx, robot = _dock_beside(walker, 25.0)
    assert [e[1] for e in events] == ["docked"], events
    assert len(seen) * DT > 4.0  # the premise: they were there, in view and in the way, for a while


def test_refined_with_someone_standing_still_on_the_way_refine_ends_its_hold_after_the_still_time():
    """The same in refine, whose check reads the obstacle memory: the fits are in, a person
    stands on the way (seen every frame, points jittering); ``path_blocked`` after
    ``dock_way_still_s``."""
    ctx, robot = _at_staging()
    task = Refine()
    task.enter(ctx, robot.state())
    for _ in range(ctx.cfg.refine_samples):
        ctx.dock.take_fits(robot.t, _fit_percept(ctx, robot.t, TROLLEY_AT), [0], ctx.pose, ctx.target, ctx.odometry_m)
    mid = ctx.pose.compose(Pose2(0.6, 0.0, 0.0))
    rng, odom, t0, events = np.random.default_rng(5), ctx.world.start.inverse(), robot.t, []
    for _ in range(int(ctx.cfg.dock_way_wait_s / DT)):
        ctx.world.memory.add(robot.t, odom.transform_points(_person(mid.x, mid.y, rng)), odom.compose(ctx.pose))
        events = robot.run(task, 1, enter=False)
        if events:
            break
    assert [e[1] for e in events] == ["path_blocked"] and "standing there" in events[0][2], events
    assert ctx.cfg.dock_way_still_s - DT <= events[0][0] - t0 <= ctx.cfg.dock_way_still_s + 3 * DT


def _refine_with_someone_on_the_way(leaves_after_s: float) -> tuple[list[tuple[float, str, str]], float, MissionContext]:
    """Refine at the staging pose, no fit coming, while a person stands on the way to the dock
    pose (seen every frame, points jittering) until ``leaves_after_s`` s, when the camera sees
    past where they stood; the target stays in view. The events, the start time, the context."""
    ctx, robot = _at_staging()
    task = Refine()
    task.enter(ctx, robot.state())
    ctx.machine.entered_t = robot.t
    mid, odom = ctx.pose.compose(Pose2(0.6, 0.0, 0.0)), ctx.world.start.inverse()
    rng, t0, events = np.random.default_rng(7), robot.t, []
    for _ in range(int(2 * ctx.cfg.dock_way_wait_s / DT)):
        ctx.dock.seen_t = robot.t
        if robot.t - t0 < leaves_after_s:
            ctx.world.memory.add(robot.t, odom.transform_points(_person(mid.x, mid.y, rng)), odom.compose(ctx.pose))
        else:
            ctx.world.memory.forget_near(odom.transform_points(np.array([[mid.x, mid.y]]))[0], 0.6)
        events = robot.run(task, 1, enter=False)
        if events:
            break
    return events, t0, ctx


def test_refine_with_someone_standing_on_the_way_before_any_fit_makes_room_after_the_still_time():
    """A walker who stopped for the robot between it and the trolley hides the panel from the
    first frame at the staging pose: that is the blocked way, not a trolley whose panel cannot
    be fitted from here. ``path_blocked`` after ``dock_way_still_s``, though the fits' clock
    (``refine_restage_s``) would have run out first."""
    events, t0, ctx = _refine_with_someone_on_the_way(math.inf)
    assert [e[1] for e in events] == ["path_blocked"] and "standing there" in events[0][2], events
    assert ctx.cfg.dock_way_still_s - DT <= events[0][0] - t0 <= ctx.cfg.dock_way_still_s + 3 * DT


def test_once_someone_on_the_way_walks_on_the_fits_clock_starts_afresh():
    leaves = 0.6 * _context().cfg.dock_way_still_s
    events, t0, ctx = _refine_with_someone_on_the_way(leaves)
    assert [e[1] for e in events] == ["target_moved"] and "no rear-plane fit from here" in events[0][2], events
    assert events[0][0] - t0 >= leaves + ctx.cfg.refine_restage_s - DT  # not refine_restage_s after arriving


def test_a_blocker_that_moves_about_on_the_way_is_waited_for_the_full_wait():
    """Something on the way that keeps moving (people milling about) is not standing for the
    robot: the full ``dock_way_wait_s``, then ``path_blocked``."""
    staging = _context().dock.staging_pose(TROLLEY_AT)

    def milling(t: float) -> np.ndarray:
        return _person(*staging.compose(Pose2(0.6, 0.15 * math.sin(2.0 * t) * 2, 0.0)).as_array()[:2])

    events, t0, ctx, _ = _dock_beside(milling, 15.0)
    assert [e[1] for e in events] == ["path_blocked"] and "standing there" not in events[0][2], events
    assert ctx.cfg.dock_way_wait_s <= events[0][0] - t0 <= ctx.cfg.dock_way_wait_s + 3 * DT


# -- grasp and back off ------------------------------------------------------------------------


class _Jaws(_Robot):
    """The robot with a grasp switch: the jaw beam (the robot's inset inside the tips) breaks
    once it reaches the near side of a bar whose axis is at reach ``bar_reach_m``; closing holds within the twin's
    tolerance of it. ``touched`` records a reach that put the arm against the bar."""

    def __init__(self, ctx: MissionContext, at: Pose2, t: float, bar_reach_m: float | None) -> None:
        super().__init__(ctx, at, t)
        self.bar_reach_m, self.touched, self.holds = bar_reach_m, False, True

    def apply(self, cmd: RobotCommand) -> None:
        super().apply(cmd)
        m, r = ROBOT.manipulator, TROLLEY.tube_radius_m
        if self.bar_reach_m is None or self.grasp == "holding":
            return
        reach, gap = self.joints[1], self.joints[2]
        # the arm's face is finger_length behind the tips: it meets the bar's near side there
        self.touched |= reach - m.finger_length_m >= self.bar_reach_m - r
        if gap >= m.gripper_open_m / 2:
            self.grasp = "in_jaws" if reach - m.jaw_beam_inset_m >= self.bar_reach_m - r else "open"
        elif self.holds and gap <= 0.001 and abs(reach - self.bar_reach_m) <= m.grasp_tolerance_m:
            self.grasp = "holding"


def _docked(target: Pose2, bar_off_m: float | None = 0.0) -> tuple[MissionContext, _Jaws]:
    """The robot at the dock pose of the target it believes at ``target``; the true bar
    ``bar_off_m`` farther than that belief puts it (None: no bar)."""
    ctx = _context(State.GRASP)
    ctx.target = target
    at = ctx.dock.dock_pose(TROLLEY_AT)
    believed = ctx.dock.grasp_reach(at, TROLLEY_AT).reach_m
    return ctx, _Jaws(ctx, at, 30.0, None if bar_off_m is None else believed + bar_off_m)


def test_grasp_refuses_a_bar_off_the_gripper_axis_then_takes_it_once_docked_again():
    ctx, robot = _docked(Pose2(0.0, 0.03, 0.0))  # the bar 3 cm across: out of the gripper's reach
    task = Grasp()
    events = robot.run(task, 5)
    assert [e[1] for e in events] == ["grasp_refused"] and ctx.retry and "mm across" in events[0][2]
    ctx.retry = False  # backed off and docked again: on the axis now
    ctx.target = TROLLEY_AT
    task.enter(ctx, robot.state())
    assert task.phase is GraspPhase.REACH
    phases = []
    for _ in range(400):  # reach, search, seat, close
        cmd, event = task.step(ctx, robot.state())
        phases.append(task.phase)
        if event is not None:
            break
        robot.apply(cmd)
    assert event[0] == "held" and not robot.touched
    assert [p for k, p in enumerate(phases) if k == 0 or p is not phases[k - 1]][:4] == [GraspPhase.REACH, GraspPhase.SEARCH, GraspPhase.SEAT, GraspPhase.CLOSE]


def test_grasp_finds_the_bar_with_the_jaw_beam_where_its_estimate_is_off():
    """The estimate off by the camera's mounting error and more, either way: the tips still
    close on the bar's axis and the arm never meets the bar (it would at +12 mm aimed blind)."""
    m = ROBOT.manipulator
    for off_mm in (-18.0, -15.0, -5.0, 0.0, 12.0, 25.0, 30.0):  # the dock leaves 20 mm of reach short of the estimate
        ctx, robot = _docked(TROLLEY_AT, off_mm / 1000)
        events = robot.run(Grasp(), 600)
        assert [e[1] for e in events] == ["held"], (off_mm, events)
        assert abs(robot.joints[1] - robot.bar_reach_m) < 0.003, off_mm  # one search period of lag, at most
        found = float(re.search(r"the bar ([-+][\d.]+) mm from its estimate", events[0][2]).group(1))
        assert abs(found - off_mm) < 3.0, (off_mm, events)
        assert not robot.touched and robot.joints[1] <= m.reach_range_m[1]


def test_grasp_refuses_when_the_jaw_beam_never_breaks():
    ctx, robot = _docked(TROLLEY_AT, bar_off_m=None)
    events = robot.run(Grasp(), 600)
    assert [e[1] for e in events] == ["grasp_refused"] and "jaw beam did not break" in events[0][2] and ctx.retry
    assert robot.joints[2] == ROBOT.manipulator.gripper_open_m  # it never closed on nothing


def test_grasp_that_closes_on_nothing_is_refused_after_the_settle_time():
    ctx, robot = _docked(TROLLEY_AT)
    robot.holds = False  # the beam breaks, but the switch never says holding
    events = robot.run(Grasp(), 600)
    assert [e[1] for e in events] == ["grasp_refused"] and events[0][2] == "the gripper closed on nothing" and ctx.retry


def test_back_off_retracts_then_reverses_to_the_staging_distance():
    for retry in (True, False):
        ctx = _context(State.BACK_OFF)
        m = ROBOT.manipulator
        ctx.joints, ctx.retry = (0.3, m.reach_range_m[1], m.gripper_open_m), retry
        start = ctx.dock.dock_pose(TROLLEY_AT)
        robot = _Robot(ctx, start, t=40.0)
        robot.joints = ctx.joints
        events = robot.run(BackOff(), 600)
        assert [e[1] for e in events] == ["backed_off_retry" if retry else "backed_off_empty"]
        assert not ctx.retry and robot.joints[1] == m.reach_range_m[0]
        back = start.inverse().compose(ctx.pose)
        assert abs(back.x + ctx.cfg.back_off_m) < ctx.cfg.back_off_tolerance_m and abs(back.y) < 0.01


def test_a_search_drives_to_a_viewpoint_only_when_it_can_turn_there_within_the_time_limit():
    limit = _context(State.SEARCH).machine.cfg.timeouts_s["search"]
    # a near viewpoint: it drives there, then turns
    ctx = _context(State.SEARCH)
    ctx.viewpoint = near = Pose2(-4.0, -1.8, -math.pi / 2)
    robot = _Robot(ctx, START)
    events = robot.run(Observe(), int(limit / DT))
    assert events and events[0][0] < limit
    assert math.hypot(ctx.pose.x - near.x, ctx.pose.y - near.y) < 0.2
    # one farther than the limit leaves time to drive to and still turn: it turns where it stands
    ctx = _context(State.SEARCH)
    ctx.viewpoint = Pose2(8.5, 5.0, 0.0)
    robot = _Robot(ctx, START)
    events = robot.run(Observe(), int(limit / DT))
    assert [e[1] for e in events] == ["none_left"] and events[0][0] < limit
    assert math.hypot(ctx.pose.x - START.x, ctx.pose.y - START.y) < 0.05


def test_refine_turns_to_face_a_target_off_the_camera_s_axis_and_its_fits_clock_starts_then():
    """At 1.2 m a trolley 15-20 deg off the camera's axis runs out of the image and the network
    finds nothing: refine first turns to face the target's estimate."""
    ctx, _ = _at_staging()
    staging = ctx.dock.staging_pose(TROLLEY_AT)
    robot = _Robot(ctx, Pose2(staging.x, staging.y, staging.yaw + math.radians(20.0)), t=10.0)
    task = Refine()
    assert robot.run(task, int(2.0 / DT)) == []
    mount = ROBOT.camera_mount
    cam = ctx.pose.compose(Pose2(mount.x_m, mount.y_m, 0.0))
    bearing = math.atan2(TROLLEY_AT.y - cam.y, TROLLEY_AT.x - cam.x) - ctx.pose.yaw
    assert abs(math.degrees(math.remainder(bearing, 2 * math.pi))) <= ctx.cfg.look_aligned_deg
    faced_t = task.fit_t0
    assert 10.0 < faced_t < 12.0
    events = robot.run(task, int((ctx.cfg.refine_restage_s + 0.5) / DT), enter=False)
    assert [e[1] for e in events] == ["target_lost"] and events[0][0] - faced_t >= ctx.cfg.refine_restage_s


@pytest.mark.parametrize("nearer_m, restaged", [(0.4, True), (0.1, False)])
def test_arrived_where_the_estimate_no_longer_puts_the_staging_pose_refine_stages_again_first(nearer_m, restaged):
    """The estimate's last update from afar, just short of ``replan_shift_m``, left the staging
    pose planned 0.4 m nearer the trolley than the estimate puts it: too near to see the trolley
    whole. Refine stages again before it waits for fits; 10 cm off, it does not. Either way the
    fits' restage budget is left whole, also when it is spent (``max_restages``): the machine's
    replans bound these."""
    for used in (0, 2):
        ctx, _ = _at_staging()
        ctx.restages = used
        robot = _Robot(ctx, ctx.dock.staging_pose(TROLLEY_AT).compose(Pose2(nearer_m, 0.0, 0.0)), t=10.0)
        events = robot.run(Refine(), 3)
        if restaged:
            assert [e[1] for e in events] == ["target_moved"] and "0.40 m from here" in events[0][2]
        else:
            assert events == []
        assert ctx.restages == used


@pytest.mark.parametrize("off, restaged", [(Pose2(0.0, 0.06, 0.0), False), (Pose2(0.0, 0.52, 0.0), True), (Pose2(0.0, 0.0, math.radians(15.0)), True)])
def test_with_its_restages_spent_refine_docks_only_within_the_dock_s_capture(off, restaged):
    """generated seed 3141 scene gen038 under d435i: two restages spent, the fits put the robot
    52 cm and 43 deg off the refined axis and it docked from there, driving its chassis into the
    trolley's frame. With ``max_restages`` used, 6 cm off is left to the dock; 52 cm or 15 deg off
    (beyond ``dock_capture_lateral_m`` / ``dock_capture_yaw_deg``) stages again."""
    ctx, _ = _at_staging()
    ctx.restages = ctx.cfg.max_restages
    robot = _Robot(ctx, ctx.dock.staging_pose(TROLLEY_AT).compose(off), t=10.0)
    task = Refine()
    task.enter(ctx, robot.state())
    task.phase = RefinePhase.FIT  # facing done: the fits' outcome alone is under test
    for _k in range(ctx.cfg.refine_samples):
        ctx.dock.take_fits(robot.t, _fit_percept(ctx, robot.t, TROLLEY_AT), [0], ctx.pose, ctx.target, ctx.odometry_m)
    events = robot.run(task, 2, enter=False)
    assert [e[1] for e in events] == (["target_moved"] if restaged else ["refined"]), events
    assert ("stage again" in events[0][2]) == restaged


def test_close_to_the_trolley_or_at_the_image_s_edge_a_keypoint_yaw_far_off_is_not_taken_even_far_from_the_staging_pose():
    """paper_grid/dir060_d09.0_yaw000 under d435i: a 0.4 m restage was planned as a loop, and on
    it, 1.5 m beside the trolley but 2 m from the staging pose, a keypoint pose 83 deg off took
    the target over and sent the robot to the trolley's side. Within ``keypoint_min_range_m`` of
    the camera the estimate stands, whatever the distance to the staging pose."""
    ctx = _context(State.PLAN)
    _confirmed_trolleys(ctx, [(TROLLEY_AT, 0.9)])
    ctx.target = TROLLEY_AT
    goal = _plan_from(ctx, START)
    ctx.machine.state = State.APPROACH
    beside = Pose2(TROLLEY_AT.x - 0.3, TROLLEY_AT.y + 1.8, -math.pi / 2)
    assert math.hypot(beside.x - goal.x, beside.y - goal.y) > ctx.cfg.replan_min_distance_m
    assert math.hypot(beside.x - TROLLEY_AT.x, beside.y - TROLLEY_AT.y) < ctx.cfg.keypoint_min_range_m
    turned = Pose2(0.1, 0.2, math.radians(83.0))
    pose = TrolleyPose(*beside.inverse().compose(turned).as_array(), np.diag([0.05**2, 0.05**2, 0.01]), "umcp", 6, 0.8)
    for k in range(3):
        ctx.world.tracker.update(1.0 + 0.1 * k, [pose], ctx.world.start.inverse().compose(beside))
    assert Follow._target_moved(ctx, beside, _now(ctx)) is None
    assert _close(ctx.target, TROLLEY_AT), ctx.target
    # 3.5 m away, but with the trolley 30 deg off the camera's axis, at the image's edge: kept too
    aside = Pose2(TROLLEY_AT.x - 3.0, TROLLEY_AT.y - 1.8, 0.0).compose(Pose2(0.0, 0.0, math.radians(60.0)))
    for k in range(3):
        ctx.world.tracker.update(2.0 + 0.1 * k, [TrolleyPose(*aside.inverse().compose(turned).as_array(), np.diag([0.05**2, 0.05**2, 0.01]), "umcp", 6, 0.8)], ctx.world.start.inverse().compose(aside))
    assert math.hypot(aside.x - TROLLEY_AT.x, aside.y - TROLLEY_AT.y) > ctx.cfg.keypoint_min_range_m
    assert Follow._target_moved(ctx, aside, _now(ctx)) is None and _close(ctx.target, TROLLEY_AT), ctx.target
    # the same swing seen with the trolley on the camera's axis from afar is taken
    ahead = Pose2(TROLLEY_AT.x - 3.5, TROLLEY_AT.y, 0.0)
    for k in range(3):
        ctx.world.tracker.update(3.0 + 0.1 * k, [TrolleyPose(*ahead.inverse().compose(turned).as_array(), np.diag([0.05**2, 0.05**2, 0.01]), "umcp", 6, 0.8)], ctx.world.start.inverse().compose(ahead))
    assert Follow._target_moved(ctx, ahead, _now(ctx)) is not None and not _close(ctx.target, TROLLEY_AT)


@pytest.mark.parametrize(("range_m", "bearing_deg", "whole"), [(9.0, 0.0, True), (9.0, 20.0, True), (9.0, 25.0, False), (3.0, 12.0, True), (3.0, 20.0, False), (2.0, 0.0, False)])
def test_the_full_view_gate_bounds_the_trolley_s_far_edge_not_its_centre(range_m, bearing_deg, whole):
    """paper_grid/dir015_d09.0_yaw090: with the gate on the estimate's centre (18 deg) every
    approach update from 9 m was dropped, 20 deg off, and the robot staged a metre beside the
    trolley. The trolley's angular half extent shrinks with range: 20 deg off is whole at 9 m,
    cut at 3 m; nearer than ``keypoint_min_range_m`` it is never whole."""
    ctx = _context(State.APPROACH)
    cam = ROBOT.camera_mount.x_m
    ctx.target = Pose2(cam + range_m * math.cos(math.radians(bearing_deg)), range_m * math.sin(math.radians(bearing_deg)), 0.0)
    assert Follow._in_full_view(ctx, Pose2(0.0, 0.0, 0.0)) is whole
    assert Follow._in_full_view(ctx, Pose2(0.0, 0.0, math.radians(bearing_deg))) is (range_m > ctx.cfg.keypoint_min_range_m)  # faced
