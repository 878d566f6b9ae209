"""The node graph against the twin over DDS, driven by an rclpy client that is not part of it:
a ``CollectTrolleys`` goal delivers the one_trolley scene's trolley (the perception node killed
on the way and respawned), with feedback through every state, typed trolley messages and a TF
tree from ``map`` to the camera's optical frame; a second graph's goal, cancelled on the
approach, stops the robot within one control period and ends cancelled, while a Foxglove client
of the graph's live view receives the camera with its detections, TF, the map, markers, plan,
state and the twin's ground truth as ROS messages."""

from __future__ import annotations

import io
import os
import re
import time

import pytest
import ros_domain  # tests/ros_domain.py

rclpy = pytest.importorskip("rclpy")
pytest.importorskip("trolleybot_interfaces", reason="build the interfaces first: bash tools/build_ros_interfaces.sh")

from trolleybot.launch import Supervisor, SupervisorConfig, node_graph  # noqa: E402

pytestmark = [pytest.mark.ros, pytest.mark.sim, pytest.mark.slow]

CONTROL_DT_S = 0.05  # config/mission.yaml's control rate, 20 Hz
LIVE_TOPICS = (
    "/camera/color/image_raw",
    "/trolleybot/perception/detections",
    "/tf",
    "/tf_static",
    "/odom",
    "/trolleybot/perception/trolleys",
    "/trolleybot/mission/markers",
    "/trolleybot/mission/map",
    "/trolleybot/mission/plan",
    "/trolleybot/mission/state",
    "/twin/truth/pose",
    "/twin/truth/markers",
)


class _Client:
    """The graph under test and an outside client of it, on a domain of their own."""

    def __init__(self, domain: int, live: bool = False) -> None:
        from geometry_msgs.msg import TwistStamped
        from rclpy.action import ActionClient
        from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
        from tf2_msgs.msg import TFMessage
        from trolleybot_interfaces.action import CollectTrolleys
        from trolleybot_interfaces.msg import TrolleyArray

        os.environ["ROS_DOMAIN_ID"] = str(domain)
        specs = node_graph(twin=True, scene="one_trolley", live_port=0 if live else None)
        for s in specs:
            s.env["ROS_DOMAIN_ID"] = str(domain)
        self.log = io.StringIO()
        self.sup = Supervisor(specs, SupervisorConfig(backoff_initial_s=0.5, stop_grace_s=5.0), self.log)
        self.sup.start()
        rclpy.init()
        self.node = rclpy.create_node("collect_trolleys_client")
        self.action = ActionClient(self.node, CollectTrolleys, "trolleybot/collect_trolleys")
        self.CollectTrolleys = CollectTrolleys
        self.feedback: list = []
        self.detections: list = []
        self.tracks: list = []
        self.cmd: list[tuple[float, float, float]] = []  # (sim stamp, v, omega)
        self.tf: dict[str, str] = {}  # child -> parent
        self.node.create_subscription(TrolleyArray, "trolleybot/perception/trolleys", self.detections.append, 10)
        self.node.create_subscription(TrolleyArray, "trolleybot/mission/tracks", self.tracks.append, 10)
        self.node.create_subscription(TwistStamped, "cmd_vel", lambda m: self.cmd.append((m.header.stamp.sec + m.header.stamp.nanosec * 1e-9, m.twist.linear.x, m.twist.angular.z)), 50)
        static = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.node.create_subscription(TFMessage, "/tf", self._on_tf, QoSProfile(depth=100))
        self.node.create_subscription(TFMessage, "/tf_static", self._on_tf, static)

    def _on_tf(self, msg) -> None:
        for t in msg.transforms:
            self.tf[t.child_frame_id] = t.header.frame_id

    def spin_until(self, done, timeout_s: float) -> bool:
        t0 = time.monotonic()
        while time.monotonic() - t0 < timeout_s:
            rclpy.spin_once(self.node, timeout_sec=0.05)
            self.sup.poll()
            if done():
                return True
        return False

    def send(self, count: int):
        assert self.action.wait_for_server(timeout_sec=120), self.log.getvalue()[-3000:]
        future = self.action.send_goal_async(self.CollectTrolleys.Goal(count=count), feedback_callback=lambda f: self.feedback.append(f.feedback))
        assert self.spin_until(future.done, 60)
        handle = future.result()
        assert handle.accepted
        return handle

    def live_url(self) -> str:
        """The live view's address, from its log line (it serves on a free port)."""
        assert self.spin_until(lambda: "Foxglove live view on" in self.log.getvalue(), 60), self.log.getvalue()[-3000:]
        return re.search(r"Foxglove live view on (ws://[\d.]+:\d+)", self.log.getvalue()).group(1)

    def close(self) -> dict:
        self.node.destroy_node()
        rclpy.shutdown()
        return self.sup.stop()

    def chain(self, frame: str) -> list[str]:
        out = [frame]
        while out[-1] in self.tf and len(out) < 10:
            out.append(self.tf[out[-1]])
        return out


