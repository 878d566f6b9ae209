"""Missions in the twin: the loop with perception in it and the fault injection (``mission.py``),
the bag it records, the top-down plot, and the demo drive."""
