"""Perception and command latency in sim time, for the in-process mission.

Over DDS a frame's percept reaches the executive some control periods after the frame was
taken, and the robot has moved on meanwhile; the mission node carries it to the present on
odometry (``perception.pipeline.percept_moved``). ``PerceptQueue`` does the same in the twin's
mission loop, so the in-process mission sees what the robot computer would: a percept
``latency_s`` of sim time late, expressed in base_link now. ``CommandQueue`` holds each command
back a number of control periods, as a motor controller's bus does.
"""

from __future__ import annotations

import math
from collections import deque

from trolleybot.frames import Pose2
from trolleybot.perception.pipeline import Percept, percept_moved


class PerceptQueue:
    """Percepts in flight: each is handed over ``latency_s`` after its frame (0: at once)."""

    def __init__(self, latency_s: float) -> None:
        if not math.isfinite(latency_s) or latency_s < 0:
            raise ValueError(f"perception latency must be a finite number of seconds >= 0, got {latency_s}")
        self.latency_s = latency_s
        self._queue: deque[tuple[float, Percept, Pose2]] = deque()

    def __len__(self) -> int:
        return len(self._queue)

    def push(self, percept: Percept, odom_then: Pose2) -> None:
        """A percept of the frame at ``percept.t``, with odometry at that time."""
        self._queue.append((percept.t + self.latency_s, percept, odom_then))

    def pop(self, t: float, odom_now: Pose2) -> Percept | None:
        """The newest percept due by ``t`` (older due ones are dropped, as a depth-1 queue does),
        carried to base_link now; None when none is due."""
        due = None
        while self._queue and self._queue[0][0] <= t + 1e-9:
            due = self._queue.popleft()
        if due is None:
            return None
        _, percept, odom_then = due
        if self.latency_s == 0.0:
            return percept
        return percept_moved(percept, odom_now.inverse().compose(odom_then))


class CommandQueue:
    """Commands applied ``steps`` control periods after they were given (0: at once)."""

    def __init__(self, steps: int, idle) -> None:
        if steps < 0:
            raise ValueError(f"command latency must be 0 or more control periods, got {steps}")
        self._queue = deque([idle] * steps)

    def pass_on(self, command):
        """Give ``command``; returns the one to apply now."""
        self._queue.append(command)
        return self._queue.popleft()
