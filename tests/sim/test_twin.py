"""The twin's reset/step contract, determinism, driving, odometry and camera labels."""

from __future__ import annotations

import dataclasses
import hashlib
import math

import numpy as np
import pytest
from twin_scenes import ROBOT_START, scene_with

from trolleybot.frames import Pose2, wrap_angle
from trolleybot.settings import load_robot
from trolleybot.sim.dataset.labels import OCCLUDED, VISIBLE
from trolleybot.sim.twin.robot import JointTargets
from trolleybot.sim.twin.twin import Command, Twin, TwinError

pytestmark = pytest.mark.sim


def _run(seed: int, steps: int = 30) -> tuple[str, np.ndarray]:
    commands = [Command(0.5, 0.3 * math.sin(i / 5)) for i in range(steps)]
    digest = hashlib.sha256()
    poses = []
    with Twin() as twin:
        obs = twin.reset(seed, "default")
        for cmd in commands:
            obs = twin.step(cmd)
            if obs.image is not None:
                digest.update(obs.image.rgb.tobytes())
                digest.update(obs.image.depth.tobytes())
            poses.append(twin.truth().robot.as_array())
    return digest.hexdigest(), np.array(poses)


def test_same_seed_same_images_and_trajectory():
    hash_a, path_a = _run(seed=3)
    hash_b, path_b = _run(seed=3)
    assert hash_a == hash_b
    np.testing.assert_array_equal(path_a, path_b)
    # the robot really moved, so the comparison compared something
    assert np.linalg.norm(path_a[-1, :2] - path_a[0, :2]) > 0.3


def test_other_seed_other_sensor_noise():
    hash_a, _ = _run(seed=3, steps=2)
    hash_b, _ = _run(seed=4, steps=2)
    assert hash_a != hash_b


def test_step_before_reset_is_an_error():
    with Twin() as twin, pytest.raises(TwinError, match="reset"):
        twin.step(Command())


def test_non_finite_command_stops_the_robot(twin):
    twin.reset(0, scene_with())
    for _ in range(20):
        twin.step(Command(0.5, 0.0))
    with pytest.raises(TwinError, match="finite"):
        twin.step(Command(float("nan"), 0.0))
    before = twin.truth().robot
    obs = twin.step(Command(0.0, 0.0))
    after = twin.truth().robot
    # braked at once (a few cm of wheel-floor braking), not ramped down at 0.8 m/s^2 (~16 cm)
    assert math.hypot(after.x - before.x, after.y - before.y) < 0.05
    assert abs(obs.odom_twist[0]) < 0.15


def _drive(twin: Twin, v: float, omega: float, seconds: float, settle_s: float = 1.0):
    steps = round(seconds / twin.control_dt)
    for _ in range(steps):
        obs = twin.step(Command(v, omega))
    for _ in range(round(settle_s / twin.control_dt)):
        obs = twin.step(Command(0.0, 0.0))
    return obs


def test_drives_one_metre_straight(twin):
    twin.reset(0, scene_with())
    start = twin.truth().robot
    _drive(twin, 0.5, 0.0, 2.0)
    rel = start.inverse().compose(twin.truth().robot)
    assert abs(rel.x - 1.0) < 0.02
    assert abs(rel.y) < 0.02
    assert abs(math.degrees(rel.yaw)) < 1.0


def test_turns_ninety_degrees(twin):
    twin.reset(0, scene_with())
    start = twin.truth().robot
    _drive(twin, 0.0, math.pi / 4, 2.0)
    rel = start.inverse().compose(twin.truth().robot)
    assert abs(math.degrees(rel.yaw) - 90.0) < 1.0
    assert math.hypot(rel.x, rel.y) < 0.02  # turned on the spot


