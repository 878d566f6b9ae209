"""The executive around people it saw in depth: staging poses, the dock's straight drive, memory.

The executive is driven through its real planner with depth points put into its obstacle memory
the way perception's frames would put them; no twin.
"""

from __future__ import annotations

import math

import numpy as np

from trolleybot.behaviour.executive import MissionExecutive, RobotState
from trolleybot.behaviour.state_machine import State
from trolleybot.behaviour.tasks.plan import Plan
from trolleybot.frames import Pose2
from trolleybot.perception.localise import TrolleyPose
from trolleybot.perception.pipeline import Percept
from trolleybot.planning.footprint import robot_footprint
from trolleybot.planning.poses import dock_pose, staging_pose
from trolleybot.settings import load_planning, load_robot, load_scene, load_trolley

ROBOT, TROLLEY, PLANNING = load_robot(), load_trolley(), load_planning()
TROLLEY_AT = Pose2(0.0, 0.0, 0.0)  # in the one_trolley hall's open middle


def _executive() -> MissionExecutive:
    ex = MissionExecutive(load_scene("one_trolley"), Pose2(-4.0, 0.0, 0.0), ROBOT, TROLLEY, PLANNING, 0.05)
    ex.ctx.target = TROLLEY_AT
    return ex


def _see_person(ex: MissionExecutive, x: float, y: float, t: float = 0.0) -> None:
    """Depth points on a person at (x, y) (map), seen by a camera 1.5 m away facing them."""
    pts = np.array([[x + 0.2 * math.cos(a), y + 0.2 * math.sin(a)] for a in np.linspace(0, 2 * math.pi, 12, endpoint=False)])
    cam = Pose2(x - 1.5, y, 0.0)
    odom = ex.ctx.world.start.inverse()
    for dt in np.arange(0.0, 1.5, 0.1):  # standing there: seen for 1.5 s
        ex.ctx.world.memory.add(t + dt, odom.transform_points(pts), odom.compose(cam))


def test_a_person_behind_the_staging_pose_moves_it_along_the_axis_not_off_it():
    ex = _executive()
    default = staging_pose(TROLLEY_AT, ROBOT, TROLLEY, PLANNING)
    _see_person(ex, default.x - 0.55, 0.35)  # just behind the robot's back corner at the default pose
    trajectory, goal = Plan()._make_plan(ex.ctx, Pose2(-4.0, 0.0, 0.0))
    assert abs(goal.y) < 1e-9 and abs(goal.yaw) < 1e-9  # still on the trolley's axis, facing it
    assert goal.x > default.x + 0.1  # nearer the trolley: room left behind the robot
    assert trajectory.duration_s > 0


def test_without_anyone_in_the_way_the_configured_staging_distance_is_used():
    ex = _executive()
    _, goal = Plan()._make_plan(ex.ctx, Pose2(-4.0, 0.0, 0.0))
    default = staging_pose(TROLLEY_AT, ROBOT, TROLLEY, PLANNING)
    assert math.hypot(goal.x - default.x, goal.y - default.y) < 1e-9


def test_the_straight_drive_to_the_dock_pose_is_checked_against_remembered_people():
    ex = _executive()
    at = staging_pose(TROLLEY_AT, ROBOT, TROLLEY, PLANNING)
    assert _way(ex, at, ex.ctx.world.remembered_points()) is None
    dock = dock_pose(TROLLEY_AT, ROBOT, TROLLEY, PLANNING)
    _see_person(ex, (at.x + dock.x) / 2, 0.25)  # beside the way, overlapping the robot's side
    hit = _way(ex, at, ex.ctx.world.remembered_points())
    assert hit is not None and abs(hit[0] - (at.x + dock.x) / 2) < 0.3 and hit[1] > 0.0
    # the trolley's own depth points (its rear panel, just ahead of the dock pose) block nothing
    ex2 = _executive()
    panel = np.array([[-TROLLEY.length_m / 2, y] for y in np.linspace(-0.25, 0.25, 8)])
    assert _way(ex2, at, panel) is None


def _way(ex: MissionExecutive, at: Pose2, points: np.ndarray) -> np.ndarray | None:
    return ex.ctx.dock.way_hit(at, TROLLEY_AT, points, ex.ctx.world, None)


def _robot(t: float, odom: Pose2, twist: tuple[float, float] = (0.0, 0.0)) -> RobotState:
    return RobotState(t, odom, twist, (0.0, 0.0, 0.0), "open")


