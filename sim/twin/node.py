"""``twin_bridge``: the digital twin as a robot on ROS 2 (lifecycle node).

Publishes what the robot's drivers would: colour and aligned depth images with their
camera_info (sensor QoS), wheel odometry, the camera IMU's yaw rate, joint states and the grasp
switch; takes body twists on ``cmd_vel`` and manipulator targets. The ``odometry`` node
(``planning/odometry/node.py``) fuses the wheels with the gyro into ``odom`` and
``odom -> base_link``, as on the robot. Frames follow DESIGN.md section 4 (images in
``camera_color_optical_frame``); stamps are sim time.

Stepping: in ``lockstep`` mode (the default, for tests and missions on a busy machine) the twin
advances one control period when the ``cmd_vel`` answering the latest odometry arrives (its
stamp echoes that wheel odometry's, which the fused ``odom`` carries on), or after ``command_timeout_s`` of wall time without one, with a
zero twist: a missing controller stops the robot; and never faster than
``max_real_time_factor`` times real time, so perception's latency in sim time stays what it is on
the robot. In ``realtime`` mode it steps on a wall-clock
timer at the control rate, with the last command (zeroed after the timeout).

Topics (see README for the table): ``camera/color/image_raw``, ``camera/color/camera_info``,
``camera/aligned_depth_to_color/image_raw``, ``wheel/odom``, ``imu``, ``joint_states``,
``manipulator/grasp_state`` out;
for viewers only, the twin's ground truth: ``twin/truth/pose`` (the robot, PoseStamped in map)
and ``twin/truth/markers`` (trolleys, people and robot), each camera frame; no robot node reads them;
``cmd_vel`` (TwistStamped), ``manipulator/command`` (JointState: lift, reach, gripper positions)
in; ``diagnostics``.
"""

from __future__ import annotations

import math
import time

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PoseStamped, TwistStamped
from nav_msgs.msg import Odometry
from rclpy.lifecycle import LifecycleNode, LifecycleState, TransitionCallbackReturn
from rclpy.qos import qos_profile_sensor_data
from sensor_msgs.msg import CameraInfo, Image, Imu, JointState
from std_msgs.msg import String
from visualization_msgs.msg import Marker, MarkerArray

from trolleybot.config import ConfigError
from trolleybot.node import BASE, MAP, marker, pose_msg, spin
from trolleybot.perception.image_wire import encode_colour, encode_depth
from trolleybot.settings import load_mission
from trolleybot.sim.twin.robot import JointTargets
from trolleybot.sim.twin.twin import Command, Twin

JOINTS = ("lift", "reach", "gripper")


def stamp(t: float) -> Time:
    """A message time from sim seconds."""
    sec = math.floor(t)
    return Time(sec=int(sec), nanosec=int(round((t - sec) * 1e9)) % 1_000_000_000)


def seconds(s: Time) -> float:
    return s.sec + s.nanosec * 1e-9


