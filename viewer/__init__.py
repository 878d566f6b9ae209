"""Watching the robot's ROS graph live: a node that relays its topics to Foxglove."""