def _through_wait(ex: MissionExecutive, here: Pose2, t: float, t_end: float = 40.0) -> tuple[Pose2, float, list[tuple[float, float]]]:
    """Step the executive while it waits (until ``t_end`` s), the robot driving its commands
    perfectly from ``here`` (odom): where it ends, the time then, and the ``(v, omega)`` sent."""
    twist, sent = (0.0, 0.0), []
    while ex.state == State.WAIT and t < t_end:
        t += 0.05
        cmd = ex.step(_robot(t, here, twist), None)
        here = here.compose(Pose2(cmd.v * 0.05, 0.0, cmd.omega * 0.05))
        twist = (cmd.v, cmd.omega)
        sent.append(twist)
    return here, t, sent


def test_blocked_on_the_way_to_the_dock_it_backs_up_to_make_room_then_plans_again():
    ex = _executive()
    ex.machine.state = State.REFINE
    ex.machine.handle(10.0, "path_blocked", "depth points on the way to the dock pose")
    assert ex.state == State.WAIT
    here, t, sent = _through_wait(ex, Pose2(0.0, 0.0, 0.0), 10.0)
    assert min(v for v, _ in sent) < -0.1  # it reversed
    assert abs(here.x + ex.ctx.cfg.make_room_m) < 0.1 and abs(here.y) < 0.02
    assert ex.state == State.PLAN and ex.machine.events[-1].detail == "replan the approach"
    ex.step(_robot(t + 0.05, here), None)
    assert ex.state == State.APPROACH  # back to the staging pose


def test_no_room_behind_means_it_waits_in_place():
    ex = _executive()
    ex.machine.state = State.REFINE
    ex.machine.handle(10.0, "path_blocked", "depth points on the way to the dock pose")
    _see_person(ex, -4.8, 0.0)  # right behind the robot (map x = -4 + odom x)
    _, _, sent = _through_wait(ex, Pose2(0.0, 0.0, 0.0), 10.0)
    assert all(cmd == (0.0, 0.0) for cmd in sent)
    assert ex.machine.events[-1].event == "wait_over"


def test_a_person_seen_face_on_is_remembered_as_a_body_not_a_surface():
    ex = _executive()
    front = np.array([[2.0, y] for y in np.linspace(-0.2, 0.2, 9)])  # base_link: someone 2 m ahead
    for k in range(15):  # 1.5 s of frames: someone standing
        t = 0.1 * k
        ex.step(_robot(t, Pose2(0.0, 0.0, 0.0)), Percept(t, (), (), front, (), False))
    xs = ex.ctx.world.remembered_points()[:, 0] - ex.ctx.world.start.x  # map -> base_link (the robot has not moved)
    assert xs.min() < 2.05 and xs.max() > 2.15  # the seen front and the body behind it
    assert xs.max() < 2.0 + ex.ctx.cfg.world.body_depth_m + 0.1


def test_a_trolley_estimate_over_the_robot_makes_it_step_away_then_plan_again():
    ex = _executive()
    # a close keypoint estimate just behind the robot, sideways: its grown box takes in the robot
    behind = TrolleyPose(-0.55, 0.0, math.pi / 2, np.diag([0.2**2, 0.2**2, 0.01]), "umcp", 2, 0.9)
    for k in range(3):
        ex.ctx.world.tracker.update(0.1 * k, [behind], Pose2(0.0, 0.0, 0.0))
    ex.machine.state = State.PLAN
    here, t = Pose2(0.0, 0.0, 0.0), 0.3
    ex.step(_robot(t, here), None)
    assert ex.state == State.WAIT
    assert "start" in ex.machine.events[-1].detail and "tracked trolley" in ex.machine.events[-1].detail
    here, t, _ = _through_wait(ex, here, t, 30.0)
    assert abs(here.x - ex.ctx.cfg.make_room_m) < 0.1 and abs(here.y) < 0.02  # ahead: away from the estimate
    assert ex.state == State.PLAN
    ex.step(_robot(t + 0.05, here), None)
    assert ex.state == State.APPROACH  # the start is clear of the estimate now


