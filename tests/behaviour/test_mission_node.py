"""The mission node's services and what it does before a mission runs (no twin needed)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

rclpy = pytest.importorskip("rclpy")

pytestmark = [pytest.mark.ros]


def _call(ex, client, srv):
    fut = client.call_async(srv.Request())
    ex.spin_until_future_complete(fut, timeout_sec=10)
    return fut.result()


def test_start_and_cancel_say_why_they_cannot():
    from rclpy.executors import SingleThreadedExecutor
    from std_msgs.msg import String
    from std_srvs.srv import Trigger

    from trolleybot.behaviour.node import MissionNode

    os.environ["ROS_DOMAIN_ID"] = str(81 + os.getpid() % 10)
    rclpy.init()
    mission = MissionNode()
    client = rclpy.create_node("mission_client")
    ex = SingleThreadedExecutor()
    ex.add_node(mission)
    ex.add_node(client)
    states = []
    from rclpy.qos import DurabilityPolicy, QoSProfile

    client.create_subscription(String, "trolleybot/mission/state", lambda m: states.append(m.data), QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))
    try:
        start = client.create_client(Trigger, "trolleybot/mission/start")
        cancel = client.create_client(Trigger, "trolleybot/mission/cancel")
        assert start.wait_for_service(timeout_sec=10) and cancel.wait_for_service(timeout_sec=10)
        r = _call(ex, start, Trigger)
        assert not r.success and r.message == "no odometry yet"
        r = _call(ex, cancel, Trigger)
        assert not r.success and r.message == "no mission is running"
        t0 = time.monotonic()
        while not states and time.monotonic() - t0 < 5:
            ex.spin_once(timeout_sec=0.1)
        assert states == ["idle"]  # latched: a late subscriber still learns the state
    finally:
        mission.destroy_node()
        client.destroy_node()
        rclpy.shutdown()


@pytest.mark.sim
@pytest.mark.slow
def test_ros_launch_starts_every_node_and_sigterm_leaves_none_running():
    env = {**os.environ, "ROS_DOMAIN_ID": str(91 + os.getpid() % 10), "PYTHONUNBUFFERED": "1"}
    command = [sys.executable, "-m", "trolleybot.cli", "ros", "launch", "--twin", "--scene", "one_trolley"]
    proc = subprocess.Popen(command, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
    lines = []
    t0 = time.monotonic()
    while time.monotonic() - t0 < 60 and not any("twin ready" in x for x in lines):
        lines.append(proc.stdout.readline())
    pids = [int(x.split("pid ")[1].rstrip(")\n")) for x in lines if "[launch] started" in x]
    assert len(pids) == 3 and any("[twin_bridge]" in x and "twin ready" in x for x in lines), "".join(lines)
    proc.send_signal(signal.SIGTERM)
    out, _ = proc.communicate(timeout=60)
    assert proc.returncode == 0, out
    for pid in pids:
        with pytest.raises(ProcessLookupError):
            os.kill(pid, 0)


def test_malformed_robot_messages_are_counted_skipped_and_the_robot_told_to_stand():
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import JointState
    from std_msgs.msg import String

    from trolleybot.behaviour.node import MissionNode
    from trolleybot.control.node import PathFollowerNode

    os.environ["ROS_DOMAIN_ID"] = str(91 + os.getpid() % 9)
    rclpy.init()
    try:
        mission, follower = MissionNode(), PathFollowerNode()
        answers = []
        mission._answer = lambda msg, v, w: answers.append(("mission", v, w))
        follower._answer = lambda msg, v, w: answers.append(("follower", v, w))
        odom = Odometry()
        odom.pose.pose.orientation.w = 1.0
        odom.pose.pose.position.x = float("nan")
        mission._on_odom(odom)
        follower._on_odom(odom)
        zero = Odometry()
        zero.pose.pose.orientation.w = 0.0  # an all-zero quaternion is no orientation
        mission._on_odom(zero)
        assert answers == [("mission", 0.0, 0.0), ("follower", 0.0, 0.0), ("mission", 0.0, 0.0)]
        before = mission.joints
        mission._on_joints(JointState(name=["lift", "reach", "gripper"], position=[float("nan"), 0.1, 0.02]))
        mission._on_grasp(String(data="exploded"))
        assert mission.joints == before and mission.grasp == "open"
        assert mission.malformed == 4 and follower.malformed == 1
        mission.destroy_node()
        follower.destroy_node()
    finally:
        rclpy.shutdown()