def _odometry_error(seed: int, sigma: float) -> tuple[float, float, float]:
    robot = load_robot()
    robot = dataclasses.replace(robot, odometry=dataclasses.replace(robot.odometry, wheel_sigma_m_per_sqrt_m=sigma))
    with Twin(robot=robot) as twin:
        twin.reset(seed, scene_with())
        start = twin.truth().robot
        obs = _drive(twin, 0.6, 0.25, 4.0, settle_s=0.5)
        truth = start.inverse().compose(twin.truth().robot)
        distance = math.hypot(truth.x, truth.y)
        return math.hypot(obs.odom.x - truth.x, obs.odom.y - truth.y), abs(float(wrap_angle(obs.odom.yaw - truth.yaw))), distance


def test_odometry_without_noise_matches_ground_truth():
    pos_err, yaw_err, distance = _odometry_error(seed=0, sigma=0.0)
    assert distance > 2.0
    assert pos_err < 0.005
    assert math.degrees(yaw_err) < 0.2


@pytest.mark.slow
def test_odometry_drift_stays_within_its_noise_model():
    sigma = 0.01  # m/sqrt(m), five times the shipped value to make the model dominate
    track = load_robot().wheels.track_m
    pos_errs, yaw_errs = [], []
    for seed in range(6):
        pos_err, yaw_err, distance = _odometry_error(seed, sigma)
        # Each wheel's travel error is a random walk with variance sigma^2 * distance.
        sigma_yaw = sigma * math.sqrt(2 * distance) / track
        # Heading error becomes lateral error along the path: bound it at 4 sigma.
        bound_pos = 4 * (sigma * math.sqrt(distance / 2) + sigma_yaw * distance / math.sqrt(3)) + 0.005
        assert yaw_err < 4 * sigma_yaw + math.radians(0.2)
        assert pos_err < bound_pos
        pos_errs.append(pos_err)
        yaw_errs.append(yaw_err)
    # and the noise is really there: the errors are not all near zero
    assert max(yaw_errs) > 0.5 * sigma * math.sqrt(2 * 2.4) / track


def test_the_gyro_reads_the_true_turn_and_keeps_a_long_wheel_s_drive_straight(twin):
    """One wheel reads 1 % long: wheel odometry bends a straight 5 m drive by ~8 deg; wheel
    travel with the gyro's heading (its offset taken standing first) stays within its noise."""
    from trolleybot.planning.odometry import WheelGyroOdometry, load_odometry

    twin.reset(0, scene_with())
    twin.set_odometry_scale(1.01, 1.0)
    g = twin.robot_cfg.gyro
    fused, wheels = WheelGyroOdometry(load_odometry()), WheelGyroOdometry(dataclasses.replace(load_odometry(), use_gyro=False))
    obs = twin.step(Command())
    start = twin.truth().robot
    rates, turns = [], []
    for k in range(round(12.0 / twin.control_dt)):  # 2 s standing, an eighth of a turn, ~5 m ahead
        before = twin.truth().robot.yaw
        cmd = Command(0.0, 0.0) if k < 40 else Command(0.0, 0.785) if k < 60 else Command(0.7, 0.0) if k < 204 else Command()
        obs = twin.step(cmd)
        for odo in (fused, wheels):
            odo.update(obs.t, obs.odom, obs.odom_twist, obs.gyro_z)
        rates.append(obs.gyro_z)
        turns.append(float(wrap_angle(twin.truth().robot.yaw - before)) / twin.control_dt)
    # the gyro reads the body's turn, scaled within its error, plus its offset and noise
    true_turn = np.array(turns)
    offset = np.mean(np.array(rates)[:40])
    assert abs(offset) <= g.bias_rad_s + 1e-3
    assert np.std(np.array(rates)[:40] - true_turn[:40]) < 3 * g.noise_rad_s_per_sqrt_hz / math.sqrt(twin.control_dt)
    assert abs(np.sum(np.array(rates) - offset) - np.sum(true_turn)) * twin.control_dt < g.scale_error * abs(np.sum(true_turn)) * twin.control_dt + math.radians(0.3)
    end = twin.truth().robot
    true_turned = float(wrap_angle(end.yaw - start.yaw))
    assert abs(math.degrees(float(wrap_angle(wheels.pose.yaw - true_turned)))) > 6.0
    assert abs(math.degrees(float(wrap_angle(fused.pose.yaw - true_turned)))) < 0.5
    true_rel = start.inverse().compose(end)
    assert math.hypot(fused.pose.x - true_rel.x, fused.pose.y - true_rel.y) < 0.1 < math.hypot(wheels.pose.x - true_rel.x, wheels.pose.y - true_rel.y)


