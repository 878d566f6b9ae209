"""``planner``: the OMPL planner as a ROS 2 service (nav_msgs/srv/GetPlan).

The mission node plans in-process; this node serves the same ``Planner`` on the scene's map to
anything else (an operator's tool, a test, RViz goal tools): ``plan`` takes start and goal poses
in ``map`` and returns the path (an empty ``nav_msgs/Path`` when there is none, with the reason
in the log and in ``diagnostics``). ``footprint`` chooses the robot alone or the robot holding a
trolley.
"""

from __future__ import annotations

import math

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path as PathMsg
from nav_msgs.srv import GetPlan
from rclpy.node import Node

from trolleybot.frames import Pose2, yaw_from_quaternion
from trolleybot.node import spin
from trolleybot.planning.footprint import robot_footprint, transport_footprint
from trolleybot.planning.planner import Planner, PlanningError
from trolleybot.planning.world import WorldMap
from trolleybot.settings import load_planning, load_robot, load_scene, load_trolley


def pose2_from_msg(p) -> Pose2:
    q = p.orientation
    return Pose2(p.position.x, p.position.y, yaw_from_quaternion(q.x, q.y, q.z, q.w))


def pose_stamped(x: float, y: float, yaw: float, stamp, frame: str = "map") -> PoseStamped:
    m = PoseStamped()
    m.header.stamp, m.header.frame_id = stamp, frame
    m.pose.position.x, m.pose.position.y = float(x), float(y)
    m.pose.orientation.z, m.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    return m


class PlannerNode(Node):
    def __init__(self) -> None:
        super().__init__("planner")
        self.declare_parameter("scene", "default")
        self.declare_parameter("footprint", "robot")  # robot | transport
        robot, trolley, self.cfg = load_robot(), load_trolley(), load_planning()
        kind = self.get_parameter("footprint").value
        if kind not in ("robot", "transport"):
            raise ValueError(f"parameter footprint must be 'robot' or 'transport', got {kind!r}")
        self.footprint = robot_footprint(robot) if kind == "robot" else transport_footprint(robot, trolley, self.cfg.dock_gap_m)
        self.planner = Planner(WorldMap(load_scene(self.get_parameter("scene").value)), self.cfg)
        self.pub_diag = self.create_publisher(DiagnosticArray, "diagnostics", 10)
        self.create_service(GetPlan, "plan", self._on_plan)

    def _on_plan(self, request, response):
        stamp = self.get_clock().now().to_msg()
        response.plan = PathMsg()
        response.plan.header.stamp, response.plan.header.frame_id = stamp, "map"
        try:
            path = self.planner.plan(pose2_from_msg(request.start.pose), pose2_from_msg(request.goal.pose), self.footprint)
        except PlanningError as e:
            self.get_logger().warn(f"no plan: {type(e).__name__}: {e}")
            self._diagnose(DiagnosticStatus.WARN, f"{type(e).__name__}: {e}", None)
            return response
        response.plan.poses = [pose_stamped(x, y, yaw, stamp) for x, y, yaw in path.poses]
        self._diagnose(DiagnosticStatus.OK, f"{len(path.poses)} poses, {path.length_m:.2f} m", path.planning_time_s)
        return response

    def _diagnose(self, level, message: str, seconds: float | None) -> None:
        status = DiagnosticStatus(level=level, name="planner: last request", message=message, hardware_id="planner")
        if seconds is not None:
            status.values = [KeyValue(key="planning_ms", value=f"{seconds * 1000:.1f}")]
        self.pub_diag.publish(DiagnosticArray(status=[status]))


def main(args=None) -> None:
    spin(PlannerNode, args)


if __name__ == "__main__":
    main()