def test_a_collect_trolleys_goal_delivers_the_trolley_with_feedback_typed_trolleys_and_tf():
    c = _Client(ros_domain.next_domain())
    killed = False
    try:
        handle = c.send(count=0)
        result_future = handle.get_result_async()

        def progress() -> bool:
            nonlocal killed
            if not killed and any(f.event == "planned" for f in c.feedback):
                os.kill(c.sup.pid("perception"), 9)  # mid-mission: on the approach
                killed = True
            return result_future.done()

        assert c.spin_until(progress, 900), c.log.getvalue()[-3000:]
        c.spin_until(lambda: False, 1.0)  # the last views and transforms
        result = result_future.result().result
    finally:
        codes = c.close()
    story = "\n".join(f"{f.state} <- {f.event} (track {f.current_track_id}, {f.delivered} delivered)" for f in c.feedback)
    assert killed and c.sup.restarts("perception") == 1, c.log.getvalue()[-3000:]
    assert result.error_code == c.CollectTrolleys.Result.NONE and result.error_msg == "", story
    assert result.delivered == 1 and [o.outcome for o in result.outcomes] == ["delivered"], story
    assert result.outcomes[0].delivered_at.x != 0.0 or result.outcomes[0].delivered_at.y != 0.0
    states = [f.state for f in c.feedback]
    for state in ("plan", "approach", "refine", "dock", "grasp", "transport", "release", "back_off", "observe", "done"):
        assert state in states, f"no feedback in {state}:\n{story}"
    assert c.feedback[-1].delivered == 1
    # typed trolleys: detections in base_link with a pose and a method, tracks in map with ids
    seen = [t for m in c.detections for t in m.trolleys]
    assert seen and all(m.header.frame_id == "base_link" for m in c.detections)
    assert any(t.method == t.METHOD_REAR_PLANE and t.rear_used for t in seen)
    # close in, the panel fitted where the mission node's cue put it (the network no longer finds the trolley)
    assert any(t.method == t.METHOD_REAR_PLANE_CUE and t.rear_used for t in seen), "no cued panel fit crossed"
    assert any(m.trolleys and m.header.frame_id == "map" and m.trolleys[0].track_id > 0 for m in c.tracks)
    assert c.chain("camera_color_optical_frame") == ["camera_color_optical_frame", "camera_link", "base_link", "odom", "map"]
    assert all(code is not None for code in codes.values())


def test_a_goal_cancelled_on_the_approach_stops_the_robot_and_ends_cancelled():
    import foxglove_client  # tests/foxglove_client.py

    c = _Client(ros_domain.next_domain(), live=True)
    try:
        handle = c.send(count=1)
        assert c.spin_until(lambda: any(f.state == "approach" for f in c.feedback), 600), c.log.getvalue()[-3000:]
        with foxglove_client.connect(c.live_url()) as ws:  # the graph's live view, mid-approach
            channels = foxglove_client.advertised(ws, LIVE_TOPICS, timeout_s=20)
            assert set(LIVE_TOPICS) <= set(channels), sorted(channels)
            subs = foxglove_client.subscribe(ws, [channels[t]["id"] for t in LIVE_TOPICS])
            live = foxglove_client.messages(ws, time.monotonic() + 20, want=set(subs))
        c.spin_until(lambda: False, 2.0)  # well on the way
        assert any(abs(v) > 0.05 for _, v, _ in c.cmd[-10:]), c.cmd[-10:]
        cancel = handle.cancel_goal_async()
        assert c.spin_until(cancel.done, 30)
        cancelled_at = c.cmd[-1][0]  # the newest command the client had when the cancel was accepted
        result_future = handle.get_result_async()
        assert c.spin_until(result_future.done, 60)
        c.spin_until(lambda: False, 1.0)
        result = result_future.result()
    finally:
        c.close()
    from action_msgs.msg import GoalStatus

    assert {LIVE_TOPICS[k - 1] for k in live} == set(LIVE_TOPICS), f"the live view sent nothing on {sorted(set(LIVE_TOPICS) - {LIVE_TOPICS[k - 1] for k in live})}"
    assert channels["/trolleybot/mission/markers"]["schemaName"] == "visualization_msgs/msg/MarkerArray"
    assert max(len(m) for m in live[LIVE_TOPICS.index("/camera/color/image_raw") + 1]) > 640 * 480 * 3  # whole frames
    assert result.status == GoalStatus.STATUS_CANCELED
    assert result.result.error_code == c.CollectTrolleys.Result.CANCELLED and "cancel" in result.result.error_msg
    after = [(t, v, w) for t, v, w in c.cmd if t > cancelled_at + CONTROL_DT_S + 1e-6]
    assert after and all(v == 0.0 and w == 0.0 for _, v, w in after), after[:5]
