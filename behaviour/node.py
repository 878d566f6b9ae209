"""``mission``: the mission executive on ROS 2, serving the ``CollectTrolleys`` action.

Hosts ``MissionExecutive``, which calls the planner (OMPL) and the MPC in-process at the control
rate, as in the twin. Every odometry message is one control period: the node feeds the
executive the robot state and the newest percept, and answers with ``cmd_vel`` (TwistStamped, its
stamp echoing the odometry's, which is what a lockstep twin waits for) and, when the manipulator
moves, ``manipulator/command``. Any failure on this path publishes zero velocity.

Action ``trolleybot/collect_trolleys`` (``trolleybot_interfaces/action/CollectTrolleys``): a goal
(how many trolleys, 0 for all) starts a mission once odometry and percepts flow; feedback at each
state change; a cancel aborts the mission and answers that period with zero velocity; the result
carries the error code (``mission_result.py``) and each trolley's outcome. One goal at a time.
``autostart:=true`` starts one mission for every trolley without a goal (the twin's launch).

In: ``odom``, ``joint_states``, ``manipulator/grasp_state``, ``trolleybot/perception/trolleys``
(TrolleyArray) and ``.../obstacles`` (PointCloud2, see ``perception/percept_wire.py``). Out:
``cmd_vel``, ``manipulator/command``, ``trolleybot/perception/mode`` (the network's duty),
``trolleybot/perception/cue`` (PoseStamped in base_link, each control period while refining or
docking: where the target stands, for the panel fit when the network no longer finds it), the
mission state on ``trolleybot/mission/state`` (latched), each transition as JSON on
``trolleybot/mission/event``, ``diagnostics``, ``map -> odom`` on ``/tf``, the map it plans in
as markers on ``trolleybot/mission/map`` (latched: walls, pillars, benches, corral), and at
``view_rate_hz``: the tracks (``trolleybot/mission/tracks``, TrolleyArray in map), their markers
(``trolleybot/mission/markers``: footprint, heading arrow, id, the target's rear plane), the plan
(``trolleybot/mission/plan``, nav_msgs/Path) and the obstacle memory
(``trolleybot/mission/obstacles``, PointCloud2 x, y, z in map).

Percepts: the perception node publishes a frame's trolleys (when the network ran) and its
obstacle points on two topics with the frame's stamp; a frame is complete when both arrived, or,
for a frame without the network, when the next frame's obstacles arrive.

It is over 400 lines because the action's life cycle, the control period and the views all
read the one executive the node owns; split apart they would share its state across modules.
"""

from __future__ import annotations

import json
import math
from collections import deque

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PoseStamped, TwistStamped
from nav_msgs.msg import Odometry, Path
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile
from rclpy.task import Future
from rclpy.time import Time
from sensor_msgs.msg import JointState, PointCloud2
from std_msgs.msg import Header, String
from tf2_msgs.msg import TFMessage
from trolleybot_interfaces.action import CollectTrolleys
from trolleybot_interfaces.msg import Trolley, TrolleyArray, TrolleyOutcome
from visualization_msgs.msg import Marker, MarkerArray

