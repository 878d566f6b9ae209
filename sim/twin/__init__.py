"""The twin itself: PyBullet world, hall, robot, trolley builds, people, props, RGB-D camera,
renderer, and the bridge node that offers them on ROS 2 (``twin.py`` holds ``Twin``)."""