def test_people_walk_their_waypoints(twin):
    scene = dataclasses.replace(
        scene_with(),
        people=(dataclasses.replace(scene_with(people=[(0.0, 0.0)]).people[0], waypoints_m=((0.0, 0.0), (2.0, 0.0)), speed_m_s=1.0),),
    )
    twin.reset(0, scene)
    for _ in range(20):  # 1 s at 1 m/s
        twin.step(Command())
    p = twin.truth().people[0]
    assert p.x == pytest.approx(1.0, abs=0.06) and p.y == pytest.approx(0.0, abs=1e-6)


@pytest.mark.parametrize("yaw_deg", [0.0, 45.0, 90.0, 180.0, -120.0])
def test_visible_keypoints_lie_on_their_trolley(twin, yaw_deg):
    twin.reset(0, scene_with(trolleys=[(ROBOT_START[0] + 3.0, 0.0, yaw_deg)]))
    truth = twin.frame_truth()
    labels = truth.keypoints[0]
    body = truth.trolley_bodies[0]
    seg = truth.render.segmentation
    visible = np.flatnonzero(labels.visibility == VISIBLE)
    assert len(visible) >= 3, labels.visibility
    for i in visible:
        col, row = np.round(labels.uv[i]).astype(int)
        window = seg[max(0, row - 2) : row + 3, max(0, col - 2) : col + 3]
        assert (window == body).any(), f"keypoint {i} at {labels.uv[i]} is not on the trolley"


def test_person_in_front_hides_keypoints(twin):
    trolley = (ROBOT_START[0] + 3.0, 0.0, 0.0)
    twin.reset(0, scene_with(trolleys=[trolley]))
    clear = twin.frame_truth().keypoints[0].visibility
    assert (clear == VISIBLE).sum() >= 3
    twin.reset(0, scene_with(trolleys=[trolley], people=[(ROBOT_START[0] + 1.5, 0.0)]))
    truth = twin.frame_truth()
    blocked = truth.keypoints[0]
    person = twin.people_bodies()[0]
    was_visible = clear == VISIBLE
    assert (blocked.visibility[was_visible] == OCCLUDED).all(), blocked.visibility
    assert (blocked.occluder[was_visible] == person).all()


def test_keypoints_out_of_frame_are_labelled_so(twin):
    # a trolley beside the robot is outside the camera's field of view
    twin.reset(0, scene_with(trolleys=[(ROBOT_START[0], 2.0, 0.0)]))
    assert (twin.frame_truth().keypoints[0].visibility == 0).all()


def test_a_render_without_segmentation_has_the_same_images_and_no_frame_labels(twin):
    # a mission switches the segmentation pass off: the camera's images do not change
    scene = scene_with(trolleys=[(ROBOT_START[0] + 3.0, 0.0, 0.0)])
    twin.reset(0, scene)
    twin.render()  # the first frame after loading differs by a few levels in 5 % of its pixels
    twin.reset(0, scene)
    full = twin.render()
    twin.segmentation = False
    twin.reset(0, scene)
    bare = twin.render()
    np.testing.assert_array_equal(full.rgb, bare.rgb)
    np.testing.assert_array_equal(full.depth, bare.depth)
    with pytest.raises(TwinError, match="without segmentation"):
        twin.frame_truth()


