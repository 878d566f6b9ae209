"""``MissionTelemetry``: the read-only view of a running mission, for those who watch it (the
mission loop, fault injection, the ROS node and its markers)."""

from __future__ import annotations

from dataclasses import dataclass

from trolleybot.behaviour.state_machine import Event, State
from trolleybot.behaviour.tasks.context import TrolleyOutcome
from trolleybot.frames import Pose2
from trolleybot.planning.profile import Trajectory


@dataclass(frozen=True)
class MissionTelemetry:
    """A snapshot of the mission for those who watch it (map frame unless said otherwise).

    Attributes
    ----------
    state, done, abort_reason : the state machine's
    events : every event so far, oldest first
    delivered : trolleys released in the corral
    tracks_odom, track_ids : confirmed trolley tracks (odom frame) and their ids
    target : the trolley being collected, best estimate, or None
    trajectory : the path being followed, or None
    relocalisations : each map match (time, accepted, detail)
    network_mode : ``every_frame``, ``coarse`` or ``off``
    last_error : the exception that aborted the mission, if one did
    outcomes : each trolley delivered or given up, in order
    target_id : the target's track, or None
    map_from_odom : the odom frame in the map (the map match's correction)
    """

    state: State
    done: bool
    abort_reason: str
    events: tuple[Event, ...]
    delivered: int
    tracks_odom: tuple[Pose2, ...]
    target: Pose2 | None
    trajectory: Trajectory | None
    relocalisations: tuple[dict, ...]
    network_mode: str
    last_error: str
    outcomes: tuple[TrolleyOutcome, ...] = ()
    track_ids: tuple[int, ...] = ()
    target_id: int | None = None
    map_from_odom: Pose2 = Pose2(0.0, 0.0, 0.0)
