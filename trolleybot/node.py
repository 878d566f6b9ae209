"""What every trolleybot ROS 2 node's ``main`` does: init, spin, and clean up on every exit.

A ``node.py`` file like the nodes it serves (only these import rclpy).
"""

from __future__ import annotations

import signal
from collections.abc import Callable

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions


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
