"""The mission's tasks, one per state of the state machine, over a shared ``MissionContext``.

``TASKS`` maps each working state to its task; observe and search share one, as do approach
and transport. The state machine (``state_machine.py``) decides which state comes next; a task
only does the state's work and reports what happened.
"""

from __future__ import annotations

from trolleybot.behaviour.state_machine import State
from trolleybot.behaviour.tasks.back_off import BackOff
from trolleybot.behaviour.tasks.context import MissionContext, Outcome, Task, TrolleyOutcome
from trolleybot.behaviour.tasks.dock import Dock
from trolleybot.behaviour.tasks.follow import Follow
from trolleybot.behaviour.tasks.grasp import Grasp
from trolleybot.behaviour.tasks.observe import Observe, ObservePhase
from trolleybot.behaviour.tasks.plan import Plan
from trolleybot.behaviour.tasks.refine import Refine, RefinePhase
from trolleybot.behaviour.tasks.release import Release
from trolleybot.behaviour.tasks.wait import Wait

__all__ = ["MissionContext", "ObservePhase", "Outcome", "RefinePhase", "Task", "TrolleyOutcome", "make_tasks"]


def make_tasks() -> dict[State, Task]:
    """A fresh task per working state (tasks keep their phase and clocks between steps)."""
    observe, follow = Observe(), Follow()
    return {
        State.OBSERVE: observe,
        State.SEARCH: observe,
        State.PLAN: Plan(),
        State.APPROACH: follow,
        State.TRANSPORT: follow,
        State.WAIT: Wait(),
        State.REFINE: Refine(),
        State.DOCK: Dock(),
        State.GRASP: Grasp(),
        State.RELEASE: Release(),
        State.BACK_OFF: BackOff(),
    }
