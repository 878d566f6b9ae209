"""The mission node's action and what it does before a mission runs (no twin needed)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest
import ros_domain  # tests/ros_domain.py

rclpy = pytest.importorskip("rclpy")

pytestmark = [pytest.mark.ros]


def test_a_goal_waits_for_odometry_a_second_is_rejected_and_a_cancel_before_the_start_ends_cancelled():
    pytest.importorskip("trolleybot_interfaces", reason="build the interfaces first: bash tools/build_ros_interfaces.sh")
    from action_msgs.msg import GoalStatus
    from rclpy.action import ActionClient
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import DurabilityPolicy, QoSProfile
    from std_msgs.msg import String
    from trolleybot_interfaces.action import CollectTrolleys

    from trolleybot.behaviour.node import MissionNode

    os.environ["ROS_DOMAIN_ID"] = str(ros_domain.next_domain())
    rclpy.init()
    mission = MissionNode()
    client = rclpy.create_node("mission_client")
    ex = SingleThreadedExecutor()
    ex.add_node(mission)
    ex.add_node(client)
    states = []
    client.create_subscription(String, "trolleybot/mission/state", lambda m: states.append(m.data), QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))
    action = ActionClient(client, CollectTrolleys, "trolleybot/collect_trolleys")

    def until(future, timeout_s=10.0):
        ex.spin_until_future_complete(future, timeout_sec=timeout_s)
        assert future.done()
        return future.result()

    try:
        assert action.wait_for_server(timeout_sec=10)
        first = until(action.send_goal_async(CollectTrolleys.Goal(count=1)))
        assert first.accepted
        second = until(action.send_goal_async(CollectTrolleys.Goal(count=0)))
        assert not second.accepted  # one goal at a time
        for _ in range(20):  # no odometry: the mission cannot start, the goal waits
            ex.spin_once(timeout_sec=0.01)
        assert mission.executive is None
        until(first.cancel_goal_async())
        mission._serve_goal(0.0)  # what the next control period does
        res = until(first.get_result_async())
        assert res.status == GoalStatus.STATUS_CANCELED
        assert res.result.error_code == CollectTrolleys.Result.CANCELLED and res.result.delivered == 0
        assert "before the mission started" in res.result.error_msg
        t0 = time.monotonic()
        while not states and time.monotonic() - t0 < 5:
            ex.spin_once(timeout_sec=0.1)
        assert states == ["idle"]  # latched: a late subscriber still learns the state
    finally:
        action.destroy()
        mission.destroy_node()
        client.destroy_node()
        rclpy.shutdown()


def test_the_result_codes_are_the_actions():
    pytest.importorskip("trolleybot_interfaces", reason="build the interfaces first: bash tools/build_ros_interfaces.sh")
    from trolleybot_interfaces.action import CollectTrolleys

    from trolleybot.behaviour.mission_result import CODES

    assert {name: getattr(CollectTrolleys.Result, name) for name in CODES} == CODES


def test_the_map_markers_are_the_maps_fixed_bodies_at_their_places():
    pytest.importorskip("trolleybot_interfaces", reason="build the interfaces first: bash tools/build_ros_interfaces.sh")
    from std_msgs.msg import Header
    from visualization_msgs.msg import Marker

    from trolleybot.behaviour.node import map_markers
    from trolleybot.scene_layout import fixed_bodies
    from trolleybot.settings import load_scene

    scene = load_scene("default")
    markers = map_markers(scene, Header(frame_id="map")).markers
    fixed = fixed_bodies(scene)
    assert len(markers) == len(fixed) and {m.ns for m in markers} == {b.key.split("[")[0] for b, _ in fixed}
    for m, (body, height) in zip(markers, fixed, strict=True):
        assert (m.pose.position.x, m.pose.position.y) == pytest.approx(body.xy) and m.scale.z == pytest.approx(height)
        assert m.type == (Marker.CYLINDER if body.radius is not None else Marker.CUBE) and m.header.frame_id == "map"


@pytest.mark.sim
@pytest.mark.slow
def test_ros_launch_starts_every_node_and_sigterm_leaves_none_running():
    env = {**os.environ, "ROS_DOMAIN_ID": str(ros_domain.next_domain()), "PYTHONUNBUFFERED": "1"}
    command = [sys.executable, "-m", "trolleybot.cli", "ros", "launch", "--twin", "--scene", "one_trolley"]
    from trolleybot.launch import node_graph

    proc = subprocess.Popen(command, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
    lines = []
    try:
        t0 = time.monotonic()
        while time.monotonic() - t0 < 60 and not any("twin ready" in x for x in lines):
            lines.append(proc.stdout.readline())
        pids = [int(x.split("pid ")[1].rstrip(")\n")) for x in lines if "[launch] started" in x]
    finally:  # whatever the checks below say, the graph is stopped: a failed check must not leave it running
        proc.send_signal(signal.SIGTERM)
        try:
            out, _ = proc.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            out, _ = proc.communicate()
    names = {s.name for s in node_graph(twin=True, scene="one_trolley")}
    assert len(pids) == len(names) and any("[twin_bridge]" in x and "twin ready" in x for x in lines), "".join(lines)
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

    os.environ["ROS_DOMAIN_ID"] = str(ros_domain.next_domain())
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
