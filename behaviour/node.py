"""``mission``: the mission executive on ROS 2.

Hosts ``MissionExecutive``, which calls the planner (OMPL) and the MPC in-process at the control
rate, as in the twin. Every odometry message is one control period: the node feeds the
executive the robot state and the newest percept, and answers with ``cmd_vel`` (TwistStamped, its
stamp echoing the odometry's, which is what a lockstep twin waits for) and, when the manipulator
moves, ``manipulator/command``. Any failure on this path publishes zero velocity.

In: ``odom``, ``joint_states``, ``manipulator/grasp_state``, ``trolleybot/perception/trolleys``
and ``.../obstacles`` (see ``perception/percept_wire.py``). Out: ``cmd_vel``,
``manipulator/command``, ``trolleybot/perception/mode`` (the network's duty), the mission state
on ``trolleybot/mission/state`` (latched) and each transition as JSON on
``trolleybot/mission/event``, ``diagnostics``. Services (std_srvs/Trigger):
``trolleybot/mission/start``, ``trolleybot/mission/cancel``.

Percepts: the perception node publishes a frame's trolleys (when the network ran) and its
obstacle points on two topics with the frame's stamp; a frame is complete when both arrived, or,
for a frame without the network, when the next frame's obstacles arrive.
"""

from __future__ import annotations

import json
import math
from collections import deque

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import TwistStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile
from rclpy.time import Time
from sensor_msgs.msg import JointState, PointCloud2
from std_msgs.msg import String
from std_srvs.srv import Trigger

from trolleybot.behaviour.executive import MissionExecutive, RobotState, load_executive
from trolleybot.behaviour.executive_config import GRASP_STATES
from trolleybot.frames import Pose2, yaw_from_quaternion
from trolleybot.node import spin
from trolleybot.perception.percept_wire import OBSTACLE_FIELDS, TROLLEY_FIELDS, WireError, percept_from_records
from trolleybot.perception.pipeline import Percept, percept_moved
from trolleybot.settings import load_mission, load_planning, load_robot, load_scene, load_trolley

JOINTS = ("lift", "reach", "gripper")


