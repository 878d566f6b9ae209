"""``perception``: UMCP detection, localisation and rear-plane refinement on ROS 2 (lifecycle node).

Owns the onnxruntime session (configure .. cleanup). Takes the colour image and the aligned depth
(sensor QoS), pairs them by stamp and runs ``Perception.process`` on each pair: the network at
``network_period_s`` of image time, or on every frame while ``trolleybot/perception/mode`` says
``every_frame`` (refine, dock), or not at all under ``off`` (a trolley held: nothing to see).
While the mission node publishes ``trolleybot/perception/cue`` (PoseStamped in base_link: where
its target stands), a frame whose detections give no fit of that panel has it fitted there; the
cue nearest the frame's stamp is used if within ``cue_max_age_s``.

Out: ``trolleybot/perception/trolleys`` (``trolleybot_interfaces/TrolleyArray`` in base_link,
published for frames the network ran on), ``trolleybot/perception/detections`` (the same frames'
boxes and visible keypoints as a ``visualization_msgs/ImageMarker`` on the colour image, for
Foxglove's Image panel and rqt), ``trolleybot/perception/obstacles`` (PointCloud2 x, y, z
in base_link, every frame), ``diagnostics`` (latency median / p90, frames, rejected frames and the
last rejection), and on ``/tf_static`` the camera's mounting: ``base_link -> camera_link ->
camera_color_optical_frame`` (``config/robot.yaml``). A malformed image or depth map is logged, counted and skipped; the node goes on
with the next frame.
"""

from __future__ import annotations

import time
from collections import deque

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point, PoseStamped
from rclpy.lifecycle import LifecycleNode, LifecycleState, TransitionCallbackReturn
from rclpy.qos import qos_profile_sensor_data
from sensor_msgs.msg import Image, PointCloud2
from std_msgs.msg import ColorRGBA, Header, String
from tf2_msgs.msg import TFMessage
from trolleybot_interfaces.msg import Trolley, TrolleyArray
from visualization_msgs.msg import ImageMarker

from trolleybot.camera_model import PinholeCamera
from trolleybot.frames import Pose2, invert_transform, rotation_y, transform_from, yaw_from_quaternion
from trolleybot.node import BASE, CAMERA, OPTICAL, TF_STATIC_QOS, cloud, spin, tf_message, transform
from trolleybot.perception.detector import Detector, ImageError
from trolleybot.perception.image_wire import decode_colour, decode_depth
from trolleybot.perception.onnx_model import ModelError
from trolleybot.perception.percept_wire import obstacles_to_records, trolley_fields, trolleys_to_records
from trolleybot.perception.pipeline import Perception
from trolleybot.settings import load_camera, load_robot

MODES = ("coarse", "every_frame", "off")
BOX_RGBA, KEYPOINT_RGBA = (1.0, 0.55, 0.1, 1.0), (0.2, 1.0, 0.3, 1.0)
KEYPOINT_ARM_PX = 5.0  # half the size of a keypoint's cross
KEYPOINT_MIN_CONF = 0.5  # keypoints drawn: those the network calls visible


def detection_marker(detections, header) -> ImageMarker:
    """One frame's detections drawn on its image: a ``LINE_LIST`` ``ImageMarker`` (pixels of the
    colour image, ``header`` its header) with each box's four edges and a cross at each visible
    keypoint; no detections, no lines (so the last frame's are cleared)."""
    m = ImageMarker(header=header, ns="detections", id=0, type=ImageMarker.LINE_LIST, action=ImageMarker.ADD, scale=2.0)
    box_c, kp_c = (ColorRGBA(r=r, g=g, b=b, a=a) for r, g, b, a in (BOX_RGBA, KEYPOINT_RGBA))
    m.outline_color = box_c
    for det in detections:
        x0, y0, x1, y1 = (float(v) for v in det.box)
        corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
        for a, b in zip(corners, corners[1:] + corners[:1], strict=True):
            m.points += [Point(x=a[0], y=a[1]), Point(x=b[0], y=b[1])]
            m.outline_colors += [box_c, box_c]
        for (u, v), c in zip(det.keypoints, det.keypoint_conf, strict=True):
            if c > KEYPOINT_MIN_CONF:
                u, v, r = float(u), float(v), KEYPOINT_ARM_PX
                m.points += [Point(x=u - r, y=v), Point(x=u + r, y=v), Point(x=u, y=v - r), Point(x=u, y=v + r)]
                m.outline_colors += [kp_c] * 4
    return m


