"""The UMCP network and its training, export and loss code (torch; not used on the robot)."""