def _t(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def _records(msg: PointCloud2, dtype: np.dtype) -> np.ndarray:
    if msg.point_step != dtype.itemsize or len(msg.data) != msg.point_step * msg.width * msg.height:
        raise ValueError(f"cloud of {msg.width}x{msg.height} points of {msg.point_step} bytes does not match {dtype.itemsize}-byte records")
    return np.frombuffer(bytes(msg.data), dtype, count=msg.width * msg.height)


class MissionNode(Node):
    """The executive between the robot's topics and the perception node's."""

    def __init__(self) -> None:
        super().__init__("mission")
        self.declare_parameter("scene", "default")  # the map: hall, furniture, corral
        self.declare_parameter("autostart", False)  # start without waiting for the start service
        self.declare_parameter("executive", "")  # an executive YAML; default config/executive.yaml
        self.scene = load_scene(self.get_parameter("scene").value)
        self.executive_cfg = load_executive(self.get_parameter("executive").value or None)
        self.executive: MissionExecutive | None = None
        self.odom: tuple[float, Pose2, tuple[float, float]] | None = None
        self.joints = (0.0, 0.0, 0.0)
        self.grasp = "open"
        self._trolleys: dict[float, np.ndarray] = {}
        self._pending_obstacles: tuple[float, np.ndarray] | None = None
        self._ready: Percept | None = None
        self._mode = ""
        self._odom_history: deque[tuple[float, Pose2]] = deque()  # (t, odom pose), the last 3 s
        self.percepts = self.network_percepts = 0  # taken in by the executive
        self.malformed = 0  # messages that could not be used (odometry, joints, grasp state, percepts): skipped
        self._events_sent = 0
        self.pub_cmd = self.create_publisher(TwistStamped, "cmd_vel", 10)
        self.pub_joints = self.create_publisher(JointState, "manipulator/command", 10)
        self.pub_mode = self.create_publisher(String, "trolleybot/perception/mode", 10)
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.pub_state = self.create_publisher(String, "trolleybot/mission/state", latched)
        self.pub_event = self.create_publisher(String, "trolleybot/mission/event", 50)
        self.pub_diag = self.create_publisher(DiagnosticArray, "diagnostics", 10)
        self.create_subscription(Odometry, "odom", self._on_odom, 10)
        self.create_subscription(JointState, "joint_states", self._on_joints, 10)
        self.create_subscription(String, "manipulator/grasp_state", self._on_grasp, 10)
        self.create_subscription(PointCloud2, "trolleybot/perception/trolleys", self._on_trolleys, 10)
        self.create_subscription(PointCloud2, "trolleybot/perception/obstacles", self._on_obstacles, 10)
        self.create_service(Trigger, "trolleybot/mission/start", self._on_start)
        self.create_service(Trigger, "trolleybot/mission/cancel", self._on_cancel)
        self.pub_state.publish(String(data="idle"))
        self._autostart = bool(self.get_parameter("autostart").value)

    # -- services ---------------------------------------------------------------------------

    def _start(self) -> str:
        if self.executive is not None and not self.executive.done:
            return "a mission is running"
        if self.odom is None:
            return "no odometry yet"
        if self.percepts == 0:
            return "no percepts from the perception node yet"
        s = self.scene.robot_start
        here = Pose2(s.xy_m[0], s.xy_m[1], s.yaw)  # the robot's map pose now
        map_from_odom = here.compose(self.odom[1].inverse())
        control_dt = 1.0 / load_mission().timing.control_rate_hz
        self.executive = MissionExecutive(self.scene, map_from_odom, load_robot(), load_trolley(), load_planning(), control_dt, self.executive_cfg)
        self._events_sent = 0
        self.get_logger().info(f"mission started in scene {self.scene.name!r}")
        return ""

    def _on_start(self, request, response):
        why = self._start()
        response.success, response.message = not why, why or "started"
        return response

    def _on_cancel(self, request, response):
        if self.executive is None or self.executive.done:
            response.success, response.message = False, "no mission is running"
            return response
        self.executive.abort(self.odom[0] if self.odom else 0.0, "cancelled by the operator")
        self._stop()
        self._report()
        response.success, response.message = True, "cancelled"
        return response

    # -- inputs -----------------------------------------------------------------------------

    def _malformed(self, what: str) -> None:
        """A message that cannot be used: logged, counted (diagnostics ``malformed``), skipped."""
        self.malformed += 1
        self.get_logger().warn(f"{what}: skipped")

    def _on_joints(self, msg: JointState) -> None:
        got = dict(zip(msg.name, msg.position, strict=False))
        if all(j in got for j in JOINTS):
            values = tuple(float(got[j]) for j in JOINTS)
            if not all(math.isfinite(v) for v in values):
                self._malformed(f"joint states with non-finite positions {values}")
                return
            self.joints = values

    def _on_grasp(self, msg: String) -> None:
        if msg.data not in GRASP_STATES:
            self._malformed(f"grasp state {msg.data!r}, not one of {list(GRASP_STATES)}")
            return
        self.grasp = msg.data

    def _cloud(self, msg: PointCloud2, dtype: np.dtype, what: str) -> tuple[float, np.ndarray] | None:
        """(frame time, records) of a perception cloud; None, logged, when it does not decode."""
        try:
            return _t(msg.header.stamp), _records(msg, dtype)
        except ValueError as e:
            self.get_logger().warn(f"{what} cloud ignored: {e}")
            return None

    def _percept(self, t: float, trolleys, obstacles):
        """The percept of a frame's two clouds; None, logged and counted, when they are not one."""
        try:
            return percept_from_records(t, trolleys, obstacles)
        except WireError as e:
            self._malformed(f"percept at t={t:.2f} s: {e}")
            return None

    def _on_trolleys(self, msg: PointCloud2) -> None:
        got = self._cloud(msg, TROLLEY_FIELDS, "trolleys")
        if got is None:
            return
        t, records = got
        if self._pending_obstacles is not None and abs(self._pending_obstacles[0] - t) < 1e-6:
            self._ready = self._percept(t, records, self._pending_obstacles[1])
            self._pending_obstacles = None
        else:
            self._trolleys = {k: v for k, v in self._trolleys.items() if t - k < 2.0}
            self._trolleys[t] = records

    def _on_obstacles(self, msg: PointCloud2) -> None:
        got = self._cloud(msg, OBSTACLE_FIELDS, "obstacles")
        if got is None:
            return
        t, records = got
        if self._pending_obstacles is not None:  # the frame before had no network run
            t_prev, prev = self._pending_obstacles
            self._ready = self._percept(t_prev, None, prev)
            self._pending_obstacles = None
        if t in self._trolleys:
            self._ready = self._percept(t, self._trolleys.pop(t), records)
        else:
            self._pending_obstacles = (t, records)

    def _on_odom(self, msg: Odometry) -> None:
        q = msg.pose.pose.orientation
        p, tw = msg.pose.pose.position, msg.twist.twist
        values = (p.x, p.y, q.x, q.y, q.z, q.w, tw.linear.x, tw.angular.z)
        if not all(math.isfinite(v) for v in values) or (q.x, q.y, q.z, q.w) == (0.0, 0.0, 0.0, 0.0):
            self._malformed(f"odometry with a non-finite or zero pose or twist {values}: the robot is told to stand")
            self._answer(msg, 0.0, 0.0)
            return
        yaw = yaw_from_quaternion(q.x, q.y, q.z, q.w)
        t = _t(msg.header.stamp)
        self.odom = (t, Pose2(msg.pose.pose.position.x, msg.pose.pose.position.y, yaw), (msg.twist.twist.linear.x, msg.twist.twist.angular.z))
        self._odom_history.append((t, self.odom[1]))
        while self._odom_history and t - self._odom_history[0][0] > 3.0:
            self._odom_history.popleft()
        if self._autostart and self.executive is None:
            self._autostart = bool(self._start())  # retried each period until perception is up
        ex = self.executive
        if ex is None or ex.done:
            if self._ready is not None:
                self.percepts += 1  # perception is up: a mission can start
                self._ready = None
            self._answer(msg, 0.0, 0.0)
            return
        try:
            percept, self._ready = self._ready, None
            if percept is not None:
                percept = self._carried_to_now(percept)
            if percept is not None:
                self.percepts += 1
                self.network_percepts += percept.network
            cmd = ex.step(RobotState(t, self.odom[1], self.odom[2], self.joints, self.grasp), percept)
        except Exception as e:  # noqa: BLE001 - the control path: whatever failed, stop and say why
            self.get_logger().error(f"executive step failed: {type(e).__name__}: {e}")
            ex.abort(t, f"mission node: {type(e).__name__}: {e}")
            self._answer(msg, 0.0, 0.0)
            self._report()
            return
        self._answer(msg, cmd.v, cmd.omega)
        if cmd.joints is not None:
            js = JointState(name=list(JOINTS), position=[float(v) for v in cmd.joints])
            js.header.stamp = msg.header.stamp
            self.pub_joints.publish(js)
        mode = ex.network_mode()
        if mode != self._mode:
            self._mode = mode
            self.pub_mode.publish(String(data=mode))
        self._report()

    def _carried_to_now(self, percept: Percept) -> Percept | None:
        """The percept in base_link now: it arrives some periods after its frame was taken
        (perception is a process of its own) and the robot has moved since. None when its
        frame is older than the odometry kept (3 s)."""
        then = min(self._odom_history, key=lambda h: abs(h[0] - percept.t), default=None)
        if then is None or abs(then[0] - percept.t) > 0.03:
            return None
        return percept_moved(percept, self.odom[1].inverse().compose(then[1]))

    # -- outputs ----------------------------------------------------------------------------

    def _answer(self, odom: Odometry, v: float, omega: float) -> None:
        cmd = TwistStamped()
        cmd.header.stamp, cmd.header.frame_id = odom.header.stamp, "base_link"
        cmd.twist.linear.x, cmd.twist.angular.z = float(v), float(omega)
        self.pub_cmd.publish(cmd)

    def _stop(self) -> None:
        cmd = TwistStamped()
        if self.odom is not None:
            cmd.header.stamp = Time(seconds=self.odom[0]).to_msg()
        self.pub_cmd.publish(cmd)

    def _report(self) -> None:
        seen = self.executive.telemetry()
        events = seen.events
        for ev in events[self._events_sent :]:
            line = json.dumps(ev.as_dict())
            self.pub_event.publish(String(data=line))
            self.get_logger().info(f"[{ev.t:7.2f} s] {ev.source.value} -> {ev.target.value} {ev.event}: {ev.detail}")
        if len(events) > self._events_sent:
            self._events_sent = len(events)
            self.pub_state.publish(String(data=seen.state.value))
            status = DiagnosticStatus(
                level=DiagnosticStatus.ERROR if seen.abort_reason else DiagnosticStatus.OK,
                name="mission: executive",
                message=seen.abort_reason or seen.state.value,
                hardware_id="robot",
            )
            status.values = [
                KeyValue(key="state", value=seen.state.value),
                KeyValue(key="delivered", value=str(seen.delivered)),
                KeyValue(key="tracks", value=str(len(seen.tracks_odom))),
                KeyValue(key="percepts", value=str(self.percepts)),
                KeyValue(key="network_percepts", value=str(self.network_percepts)),
                KeyValue(key="malformed", value=str(self.malformed)),
            ]
            self.pub_diag.publish(DiagnosticArray(status=[status]))


def main(args=None) -> None:
    spin(MissionNode, args, lambda n: n._stop())


if __name__ == "__main__":
    main()
