"""The perception node over DDS, fed by the twin bridge: poses out, bad frames survived, respawn."""

from __future__ import annotations

import io
import os
import sys
import time

import numpy as np
import pytest

rclpy = pytest.importorskip("rclpy")

from trolleybot.launch import ProcessSpec, Supervisor, SupervisorConfig  # noqa: E402

pytestmark = [pytest.mark.ros, pytest.mark.sim, pytest.mark.slow]


def _records(msg) -> np.ndarray:
    from trolleybot.perception.percept_wire import TROLLEY_FIELDS

    return np.frombuffer(bytes(msg.data), TROLLEY_FIELDS, count=msg.width)


def test_poses_from_the_twin_a_malformed_frame_is_skipped_and_a_killed_node_comes_back():
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.qos import qos_profile_sensor_data
    from sensor_msgs.msg import Image, PointCloud2

    domain = str(21 + os.getpid() % 20)
    env = {"ROS_DOMAIN_ID": domain}
    os.environ["ROS_DOMAIN_ID"] = domain
    log = io.StringIO()
    sup = Supervisor(
        [ProcessSpec("twin_bridge", (sys.executable, "-m", "trolleybot.sim.twin.node"), env=env), ProcessSpec("perception", (sys.executable, "-m", "trolleybot.perception.node"), env=env)],
        SupervisorConfig(backoff_initial_s=0.5, stop_grace_s=5.0),
        log,
    )
    sup.start()
    rclpy.init()
    node = rclpy.create_node("perception_test")
    clouds: list[tuple[float, np.ndarray]] = []
    diags: list = []
    node.create_subscription(PointCloud2, "trolleybot/perception/trolleys", lambda m: clouds.append((time.monotonic(), _records(m))), 10)
    node.create_subscription(DiagnosticArray, "diagnostics", lambda m: diags.extend(s for s in m.status if s.name.startswith("perception")), 10)
    bad = node.create_publisher(Image, "camera/color/image_raw", qos_profile_sensor_data)

    def spin_until(cond, timeout_s: float) -> bool:
        t0 = time.monotonic()
        while time.monotonic() - t0 < timeout_s:
            rclpy.spin_once(node, timeout_sec=0.1)
            sup.poll()
            if cond():
                return True
        return False

    try:
        assert spin_until(lambda: any(len(r) for _, r in clouds), 120), log.getvalue()
        r = next(r for _, r in clouds if len(r))
        # the default scene's first trolley stands 5.0 m ahead, 0.8 m left of the robot's start
        near = r[np.argmin(np.hypot(r["x"] - 5.0, r["y"] - 0.8))]
        assert np.hypot(near["x"] - 5.0, near["y"] - 0.8) < 0.6
        msg = Image(height=480, width=640, encoding="rgb8", step=100, data=bytes(100 * 480))  # step too short
        bad.publish(msg)
        assert spin_until(lambda: any(s.message and "step 100" in s.message for s in diags), 60), log.getvalue()
        before = len(clouds)
        assert spin_until(lambda: len(clouds) > before, 60)  # good frames go on being processed
        assert "frame skipped: colour image" in log.getvalue()
        # killed: the supervisor starts it again, and poses come back
        pid = sup.pid("perception")
        os.kill(pid, 9)
        assert spin_until(lambda: sup.pid("perception") not in (None, pid), 30)
        t_restart = time.monotonic()
        assert spin_until(lambda: any(t > t_restart for t, _ in clouds), 120), log.getvalue()
        assert sup.restarts("perception") == 1
    finally:
        node.destroy_node()
        rclpy.shutdown()
        sup.stop()
