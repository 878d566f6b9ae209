"""What every trolleybot ROS 2 node shares: ``spin`` (init, spin, clean up on every exit) and
the REP-105 frames it publishes on ``/tf`` and ``/tf_static``.

A ``node.py`` file like the nodes it serves (only these import rclpy).
"""

from __future__ import annotations

import signal
from collections.abc import Callable

import numpy as np
import rclpy
from geometry_msgs.msg import TransformStamped
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from sensor_msgs.msg import PointCloud2, PointField
from tf2_msgs.msg import TFMessage

from trolleybot.frames import Pose2, quaternion_from_rotation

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