class TwinBridge(LifecycleNode):
    """The twin behind the robot's topics; owns the PyBullet client (configure .. cleanup)."""

    def __init__(self) -> None:
        super().__init__("twin_bridge")
        self.declare_parameter("scene", "default")
        self.declare_parameter("seed", 0)
        self.declare_parameter("mode", "lockstep")  # lockstep | realtime
        self.declare_parameter("command_timeout_s", 0.5)
        # lockstep never runs faster than this times real time (0: unbounded): a twin racing ahead
        # would make perception's latency, in sim seconds, many times what it is on the robot
        self.declare_parameter("max_real_time_factor", 1.0)
        self.declare_parameter("autostart", True)
        # how kind the twin is (config/realism.yaml): the missions' default, stereo depth and
        # the rest; over DDS the latencies are the graph's own, so only the twin's part applies
        self.declare_parameter("realism", "d435i")
        self.twin: Twin | None = None
        self._timer = None
        if self.get_parameter("autostart").value:
            self.trigger_configure()
            self.trigger_activate()

    # -- lifecycle --------------------------------------------------------------------------

    def on_configure(self, state: LifecycleState) -> TransitionCallbackReturn:
        p = {n: self.get_parameter(n).value for n in ("scene", "seed", "mode", "command_timeout_s")}
        if p["mode"] not in ("lockstep", "realtime"):
            self.get_logger().error(f"parameter mode must be 'lockstep' or 'realtime', got {p['mode']!r}")
            return TransitionCallbackReturn.FAILURE
        self.mode, self.timeout_s = p["mode"], float(p["command_timeout_s"])
        rtf = float(self.get_parameter("max_real_time_factor").value)
        self._min_step_wall = 0.0 if rtf <= 0 else 1.0 / (rtf * load_mission().timing.control_rate_hz)
        self._last_step_wall = -math.inf
        try:
            self.twin = Twin(realism=str(self.get_parameter("realism").value))
        except ConfigError as e:
            self.get_logger().error(f"parameter realism: {e}")
            return TransitionCallbackReturn.FAILURE
        self.twin.segmentation = False  # the bridge publishes poses for truth, never a frame's labels
        self.obs = self.twin.reset(int(p["seed"]), p["scene"])
        cam = self.twin.camera_model
        self.info = CameraInfo(width=cam.width, height=cam.height, distortion_model="plumb_bob", d=[0.0] * 5)
        self.info.k = [float(v) for v in cam.K.ravel()]
        self.info.r = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
        self.info.p = [float(cam.K[0, 0]), 0.0, float(cam.K[0, 2]), 0.0, 0.0, float(cam.K[1, 1]), float(cam.K[1, 2]), 0.0, 0.0, 0.0, 1.0, 0.0]
        self.pub_rgb = self.create_lifecycle_publisher(Image, "camera/color/image_raw", qos_profile_sensor_data)
        self.pub_info = self.create_lifecycle_publisher(CameraInfo, "camera/color/camera_info", qos_profile_sensor_data)
        self.pub_depth = self.create_lifecycle_publisher(Image, "camera/aligned_depth_to_color/image_raw", qos_profile_sensor_data)
        self.pub_odom = self.create_lifecycle_publisher(Odometry, "wheel/odom", 10)
        self.pub_imu = self.create_lifecycle_publisher(Imu, "imu", 50)
        self.pub_joints = self.create_lifecycle_publisher(JointState, "joint_states", 10)
        self.pub_grasp = self.create_lifecycle_publisher(String, "manipulator/grasp_state", 10)
        self.pub_diag = self.create_lifecycle_publisher(DiagnosticArray, "diagnostics", 10)
        # ground truth, for viewers only (Foxglove, RViz): no node of the robot's subscribes to it
        self.pub_true_pose = self.create_lifecycle_publisher(PoseStamped, "twin/truth/pose", 10)
        self.pub_truth = self.create_lifecycle_publisher(MarkerArray, "twin/truth/markers", 10)
        self.sub_cmd = self.create_subscription(TwistStamped, "cmd_vel", self._on_cmd, 10)
        self.sub_joints = self.create_subscription(JointState, "manipulator/command", self._on_joints, 10)
        self._cmd = (0.0, 0.0)
        self._cmd_wall = -math.inf
        self._answered = False
        self._joints: JointTargets | None = None
        self._published_t = -1.0
        self._step_ms: list[float] = []
        self.malformed = 0  # commands that could not be used (non-finite twist or joint targets)
        self.get_logger().info(f"twin ready: scene {p['scene']!r}, seed {p['seed']}, {self.mode}, renderer {self.twin.renderer}")
        return TransitionCallbackReturn.SUCCESS

    def on_activate(self, state: LifecycleState) -> TransitionCallbackReturn:
        period = self.twin.control_dt if self.mode == "realtime" else 0.002
        self._timer = self.create_timer(period, self._tick)
        result = super().on_activate(state)  # activates the lifecycle publishers
        self._publish(self.obs)
        return result

    def on_deactivate(self, state: LifecycleState) -> TransitionCallbackReturn:
        if self._timer is not None:
            self.destroy_timer(self._timer)
            self._timer = None
        return super().on_deactivate(state)

    def on_cleanup(self, state: LifecycleState) -> TransitionCallbackReturn:
        if self.twin is not None:
            self.twin.close()
            self.twin = None
        return TransitionCallbackReturn.SUCCESS

    def on_shutdown(self, state: LifecycleState) -> TransitionCallbackReturn:
        return self.on_cleanup(state)

    # -- callbacks --------------------------------------------------------------------------

    def _on_cmd(self, msg: TwistStamped) -> None:
        v, w = float(msg.twist.linear.x), float(msg.twist.angular.z)
        if not (math.isfinite(v) and math.isfinite(w)):
            self.malformed += 1
            self.get_logger().warn(f"cmd_vel with a non-finite twist ({v}, {w}) ignored: stopping")
            v, w = 0.0, 0.0
        self._cmd, self._cmd_wall = (v, w), time.monotonic()
        if abs(seconds(msg.header.stamp) - self._published_t) < 1e-6:
            self._answered = True

    def _on_joints(self, msg: JointState) -> None:
        got = dict(zip(msg.name, msg.position, strict=False))
        if set(got) != set(JOINTS) or not all(math.isfinite(v) for v in got.values()):
            self.malformed += 1
            self.get_logger().warn(f"manipulator/command needs finite positions for {list(JOINTS)}, got {got}: ignored")
            return
        self._joints = JointTargets(got["lift"], got["reach"], got["gripper"])

    def _tick(self) -> None:
        stale = time.monotonic() - self._cmd_wall > self.timeout_s
        if self.mode == "lockstep" and not self._answered and not stale:
            return
        if self.mode == "lockstep" and time.monotonic() - self._last_step_wall < self._min_step_wall:
            return
        self._last_step_wall = time.monotonic()
        v, w = (0.0, 0.0) if stale else self._cmd
        t0 = time.perf_counter()
        self.obs = self.twin.step(Command(v, w, self._joints))
        self._step_ms.append((time.perf_counter() - t0) * 1000.0)
        self._answered = False
        if stale:
            self._cmd_wall = time.monotonic()  # one timed-out step per timeout, not one per tick
        self._publish(self.obs)

    def _publish(self, obs) -> None:
        t = obs.t
        head = stamp(t)
        if obs.image is not None:
            for pub, (enc, h, w, step, data) in ((self.pub_rgb, encode_colour(obs.image.rgb)), (self.pub_depth, encode_depth(obs.image.depth))):
                msg = Image(height=h, width=w, encoding=enc, is_bigendian=0, step=step, data=data)
                msg.header.stamp, msg.header.frame_id = head, "camera_color_optical_frame"
                pub.publish(msg)
            self.info.header.stamp, self.info.header.frame_id = head, "camera_color_optical_frame"
            self.pub_info.publish(self.info)
            # ground truth at the camera's rate: Twin.truth() transforms every trolley's keypoints,
            # work the 20 Hz step need not do for a viewer
            truth = self.twin.truth()
            self.pub_truth.publish(truth_markers(truth, self.twin, head))
            true_pose = PoseStamped(pose=pose_msg(truth.robot))
            true_pose.header.stamp, true_pose.header.frame_id = head, MAP
            self.pub_true_pose.publish(true_pose)
        js = JointState(name=list(JOINTS), position=[obs.joints.lift_m, obs.joints.reach_m, obs.joints.gripper_m])
        js.header.stamp = head
        self.pub_joints.publish(js)
        self.pub_grasp.publish(String(data=obs.grasp))
        imu = Imu()
        imu.header.stamp, imu.header.frame_id = head, BASE
        imu.angular_velocity.z = obs.gyro_z
        imu.orientation_covariance[0] = -1.0  # no orientation estimate (REP-145)
        self.pub_imu.publish(imu)
        odom = Odometry()
        odom.header.stamp, odom.header.frame_id, odom.child_frame_id = head, "odom", "base_link"
        odom.pose.pose.position.x, odom.pose.pose.position.y = obs.odom.x, obs.odom.y
        odom.pose.pose.orientation.z, odom.pose.pose.orientation.w = math.sin(obs.odom.yaw / 2), math.cos(obs.odom.yaw / 2)
        odom.twist.twist.linear.x, odom.twist.twist.angular.z = obs.odom_twist
        self._published_t = t
        self.pub_odom.publish(odom)  # last: the odometry node fuses it with the IMU message before it
        if len(self._step_ms) >= 100:
            self._diagnose(head)

    def _diagnose(self, head: Time) -> None:
        ms = sorted(self._step_ms)
        self._step_ms = []
        status = DiagnosticStatus(level=DiagnosticStatus.OK, name="twin_bridge: twin", message=f"{self.mode}, renderer {self.twin.renderer}", hardware_id="pybullet")
        status.values = [
            KeyValue(key="step_ms_median", value=f"{ms[len(ms) // 2]:.2f}"),
            KeyValue(key="step_ms_max", value=f"{ms[-1]:.2f}"),
            KeyValue(key="malformed", value=str(self.malformed)),
        ]
        arr = DiagnosticArray(status=[status])
        arr.header.stamp = head
        self.pub_diag.publish(arr)


