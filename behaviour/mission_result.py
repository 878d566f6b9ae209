"""A finished mission as an action result: a typed error code and per-trolley outcomes.

The codes are ``trolleybot_interfaces/action/CollectTrolleys``'s (config/ros/interfaces), in the
manner of Nav2's docking actions: 0 for success, 9xx for each way a mission fails. The mission
node fills the action's result from :func:`mission_result`; no ROS here, so it is tested alone.
"""

from __future__ import annotations

from dataclasses import dataclass

from trolleybot.behaviour.state_machine import State
from trolleybot.behaviour.tasks.context import TrolleyOutcome

NONE = 0
NO_TROLLEY_FOUND = 901
FAILED_TO_PLAN = 902
FAILED_TO_DOCK = 903
FAILED_TO_DELIVER = 904
TIMEOUT = 905
CANCELLED = 906
ROBOT_FAULT = 907
UNKNOWN = 999

CODES = {
    "NONE": NONE,
    "NO_TROLLEY_FOUND": NO_TROLLEY_FOUND,
    "FAILED_TO_PLAN": FAILED_TO_PLAN,
    "FAILED_TO_DOCK": FAILED_TO_DOCK,
    "FAILED_TO_DELIVER": FAILED_TO_DELIVER,
    "TIMEOUT": TIMEOUT,
    "CANCELLED": CANCELLED,
    "ROBOT_FAULT": ROBOT_FAULT,
    "UNKNOWN": UNKNOWN,
}

# the event that used up a trolley's last retry -> what failed
_GIVE_UP_CODES = {
    "dock_out_of_tolerance": FAILED_TO_DOCK,
    "grasp_refused": FAILED_TO_DOCK,
    "target_moved": FAILED_TO_DOCK,
    "target_lost": NO_TROLLEY_FOUND,
    "nothing_seen": NO_TROLLEY_FOUND,
    "wait_over": FAILED_TO_PLAN,
}
# words of an abort reason -> what failed, the first that matches
_ABORT_CODES = (
    ("cancel", CANCELLED),
    ("interrupted", CANCELLED),
    ("timeout", TIMEOUT),
    ("time limit", TIMEOUT),
    ("lost the held trolley", FAILED_TO_DELIVER),
    ("corral", FAILED_TO_DELIVER),
    ("path still blocked", FAILED_TO_PLAN),
    ("no path", FAILED_TO_PLAN),
    ("executive failed", ROBOT_FAULT),
    ("mission node", ROBOT_FAULT),
)


@dataclass(frozen=True)
class MissionResult:
    """``error_code`` (one of :data:`CODES`), ``error_msg`` in words (empty on success), the
    trolleys delivered and what became of each trolley the mission went for."""

    error_code: int
    error_msg: str
    delivered: int
    outcomes: tuple[TrolleyOutcome, ...]

    @property
    def code_name(self) -> str:
        return next(name for name, code in CODES.items() if code == self.error_code)


def mission_result(state: State, abort_reason: str, delivered: int, outcomes: tuple[TrolleyOutcome, ...], wanted: int | None) -> MissionResult:
    """The result of a mission that ended in ``state`` (``done`` or ``aborted``).

    ``wanted``: the goal's count (None: every trolley found). A mission that is done succeeds
    when it delivered what was wanted (at least one trolley when every one was); otherwise the
    last trolley given up says what failed, or, with none given up, no trolley was found.
    """
    if state not in (State.DONE, State.ABORTED):
        raise ValueError(f"the mission has not ended: it is in {state.value}")
    if state == State.ABORTED:
        low = abort_reason.lower()
        code = next((c for words, c in _ABORT_CODES if words in low), UNKNOWN)
        return MissionResult(code, abort_reason, delivered, outcomes)
    enough = delivered >= wanted if wanted is not None else delivered >= 1
    if enough:
        return MissionResult(NONE, "", delivered, outcomes)
    given_up = [o for o in outcomes if o.outcome == "given_up"]
    asked = "every trolley found" if wanted is None else f"{wanted} trolley(s)"
    if not given_up:
        return MissionResult(NO_TROLLEY_FOUND, f"{delivered} delivered of {asked}: no other trolley found", delivered, outcomes)
    last = given_up[-1]
    code = _GIVE_UP_CODES.get(last.cause, UNKNOWN)
    return MissionResult(code, f"{delivered} delivered of {asked}; track {last.track_id} given up: {last.reason}", delivered, outcomes)
