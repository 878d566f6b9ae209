"""The mission's state machine: pure transition logic, no twin, no ROS.

The executive (the mission loop) does the work of each state and reports what happened as an
event; ``MissionMachine.handle(t, event)`` returns the next state, applying the recovery rules:

- target lost (approach, refine, dock): search (turn and look), then observe again;
- target moved (approach; refine that sees no rear panel): plan again to a new staging pose, up
  to ``max_replans`` times, then give the trolley up; an estimate that turned (the trolley's
  position where it was planned for, its yaw from afar settling) plans again uncounted;
- path blocked (approach, transport): wait, then plan again, up to ``max_replans`` times, counted
  apart from the target's moves (``waits``: people milling about a trolley block the way again
  and again while the trolley stands still, and five such waits used to leave no replan for the
  move that refine's first view of the trolley makes); then give the trolley up (approach) or
  abort (transport: the held trolley cannot be left anywhere);
- the straight way from staging to dock blocked (someone stands on it): wait (making room), then
  plan again, up to ``max_dock_way_waits`` times, counted apart from the approach's replans (the
  approach's troubles are not the dock's); then give the trolley up;
- nothing found by a full turn, but something stood in the view: search from aside
  (``view_blocked``) before concluding that no trolley is left;
- dock out of tolerance or grasp refused: back off to the staging pose and refine again, up to
  ``max_dock_retries`` times, then give the trolley up (the mission goes on with the next one);
- a state that outlasts its time limit: abort with the reason;
- no trolley left to collect: done.

Every transition is kept as an ``Event`` with its time, for the mission report.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

from trolleybot.config import ConfigError


class State(str, Enum):  # noqa: UP042 - StrEnum changes what str() of a state gives
    OBSERVE = "observe"
    PLAN = "plan"
    APPROACH = "approach"
    REFINE = "refine"
    DOCK = "dock"
    GRASP = "grasp"
    TRANSPORT = "transport"
    RELEASE = "release"
    BACK_OFF = "back_off"
    SEARCH = "search"
    WAIT = "wait"
    DONE = "done"
    ABORTED = "aborted"


TERMINAL = (State.DONE, State.ABORTED)


@dataclass(frozen=True)
class MachineConfig:
    """Recovery limits (seconds of sim time, counts)."""

    max_dock_retries: int = 2
    max_searches: int = 3  # per trolley, before it is given up
    max_replans: int = 5  # per leg (approach or transport): the target's moves, and apart from them, waits for a blocked path
    max_dock_way_waits: int = 5  # per trolley: waits for the way from staging to dock pose to clear
    timeouts_s: dict[str, float] = field(
        default_factory=lambda: {
            "observe": 10.0,
            "plan": 5.0,
            "approach": 120.0,
            "refine": 10.0,
            "dock": 40.0,
            "grasp": 20.0,
            "transport": 180.0,
            "release": 20.0,
            "back_off": 20.0,
            "search": 20.0,
            "wait": 30.0,
        }
    )

    def __post_init__(self) -> None:
        states = {s.value for s in State if s not in TERMINAL}
        for name, limit in self.timeouts_s.items():
            if name not in states:
                raise ConfigError(f"not a state with a timeout; expected one of {sorted(states)}", key=f"timeouts_s.{name}", value=name)
            if not limit > 0:
                raise ConfigError("a timeout must be > 0 s", key=f"timeouts_s.{name}", value=limit)


@dataclass(frozen=True)
class Event:
    """One transition: when, from where to where, on what, and why."""

    t: float
    source: State
    target: State
    event: str
    detail: str = ""

    def as_dict(self) -> dict:
        return {"t": round(self.t, 3), "from": self.source.value, "to": self.target.value, "event": self.event, "detail": self.detail}


# (state, event) -> next state, for the transitions without counters
TABLE: dict[tuple[State, str], State] = {
    (State.OBSERVE, "trolley_found"): State.PLAN,
    (State.OBSERVE, "none_left"): State.DONE,
    (State.OBSERVE, "nothing_seen"): State.SEARCH,
    (State.OBSERVE, "view_blocked"): State.SEARCH,  # look again from aside before "none left"
    (State.SEARCH, "trolley_found"): State.PLAN,
    (State.SEARCH, "view_blocked"): State.SEARCH,
    (State.SEARCH, "none_left"): State.DONE,
    (State.PLAN, "planned"): State.APPROACH,
    (State.PLAN, "no_path"): State.WAIT,
    (State.APPROACH, "arrived"): State.REFINE,
    (State.APPROACH, "path_blocked"): State.WAIT,
    (State.APPROACH, "target_moved"): State.PLAN,
    (State.APPROACH, "estimate_turned"): State.PLAN,  # not counted: the trolley did not move
    (State.APPROACH, "target_lost"): State.SEARCH,
    (State.REFINE, "refined"): State.DOCK,
    (State.REFINE, "target_moved"): State.PLAN,
    (State.REFINE, "target_lost"): State.SEARCH,
    (State.REFINE, "path_blocked"): State.WAIT,  # someone stands on the way to the dock pose
    (State.DOCK, "docked"): State.GRASP,
    (State.DOCK, "target_lost"): State.SEARCH,
    (State.DOCK, "path_blocked"): State.WAIT,
    (State.GRASP, "held"): State.PLAN,  # the transport leg is planned like any other
    (State.TRANSPORT, "arrived"): State.RELEASE,
    (State.TRANSPORT, "path_blocked"): State.WAIT,
    (State.RELEASE, "released"): State.BACK_OFF,
    (State.BACK_OFF, "backed_off_empty"): State.OBSERVE,
    (State.BACK_OFF, "backed_off_retry"): State.REFINE,
}


@dataclass
class MissionMachine:
    """The state, its clock, the counters and the event log."""

    cfg: MachineConfig = field(default_factory=MachineConfig)
    state: State = State.OBSERVE
    entered_t: float = 0.0
    events: list[Event] = field(default_factory=list)
    dock_retries: int = 0
    searches: int = 0
    replans: int = 0  # plans again because the target moved
    waits: int = 0  # plans again after a wait for a blocked path (approach or transport)
    dock_way_waits: int = 0
    carrying: bool = False  # a trolley is held (transport leg) or being released
    abort_reason: str = ""
    given_up: int = 0

    @property
    def done(self) -> bool:
        return self.state in TERMINAL

    def _go(self, t: float, target: State, event: str, detail: str = "") -> State:
        self.events.append(Event(t, self.state, target, event, detail))
        self.state, self.entered_t = target, t
        return target

    def tick(self, t: float) -> State:
        """Check the current state's time limit; aborts when it is exceeded."""
        if self.done:
            return self.state
        limit = self.cfg.timeouts_s.get(self.state.value)
        if limit is not None and t - self.entered_t > limit:
            self.abort_reason = f"timeout: {self.state.value} took more than {limit:.0f} s"
            return self._go(t, State.ABORTED, "timeout", self.abort_reason)
        return self.state

    def abort(self, t: float, reason: str) -> State:
        self.abort_reason = reason
        return self._go(t, State.ABORTED, "abort", reason)

    def handle(self, t: float, event: str, detail: str = "") -> State:
        """Apply ``event`` (reported by the executive at time ``t``); returns the new state."""
        if self.done:
            raise RuntimeError(f"mission already {self.state.value}; got event {event!r}")
        s = self.state
        if event in ("dock_out_of_tolerance", "grasp_refused") and s in (State.DOCK, State.GRASP):
            self.dock_retries += 1
            if self.dock_retries > self.cfg.max_dock_retries:
                return self._give_up(t, event, f"{detail}; {self.cfg.max_dock_retries} retries used".strip("; "))
            return self._go(t, State.BACK_OFF, event, f"retry {self.dock_retries}/{self.cfg.max_dock_retries}: {detail}".rstrip(": "))
        if event in ("target_lost", "nothing_seen") and (s, event) in TABLE:
            self.searches += 1
            if self.searches > self.cfg.max_searches:
                return self._give_up(t, event, "not found again")
        if s == State.SEARCH and event == "nothing_seen":
            self.searches += 1
            if self.searches > self.cfg.max_searches:
                return self._give_up(t, event, "searched without finding a trolley")
            return self._go(t, State.SEARCH, event, detail)
        if event == "target_moved" and (s, event) in TABLE:
            self.replans += 1
            if self.replans > self.cfg.max_replans:
                return self._give_up(t, event, f"target kept moving: {self.cfg.max_replans} replans used")
        if event == "wait_over" and s == State.WAIT and self._waited_for_the_dock_way():
            self.dock_way_waits += 1
            if self.dock_way_waits > self.cfg.max_dock_way_waits:
                return self._give_up(t, event, f"the way to the dock pose still blocked after {self.cfg.max_dock_way_waits} waits")
            return self._go(t, State.PLAN, event, "replan the approach")
        if event == "wait_over" and s == State.WAIT:
            self.waits += 1
            if self.waits > self.cfg.max_replans:
                if not self.carrying:  # the way to this trolley stays blocked: try the next one
                    return self._give_up(t, event, f"path still blocked after {self.cfg.max_replans} replans")
                return self.abort(t, f"path still blocked after {self.cfg.max_replans} replans")
            return self._go(t, State.PLAN, event, "replan the transport leg" if self.carrying else "replan the approach")
        if (s, event) not in TABLE:
            raise ValueError(f"event {event!r} is not expected in state {s.value!r}")
        target = TABLE[(s, event)]
        if event == "held":
            self.carrying = True
            self.replans = self.waits = 0
        if event == "released":
            self.carrying = False
        if event == "trolley_found":
            self._reset_trolley_counters()
        if event == "planned" and self.carrying:
            target = State.TRANSPORT
        return self._go(t, target, event, detail)

    def _waited_for_the_dock_way(self) -> bool:
        """Whether the wait now ending began on the way from staging to dock pose blocked."""
        last = self.events[-1] if self.events else None
        return last is not None and last.event == "path_blocked" and last.source in (State.REFINE, State.DOCK)

    def _reset_trolley_counters(self) -> None:
        """Start every per-trolley budget afresh (a trolley found, or one given up)."""
        self.dock_retries = self.searches = self.replans = self.waits = self.dock_way_waits = 0

    def _give_up(self, t: float, event: str, detail: str) -> State:
        """Leave this trolley: back off if near it, else look for the next one."""
        self.given_up += 1
        self._reset_trolley_counters()
        if self.carrying:
            return self.abort(t, f"lost the held trolley: {detail}")
        return self._go(t, State.OBSERVE, event, f"trolley given up: {detail}")
