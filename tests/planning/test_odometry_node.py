"""The odometry node: each wheel message is answered once, fused with the IMU of its period in
either order of arrival; a missing IMU falls back to the wheels' heading; bad messages are
skipped and counted."""

from __future__ import annotations

import math
import os

import pytest
import ros_domain  # tests/ros_domain.py

rclpy = pytest.importorskip("rclpy")

pytestmark = pytest.mark.ros


@pytest.fixture
def node():
    from trolleybot.planning.odometry.node import OdometryNode

    os.environ["ROS_DOMAIN_ID"] = str(ros_domain.next_domain())
    rclpy.init()
    n = OdometryNode()
    out = []
    n.pub_odom.publish = out.append  # what it would publish, in order
    n.published = out
    yield n
    n.destroy_node()
    rclpy.shutdown()


def _wheel(t: float, x: float, yaw: float, v: float, w: float):
    from nav_msgs.msg import Odometry

    m = Odometry()
    m.header.stamp.sec, m.header.stamp.nanosec = int(t), round((t - int(t)) * 1e9)
    m.pose.pose.position.x = x
    m.pose.pose.orientation.z, m.pose.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    m.twist.twist.linear.x, m.twist.twist.angular.z = v, w
    return m


def _imu(t: float, rate: float):
    from sensor_msgs.msg import Imu

    m = Imu()
    m.header.stamp.sec, m.header.stamp.nanosec = int(t), round((t - int(t)) * 1e9)
    m.angular_velocity.z = rate
    return m


def _yaw(m) -> float:
    q = m.pose.pose.orientation
    return 2 * math.atan2(q.z, q.w)


def test_wheels_and_imu_in_either_order_give_one_fused_odometry_each_with_the_wheel_stamp(node):
    node._on_wheel(_wheel(0.0, 0.0, 0.0, 0.0, 0.0))
    node._on_imu(_imu(0.0, 0.0))
    # the wheels say the robot turned 0.05 rad in 0.05 s; the gyro says 0.5 rad/s (0.025 rad)
    node._on_imu(_imu(0.05, 0.5))
    node._on_wheel(_wheel(0.05, 0.02, 0.05, 0.4, 1.0))
    node._on_wheel(_wheel(0.10, 0.04, 0.10, 0.4, 1.0))  # its IMU comes after it: it waits
    assert len(node.published) == 2
    node._on_imu(_imu(0.10, 0.5))
    assert [m.header.stamp.nanosec for m in node.published] == [0, 50_000_000, 100_000_000]
    assert _yaw(node.published[-1]) == pytest.approx(0.05, abs=1e-9)  # 2 x 0.025 from the gyro, not 0.1
    assert node.odometry.gyro_rejected == 0


def test_a_wheel_message_whose_imu_never_comes_is_fused_on_the_wheels_when_the_next_arrives(node):
    node._on_imu(_imu(0.0, 0.0))
    node._on_wheel(_wheel(0.0, 0.0, 0.0, 0.0, 0.0))
    node._on_wheel(_wheel(0.05, 0.02, 0.05, 0.4, 1.0))  # no IMU for it
    node._on_wheel(_wheel(0.10, 0.04, 0.10, 0.4, 1.0))
    assert len(node.published) == 2 and node.odometry.gyro_rejected == 1
    assert _yaw(node.published[-1]) == pytest.approx(0.05, abs=1e-9)  # the wheels' 0.05 rad


def test_bad_messages_are_skipped_and_counted(node):
    node._on_imu(_imu(0.0, float("nan")))
    node._on_imu(_imu(0.0, 0.0))
    node._on_wheel(_wheel(0.0, 0.0, 0.0, 0.0, 0.0))
    node._on_imu(_imu(0.05, 0.0))
    node._on_wheel(_wheel(0.05, float("inf"), 0.0, 0.0, 0.0))
    assert node.malformed == 2 and len(node.published) == 1
