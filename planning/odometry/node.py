"""``odometry``: wheel odometry with the gyro's heading on ROS 2 (``planning/odometry/fusion.py``).

In: ``wheel/odom`` (nav_msgs/Odometry, the base's wheel odometry) and ``imu`` (sensor_msgs/Imu,
the camera IMU's angular velocity; ``angular_velocity.z`` is taken as base_link's yaw rate). Out:
``odom`` (nav_msgs/Odometry, odom -> base_link) and ``odom -> base_link`` on ``/tf``, each
stamped as the wheel odometry it answers, so a controller that echoes the stamp (and a lockstep
twin waiting for that echo) works as if it read the wheels. Every node of the robot that needs
odometry reads ``odom``.

Each wheel message is fused with the mean gyro rate of the IMU messages stamped since the one
before, once an IMU message stamped at or after it has arrived (the two topics may be delivered in
either order); a wheel message still waiting when the next one arrives is fused without the gyro
(its heading from the wheels, counted in ``diagnostics``). Messages that cannot be used (a
non-finite pose, twist or rate; time going backwards) are skipped, logged and counted.
"""

from __future__ import annotations

import dataclasses
import math

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from nav_msgs.msg import Odometry
from rclpy.node import Node
from sensor_msgs.msg import Imu
from tf2_msgs.msg import TFMessage

from trolleybot.frames import Pose2, yaw_from_quaternion
from trolleybot.node import BASE, ODOM, TF_QOS, spin, tf_message, transform
from trolleybot.planning.odometry.fusion import OdometryError, WheelGyroOdometry, load_odometry


def _t(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


class OdometryNode(Node):
    def __init__(self) -> None:
        super().__init__("odometry")
        self.declare_parameter("use_gyro", True)
        self.odometry = WheelGyroOdometry(dataclasses.replace(load_odometry(), use_gyro=bool(self.get_parameter("use_gyro").value)))
        self._rates: list[tuple[float, float]] = []  # (t, yaw rate) of the IMU since the last fused wheel message
        self._imu_t = -math.inf  # the newest IMU stamp
        self._waiting: Odometry | None = None  # a wheel message whose IMU has not arrived yet
        self.malformed = 0
        self.fused = 0
        self.pub_odom = self.create_publisher(Odometry, "odom", 10)
        self.pub_tf = self.create_publisher(TFMessage, "/tf", TF_QOS)
        self.pub_diag = self.create_publisher(DiagnosticArray, "diagnostics", 10)
        self.create_subscription(Imu, "imu", self._on_imu, 50)
        self.create_subscription(Odometry, "wheel/odom", self._on_wheel, 10)

    def _on_imu(self, msg: Imu) -> None:
        t, rate = _t(msg.header.stamp), float(msg.angular_velocity.z)
        if not math.isfinite(rate):
            self._skip(f"IMU message at t={t:.3f} s with a non-finite yaw rate {rate}")
            return
        self._rates.append((t, rate))
        self._imu_t = max(self._imu_t, t)
        if self._waiting is not None and self._imu_t >= _t(self._waiting.header.stamp):
            waiting, self._waiting = self._waiting, None
            self._fuse(waiting)

    def _on_wheel(self, msg: Odometry) -> None:
        if self._waiting is not None:  # its IMU never came: the wheels' heading for that period
            waiting, self._waiting = self._waiting, None
            self._fuse(waiting)
        if self._imu_t >= _t(msg.header.stamp):
            self._fuse(msg)
        else:
            self._waiting = msg

    def _fuse(self, msg: Odometry) -> None:
        t = _t(msg.header.stamp)
        rates = [r for tr, r in self._rates if tr <= t]
        self._rates = [(tr, r) for tr, r in self._rates if tr > t]
        gyro = sum(rates) / len(rates) if rates else math.nan
        q = msg.pose.pose.orientation
        wheel = Pose2(msg.pose.pose.position.x, msg.pose.pose.position.y, yaw_from_quaternion(q.x, q.y, q.z, q.w))
        try:
            pose = self.odometry.update(t, wheel, (msg.twist.twist.linear.x, msg.twist.twist.angular.z), gyro)
        except OdometryError as e:
            self._skip(f"wheel odometry at t={t:.3f} s skipped: {e}")
            return
        self.fused += 1
        out = Odometry()
        out.header.stamp, out.header.frame_id, out.child_frame_id = msg.header.stamp, ODOM, BASE
        out.pose.pose.position.x, out.pose.pose.position.y = pose.x, pose.y
        out.pose.pose.orientation.z, out.pose.pose.orientation.w = math.sin(pose.yaw / 2), math.cos(pose.yaw / 2)
        out.twist.twist.linear.x, out.twist.twist.angular.z = self.odometry.twist
        self.pub_tf.publish(tf_message(transform(ODOM, BASE, pose, msg.header.stamp)))
        self.pub_odom.publish(out)  # last: a controller answering it finds the frame already out
        if self.fused % 100 == 0:
            self._diagnose()

    def _skip(self, why: str) -> None:
        self.malformed += 1
        self.get_logger().warn(why)
        self._diagnose()

    def _diagnose(self) -> None:
        o = self.odometry
        level = DiagnosticStatus.OK if o.offset_known and not self.malformed else DiagnosticStatus.WARN
        message = "gyro offset taken standing" if o.offset_known else "gyro offset not yet taken (the robot has not stood still)"
        status = DiagnosticStatus(level=level, name="odometry: wheels and gyro", message=message)
        status.values = [
            KeyValue(key="gyro_offset_deg_s", value=f"{math.degrees(o.offset_rad_s):.4f}"),
            KeyValue(key="fused", value=str(self.fused)),
            KeyValue(key="without_gyro", value=str(o.gyro_rejected)),
            KeyValue(key="malformed", value=str(self.malformed)),
        ]
        diag = DiagnosticArray(status=[status])
        diag.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(diag)


def main(args=None) -> None:
    spin(OdometryNode, args)


if __name__ == "__main__":
    main()