from trolleybot.behaviour.executive import MissionExecutive, RobotState, load_executive
from trolleybot.behaviour.executive_config import GRASP_STATES
from trolleybot.behaviour.mission_result import CANCELLED, NONE, MissionResult, mission_result
from trolleybot.behaviour.telemetry import MissionTelemetry
from trolleybot.frames import Pose2, quaternion_from_yaw, yaw_from_quaternion
from trolleybot.node import MAP, ODOM, TF_QOS, cloud, marker, pose_msg, spin, tf_message, transform
from trolleybot.perception.percept_wire import OBSTACLE_FIELDS, WireError, percept_from_records, records_from_trolley_msgs
from trolleybot.perception.pipeline import Percept, percept_moved
from trolleybot.scene_layout import fixed_bodies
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
        self.declare_parameter("autostart", False)  # one mission for every trolley, without a goal
        self.declare_parameter("executive", "")  # an executive YAML; default config/executive.yaml
        self.declare_parameter("view_rate_hz", 2.0)  # tracks, markers, plan and obstacle memory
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
        self._view_t = -math.inf
        # the action: the goal being served, its count, and the future its execute coroutine awaits
        self._goal = None
        self._wanted: int | None = None
        self._finished: Future | None = None
        self._served: MissionExecutive | None = None  # the goal's mission, once started
        self.pub_cmd = self.create_publisher(TwistStamped, "cmd_vel", 10)
        self.pub_joints = self.create_publisher(JointState, "manipulator/command", 10)
        self.pub_mode = self.create_publisher(String, "trolleybot/perception/mode", 10)
        self.pub_cue = self.create_publisher(PoseStamped, "trolleybot/perception/cue", 10)
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.pub_state = self.create_publisher(String, "trolleybot/mission/state", latched)
        self.pub_event = self.create_publisher(String, "trolleybot/mission/event", 50)
        self.pub_diag = self.create_publisher(DiagnosticArray, "diagnostics", 10)
        self.pub_tf = self.create_publisher(TFMessage, "/tf", TF_QOS)
        self.pub_tracks = self.create_publisher(TrolleyArray, "trolleybot/mission/tracks", 10)
        self.pub_markers = self.create_publisher(MarkerArray, "trolleybot/mission/markers", 10)
        self.pub_plan = self.create_publisher(Path, "trolleybot/mission/plan", 10)
        self.pub_memory = self.create_publisher(PointCloud2, "trolleybot/mission/obstacles", 10)
        self.pub_map = self.create_publisher(MarkerArray, "trolleybot/mission/map", latched)
        self.create_subscription(Odometry, "odom", self._on_odom, 10)
        self.create_subscription(JointState, "joint_states", self._on_joints, 10)
        self.create_subscription(String, "manipulator/grasp_state", self._on_grasp, 10)
        self.create_subscription(TrolleyArray, "trolleybot/perception/trolleys", self._on_trolleys, 10)
        self.create_subscription(PointCloud2, "trolleybot/perception/obstacles", self._on_obstacles, 10)
        self.action = ActionServer(self, CollectTrolleys, "trolleybot/collect_trolleys", execute_callback=self._execute, goal_callback=self._on_goal, cancel_callback=self._on_cancel_request)
        self.pub_state.publish(String(data="idle"))
        header = Path().header
        header.stamp, header.frame_id = self.get_clock().now().to_msg(), MAP
        self.pub_map.publish(map_markers(self.scene, header))
        self._autostart = bool(self.get_parameter("autostart").value)

    # -- the action -------------------------------------------------------------------------

    def _running(self) -> bool:
        return self.executive is not None and not self.executive.done

    def _start(self, wanted: int | None) -> str:
        """Start a mission; "" when it started, else why it cannot yet."""
        if self._running():
            return "a mission is running"
        if self.odom is None:
            return "no odometry yet"
        if self.percepts == 0:
            return "no percepts from the perception node yet"
        s = self.scene.robot_start
        here = Pose2(s.xy_m[0], s.xy_m[1], s.yaw)  # the robot's map pose now
        map_from_odom = here.compose(self.odom[1].inverse())
        control_dt = 1.0 / load_mission().timing.control_rate_hz
        self.executive = MissionExecutive(self.scene, map_from_odom, load_robot(), load_trolley(), load_planning(), control_dt, self.executive_cfg, wanted)
        self._events_sent = 0
        self.get_logger().info(f"mission started in scene {self.scene.name!r} for {wanted or 'every'} trolley(s)")
        return ""

    def _on_goal(self, request) -> GoalResponse:
        if self._goal is not None or self._running():
            self.get_logger().warn("CollectTrolleys goal rejected: a mission is running")
            return GoalResponse.REJECT
        return GoalResponse.ACCEPT

    def _on_cancel_request(self, goal_handle) -> CancelResponse:
        return CancelResponse.ACCEPT  # carried out at the next control period (_serve_goal)

    async def _execute(self, goal_handle):
        """Serve one goal: the mission starts at the next control period that can start it, and
        this coroutine waits (without blocking the executor) for the period that ends it."""
        self._goal, self._wanted, self._finished, self._served = goal_handle, (goal_handle.request.count or None), Future(), None
        try:
            outcome: MissionResult = await self._finished
        finally:
            self._goal = self._finished = self._served = None
        result = CollectTrolleys.Result(error_code=outcome.error_code, error_msg=outcome.error_msg, delivered=outcome.delivered)
        for o in outcome.outcomes:
            msg = TrolleyOutcome(track_id=max(o.track_id, 0), outcome=o.outcome, reason=o.reason)
            if o.slot is not None:
                msg.delivered_at.x, msg.delivered_at.y, msg.delivered_at.theta = o.slot.x, o.slot.y, o.slot.yaw
            result.outcomes.append(msg)
        if outcome.error_code == CANCELLED and goal_handle.is_cancel_requested:
            goal_handle.canceled()
        elif outcome.error_code == NONE:
            goal_handle.succeed()
        else:
            goal_handle.abort()
        return result

    def _serve_goal(self, t: float) -> None:
        """Once per control period: start the goal's mission when it can, carry out a cancel
        (the step that follows halts the robot), and hand the result to the waiting coroutine
        when the mission has ended."""
        goal, ex = self._goal, self._served
        if goal is None or self._finished is None or self._finished.done():
            return
        if ex is None:  # not started yet: odometry or percepts still missing
            if goal.is_cancel_requested:
                self._finished.set_result(MissionResult(CANCELLED, "cancelled before the mission started", 0, ()))
            elif not self._start(self._wanted):
                self._served = self.executive
            return
        if goal.is_cancel_requested and not ex.done:
            ex.abort(t, "cancelled by the client")
        if ex.done:
            seen = ex.telemetry()
            self._finished.set_result(mission_result(seen.state, seen.abort_reason, seen.delivered, seen.outcomes, self._wanted))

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

    def _on_trolleys(self, msg: TrolleyArray) -> None:
        t = _t(msg.header.stamp)
        try:
            records = records_from_trolley_msgs(msg.trolleys)
        except WireError as e:
            self._malformed(f"trolleys at t={t:.2f} s: {e}")
            return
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
            self._autostart = bool(self._start(None))  # retried each period until perception is up
        self._serve_goal(t)
        ex = self.executive
        if ex is None or ex.done:
            if self._ready is not None:
                self.percepts += 1  # perception is up: a mission can start
                self._ready = None
            self._answer(msg, 0.0, 0.0)
            if ex is not None:  # ended (a cancel ends it here): its last events, map -> odom, views
                self._report(msg.header.stamp)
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
            self._report(msg.header.stamp)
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
        cue = ex.panel_cue(self.odom[1])
        if cue is not None:  # where the target stands now, for the panel fit without a detection
            self.pub_cue.publish(PoseStamped(header=Header(stamp=msg.header.stamp, frame_id="base_link"), pose=pose_msg(cue)))
        self._report(msg.header.stamp)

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

    def _report(self, stamp=None) -> None:
        seen = self.executive.telemetry()
        events = seen.events
        for ev in events[self._events_sent :]:
            line = json.dumps(ev.as_dict())
            self.pub_event.publish(String(data=line))
            self.get_logger().info(f"[{ev.t:7.2f} s] {ev.source.value} -> {ev.target.value} {ev.event}: {ev.detail}")
        if stamp is not None:
            self.pub_tf.publish(tf_message(transform(MAP, ODOM, seen.map_from_odom, stamp)))
            if self.odom[0] - self._view_t >= 1.0 / float(self.get_parameter("view_rate_hz").value) - 1e-6:
                self._view_t = self.odom[0]
                self._publish_views(seen, stamp)
        if len(events) > self._events_sent:
            self._events_sent = len(events)
            self.pub_state.publish(String(data=seen.state.value))
            if self._goal is not None and self._served is self.executive:
                last = events[-1]
                self._goal.publish_feedback(CollectTrolleys.Feedback(state=seen.state.value, event=last.event, current_track_id=max(seen.target_id or 0, 0), delivered=seen.delivered))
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

    def _publish_views(self, seen: MissionTelemetry, stamp) -> None:
        """Tracks, their markers, the plan and the obstacle memory, all in the map."""
        header = Path().header
        header.stamp, header.frame_id = stamp, MAP
        trolley = load_trolley()
        tracks = TrolleyArray(header=header)
        markers = MarkerArray(markers=[Marker(header=header, action=Marker.DELETEALL)])
        for tid, odom_pose in zip(seen.track_ids, seen.tracks_odom, strict=True):
            p = seen.map_from_odom.compose(odom_pose)
            msg = Trolley(track_id=tid, score=1.0)
            msg.pose.pose.position.x, msg.pose.pose.position.y = p.x, p.y
            _, _, msg.pose.pose.orientation.z, msg.pose.pose.orientation.w = quaternion_from_yaw(p.yaw)
            tracks.trolleys.append(msg)
            target = tid == seen.target_id
            colour = (1.0, 0.55, 0.1, 0.6) if target else (0.2, 0.5, 1.0, 0.5)
            markers.markers += [
                marker(header, "footprint", tid, Marker.CUBE, msg.pose.pose, (trolley.length_m, trolley.width_m, 0.05), colour, z=0.025),
                marker(header, "heading", tid, Marker.ARROW, msg.pose.pose, (0.8, 0.08, 0.08), colour, z=0.1),
                marker(header, "id", tid, Marker.TEXT_VIEW_FACING, msg.pose.pose, (0.0, 0.0, 0.3), (1.0, 1.0, 1.0, 1.0), z=1.2, text=f"track {tid}"),
            ]
            if target and seen.target is not None:  # the refined rear plane: a panel across the trolley's back
                rear = seen.target.compose(Pose2(-trolley.length_m / 2, 0.0, 0.0))
                pose = msg.pose.pose.__class__()
                pose.position.x, pose.position.y = rear.x, rear.y
                _, _, pose.orientation.z, pose.orientation.w = quaternion_from_yaw(rear.yaw)
                markers.markers.append(marker(header, "rear_plane", tid, Marker.CUBE, pose, (0.01, trolley.width_m, 0.6), (1.0, 0.9, 0.2, 0.8), z=0.5))
        self.pub_tracks.publish(tracks)
        self.pub_markers.publish(markers)
        path = Path(header=header)
        if seen.trajectory is not None:
            for x, y, yaw in seen.trajectory.poses[:: max(1, len(seen.trajectory.poses) // 200)]:
                ps = PoseStamped(header=header)
                ps.pose.position.x, ps.pose.position.y = float(x), float(y)
                _, _, ps.pose.orientation.z, ps.pose.orientation.w = quaternion_from_yaw(float(yaw))
                path.poses.append(ps)
        self.pub_plan.publish(path)
        pts = self.executive.obstacle_memory()
        records = np.zeros(len(pts), OBSTACLE_FIELDS)
        if len(pts):
            records["x"], records["y"] = pts[:, 0], pts[:, 1]
        self.pub_memory.publish(cloud(records, header))


MAP_COLOURS = {"hall": (0.85, 0.86, 0.88, 0.35), "pillars": (0.85, 0.86, 0.88, 0.35), "benches": (0.5, 0.4, 0.3, 1.0), "corral": (0.95, 0.8, 0.1, 1.0)}


def map_markers(scene, header) -> MarkerArray:
    """The map the mission plans in, as markers in ``map``: walls, pillars, benches, corral rails
    (``scene_layout.fixed_bodies``), one namespace each."""
    out = MarkerArray()
    for i, (body, height) in enumerate(fixed_bodies(scene)):
        kind = body.key.split("[")[0]
        pose = pose_msg(Pose2(body.xy[0], body.xy[1], body.yaw))
        if body.radius is not None:
            shape, scale = Marker.CYLINDER, (2 * body.radius, 2 * body.radius, height)
        else:
            shape, scale = Marker.CUBE, (2 * body.half[0], 2 * body.half[1], height)
        out.markers.append(marker(header, kind, i, shape, pose, scale, MAP_COLOURS[kind], z=height / 2))
    return out


def main(args=None) -> None:
    spin(MissionNode, args, lambda n: n._stop())


if __name__ == "__main__":
    main()