def trolley_array(records: np.ndarray, header) -> TrolleyArray:
    """A ``TrolleyArray`` of ``percept_wire`` records (track id 0: detections of one frame)."""
    out = TrolleyArray(header=header)
    for r in records:
        f = trolley_fields(r)
        msg = Trolley(score=f["score"], method=f["method"], keypoints_used=f["keypoints_used"], rear_tried=f["rear_tried"], rear_used=f["rear_used"])
        msg.rear_lateral_from_plane, msg.rear_inlier_ratio, msg.rear_reason = f["rear_lateral_from_plane"], f["rear_inlier_ratio"], f["rear_reason"]
        msg.pose.pose.position.x, msg.pose.pose.position.y = f["x"], f["y"]
        msg.pose.pose.orientation.z, msg.pose.pose.orientation.w = float(np.sin(f["yaw"] / 2)), float(np.cos(f["yaw"] / 2))
        msg.pose.covariance = f["covariance"]
        out.trolleys.append(msg)
    return out


def camera_transforms(camera: PinholeCamera, mount, stamp) -> TFMessage:
    """``base_link -> camera_link -> camera_color_optical_frame`` of the camera's mounting."""
    link2base = transform_from(rotation_y(mount.pitch_rad), np.array([mount.x_m, mount.y_m, mount.z_m]))
    return tf_message(transform(BASE, CAMERA, link2base, stamp), transform(CAMERA, OPTICAL, invert_transform(link2base) @ camera.optical2base, stamp))