def test_no_step_away_into_someone():
    ex = _executive()
    behind = TrolleyPose(-0.55, 0.0, math.pi / 2, np.diag([0.2**2, 0.2**2, 0.01]), "umcp", 2, 0.9)
    for k in range(3):
        ex.ctx.world.tracker.update(0.1 * k, [behind], Pose2(0.0, 0.0, 0.0))
    _see_person(ex, -4.0 + 0.9, 0.0)  # right ahead of the robot
    ex.machine.state = State.PLAN
    ex.step(_robot(0.3, Pose2(0.0, 0.0, 0.0)), None)
    assert ex.state == State.WAIT
    for k in range(20):
        cmd = ex.step(_robot(0.35 + 0.05 * k, Pose2(0.0, 0.0, 0.0)), None)
        assert cmd.v == 0.0


def test_someone_standing_0_3_m_behind_the_staging_pose_leaves_it_free_wherever_the_grid_falls():
    # a person (shoulders and arms 0.58 m wide, 0.22 m deep) seen face on from the start, 0.3 m
    # behind the robot's footprint at the staging pose and overlapping its side by 5 cm: the
    # body behind the seen front, the memory's grid and the planner's margin must not close the
    # gap, wherever the memory's cell edges fall (the scene shifted across a cell)
    for dx in np.arange(0.0, 0.15, 0.025):
        for dy in (0.0, 0.05, 0.1):
            ex = _executive()
            at = Pose2(TROLLEY_AT.x + dx, TROLLEY_AT.y + dy, 0.0)
            ex.ctx.target = at
            default = staging_pose(at, ROBOT, TROLLEY, PLANNING)
            back, side = default.x - ROBOT.base.length_m / 2, default.y + ROBOT.base.width_m / 2
            centre = (back - 0.3 - 0.11, side - 0.05 + 0.29)
            front = np.array([[centre[0] - 0.11, centre[1] + d] for d in np.linspace(-0.29, 0.29, 15)])
            start = Pose2(-4.0, 0.0, 0.0)
            seen = start.inverse().transform_points(front)
            for k in range(15):  # 1.5 s of frames: someone standing
                t = 0.1 * k
                ex.step(_robot(t, Pose2(0.0, 0.0, 0.0)), Percept(t, (), (), seen, (), False))
            assert len(ex.ctx.world.remembered_points())
            # what the plan to staging checks first (no path search: OMPL's time limit is wall time)
            planner = ex.ctx.planner(ex.ctx.world.planning_map(ex.ctx.target_id, True, None))
            assert planner.is_free(default, robot_footprint(ROBOT)), (dx, dy)


def test_no_path_for_someone_beside_the_robot_at_the_staging_pose_it_looks_then_backs_away_from_them():
    """occlusion/crowd_of_three_yaw240 under d435i: a walker stopped for the robot beside the
    staging poses, and the robot waited for them (no path) until it gave the trolley up. Having
    turned to face them, it backs away ``make_room_m`` so that they can walk on."""
    ex = _executive()
    default = staging_pose(TROLLEY_AT, ROBOT, TROLLEY, PLANNING)
    person = (default.x - 0.15, 0.0)  # across every staging distance on the axis
    _see_person(ex, *person)
    start = ex.ctx.world.start
    here = start.inverse().compose(Pose2(person[0] - 0.2, 0.95, 0.0))  # odom: beside them, facing the trolley's side
    ex.machine.state = State.PLAN
    t = 1.5
    ex.step(_robot(t, here), None)
    assert ex.state == State.WAIT and ex.machine.events[-1].event == "no_path"
    d0 = math.hypot(start.compose(here).x - person[0], start.compose(here).y - person[1])
    here, t, sent = _through_wait(ex, here, t)
    at = start.compose(here)
    assert min(v for v, _ in sent) < -0.1  # reversed, having turned to face them
    assert math.hypot(at.x - person[0], at.y - person[1]) > d0 + 0.8 * ex.ctx.cfg.make_room_m
    assert ex.machine.events[-1].event == "wait_over"


def test_no_path_for_someone_far_from_the_robot_it_only_looks():
    ex = _executive()
    default = staging_pose(TROLLEY_AT, ROBOT, TROLLEY, PLANNING)
    _see_person(ex, default.x - 0.15, 0.0)
    here = Pose2(0.0, 0.0, 0.0)  # the start, 2.5 m from them
    ex.machine.state = State.PLAN
    t = 1.5
    ex.step(_robot(t, here), None)
    assert ex.state == State.WAIT and ex.machine.events[-1].event == "no_path"
    here, t, sent = _through_wait(ex, here, t)
    assert all(v == 0.0 for v, _ in sent)
    assert abs(here.x) < 1e-9 and abs(here.y) < 1e-9
