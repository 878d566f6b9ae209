"""What goes wrong on the way, injected into a twin mission: camera dropouts, a trolley nudged
during the approach, a person stepping onto the path, wheel odometry off by a scale. The
executive is never told; ``inject`` acts on the twin alone, reading the executive's telemetry to
know where the approach and the path are.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from trolleybot.behaviour.executive import MissionTelemetry
from trolleybot.behaviour.state_machine import State
from trolleybot.frames import Pose2
from trolleybot.sim.twin.twin import Twin


@dataclass(frozen=True)
class Dropout:
    """No camera frames reach perception from ``start_s`` for ``duration_s`` (sim time)."""

    start_s: float
    duration_s: float


@dataclass(frozen=True)
class Nudge:
    """Push the target trolley by ``(dx, dy)`` m, ``dyaw_deg`` once the approach has run ``after_s``."""

    after_s: float
    dx_m: float
    dy_m: float
    dyaw_deg: float = 0.0


@dataclass(frozen=True)
class PersonInPath:
    """Person ``index`` steps onto the approach path ``ahead_m`` in front of the robot for ``hold_s``."""

    index: int
    after_s: float
    ahead_m: float = 1.2
    hold_s: float = 6.0


@dataclass(frozen=True)
class Faults:
    """What goes wrong in a run, unannounced to the executive.

    ``odometry_scale`` scales each wheel's encoder travel (left, right) from the start: 1.01 on
    one wheel is a 1 % radius error: odometry's heading drifts by 0.01 / track rad per metre driven.
    """

    dropouts: tuple[Dropout, ...] = ()
    nudge: Nudge | None = None
    person: PersonInPath | None = None
    odometry_scale: tuple[float, float] = (1.0, 1.0)


@dataclass
class FaultState:
    approach_t0: float | None = None
    nudged: bool = False
    person_t0: float | None = None
    person_done: bool = False
    log: list[dict] = field(default_factory=list)


def inject(twin: Twin, mission: MissionTelemetry, faults: Faults, fs: FaultState, t: float) -> None:
    """Apply the configured faults at their moment (sim side only)."""
    approaching = mission.state == State.APPROACH
    if approaching and fs.approach_t0 is None:
        fs.approach_t0 = t
    n = faults.nudge
    if n is not None and not fs.nudged and fs.approach_t0 is not None and t - fs.approach_t0 >= n.after_s and approaching:
        truth = twin.truth()
        # the target: the trolley nearest to the executive's estimate
        est = mission.target
        i = min(range(len(truth.trolleys)), key=lambda k: math.hypot(truth.trolleys[k].pose.x - est.x, truth.trolleys[k].pose.y - est.y))
        p = truth.trolleys[i].pose
        moved = Pose2(p.x + n.dx_m, p.y + n.dy_m, p.yaw + math.radians(n.dyaw_deg))
        twin.place_trolley(i, moved)
        fs.nudged = True
        fs.log.append({"t": t, "fault": "nudge", "trolley": i, "to": [moved.x, moved.y, math.degrees(moved.yaw)]})
    pf = faults.person
    if pf is not None and not fs.person_done and fs.approach_t0 is not None:
        if fs.person_t0 is None and approaching and t - fs.approach_t0 >= pf.after_s:
            robot = twin.truth().robot
            spot = _on_path_ahead(mission, robot, pf.ahead_m)
            twin.place_person(pf.index, spot)
            fs.person_t0 = t
            fs.log.append({"t": t, "fault": "person_in_path", "person": pf.index, "at": [spot.x, spot.y]})
        elif fs.person_t0 is not None and t - fs.person_t0 >= pf.hold_s:
            far = Pose2(-100.0, -100.0, 0.0)  # walks off
            twin.place_person(pf.index, far)
            fs.person_done = True
            fs.log.append({"t": t, "fault": "person_left", "person": pf.index})


def _on_path_ahead(mission: MissionTelemetry, robot: Pose2, ahead_m: float) -> Pose2:
    """A point on the executive's current path about ``ahead_m`` ahead of the robot (map)."""
    tr = mission.trajectory
    if tr is None:
        return robot.compose(Pose2(ahead_m, 0.0, 0.0))
    d = np.hypot(tr.poses[:, 0] - robot.x, tr.poses[:, 1] - robot.y)
    k = int(np.argmin(d))
    travelled = np.concatenate(([0.0], np.cumsum(np.hypot(*np.diff(tr.poses[k:, :2], axis=0).T))))
    j = k + int(np.searchsorted(travelled, ahead_m))
    j = min(j, len(tr.poses) - 1)
    x, y, yaw = tr.poses[j]
    return Pose2(float(x), float(y), float(yaw))
