"""ROS 2 middleware profiles (Fast DDS XML)."""