def truth_markers(truth, twin: Twin, head: Time) -> MarkerArray:
    """The twin's trolleys (the held one orange), people and robot at their true poses, in ``map``."""
    out = MarkerArray(markers=[Marker(action=Marker.DELETEALL)])
    out.markers[0].header.stamp, out.markers[0].header.frame_id = head, MAP
    header = out.markers[0].header
    tc, base = twin.trolley_cfg, twin.robot_cfg.base
    for tr in truth.trolleys:
        rgba = (1.0, 0.55, 0.1, 0.9) if tr.index == truth.held_trolley else (0.2, 0.45, 0.9, 0.9)
        out.markers.append(marker(header, "trolleys", tr.index, Marker.CUBE, pose_msg(tr.pose), (tc.length_m, tc.width_m, 1.0), rgba, z=0.5))
    for i, p in enumerate(truth.people):
        out.markers.append(marker(header, "people", i, Marker.CYLINDER, pose_msg(p), (0.45, 0.45, 1.7), (0.85, 0.3, 0.3, 0.9), z=0.85))
    out.markers.append(marker(header, "robot", 0, Marker.CUBE, pose_msg(truth.robot), (base.length_m, base.width_m, base.height_m), (0.3, 0.32, 0.36, 1.0), z=base.height_m / 2))
    return out


def main(args=None) -> None:
    spin(TwinBridge, args, lambda n: n.on_cleanup(None))


if __name__ == "__main__":
    main()