def test_depth_is_metric_and_aligned(twin):
    twin.reset(0, scene_with(trolleys=[(ROBOT_START[0] + 3.0, 0.0, 0.0)]))
    truth = twin.frame_truth()
    labels = truth.keypoints[0]
    i = 0  # handle_left, seen from behind
    col, row = np.round(labels.uv[i]).astype(int)
    window = truth.render.depth[row - 2 : row + 3, col - 2 : col + 3]
    # the handle tube's near surface: within its radius (plus a pixel of slant) of the axis
    assert np.min(np.abs(window - labels.depth[i])) < 0.03
    expected = 3.0 - 0.2 - 0.375  # base->trolley minus camera x minus rear frame offset
    assert labels.depth[i] == pytest.approx(expected, abs=0.01)


def test_the_standing_robot_is_level_so_the_panel_is_as_far_as_the_camera_model_says(twin):
    # 0.8 m from camera to the rear panel's face, the robot standing still; the depth at the
    # image centre is that distance along the optical axis when the chassis stands level (the
    # nose-heavy robot tipped onto a front ball 1 mm clear of the floor put the camera 3.5 mm
    # ahead, and the panel as near)
    face_x = twin.trolley_cfg.panel_rear_face_x_m()
    cam_x = twin.camera_model.optical2base[0, 3]
    trolley_x = ROBOT_START[0] + cam_x + 0.8 - face_x
    twin.reset(0, scene_with(trolleys=[(trolley_x, 0.0, 0.0)]))
    for _ in range(40):  # 2 s to settle on wheels and balls
        twin.step(Command(0.0, 0.0))
    truth = twin.truth()
    expected = truth.trolleys[0].pose.x + face_x - (truth.robot.x + cam_x)
    image = twin.render()
    h, w = image.depth.shape
    centre = image.depth[h // 2 - 4 : h // 2 + 5, w // 2 - 4 : w // 2 + 5]
    assert np.nanmedian(centre) == pytest.approx(expected, abs=0.001)


def _docking_geometry(twin: Twin, gap: float = 0.05) -> tuple[float, float, float]:
    """Trolley x (yaw 0, rear toward the robot at its start, ``gap`` m from its front) and the
    lift and reach that put the grasp point on the trolley's grasp bar."""
    robot, trolley = twin.robot_cfg, twin.trolley_cfg
    front = robot.base.length_m / 2
    gx, _, gz = trolley.grasp_feature_m
    trolley_x = ROBOT_START[0] + front + gap + trolley.length_m / 2
    reach = (trolley_x + gx) - (ROBOT_START[0] + front)
    return trolley_x, gz, reach


def test_grasp_holds_within_tolerance_and_is_refused_outside(twin):
    """Dock the robot behind a trolley (placed by ground truth), grasp, pull it, release."""
    m = twin.robot_cfg.manipulator
    trolley_x, gz, reach = _docking_geometry(twin)
    # short of the bar: overshooting it drives the arm into the bar (a collision, tested below);
    # 4 cm left of the bar's centre is still on the bar, a tube across the trolley
    for offset, across, expect in ((0.0, 0.0, "holding"), (0.0, 0.04, "holding"), (-(m.grasp_tolerance_m + 0.02), 0.0, "refused")):
        twin.reset(0, scene_with(trolleys=[(trolley_x, across, 0.0)]))
        obs = twin.step(Command(joints=JointTargets(gz, reach + offset, m.gripper_open_m)))
        for _ in range(60):
            obs = twin.step(Command())
        assert np.linalg.norm(obs.joints.lift_m - gz) < 0.005
        for _ in range(40):
            obs = twin.step(Command(joints=JointTargets(gz, reach + offset, 0.0)))
            if obs.grasp in ("holding", "refused"):
                break
        assert obs.grasp == expect
        before = twin.truth().trolleys[0].pose
        _drive(twin, -0.3, 0.0, 2.0)
        after = twin.truth().trolleys[0].pose
        moved = math.hypot(after.x - before.x, after.y - before.y)
        if expect == "holding":
            assert twin.truth().held_trolley == 0
            assert moved == pytest.approx(0.6, abs=0.05)  # pulled along with the robot
            obs = twin.step(Command(joints=JointTargets(gz, reach, m.gripper_open_m)))
            assert obs.grasp == "open" and twin.truth().held_trolley is None
            released = twin.truth().trolleys[0].pose
            _drive(twin, -0.3, 0.0, 1.0)
            still = twin.truth().trolleys[0].pose
            assert math.hypot(still.x - released.x, still.y - released.y) < 0.02
        else:
            assert twin.truth().held_trolley is None
            assert moved < 0.02
    assert twin.truth().collisions == ()


def test_the_grip_distance_is_to_the_bar_s_axis_on_its_length_not_to_its_centre(twin):
    from trolleybot.sim.twin.urdf import FINGER_WIDTH_M

    twin.reset(0, scene_with(trolleys=[(2.0, 1.0, 90.0)]))
    trolley = twin._episode().trolleys[0]
    frame = trolley.frame()
    bar = np.array(twin.trolley_cfg.grasp_feature_m)
    end = twin.trolley_cfg.handle_half_width_m - FINGER_WIDTH_M / 2  # the fingers' width stays on the tube

    def world(dx, dy, dz):
        return (frame @ np.r_[bar + (dx, dy, dz), 1.0])[:3]

    assert trolley.grip_distance(world(0.0, 0.0, 0.0)) == pytest.approx(0.0, abs=1e-6)
    assert trolley.grip_distance(world(0.0, 0.1, 0.0)) == pytest.approx(0.0, abs=1e-6)
    assert trolley.grip_distance(world(0.01, -0.2, 0.0)) == pytest.approx(0.01, abs=1e-6)
    assert trolley.grip_distance(world(0.0, end + 0.03, 0.0)) == pytest.approx(0.03, abs=1e-6)
    assert trolley.grip_distance(world(0.0, 0.0, -0.02)) == pytest.approx(0.02, abs=1e-6)


def test_an_arm_driven_into_the_grasp_bar_is_a_manipulator_collision(twin):
    """The fingers close around the bar, but the arm behind them is solid: reaching 4 cm past
    the bar pushes the trolley, and that contact is a collision of the manipulator."""
    m = twin.robot_cfg.manipulator
    trolley_x, gz, reach = _docking_geometry(twin)
    twin.reset(0, scene_with(trolleys=[(trolley_x, 0.0, 0.0)]))
    twin.step(Command(joints=JointTargets(gz, reach - 0.02, m.gripper_open_m)))
    for _ in range(40):
        twin.step(Command())
    assert twin.truth().collisions == ()  # the open fingers straddle the bar without a contact
    twin.step(Command(joints=JointTargets(gz, reach + 0.04, m.gripper_open_m)))
    for _ in range(40):
        twin.step(Command())
    events = twin.truth().collisions
    assert [(e.kind, e.mover) for e in events] == [("trolley", "manipulator")]
    assert events[0].body == twin.truth().trolleys[0].body
    ours, theirs = events[0].links  # the link pair names the parts that met
    assert ours in {"lift_carriage", "reach_arm", "finger_upper", "finger_lower"} and theirs in {"grasp_bar", "trolley_base"}, events[0].links


def test_the_jaw_beam_breaks_once_the_open_tips_pass_the_bar_s_near_side(twin):
    """The grasp switch's ``in_jaws``: open jaws whose tips stop 5 mm short of the bar's near
    side read open; 5 mm past it, in_jaws; the beam is the fingers' own (closed: nothing)."""
    m = twin.robot_cfg.manipulator
    r = twin.trolley_cfg.tube_radius_m
    trolley_x, gz, reach = _docking_geometry(twin)
    for tips, gap, expect in ((-r - 0.005, m.gripper_open_m, "open"), (-r + 0.005, m.gripper_open_m, "in_jaws"), (0.0, m.gripper_open_m, "in_jaws")):
        twin.reset(0, scene_with(trolleys=[(trolley_x, 0.0, 0.0)]))
        for _ in range(60):
            obs = twin.step(Command(joints=JointTargets(gz, reach + tips, gap)))
        assert obs.grasp == expect, (tips, obs.grasp)
    twin.reset(0, scene_with())  # no trolley: nothing between the jaws at any reach
    for _ in range(60):
        obs = twin.step(Command(joints=JointTargets(gz, m.reach_range_m[1], m.gripper_open_m)))
    assert obs.grasp == "open"
    assert twin.truth().collisions == ()


def test_trolley_casters_roll_and_swivel(twin):
    """Pull a grasped trolley through a turn: its wheels roll and its casters swivel."""
    from trolleybot.sim.twin.bullet import joint_indices

    trolley_cfg = twin.trolley_cfg
    trolley_x, gz, reach = _docking_geometry(twin)
    twin.reset(0, scene_with(trolleys=[(trolley_x, 0.0, 0.0)]))
    for _ in range(40):
        obs = twin.step(Command(joints=JointTargets(gz, reach, 0.0)))
    assert obs.grasp == "holding"
    body = twin.truth().trolleys[0].body
    joints = joint_indices(twin.client, body)
    wheel = joints["front_left_wheel_joint"]
    swivel = joints["front_left_swivel_joint"]
    w0 = twin.client.getJointState(body, wheel)[0]
    s0 = twin.client.getJointState(body, swivel)[0]
    _drive(twin, 0.4, 0.0, 2.5)  # push it 1 m forward
    w1 = twin.client.getJointState(body, wheel)[0]
    assert abs(w1 - w0) * trolley_cfg.wheel_radius_m == pytest.approx(1.0, abs=0.1)
    _drive(twin, 0.3, 0.5, 3.0)  # push it through a left turn
    s1 = twin.client.getJointState(body, swivel)[0]
    assert abs(float(wrap_angle(s1 - s0))) > math.radians(10)
    assert twin.truth().collisions == ()


def test_a_walking_person_stops_for_the_robot_and_walks_on_once_it_is_gone(twin):
    start = scene_with().robot_start.xy_m
    walker = dataclasses.replace(scene_with(people=[(0.0, 0.0)]).people[0], waypoints_m=((start[0] + 3.0, start[1]), (start[0] - 3.0, start[1])), speed_m_s=1.0)
    twin.reset(0, dataclasses.replace(scene_with(), people=(walker,)))
    for _ in range(80):  # 4 s: would reach and pass the robot at 3 m
        twin.step(Command())
    p = twin.truth().people[0]
    assert p.x - start[0] > 0.5  # stopped short, on the near side
    assert twin.truth().collisions == ()
    twin.place_robot(Pose2(start[0], start[1] + 3.0, 0.0))  # out of the way
    for _ in range(40):
        twin.step(Command())
    assert twin.truth().people[0].x < start[0]


def test_a_walking_person_steps_back_from_a_robot_driving_at_them(twin):
    start = scene_with().robot_start.xy_m
    # the walker comes towards the robot, which drives towards the walker
    walker = dataclasses.replace(scene_with(people=[(0.0, 0.0)]).people[0], waypoints_m=((start[0] + 3.0, start[1]), (start[0] - 3.0, start[1])), speed_m_s=0.8)
    twin.reset(0, dataclasses.replace(scene_with(), people=(walker,)))
    for _ in range(100):  # 5 s at 0.3 m/s
        twin.step(Command(0.3, 0.0))
    assert twin.truth().collisions == ()


def test_at_the_dock_the_trolley_fills_the_camera_image(twin):
    # why the mission renders no frames while it carries a trolley: there is nothing else to see
    from trolleybot.planning.poses import dock_pose
    from trolleybot.settings import load_planning

    twin.reset(0, scene_with(trolleys=[(ROBOT_START[0] + 3.0, ROBOT_START[1] + 1.0, 30.0)]))
    truth = twin.truth().trolleys[0]
    twin.place_robot(dock_pose(truth.pose, twin.robot_cfg, twin.trolley_cfg, load_planning()))
    twin.render()
    seg = twin.frame_truth().render.segmentation
    assert (seg == truth.body).mean() > 0.99
