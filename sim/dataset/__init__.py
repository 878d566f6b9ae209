"""Dataset tooling: render labelled images from the twin (``render.py``, ``labels.py``), check
them, show them, and pack them for a machine without PyBullet."""
