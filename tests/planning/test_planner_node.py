"""The planner service and the path follower over DDS, the follower driving the twin bridge."""

from __future__ import annotations

import math
import os
import subprocess
import sys
import time

import numpy as np
import pytest
import ros_domain  # tests/ros_domain.py

rclpy = pytest.importorskip("rclpy")

pytestmark = [pytest.mark.ros, pytest.mark.sim, pytest.mark.slow]


def test_a_planned_path_is_served_and_followed_by_the_twin():
    from nav_msgs.msg import Odometry
    from nav_msgs.msg import Path as PathMsg
    from nav_msgs.srv import GetPlan
    from rclpy.executors import SingleThreadedExecutor
    from std_msgs.msg import String

    from trolleybot.control.node import PathFollowerNode
    from trolleybot.planning.node import PlannerNode, pose2_from_msg, pose_stamped
    from trolleybot.planning.odometry.node import OdometryNode

    domain = str(ros_domain.next_domain())
    os.environ["ROS_DOMAIN_ID"] = domain
    bridge = subprocess.Popen([sys.executable, "-m", "trolleybot.sim.twin.node", "--ros-args", "-p", "scene:=one_trolley"], env={**os.environ}, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
    rclpy.init()
    planner = PlannerNode()  # the default scene's map: the one_trolley scene is the same hall
    follower = PathFollowerNode()
    odometry = OdometryNode()  # the bridge's wheel odometry and IMU -> odom, which the follower tracks on
    client = rclpy.create_node("plan_client")
    ex = SingleThreadedExecutor()
    for n in (planner, follower, odometry, client):
        ex.add_node(n)
    status, odom = [], []
    client.create_subscription(String, "path_follower/status", lambda m: status.append(m.data), 10)
    client.create_subscription(Odometry, "odom", lambda m: odom.append(m), 10)
    try:
        # 1.5 m ahead of the robot's start, 0.5 m to its left
        cli = client.create_client(GetPlan, "plan")
        assert cli.wait_for_service(timeout_sec=10)
        req = GetPlan.Request()
        stamp = client.get_clock().now().to_msg()
        req.start, req.goal = pose_stamped(1.0, -1.0, 0.0, stamp), pose_stamped(2.5, -0.5, 0.0, stamp)
        fut = cli.call_async(req)
        ex.spin_until_future_complete(fut, timeout_sec=20)
        poses = [pose2_from_msg(p.pose) for p in fut.result().plan.poses]
        assert len(poses) > 10
        assert math.hypot(poses[0].x - 1.0, poses[0].y + 1.0) < 1e-6 and math.hypot(poses[-1].x - 2.5, poses[-1].y + 0.5) < 1e-6
        # the robot starts at (1, -1) facing +x: odom is the map shifted by the start
        path = client.create_publisher(PathMsg, "path", 10)
        t0 = time.monotonic()
        while not odom and time.monotonic() - t0 < 60:
            ex.spin_once(timeout_sec=0.1)
        msg = fut.result().plan
        for p in msg.poses:
            p.pose.position.x -= 1.0
            p.pose.position.y += 1.0
        path.publish(msg)
        t0 = time.monotonic()
        while "arrived" not in status and time.monotonic() - t0 < 120:
            ex.spin_once(timeout_sec=0.1)
        assert "following" in status and "arrived" in status
        end = odom[-1].pose.pose.position
        assert np.hypot(end.x - 1.5, end.y - 0.5) < 0.05
        # no plan into a pillar: an empty path, not a crash
        req.goal = pose_stamped(3.0, 3.0, 0.0, stamp)
        fut = cli.call_async(req)
        ex.spin_until_future_complete(fut, timeout_sec=20)
        assert fut.result().plan.poses == []
    finally:
        for n in (planner, follower, odometry, client):
            n.destroy_node()
        rclpy.shutdown()
        bridge.send_signal(2)
        try:
            bridge.wait(20)
        except subprocess.TimeoutExpired:
            bridge.kill()
