"""The twin bridge over DDS: a separate process publishes the robot's topics (and, for viewers, the
twin's ground truth) and obeys cmd_vel."""

from __future__ import annotations

import math
import os
import subprocess
import sys
import time

import pytest
import ros_domain  # tests/ros_domain.py

rclpy = pytest.importorskip("rclpy")

pytestmark = [pytest.mark.ros, pytest.mark.sim, pytest.mark.slow]


def test_the_bridge_publishes_the_robot_topics_and_drives_on_cmd_vel():
    from geometry_msgs.msg import PoseStamped, TwistStamped
    from nav_msgs.msg import Odometry
    from rclpy.qos import qos_profile_sensor_data
    from sensor_msgs.msg import CameraInfo, Image, Imu
    from visualization_msgs.msg import MarkerArray

    from trolleybot.frames import yaw_from_quaternion
    from trolleybot.settings import load_scene

    domain = str(ros_domain.next_domain())
    env = {**os.environ, "ROS_DOMAIN_ID": domain, "PYTHONUNBUFFERED": "1"}
    bridge = subprocess.Popen([sys.executable, "-m", "trolleybot.sim.twin.node", "--ros-args", "-p", "scene:=default"], env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    # the robot's odometry node: the bridge's wheel odometry and IMU in, odom out
    fusion = subprocess.Popen([sys.executable, "-m", "trolleybot.planning.odometry.node"], env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    os.environ["ROS_DOMAIN_ID"] = domain
    rclpy.init()
    node = rclpy.create_node("bridge_test")
    got = {"odom": [], "wheel": [], "imu": [], "rgb": [], "depth": [], "info": [], "true_pose": [], "truth": []}
    pub = node.create_publisher(TwistStamped, "cmd_vel", 10)

    def on_odom(msg: Odometry) -> None:
        got["odom"].append(msg)
        t = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        cmd = TwistStamped()
        cmd.header.stamp = msg.header.stamp  # answers this odometry: the bridge steps
        cmd.twist.linear.x = 0.3 if t < 2.0 else 0.0
        pub.publish(cmd)

    node.create_subscription(Odometry, "odom", on_odom, 10)
    node.create_subscription(Odometry, "wheel/odom", lambda m: got["wheel"].append(m), 10)
    node.create_subscription(Imu, "imu", lambda m: got["imu"].append(m), 50)
    node.create_subscription(Image, "camera/color/image_raw", lambda m: got["rgb"].append(m), qos_profile_sensor_data)
    node.create_subscription(Image, "camera/aligned_depth_to_color/image_raw", lambda m: got["depth"].append(m), qos_profile_sensor_data)
    node.create_subscription(CameraInfo, "camera/color/camera_info", lambda m: got["info"].append(m), qos_profile_sensor_data)
    node.create_subscription(PoseStamped, "twin/truth/pose", lambda m: got["true_pose"].append(m), 10)
    node.create_subscription(MarkerArray, "twin/truth/markers", lambda m: got["truth"].append(m), 10)
    try:
        t0 = time.monotonic()
        # Sensor QoS is best effort: a loaded machine drops frames, so the test runs until it has
        # 10 colour frames as well as 3 s of sim time (the robot stands still after 2 s).
        while time.monotonic() - t0 < 120 and not (got["odom"] and got["odom"][-1].header.stamp.sec >= 3 and len(got["rgb"]) >= 10):
            rclpy.spin_once(node, timeout_sec=0.1)
            assert bridge.poll() is None, bridge.stdout.read()
            assert fusion.poll() is None, fusion.stdout.read()
    finally:
        node.destroy_node()
        rclpy.shutdown()
        outs = []
        for proc in (bridge, fusion):
            proc.send_signal(2)
            try:
                outs.append(proc.communicate(timeout=20)[0])
            except subprocess.TimeoutExpired:
                proc.kill()
                outs.append(proc.communicate()[0])
        out = "\n".join(outs)
    assert got["odom"], out
    # each fused odometry answers a wheel message of the same stamp, with the IMU's rate of that period
    wheel_stamps = {(m.header.stamp.sec, m.header.stamp.nanosec) for m in got["wheel"]}
    # (this client's subscriptions match at their own times, and keep-last queues may drop under load:
    # compare on the fused messages whose wheel message it also received, nearly all of them)
    first = min(wheel_stamps)
    matched = [(m.header.stamp.sec, m.header.stamp.nanosec) in wheel_stamps for m in got["odom"] if (m.header.stamp.sec, m.header.stamp.nanosec) >= first]
    assert matched and sum(matched) >= 0.9 * len(matched), (sum(matched), len(matched))
    # the IMU comes every control period as the wheel odometry does; sensor QoS is best effort, and a
    # loaded machine dropped 5 of 61 once (CI), so the count is checked against three quarters of them
    assert len(got["imu"]) >= 0.75 * len(got["odom"]) and all(math.isfinite(m.angular_velocity.z) for m in got["imu"])
    imu_stamps = [(m.header.stamp.sec, m.header.stamp.nanosec) for m in got["imu"]]
    assert imu_stamps == sorted(set(imu_stamps)), "IMU stamps repeat or go back"
    assert got["imu"][0].orientation_covariance[0] == -1.0
    last = got["odom"][-1]
    assert last.header.stamp.sec >= 3 and last.header.frame_id == "odom" and last.child_frame_id == "base_link"
    # 2 s at 0.3 m/s, less the ramp up and down
    assert 0.45 < last.pose.pose.position.x < 0.65 and abs(last.pose.pose.position.y) < 0.05
    assert len(got["rgb"]) >= 10 and got["rgb"][0].encoding == "rgb8" and (got["rgb"][0].width, got["rgb"][0].height) == (640, 480)
    assert got["depth"] and got["depth"][0].encoding == "32FC1"
    assert got["info"] and math.isclose(got["info"][0].k[0], 615.0, rel_tol=0.05)
    assert bridge.returncode is not None
    # ground truth for viewers: the robot where it truly is (its start plus the drive), the scene's bodies
    scene = load_scene("default")
    start, true = scene.robot_start, got["true_pose"][-1].pose
    assert got["true_pose"][-1].header.frame_id == "map"
    yaw = scene.robot_start.yaw
    along = (true.position.x - start.xy_m[0]) * math.cos(yaw) + (true.position.y - start.xy_m[1]) * math.sin(yaw)
    assert 0.45 < along < 0.65 and abs(yaw_from_quaternion(true.orientation.x, true.orientation.y, true.orientation.z, true.orientation.w) - yaw) < 0.05
    ns = [m.ns for m in got["truth"][-1].markers[1:]]
    assert ns.count("trolleys") == len(scene.trolleys) and ns.count("people") == len(scene.people) and ns.count("robot") == 1


def test_a_non_finite_command_stops_the_robot_and_is_counted():
    from geometry_msgs.msg import TwistStamped
    from sensor_msgs.msg import JointState

    from trolleybot.sim.twin.node import TwinBridge

    os.environ["ROS_DOMAIN_ID"] = str(ros_domain.next_domain())
    rclpy.init()
    try:
        node = TwinBridge()  # not configured: no twin (its renderer and rclpy share a process badly); the callbacks alone
        node.malformed, node._published_t, node._joints = 0, -1.0, None
        cmd = TwistStamped()
        cmd.twist.linear.x = 0.3
        node._on_cmd(cmd)
        assert node._cmd == (0.3, 0.0)
        cmd.twist.angular.z = float("nan")
        node._on_cmd(cmd)
        joints_before = node._joints
        node._on_joints(JointState(name=["lift", "reach", "gripper"], position=[0.3, float("inf"), 0.05]))
        assert node._cmd == (0.0, 0.0) and node._joints == joints_before and node.malformed == 2
        node.destroy_node()
    finally:
        rclpy.shutdown()
