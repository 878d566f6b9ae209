"""The perception node over DDS, fed by the twin bridge: poses out, bad frames survived, respawn."""

from __future__ import annotations

import io
import os
import sys
import time

import numpy as np
import pytest
import ros_domain  # tests/ros_domain.py

rclpy = pytest.importorskip("rclpy")

from trolleybot.launch import ProcessSpec, Supervisor, SupervisorConfig  # noqa: E402

pytestmark = [pytest.mark.ros]


pytest.importorskip("trolleybot_interfaces", reason="build the interfaces first: bash tools/build_ros_interfaces.sh")


def _records(msg) -> np.ndarray:
    from trolleybot.perception.percept_wire import records_from_trolley_msgs

    return records_from_trolley_msgs(msg.trolleys)


@pytest.mark.parametrize("used", [True, False])
def test_a_percept_crosses_as_a_trolley_array_and_comes_back_the_same(used):
    from std_msgs.msg import Header

    from trolleybot.perception.localise import TrolleyPose
    from trolleybot.perception.node import trolley_array
    from trolleybot.perception.percept_wire import percept_from_records, trolleys_to_records
    from trolleybot.perception.pipeline import Percept
    from trolleybot.perception.rear_plane import RearPlaneResult

    cov = np.array([[4e-4, 1e-5, 2e-5], [1e-5, 9e-4, -3e-5], [2e-5, -3e-5, 1e-3]])
    pose = TrolleyPose(3.2, -0.4, 2.9, cov, "rear_plane" if used else "umcp", 5, 0.87)
    fit = RearPlaneResult(pose, used, "" if used else "inlier ratio too low", 0.8, 300, lateral_from_plane=used)
    percept = Percept(12.5, (pose,), (), np.zeros((0, 2)), (fit,), True)
    msg = trolley_array(trolleys_to_records(percept), Header(frame_id="base_link"))
    t = msg.trolleys[0]
    assert t.track_id == 0 and t.method == (t.METHOD_REAR_PLANE if used else t.METHOD_UMCP) and t.keypoints_used == 5
    assert np.isclose(t.pose.covariance[35], 1e-3) and np.isclose(t.pose.covariance[5], 2e-5) and t.pose.covariance[14] == 0.0
    back = percept_from_records(12.5, _records(msg), None).poses[0]
    assert np.allclose((back.x_m, back.y_m, back.yaw_rad), (3.2, -0.4, 2.9), atol=1e-6) and np.allclose(back.covariance, cov, atol=1e-9)
    again = percept_from_records(12.5, _records(msg), None).rear_plane[0]
    assert (again.used, again.reason, again.lateral_from_plane) == (used, fit.reason, used)


def test_detections_are_drawn_on_the_image_as_one_line_list():
    from std_msgs.msg import Header
    from visualization_msgs.msg import ImageMarker

    from trolleybot.perception.detector import Detection
    from trolleybot.perception.node import detection_marker

    kps = np.array([[300.0, 260.0], [340.0, 262.0], [300.0, 330.0], [340.0, 332.0], [290.0, 200.0], [350.0, 200.0]])
    conf = np.array([0.9, 0.9, 0.9, 0.2, 0.9, 0.1])  # two keypoints not visible
    det = Detection(np.array([280.0, 190.0, 360.0, 340.0]), 0.9, kps, conf, np.full(360, 1 / 360), 10.0, 5.0, "observation")
    m = detection_marker((det,), Header(frame_id="camera_color_optical_frame"))
    assert m.type == ImageMarker.LINE_LIST and m.header.frame_id == "camera_color_optical_frame"
    assert len(m.points) == 8 + 4 * 4 and len(m.outline_colors) == len(m.points)  # 4 edges, a cross per visible keypoint
    xs, ys = {p.x for p in m.points[:8]}, {p.y for p in m.points[:8]}
    assert xs == {280.0, 360.0} and ys == {190.0, 340.0}
    centres = {((a.x + b.x) / 2, (a.y + b.y) / 2) for a, b in zip(m.points[8::2], m.points[9::2], strict=True)}
    assert centres == {(float(u), float(v)) for (u, v), c in zip(kps, conf, strict=True) if c > 0.5}
    assert len(detection_marker((), Header()).points) == 0  # a frame without trolleys clears the last one's


@pytest.mark.slow
@pytest.mark.sim
def test_poses_from_the_twin_a_malformed_frame_is_skipped_and_a_killed_node_comes_back():
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.qos import qos_profile_sensor_data
    from sensor_msgs.msg import Image
    from trolleybot_interfaces.msg import TrolleyArray

    domain = str(ros_domain.next_domain())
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
    node.create_subscription(TrolleyArray, "trolleybot/perception/trolleys", lambda m: clouds.append((time.monotonic(), _records(m))), 10)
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
