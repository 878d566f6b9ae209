"""The PyBullet digital twin: hall, robot, trolleys, people, RGB-D camera.

Import :class:`trolleybot.sim.twin.Twin` for the reset/step contract.
"""
