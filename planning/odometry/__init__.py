"""Odometry: wheel travel with the gyro's heading (``fusion.py``), and its ROS node (``node.py``)."""

from trolleybot.planning.odometry.fusion import OdometryError, OdometryFusionConfig, WheelGyroOdometry, load_odometry

__all__ = ["OdometryError", "OdometryFusionConfig", "WheelGyroOdometry", "load_odometry"]
