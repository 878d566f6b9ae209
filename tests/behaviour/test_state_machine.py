"""The mission's transition logic, every recovery path, without the twin."""

import itertools

import pytest

from trolleybot.behaviour.state_machine import MachineConfig, MissionMachine, State

HAPPY = [
    ("trolley_found", State.PLAN),
    ("planned", State.APPROACH),
    ("arrived", State.REFINE),
    ("refined", State.DOCK),
    ("docked", State.GRASP),
    ("held", State.PLAN),
    ("planned", State.TRANSPORT),
    ("arrived", State.RELEASE),
    ("released", State.BACK_OFF),
    ("backed_off_empty", State.OBSERVE),
]


def _run(m: MissionMachine, events, t0: float = 0.0) -> float:
    t = t0
    for event, want in events:
        t += 1.0
        assert m.handle(t, event) == want, (event, m.state)
    return t


def test_one_trolley_happy_path_then_done_and_every_transition_is_logged():
    m = MissionMachine()
    t = _run(m, HAPPY)
    assert m.handle(t + 1, "none_left") == State.DONE and m.done
    assert [e.event for e in m.events] == [e for e, _ in HAPPY] + ["none_left"]
    assert all(b.t >= a.t for a, b in itertools.pairwise(m.events))
    assert m.events[0].as_dict() == {"t": 1.0, "from": "observe", "to": "plan", "event": "trolley_found", "detail": ""}


def test_transport_replans_go_back_to_transport_not_approach():
    m = MissionMachine()
    _run(m, HAPPY[:7])
    assert m.state == State.TRANSPORT
    assert m.handle(10, "path_blocked") == State.WAIT
    assert m.handle(12, "wait_over") == State.PLAN
    assert m.handle(13, "planned") == State.TRANSPORT


def test_target_lost_searches_and_re_observes():
    m = MissionMachine()
    _run(m, HAPPY[:2])
    assert m.handle(5, "target_lost") == State.SEARCH
    assert m.handle(6, "nothing_seen") == State.SEARCH
    assert m.handle(7, "trolley_found") == State.PLAN


def test_a_trolley_that_stays_lost_is_given_up():
    m = MissionMachine(MachineConfig(max_searches=2))
    _run(m, HAPPY[:2])
    m.handle(5, "target_lost")
    m.handle(6, "nothing_seen")
    assert m.handle(7, "nothing_seen") == State.OBSERVE
    assert m.given_up == 1 and "given up" in m.events[-1].detail


def test_an_approach_that_stays_blocked_gives_the_trolley_up():
    m = MissionMachine(MachineConfig(max_replans=2))
    _run(m, HAPPY[:2])
    for k in range(2):
        assert m.handle(10 + k, "path_blocked") == State.WAIT
        assert m.handle(10.5 + k, "wait_over") == State.PLAN
        assert m.handle(10.7 + k, "planned") == State.APPROACH
    m.handle(20, "path_blocked")
    assert m.handle(21, "wait_over") == State.OBSERVE
    assert m.given_up == 1 and "path still blocked after 2 replans" in m.events[-1].detail


def test_waits_for_the_way_to_the_dock_are_counted_apart_from_the_approach_s_replans():
    """A walker crossing the approach used up its replans; a person standing on the way from
    staging to dock pose is a trouble of its own, with its own budget."""
    m = MissionMachine(MachineConfig(max_replans=1, max_dock_way_waits=2))
    t = _run(m, HAPPY[:2])
    m.handle(t + 1, "path_blocked")
    assert m.handle(t + 2, "wait_over") == State.PLAN and m.waits == 1  # the approach's one wait
    t = _run(m, [("planned", State.APPROACH), ("arrived", State.REFINE)], t + 2)
    for k, blocked_in in enumerate((State.REFINE, State.DOCK)):
        if blocked_in == State.DOCK:
            t = _run(m, [("refined", State.DOCK)], t)
        assert m.handle(t + 1, "path_blocked") == State.WAIT
        assert m.handle(t + 2, "wait_over") == State.PLAN and m.dock_way_waits == k + 1 and m.waits == 1
        t = _run(m, [("planned", State.APPROACH), ("arrived", State.REFINE)], t + 2)
    m.handle(t + 1, "path_blocked")
    assert m.handle(t + 2, "wait_over") == State.OBSERVE
    assert m.given_up == 1 and "the way to the dock pose still blocked after 2 waits" in m.events[-1].detail
    assert m.handle(t + 3, "trolley_found") == State.PLAN and m.dock_way_waits == 0 == m.waits


def test_a_transport_that_stays_blocked_aborts():
    m = MissionMachine(MachineConfig(max_replans=1))
    _run(m, HAPPY[:7])
    m.handle(10, "path_blocked")
    assert m.handle(11, "wait_over") == State.PLAN
    m.handle(12, "planned")
    m.handle(13, "path_blocked")
    assert m.handle(14, "wait_over") == State.ABORTED
    assert "blocked" in m.abort_reason


def test_a_blocked_view_searches_from_aside_before_none_left():
    m = MissionMachine()
    assert m.handle(1, "view_blocked") == State.SEARCH
    assert m.handle(2, "view_blocked") == State.SEARCH
    assert m.searches == 0  # looking aside is not a search for a lost target
    assert m.handle(3, "none_left") == State.DONE
    m = MissionMachine()
    m.handle(1, "view_blocked")
    assert m.handle(2, "trolley_found") == State.PLAN


