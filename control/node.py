"""``path_follower``: the MPC tracking a nav_msgs/Path on ROS 2.

The mission node runs the same ``MotionController`` in-process; this node offers it on its own:
a ``path`` (poses in ``odom``) is time-parameterised with ``follow_limits`` (control.yaml; Ruckig profiles)
and tracked on each ``odom`` message, answered by a ``cmd_vel`` TwistStamped (stamp echoing the
odometry). Zero velocity when there is no path, when the path ends, and on any failure.
"""

from __future__ import annotations

import math

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import TwistStamped
from nav_msgs.msg import Odometry
from nav_msgs.msg import Path as PathMsg
from rclpy.node import Node
from std_msgs.msg import String

from trolleybot.control.controller import MotionController
from trolleybot.control.mpc import load_control
from trolleybot.frames import yaw_from_quaternion
from trolleybot.node import spin
from trolleybot.planning.profile import time_parameterise


def _yaw(q) -> float:
    return yaw_from_quaternion(q.x, q.y, q.z, q.w)


class PathFollowerNode(Node):
    def __init__(self) -> None:
        super().__init__("path_follower")
        self.declare_parameter("control_dt_s", 0.05)
        self.dt = float(self.get_parameter("control_dt_s").value)
        control = load_control()
        self.limits = control.follow_limits
        self.controller = MotionController(control.mpc)
        self._pending: np.ndarray | None = None
        self.malformed = 0  # paths and odometry that could not be used (skipped; in its diagnostics)
        self.pub_cmd = self.create_publisher(TwistStamped, "cmd_vel", 10)
        self.pub_status = self.create_publisher(String, "path_follower/status", 10)
        self.pub_diag = self.create_publisher(DiagnosticArray, "diagnostics", 10)
        self.create_subscription(PathMsg, "path", self._on_path, 10)
        self.create_subscription(Odometry, "odom", self._on_odom, 10)

    def _on_path(self, msg: PathMsg) -> None:
        poses = np.array([[p.pose.position.x, p.pose.position.y, _yaw(p.pose.orientation)] for p in msg.poses])
        if len(poses) < 2 or not np.isfinite(poses).all():
            self.get_logger().warn(f"path of {len(poses)} poses ignored: it needs 2 or more finite poses")
            self.malformed += 1
            self._diagnose()
            return
        self._pending = poses

    def _on_odom(self, msg: Odometry) -> None:
        t = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        pose = (msg.pose.pose.position.x, msg.pose.pose.position.y, _yaw(msg.pose.pose.orientation))
        v = w = 0.0
        if not (all(math.isfinite(x) for x in pose) and math.isfinite(msg.twist.twist.linear.x) and math.isfinite(msg.twist.twist.angular.z)):
            self.malformed += 1
            self.get_logger().warn(f"odometry with a non-finite pose or twist {pose}: stand still, message skipped")
            self._answer(msg, 0.0, 0.0)
            self._diagnose()
            return
        try:
            if self._pending is not None:
                self.controller.follow(time_parameterise(self._pending, self.limits, self.dt), t)
                self._pending = None
                self.pub_status.publish(String(data="following"))
            if self.controller.mode == "track":
                cmd = self.controller.step(t, pose, (msg.twist.twist.linear.x, msg.twist.twist.angular.z))
                v, w = cmd.v, cmd.omega
                if self.controller.tracking_done(t) and abs(v) < 0.01 and abs(w) < 0.02:
                    self.controller.stop()
                    self.pub_status.publish(String(data="arrived"))
        except Exception as e:  # noqa: BLE001 - the control path: stop and say why
            self.get_logger().error(f"path tracking failed: {type(e).__name__}: {e}")
            self.controller.stop()
            v = w = 0.0
        self._answer(msg, v, w)

    def _diagnose(self) -> None:
        """Publish how many messages were unusable (paths and odometry skipped)."""
        status = DiagnosticStatus(level=DiagnosticStatus.WARN, name="path_follower: inputs", message="malformed messages skipped", hardware_id="robot")
        status.values = [KeyValue(key="malformed", value=str(self.malformed))]
        self.pub_diag.publish(DiagnosticArray(status=[status]))

    def _answer(self, odom: Odometry, v: float, w: float) -> None:
        out = TwistStamped()
        out.header.stamp, out.header.frame_id = odom.header.stamp, "base_link"
        out.twist.linear.x, out.twist.angular.z = float(v), float(w)
        self.pub_cmd.publish(out)


def main(args=None) -> None:
    spin(PathFollowerNode, args)


if __name__ == "__main__":
    main()
