"""The node graph against the twin over DDS: a one-trolley mission, the perception node killed
on the way, respawned, and the mission completes."""

from __future__ import annotations

import io
import json
import os
import time

import pytest

rclpy = pytest.importorskip("rclpy")

from trolleybot.launch import Supervisor, SupervisorConfig, node_graph  # noqa: E402

pytestmark = [pytest.mark.ros, pytest.mark.sim, pytest.mark.slow]


def test_one_trolley_mission_over_dds_survives_a_perception_crash():
    from std_msgs.msg import String

    domain = str(61 + os.getpid() % 20)
    os.environ["ROS_DOMAIN_ID"] = domain
    specs = node_graph(twin=True, scene="one_trolley", autostart=True)
    for s in specs:
        s.env["ROS_DOMAIN_ID"] = domain
    log = io.StringIO()
    sup = Supervisor(specs, SupervisorConfig(backoff_initial_s=0.5, stop_grace_s=5.0), log)
    sup.start()
    rclpy.init()
    node = rclpy.create_node("ros_mission_test")
    events: list[dict] = []
    node.create_subscription(String, "trolleybot/mission/event", lambda m: events.append(json.loads(m.data)), 50)
    killed = False
    try:
        t0 = time.monotonic()
        while time.monotonic() - t0 < 900:
            rclpy.spin_once(node, timeout_sec=0.1)
            sup.poll()
            names = [e["event"] for e in events]
            if not killed and "planned" in names:
                os.kill(sup.pid("perception"), 9)  # mid-mission: on the approach
                killed = True
            if names and events[-1]["to"] in ("done", "aborted"):
                break
    finally:
        node.destroy_node()
        rclpy.shutdown()
        codes = sup.stop()
    names = [e["event"] for e in events]
    story = "\n".join(f"{e['t']:7.2f} {e['from']} -> {e['to']} {e['event']}: {e['detail']}" for e in events)
    assert killed and sup.restarts("perception") == 1, log.getvalue()[-3000:]
    assert events and events[-1]["to"] == "done", story
    for ev in ("trolley_found", "refined", "docked", "held", "released", "none_left"):
        assert ev in names, f"no {ev}:\n{story}"
    assert all(c is not None for c in codes.values())
