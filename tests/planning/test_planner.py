"""Planning: collision-free paths, typed errors, footprints, and the poses around a trolley."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from trolleybot.control.mpc import load_control
from trolleybot.frames import Pose2
from trolleybot.planning.footprint import rectangle, robot_footprint, transport_footprint
from trolleybot.planning.planner import GoalOccupied, NoPathFound, Planner, PlannerTimedOut, StartOccupied, along_heading
from trolleybot.planning.poses import corral_slots, dock_pose, staging_pose
from trolleybot.planning.profile import time_parameterise
from trolleybot.planning.world import Disc, Rect, WorldMap, trolley_obstacle
from trolleybot.settings import PillarConfig, load_planning, load_robot, load_scene, load_trolley

ROBOT, TROLLEY, CFG = load_robot(), load_trolley(), load_planning()


def _path_is_free(planner: Planner, path, footprint) -> None:
    for x, y, yaw in path.poses:
        assert planner.is_free(Pose2(x, y, yaw), footprint), (x, y, yaw)
    steps = np.hypot(*np.diff(path.poses[:, :2], axis=0).T)
    assert steps.max() < 0.1


@pytest.mark.parametrize("space", ["se2", "reeds_shepp", "dubins"])
@pytest.mark.parametrize("goal", [(3.0, 0.0, 90.0), (6.5, -1.0, -90.0), (-1.0, 5.0, 180.0)])
def test_paths_in_the_default_hall_are_collision_free(space, goal):
    world = WorldMap(load_scene("default"))
    planner = Planner(world, dataclasses.replace(CFG, state_spaces=(space,)))
    fp = robot_footprint(ROBOT)
    g = Pose2(goal[0], goal[1], math.radians(goal[2]))
    path = planner.plan(Pose2(-7.5, 0.0, 0.0), g, fp)
    assert np.allclose(path.poses[0, :2], (-7.5, 0.0)) and np.allclose(path.poses[-1, :2], goal[:2], atol=1e-6)
    _path_is_free(planner, path, fp)
    assert path.length_m >= math.hypot(goal[0] + 7.5, goal[1]) - 1e-6


def test_occupied_start_and_goal_raise_their_own_errors():
    world = WorldMap(load_scene("default"))
    planner = Planner(world, CFG)
    fp = robot_footprint(ROBOT)
    with pytest.raises(StartOccupied, match="start"):
        planner.plan(Pose2(-3.0, 3.0, 0.0), Pose2(0.0, 0.0, 0.0), fp)  # on a pillar
    with pytest.raises(GoalOccupied, match="goal"):
        planner.plan(Pose2(-7.5, 0.0, 0.0), Pose2(9.95, 0.0, 0.0), fp)  # in the wall


def test_a_start_inside_the_margin_is_left_straight_then_planned():
    # odometry drift leaves the robot 5 cm from a pillar (margin 0.12 m): back out, then plan
    world = WorldMap(load_scene("default"))
    planner = Planner(world, CFG)
    fp = robot_footprint(ROBOT)
    front = ROBOT.base.length_m / 2
    start = Pose2(-3.0 - 0.35 - 0.05 - front, 3.0, 0.0)  # facing the pillar at (-3, 3)
    assert not planner.is_free(start, fp)
    path = planner.plan(start, Pose2(-7.5, 0.0, 0.0), fp)
    assert np.allclose(path.poses[0], start.as_array())
    first_free = next(i for i, p in enumerate(path.poses) if planner.is_free(Pose2(*p), fp))
    escape = path.poses[: first_free + 1]
    assert np.allclose(escape[:, 1], 3.0) and np.all(np.diff(escape[:, 0]) < 0)  # straight back
    assert escape[0, 0] - escape[-1, 0] <= CFG.start_escape_m
    _path_is_free(planner, type(path)(path.poses[first_free:], 0.0, 0.0, fp.name), fp)
    stuck = dataclasses.replace(CFG, start_escape_m=0.0)
    with pytest.raises(StartOccupied):
        Planner(world, stuck).plan(start, Pose2(-7.5, 0.0, 0.0), fp)


def test_an_enclosed_goal_is_no_path_and_a_tiny_budget_times_out():
    scene = load_scene("default")
    ring = [PillarConfig((5.0 + 1.2 * math.cos(a), 1.5 + 1.2 * math.sin(a)), 0.35) for a in np.linspace(0, 2 * math.pi, 12, endpoint=False)]
    world = WorldMap(dataclasses.replace(scene, pillars=scene.pillars + tuple(ring)))
    planner = Planner(world, CFG)
    fp = robot_footprint(ROBOT)
    with pytest.raises(NoPathFound):
        planner.plan(Pose2(-7.5, 0.0, 0.0), Pose2(5.0, 1.5, 0.0), fp)
    with pytest.raises(PlannerTimedOut):
        planner.plan(Pose2(-7.5, 0.0, 0.0), Pose2(8.0, 5.0, 0.0), fp, time_limit_s=1e-5)


def test_transport_footprint_keeps_the_trolley_off_a_pillar_the_robot_alone_clears():
    world = WorldMap(dataclasses.replace(load_scene("default"), pillars=(PillarConfig((0.0, 0.0), 0.3),)))
    planner = Planner(world, CFG)
    alone, loaded = robot_footprint(ROBOT), transport_footprint(ROBOT, TROLLEY, CFG.dock_gap_m)
    pose = Pose2(-0.9, 0.0, 0.0)  # pillar 0.9 m ahead: clear of the robot, under the trolley
    assert planner.is_free(pose, alone)
    assert not planner.is_free(pose, loaded)
    path = planner.plan(Pose2(-2.5, 0.0, 0.0), Pose2(2.5, 0.0, 0.0), loaded)
    _path_is_free(planner, path, loaded)
    for x, y, yaw in path.poses:
        pts = Pose2(x, y, yaw).transform_points(loaded.points)
        assert np.all(np.hypot(pts[:, 0], pts[:, 1]) > 0.3 + CFG.clearance_margin_m)


def _longest_reverse(poses: np.ndarray) -> float:
    run = best = 0.0
    for a in along_heading(poses):
        run = run - a if a < 0 else 0.0
        best = max(best, run)
    return best


def test_a_long_reverse_stretch_is_driven_forward_with_a_half_turn_in_place_at_each_end():
    world = WorldMap(load_scene("default"))
    planner = Planner(world, CFG)
    fp = robot_footprint(ROBOT)
    # 2 m straight back along x, facing +x: the camera would look away from where the robot goes
    back = np.column_stack((np.linspace(0.0, -2.0, 41), np.zeros(41), np.zeros(41)))
    poses = planner._forward(back, fp, 0.3)
    assert _longest_reverse(back) == pytest.approx(2.0) and _longest_reverse(poses) < 1e-9
    assert np.allclose(poses[0], back[0]) and np.allclose(poses[-1], back[-1])  # same ends, same heading at the end
    turns = np.hypot(*np.diff(poses[:, :2], axis=0).T) < 1e-9
    assert turns.sum() >= 2 * 36  # two half turns in 5 deg steps
    driven = poses[1:][~turns]
    assert np.allclose(np.abs(driven[:, 2]), math.pi)  # facing -x, the way it goes
    assert all(planner.is_free(Pose2(*p), fp) for p in poses)
    # short stretches stay as planned; so does one in a corridor too narrow to turn round in
    assert np.array_equal(planner._forward(back[:5], fp, 0.3), back[:5])
    half = ROBOT.base.width_m / 2 + CFG.clearance_margin_m + 0.04  # the robot fits (a map cell to spare), turning it does not
    walls = [Rect(Pose2(-1.0, side * (half + 0.1), 0.0), 4.0, 0.2, "corridor wall") for side in (1.0, -1.0)]
    narrow = Planner(WorldMap(load_scene("default"), walls), CFG)
    assert all(narrow.is_free(Pose2(*p), fp) for p in back) and narrow._turn(back[0], math.pi, fp) is None
    assert np.array_equal(narrow._forward(back, fp, 0.3), back)


def test_a_long_reverse_stretch_from_where_the_robot_cannot_turn_reverses_only_until_it_can():
    """occlusion/standing_on_line_yaw000 (ideal, 8dc99f2): at a staging pose 0.15 m from a
    trolley's box the robot could not turn round, so a 2.5 m reverse stretch stayed in reverse and
    drove blind into someone standing behind it. It reverses to the first pose where it can turn,
    and drives the rest facing the way it goes."""
    fp = robot_footprint(ROBOT)
    front = ROBOT.base.length_m / 2
    wall = Rect(Pose2(front + 0.13 + 0.1, 0.0, 0.0), 0.2, 3.0, "box ahead")  # 0.13 m ahead: free, but no room to turn
    planner = Planner(WorldMap(load_scene("default"), [wall]), CFG)
    back = np.column_stack((np.linspace(0.0, -2.0, 41), np.zeros(41), np.zeros(41)))
    assert planner.is_free(Pose2(*back[0]), fp) and planner._turn(back[0], math.pi, fp) is None
    poses = planner._forward(back, fp, 0.3)
    assert np.allclose(poses[0], back[0]) and np.allclose(poses[-1], back[-1])
    assert 0.0 < _longest_reverse(poses) < 0.2  # back until the corners clear the box, no farther
    assert all(planner.is_free(Pose2(*p), fp) for p in poses)
    turns = np.hypot(*np.diff(poses[:, :2], axis=0).T) < 1e-9
    assert turns.sum() >= 2 * 36  # turned round, and back at the end


def test_plans_for_the_robot_reverse_no_more_than_the_configured_stretch_and_transport_plans_keep_reverse():
    world = WorldMap(load_scene("default"))
    planner = Planner(world, CFG)
    fp = robot_footprint(ROBOT)
    for start, goal in ((Pose2(-7.5, 0.0, math.pi), Pose2(3.0, 0.0, 0.0)), (Pose2(0.0, -4.0, math.pi / 2), Pose2(-6.0, -4.5, math.pi / 2))):
        path = planner.plan(start, goal, fp)
        assert _longest_reverse(path.poses) <= CFG.max_reverse_m + 1e-6
        assert all(planner.is_free(Pose2(*p), fp) for p in path.poses)
        traj = time_parameterise(path.poses, load_control().follow_limits, 0.05)
        assert np.all(traj.v >= -1e-9)  # the reference never reverses
    assert not transport_footprint(ROBOT, TROLLEY, CFG.dock_gap_m).front_back_symmetric  # turned about, it would sweep other ground


def test_the_path_kept_is_the_cheapest_of_those_planned_in_every_space(monkeypatch):
    world = WorldMap(load_scene("default"))
    cfg = dataclasses.replace(CFG, state_spaces=("reeds_shepp", "dubins"), solutions_per_space=2)
    planner = Planner(world, cfg)
    fp = robot_footprint(ROBOT)
    solved, real = [], Planner._solve

    def record(self, si, s, g, deadline):
        poses = real(self, si, s, g, deadline)
        solved.append((si.getStateSpace().getName(), poses))
        return poses

    monkeypatch.setattr(Planner, "_solve", record)
    path = planner.plan(Pose2(-7.5, 0.0, math.pi), Pose2(6.5, -1.0, -math.pi / 2), fp)
    assert len(solved) == 4 and all(p is not None for _, p in solved)
    costs = [planner._cost(planner._forward(p, fp, cfg.max_reverse_m)) for _, p in solved]
    assert planner._cost(path.poses) == pytest.approx(min(costs))
    # the cost counts turns: a half turn in place costs what 0.55 m x pi of driving does
    turn = np.column_stack((np.zeros(37), np.zeros(37), np.radians(np.arange(0, 181, 5.0))))
    assert planner._cost(turn) == pytest.approx(cfg.turn_cost_m_per_rad * math.pi)


def test_a_dubins_path_drives_forward_and_reeds_shepp_takes_over_where_no_forward_path_turns():
    fp = robot_footprint(ROBOT)
    dubins = Planner(WorldMap(load_scene("default")), dataclasses.replace(CFG, state_spaces=("dubins",), max_reverse_m=None))
    path = dubins.plan(Pose2(-7.5, 0.0, 0.0), Pose2(-8.5, 0.0, 0.0), fp)  # 1 m straight behind: a loop, forward
    assert _longest_reverse(path.poses) < 1e-9 and path.length_m > 1.5
    # a dead end too narrow to turn in, facing its end, the goal 1.5 m behind: only reversing gets there
    half = ROBOT.base.width_m / 2 + CFG.clearance_margin_m + 0.04
    walls = [Rect(Pose2(-1.0, side * (half + 0.1), 0.0), 4.0, 0.2, "corridor wall") for side in (1.0, -1.0)]
    walls.append(Rect(Pose2(0.6, 0.0, 0.0), 0.2, 2 * half + 0.4, "corridor end"))
    world = WorldMap(load_scene("default"), walls)
    start, goal = Pose2(0.0, 0.0, 0.0), Pose2(-1.5, 0.0, 0.0)
    with pytest.raises(PlannerTimedOut, match="dubins"):
        Planner(world, dataclasses.replace(CFG, state_spaces=("dubins",))).plan(start, goal, fp, time_limit_s=0.3)
    both = Planner(world, dataclasses.replace(CFG, state_spaces=("reeds_shepp", "dubins")))  # in order: the first has the time first
    path = both.plan(start, goal, fp, time_limit_s=1.0)
    assert _longest_reverse(path.poses) > 1.0  # it stays in reverse: there is no room to turn round
    _path_is_free(both, path, fp)


def test_footprint_points_outline_the_rectangle_densely():
    fp = rectangle("box", (-0.3, 0.5), 0.2)
    assert fp.points[:, 0].min() == -0.3 and fp.points[:, 0].max() == 0.5
    assert np.abs(fp.points[:, 1]).max() == 0.2
    # every point of the outline is within half the spacing of a footprint point
    t = np.linspace(0, 1, 200)
    outline = np.vstack([np.column_stack((-0.3 + 0.8 * t, np.full_like(t, y))) for y in (-0.2, 0.2)] + [np.column_stack((np.full_like(t, x), -0.2 + 0.4 * t)) for x in (-0.3, 0.5)])
    d = np.hypot(outline[:, None, 0] - fp.points[None, :, 0], outline[:, None, 1] - fp.points[None, :, 1]).min(axis=1)
    assert d.max() <= 0.026


def test_staging_and_dock_poses_sit_on_the_trolley_axis_behind_its_rear():
    trolley = Pose2(2.0, 1.0, math.radians(40))
    for pose, gap in ((staging_pose(trolley, ROBOT, TROLLEY, CFG), CFG.staging_distance_m), (dock_pose(trolley, ROBOT, TROLLEY, CFG), CFG.dock_gap_m)):
        rel = trolley.inverse().compose(pose)
        assert abs(rel.y) < 1e-9 and abs(rel.yaw) < 1e-9
        front = rel.x + ROBOT.base.length_m / 2
        assert front == pytest.approx(TROLLEY.rear_frame_x_m - gap)


def test_corral_slots_fit_inside_the_corral_and_do_not_overlap():
    scene = load_scene("default")
    slots = corral_slots(scene, TROLLEY, CFG)
    assert len(slots) >= 4
    c = scene.corral
    corral = Pose2(c.pose.xy_m[0], c.pose.xy_m[1], c.pose.yaw)
    for s in slots:
        corners = corral.inverse().transform_points(trolley_obstacle(s, TROLLEY).corners())
        assert corners[:, 0].min() > 0 and corners[:, 0].max() < c.depth_m
        assert np.abs(corners[:, 1]).max() < c.width_m / 2
    xy = np.array([[s.x, s.y] for s in slots])
    d = np.hypot(*(xy[:, None] - xy[None]).transpose(2, 0, 1))
    assert d[np.triu_indices(len(slots), 1)].min() >= TROLLEY.width_m


def test_run_time_obstacles_block_the_map():
    world = WorldMap(load_scene("default"))
    planner = Planner(world.with_dynamic([trolley_obstacle(Pose2(0.0, 0.0, 0.0), TROLLEY)], [(2.0, 0.0)]), CFG)
    fp = robot_footprint(ROBOT)
    assert not planner.is_free(Pose2(0.0, 0.0, 0.0), fp)
    assert not planner.is_free(Pose2(2.0, 0.0, 0.0), fp)
    assert Planner(world, CFG).is_free(Pose2(0.0, 0.0, 0.0), fp)
    assert isinstance(world.obstacles[0], (Disc, Rect))


def test_a_pose_that_is_not_finite_is_an_invalid_pose_not_an_occupied_one():
    from trolleybot.planning.planner import InvalidPose

    planner = Planner(WorldMap(load_scene("default")), CFG)
    for start, goal in ((Pose2(math.nan, 0.0, 0.0), Pose2(1.0, 1.0, 0.0)), (Pose2(-7.5, 0.0, 0.0), Pose2(1.0, math.inf, 0.0))):
        with pytest.raises(InvalidPose, match="not finite"):
            planner.plan(start, goal, robot_footprint(ROBOT))


@pytest.mark.parametrize(
    "line, reason",
    [
        ("state_spaces: reeds_shepp", "expected a list"),
        ("state_spaces: [reeds_shep]", "must list one or more of"),
        ("state_spaces: []", "must list one or more of"),
        ("solutions_per_space: 0", "solutions_per_space"),
    ],
)
def test_a_bad_state_space_list_in_planning_yaml_is_refused_with_its_key(tmp_path, line, reason):
    from trolleybot.config import ConfigError, config_path

    key = line.split(":")[0]
    lines = Path(config_path("planning.yaml")).read_text().splitlines()
    text = "\n".join(line if raw.startswith(key + ":") else raw for raw in lines)
    (tmp_path / "planning.yaml").write_text(text)
    with pytest.raises(ConfigError, match=key) as err:
        load_planning(tmp_path / "planning.yaml")
    assert reason in str(err.value)
