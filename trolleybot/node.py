"""What every trolleybot ROS 2 node shares: ``spin`` (init, spin, clean up on every exit), the
REP-105 frames it publishes on ``/tf`` and ``/tf_static``, clouds and markers.

A ``node.py`` file like the nodes it serves (only these import rclpy).
"""

from __future__ import annotations

import signal
from collections.abc import Callable

import numpy as np
import rclpy
from geometry_msgs.msg import Pose, TransformStamped
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from sensor_msgs.msg import PointCloud2, PointField
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import Marker

from trolleybot.frames import Pose2, quaternion_from_rotation, quaternion_from_yaw

# REP-105 and the RealSense driver's names (DESIGN.md section 4)
MAP, ODOM, BASE, CAMERA, OPTICAL = "map", "odom", "base_link", "camera_link", "camera_color_optical_frame"
# tf2's own QoS: /tf reliable, keep last 100; /tf_static also transient local, so late joiners get it
TF_QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
TF_STATIC_QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)


def transform(parent: str, child: str, child2parent: np.ndarray | Pose2, stamp) -> TransformStamped:
    """A ``TransformStamped`` placing ``child`` in ``parent``: a ``(4, 4)`` matrix or a floor pose."""
    m = child2parent.to_transform() if isinstance(child2parent, Pose2) else np.asarray(child2parent, float)
    msg = TransformStamped()
    msg.header.stamp, msg.header.frame_id, msg.child_frame_id = stamp, parent, child
    msg.transform.translation.x, msg.transform.translation.y, msg.transform.translation.z = (float(v) for v in m[:3, 3])
    q = msg.transform.rotation
    q.x, q.y, q.z, q.w = (float(v) for v in quaternion_from_rotation(m[:3, :3]))
    return msg


def tf_message(*transforms: TransformStamped) -> TFMessage:
    return TFMessage(transforms=list(transforms))


def cloud(records: np.ndarray, header) -> PointCloud2:
    """A PointCloud2 of float32 structured ``records`` (one point each)."""
    fields = [PointField(name=n, offset=records.dtype.fields[n][1], datatype=PointField.FLOAT32, count=1) for n in records.dtype.names]
    step = records.dtype.itemsize
    return PointCloud2(header=header, height=1, width=len(records), fields=fields, is_bigendian=False, point_step=step, row_step=step * len(records), data=records.tobytes(), is_dense=True)


def pose_msg(p: Pose2) -> Pose:
    """A floor pose as a ``geometry_msgs/Pose`` (z 0, a rotation about z)."""
    msg = Pose()
    msg.position.x, msg.position.y = float(p.x), float(p.y)
    q = msg.orientation
    q.x, q.y, q.z, q.w = (float(v) for v in quaternion_from_yaw(p.yaw))
    return msg


def marker(header, ns: str, mid: int, kind: int, pose, scale, rgba, z: float = 0.0, text: str = "") -> Marker:
    """A ``Marker`` of ``kind`` (``Marker.CUBE``, ...) at ``pose``'s x, y and heading, raised to
    ``z`` (m), of ``scale`` (m) and colour ``rgba`` (0-1)."""
    m = Marker(header=header, ns=ns, id=int(mid), type=kind, action=Marker.ADD, text=text)
    m.pose.position.x, m.pose.position.y, m.pose.position.z = pose.position.x, pose.position.y, z
    m.pose.orientation = pose.orientation
    m.scale.x, m.scale.y, m.scale.z = (float(v) for v in scale)
    m.color.r, m.color.g, m.color.b, m.color.a = (float(v) for v in rgba)
    return m


def _interrupt(signum, frame) -> None:
    raise KeyboardInterrupt


def spin(make: Callable[[], Node], args=None, before_shutdown: Callable[[Node], None] | None = None) -> None:
    """Create the node with ``make`` and spin it until Ctrl-C, SIGTERM or an external shutdown.

    ``before_shutdown`` runs while the context is still up (to publish a last zero velocity,
    say): with it, SIGINT and SIGTERM are handled here rather than by rclpy, whose handler
    would shut the context down first.
    """
    if before_shutdown is not None:
        rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
        signal.signal(signal.SIGTERM, _interrupt)
    else:
        rclpy.init(args=args)  # Jazzy's rclpy.init is not yet a context manager
    node = None
    try:
        node = make()
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            if before_shutdown is not None and rclpy.ok():
                before_shutdown(node)
            node.destroy_node()
        rclpy.try_shutdown()
