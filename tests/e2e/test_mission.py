"""Missions in the twin with the shipped UMCP model in the loop, and the three faults."""

from __future__ import annotations

import dataclasses
import json
import math
import multiprocessing
from concurrent.futures import ProcessPoolExecutor

import pytest

from trolleybot.settings import Pose2Config, TrolleyPlacement, load_scene
from trolleybot.sim.missions.mission import Dropout, Faults, Nudge, PersonInPath, run_mission

pytestmark = [pytest.mark.sim, pytest.mark.slow]

KEYS = ("delivered", "trolleys", "collisions", "sim_time_s", "wall_time_s")


def _scene(start_xy, people=()):
    """One trolley near the corral; the default hall around it."""
    base = load_scene("default")
    return dataclasses.replace(
        base,
        name="one_trolley",
        trolleys=(TrolleyPlacement(Pose2Config((4.0, -1.5), 0.0), "idle", "steel_blue"),),
        people=people,
        robot_start=Pose2Config(start_xy, 0.0),
        demo_route_m=(),
    )


def _mission(*args, **kwargs) -> dict:
    """``run_mission`` in a fresh process, as a suite runs each scenario. OMPL takes its seed only
    before a process's first plan, so a second mission in one process plans on from where the first
    left the random stream: in one pytest worker a test's outcome would hang on the tests run before
    it (the person-in-path mission held alone and ran out of time third in line)."""
    with ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("spawn")) as pool:
        return pool.submit(run_mission, *args, **kwargs).result()


def _within_bars(err: dict) -> None:
    assert abs(err["lateral_m"]) <= 0.02
    assert abs(err["longitudinal_m"]) <= 0.02
    assert abs(err["yaw_deg"]) <= 1.0


def _events(report) -> list[str]:
    return [e["event"] for e in report["events"]]


def test_one_trolley_mission_delivers_with_the_shipped_model(tmp_path):
    report = _mission(tmp_path, _scene((1.0, -1.0)), seed=0, max_sim_s=200, progress=False)
    assert report["outcome"] == "done", report["abort_reason"]
    assert report["delivered"] == 1
    assert report["collisions"] == []
    _within_bars(report["trolleys"][0]["dock_error"])
    assert report["perception"]["network_frames"] > 50  # the model really ran
    ex = report["executive"]
    assert ex["steps"] == pytest.approx(report["sim_time_s"] * 20, abs=30)
    assert 0 < ex["step_ms_median"] <= ex["step_ms_p95"] <= ex["step_ms_max"] and ex["frame_step_ms_median"] > 0
    on_disk = json.loads((tmp_path / "mission.json").read_text())
    assert all(k in on_disk for k in KEYS)
    assert set(on_disk["trolleys"][0]["dock_error"]) == {"lateral_m", "longitudinal_m", "yaw_deg"}
    assert (tmp_path / "trajectory.png").stat().st_size > 10_000
    assert on_disk["snapshots"] and (tmp_path / on_disk["snapshots"][0]).exists()
    assert _events(report)[-1] == "none_left"
    _check_bag(tmp_path / "bag", report)


def _check_bag(path, report) -> None:
    """The bag opens as rosbag2 / MCAP and holds every topic, odometry at the control rate."""
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_typestore

    ts = get_typestore(Stores.ROS2_JAZZY)
    assert len(list(path.glob("*.mcap"))) == 1
    assert "storage_identifier: mcap" in (path / "metadata.yaml").read_text()
    with Reader(path) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
        assert set(counts) >= {"/odom", "/cmd_vel", "/camera/color/image_raw/compressed", "/trolleybot/trolleys", "/trolleybot/mission/event"}
        assert counts["/odom"] == pytest.approx(report["sim_time_s"] * 20, abs=30)
        assert counts["/trolleybot/mission/event"] == len(report["events"])
        assert counts["/camera/color/image_raw/compressed"] > 10
        odom = [c for c in reader.connections if c.topic == "/odom"]
        _, stamp, raw = next(reader.messages(connections=odom))
        msg = ts.deserialize_cdr(raw, "nav_msgs/msg/Odometry")
        assert msg.header.frame_id == "odom" and msg.child_frame_id == "base_link"


def test_a_trolley_nudged_during_the_approach_and_a_second_s_dropout_after_are_ridden_out(tmp_path):
    # one mission for two faults (each a mission of its own cost the CI ~3 min): the trolley is
    # pushed 1.5 s into the approach, and the camera gives nothing for a second at 15 s, on the
    # approach planned again for where the trolley went
    faults = Faults(nudge=Nudge(after_s=1.5, dx_m=0.3, dy_m=0.5, dyaw_deg=25.0), dropouts=(Dropout(start_s=15.0, duration_s=1.0),))
    report = _mission(tmp_path, _scene((-2.0, -1.0)), seed=2, max_sim_s=150, faults=faults, progress=False, stop_event="held")
    assert report["faults"][0]["fault"] == "nudge"
    assert report["perception"]["frames_dropped_by_fault"] == 10
    assert [e["to"] for e in report["events"] if e["t"] <= 15.0][-1] == "approach", report["events"]  # the dropout falls on the approach
    events = _events(report)
    assert "target_moved" in events
    assert report["outcome"] == "stopped" and "held" in events
    assert report["collisions"] == []
    err = report["trolleys"][0]["dock_error"]
    _within_bars(err)
    moved = report["trolleys"][0]["final_pose"]
    assert math.hypot(moved["x_m"] - 4.3, moved["y_m"] - (-1.0)) < 0.05  # docked where it went


def test_a_person_stepping_into_the_path_stops_the_robot_until_the_way_is_clear(tmp_path):
    base = load_scene("default")
    bystander = dataclasses.replace(base.people[0], waypoints_m=((-6.0, 5.0),), speed_m_s=0.0)
    faults = Faults(person=PersonInPath(index=0, after_s=2.0, ahead_m=1.3, hold_s=5.0))
    report = _mission(tmp_path, _scene((-2.0, -1.0), people=(bystander,)), seed=3, max_sim_s=150, faults=faults, progress=False, stop_event="held")
    events = _events(report)
    assert "path_blocked" in events and "wait_over" in events and "held" in events, report["events"]
    assert events.index("path_blocked") < events.index("held")
    assert report["collisions"] == []
    _within_bars(report["trolleys"][0]["dock_error"])
