"""A finished mission as CollectTrolleys' result: the error code says what failed."""

from __future__ import annotations

import pytest

from trolleybot.behaviour.mission_result import (
    CANCELLED,
    FAILED_TO_DOCK,
    FAILED_TO_PLAN,
    NO_TROLLEY_FOUND,
    NONE,
    ROBOT_FAULT,
    TIMEOUT,
    UNKNOWN,
    mission_result,
)
from trolleybot.behaviour.state_machine import State
from trolleybot.behaviour.tasks.context import TrolleyOutcome
from trolleybot.frames import Pose2

DELIVERED = TrolleyOutcome(1, "delivered", slot=Pose2(10.0, 8.0, 0.0))


def test_done_with_what_was_wanted_is_success():
    r = mission_result(State.DONE, "", 1, (DELIVERED,), wanted=1)
    assert (r.error_code, r.error_msg, r.delivered, r.code_name) == (NONE, "", 1, "NONE")
    assert mission_result(State.DONE, "", 1, (DELIVERED,), wanted=None).error_code == NONE


def test_done_short_of_the_goal_says_why_from_the_last_give_up():
    docked_badly = TrolleyOutcome(2, "given_up", "dock 3 cm off; 2 retries used", cause="dock_out_of_tolerance")
    r = mission_result(State.DONE, "", 1, (DELIVERED, docked_badly), wanted=2)
    assert r.error_code == FAILED_TO_DOCK and "track 2 given up: dock 3 cm off" in r.error_msg and r.delivered == 1
    blocked = TrolleyOutcome(3, "given_up", "path still blocked after 3 replans", cause="wait_over")
    assert mission_result(State.DONE, "", 0, (blocked,), wanted=None).error_code == FAILED_TO_PLAN
    odd = TrolleyOutcome(4, "given_up", "?", cause="an_event_of_tomorrow")
    assert mission_result(State.DONE, "", 0, (odd,), wanted=1).error_code == UNKNOWN


def test_done_with_nothing_found_is_no_trolley_found():
    r = mission_result(State.DONE, "", 0, (), wanted=None)
    assert r.error_code == NO_TROLLEY_FOUND and "no other trolley found" in r.error_msg


@pytest.mark.parametrize(
    ("reason", "code"),
    [
        ("cancelled by the operator", CANCELLED),
        ("timeout: dock took more than 60 s", TIMEOUT),
        ("sim time limit 900 s reached", TIMEOUT),
        ("executive failed in plan: ValueError: x", ROBOT_FAULT),
        ("mission node: RuntimeError: y", ROBOT_FAULT),
        ("path still blocked after 3 replans", FAILED_TO_PLAN),
        ("the sky fell", UNKNOWN),
    ],
)
def test_an_aborted_mission_maps_its_reason_to_a_code(reason, code):
    r = mission_result(State.ABORTED, reason, 0, (), wanted=1)
    assert r.error_code == code and r.error_msg == reason


def test_a_mission_still_running_has_no_result():
    with pytest.raises(ValueError, match="has not ended"):
        mission_result(State.DOCK, "", 0, (), wanted=1)