def test_no_path_waits_before_replanning():
    m = MissionMachine()
    _run(m, HAPPY[:1])
    assert m.handle(3, "no_path") == State.WAIT
    assert m.handle(5, "wait_over") == State.PLAN


@pytest.mark.parametrize("failure, state_before", [("dock_out_of_tolerance", State.DOCK), ("grasp_refused", State.GRASP)])
def test_dock_failures_back_off_and_retry_then_give_up(failure, state_before):
    m = MissionMachine(MachineConfig(max_dock_retries=2))
    upto = HAPPY[:4] if state_before == State.DOCK else HAPPY[:5]
    t = _run(m, upto)
    for _ in range(2):
        assert m.handle(t + 1, failure) == State.BACK_OFF
        assert m.handle(t + 2, "backed_off_retry") == State.REFINE
        assert m.handle(t + 3, "refined") == State.DOCK
        if state_before == State.GRASP:
            assert m.handle(t + 4, "docked") == State.GRASP
        t += 5
    assert m.handle(t + 1, failure) == State.OBSERVE  # third failure: the trolley is given up
    assert m.given_up == 1


def test_a_state_that_takes_too_long_aborts_with_the_reason():
    m = MissionMachine(MachineConfig(timeouts_s={"observe": 5.0}))
    assert m.tick(4.0) == State.OBSERVE
    assert m.tick(5.5) == State.ABORTED
    assert "observe" in m.abort_reason and m.events[-1].event == "timeout"


def test_unexpected_events_are_errors_and_a_finished_mission_takes_none():
    m = MissionMachine()
    with pytest.raises(ValueError, match="not expected in state 'observe'"):
        m.handle(1, "docked")
    m.handle(2, "none_left")
    with pytest.raises(RuntimeError, match="already done"):
        m.handle(3, "trolley_found")


def test_losing_the_held_trolley_aborts():
    m = MissionMachine(MachineConfig(max_dock_retries=0))
    _run(m, HAPPY[:6])
    m.carrying = True
    m.state = State.GRASP  # a grasp that slips while leaving
    assert m.handle(20, "grasp_refused") == State.ABORTED
    assert "held trolley" in m.abort_reason


@pytest.mark.parametrize("state_events", [HAPPY[:2], HAPPY[:3]])
def test_target_moved_replans_then_gives_the_trolley_up(state_events):
    # approach: the estimate moved; refine: no rear panel seen from the staging pose
    m = MissionMachine(MachineConfig(max_replans=2))
    t = _run(m, state_events)
    before = m.state
    for k in range(2):
        assert m.handle(t + 1 + 3 * k, "target_moved") == State.PLAN
        m.handle(t + 2 + 3 * k, "planned")
        if before == State.REFINE:
            m.handle(t + 3 + 3 * k, "arrived")
    assert m.handle(t + 10, "target_moved") == State.OBSERVE
    assert m.given_up == 1 and "kept moving" in m.events[-1].detail


def test_waits_for_a_blocked_path_leave_the_target_s_moves_their_own_budget():
    """People milling about a standing trolley block the way to its staging pose again and again
    (occlusion/crowd_of_three_yaw300 under ``ideal``: five waits, then refine's first view of the
    trolley moved it, and the sixth count gave the trolley up); the moves keep their budget, and
    each kind still gives the trolley up at its own limit."""
    m = MissionMachine(MachineConfig(max_replans=2))
    t = _run(m, HAPPY[:2])  # approaching
    for k in range(2):
        assert m.handle(t + 1 + 3 * k, "path_blocked") == State.WAIT
        assert m.handle(t + 2 + 3 * k, "wait_over") == State.PLAN
        assert m.handle(t + 3 + 3 * k, "planned") == State.APPROACH
    assert (m.waits, m.replans) == (2, 0)
    t = _run(m, [("arrived", State.REFINE)], t + 10)
    for k in range(2):
        assert m.handle(t + 1 + 3 * k, "target_moved") == State.PLAN
        m.handle(t + 2 + 3 * k, "planned")
        m.handle(t + 3 + 3 * k, "arrived")
    assert (m.waits, m.replans) == (2, 2) and m.given_up == 0
    assert m.handle(t + 10, "target_moved") == State.OBSERVE
    assert m.given_up == 1 and "kept moving" in m.events[-1].detail
    assert (m.waits, m.replans) == (0, 0)


def test_an_estimate_that_turned_replans_without_counting():
    m = MissionMachine(MachineConfig(max_replans=1))
    t = _run(m, HAPPY[:2])  # approaching
    for k in range(4):
        assert m.handle(t + 1 + 2 * k, "estimate_turned") == State.PLAN
        assert m.handle(t + 2 + 2 * k, "planned") == State.APPROACH
    assert m.replans == 0 and m.given_up == 0
    assert m.handle(t + 10, "target_moved") == State.PLAN and m.handle(t + 11, "planned") == State.APPROACH
    assert m.handle(t + 12, "target_moved") == State.OBSERVE  # the trolley itself moved: counted