class PerceptionNode(LifecycleNode):
    """Images in, trolley poses and obstacle points out."""

    def __init__(self) -> None:
        super().__init__("perception")
        self.declare_parameter("model", "")
        self.declare_parameter("threads", 2)
        self.declare_parameter("network_period_s", 0.2)
        self.declare_parameter("autostart", True)
        self.declare_parameter("cue_max_age_s", 0.3)
        self.perception: Perception | None = None
        self.pub_tf_static = self.create_publisher(TFMessage, "/tf_static", TF_STATIC_QOS)
        if self.get_parameter("autostart").value:
            self.trigger_configure()
            self.trigger_activate()

    def on_configure(self, state: LifecycleState) -> TransitionCallbackReturn:
        model = self.get_parameter("model").value or None
        try:
            detector = Detector(model, threads=int(self.get_parameter("threads").value))
        except ModelError as e:
            self.get_logger().error(f"cannot load the model: {e}")
            return TransitionCallbackReturn.FAILURE
        mount = load_robot().camera_mount
        camera = PinholeCamera.from_config(load_camera(), mount)
        self.perception = Perception(detector, camera)
        self.pub_tf_static.publish(camera_transforms(camera, mount, self.get_clock().now().to_msg()))
        self.period_s = float(self.get_parameter("network_period_s").value)
        self.mode = "coarse"
        self._colour: tuple[float, np.ndarray] | None = None
        self._depth: tuple[float, np.ndarray] | None = None
        self._net_t = -np.inf
        self._ms: list[float] = []
        self.frames = self.rejected = 0
        self.last_rejection = ""
        self.pub_trolleys = self.create_lifecycle_publisher(TrolleyArray, "trolleybot/perception/trolleys", 10)
        self.pub_detections = self.create_lifecycle_publisher(ImageMarker, "trolleybot/perception/detections", 10)
        self.pub_obstacles = self.create_lifecycle_publisher(PointCloud2, "trolleybot/perception/obstacles", 10)
        self.pub_diag = self.create_lifecycle_publisher(DiagnosticArray, "diagnostics", 10)
        self.create_subscription(Image, "camera/color/image_raw", self._on_colour, qos_profile_sensor_data)
        self.create_subscription(Image, "camera/aligned_depth_to_color/image_raw", self._on_depth, qos_profile_sensor_data)
        self.create_subscription(String, "trolleybot/perception/mode", self._on_mode, 10)
        self.cue_max_age_s = float(self.get_parameter("cue_max_age_s").value)
        self._cues: deque[tuple[float, Pose2]] = deque(maxlen=64)  # (stamp s, target in base_link)
        self.create_subscription(PoseStamped, "trolleybot/perception/cue", self._on_cue, 10)
        self.get_logger().info(f"model {detector.model.path} loaded")
        return TransitionCallbackReturn.SUCCESS

    def on_cleanup(self, state: LifecycleState) -> TransitionCallbackReturn:
        self.perception = None  # frees the onnxruntime session
        return TransitionCallbackReturn.SUCCESS

    def on_shutdown(self, state: LifecycleState) -> TransitionCallbackReturn:
        return self.on_cleanup(state)

    # -- callbacks --------------------------------------------------------------------------

    def _on_mode(self, msg: String) -> None:
        if msg.data not in MODES:
            self.get_logger().warn(f"perception mode must be one of {list(MODES)}, got {msg.data!r}: kept {self.mode}")
            return
        self.mode = msg.data

    def _on_cue(self, msg: PoseStamped) -> None:
        p, q = msg.pose.position, msg.pose.orientation
        values = (p.x, p.y, q.z, q.w)
        if msg.header.frame_id != "base_link" or not all(np.isfinite(values)) or (q.z, q.w) == (0.0, 0.0):
            self.get_logger().warn(f"a cue must be a finite pose in base_link, got {values} in {msg.header.frame_id!r}: ignored")
            return
        self._cues.append((msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9, Pose2(float(p.x), float(p.y), yaw_from_quaternion(q.x, q.y, q.z, q.w))))

    def _cue_at(self, t: float) -> Pose2 | None:
        """The cue stamped nearest ``t``, if within ``cue_max_age_s``."""
        best = min(self._cues, key=lambda c: abs(c[0] - t), default=None)
        return best[1] if best is not None and abs(best[0] - t) <= self.cue_max_age_s else None

    def _on_colour(self, msg: Image) -> None:
        try:
            rgb = decode_colour(msg.encoding, msg.height, msg.width, msg.step, bytes(msg.data), bool(msg.is_bigendian))
        except ImageError as e:
            self._reject(f"colour image: {e}")
            return
        self._colour = (msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9, rgb, msg.header)
        self._try()

    def _on_depth(self, msg: Image) -> None:
        try:
            depth = decode_depth(msg.encoding, msg.height, msg.width, msg.step, bytes(msg.data), bool(msg.is_bigendian))
        except ImageError as e:
            self._reject(f"depth image: {e}")
            return
        self._depth = (msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9, depth)
        self._try()

    def _reject(self, why: str) -> None:
        self.rejected += 1
        self.last_rejection = why
        self.get_logger().warn(f"frame skipped: {why}")
        self._diagnose()

    def _try(self) -> None:
        if self._colour is None or self._depth is None or abs(self._colour[0] - self._depth[0]) > 1e-6:
            return
        (t, rgb, header), (_, depth) = self._colour, self._depth
        self._colour = self._depth = None
        detect = self.mode == "every_frame" or (self.mode == "coarse" and t - self._net_t >= self.period_s - 1e-6)
        t0 = time.perf_counter()
        try:
            percept = self.perception.process(t, rgb, depth, detect=detect, cue=self._cue_at(t) if detect else None)
        except ImageError as e:
            self._reject(str(e))
            return
        self._ms.append((time.perf_counter() - t0) * 1000.0)
        self.frames += 1
        image_header = Header(stamp=header.stamp, frame_id=header.frame_id)
        header.frame_id = "base_link"
        if detect:
            self._net_t = t
            self.pub_detections.publish(detection_marker(percept.detections, image_header))
            self.pub_trolleys.publish(trolley_array(trolleys_to_records(percept), header))
        self.pub_obstacles.publish(cloud(obstacles_to_records(percept), header))
        if len(self._ms) >= 20:
            self._diagnose()

    def _diagnose(self) -> None:
        ms = sorted(self._ms)
        self._ms = []
        level = DiagnosticStatus.WARN if self.last_rejection else DiagnosticStatus.OK
        status = DiagnosticStatus(level=level, name="perception: frames", message=self.last_rejection or "ok", hardware_id="camera")
        status.values = [
            KeyValue(key="frame_ms_median", value=f"{ms[len(ms) // 2]:.1f}" if ms else "-"),
            KeyValue(key="frame_ms_p90", value=f"{ms[int(0.9 * (len(ms) - 1))]:.1f}" if ms else "-"),
            KeyValue(key="frames", value=str(self.frames)),
            KeyValue(key="frames_rejected", value=str(self.rejected)),
            KeyValue(key="mode", value=self.mode),
        ]
        arr = DiagnosticArray(status=[status])
        arr.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(arr)


def main(args=None) -> None:
    spin(PerceptionNode, args)


if __name__ == "__main__":
    main()
