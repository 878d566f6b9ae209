"""Scenario suites: loading and expansion, bad files, the report's figures, resuming."""

from __future__ import annotations

import dataclasses
import json
import math
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from trolleybot.cli import main
from trolleybot.config import ConfigError
from trolleybot.frames import Pose2
from trolleybot.planning.poses import corral_slots, slot_holding
from trolleybot.settings import load_planning, load_scene, load_trolley
from trolleybot.sim.suites.provenance import ProvenanceMismatch, current, scenario_hash
from trolleybot.sim.suites.report import reason_key, summarise, wilson_interval, write_report
from trolleybot.sim.suites.runner import RESULT, _reason, load_results, repeated, result_from_report, result_problem, run_suite, select
from trolleybot.sim.suites.scenarios import expand, keypoints_in_view, load_suite, scenario_seed, suite_names

SUITES = ["clutter", "faults", "occlusion", "paper_grid"]


def test_the_four_suites_are_shipped():
    assert suite_names() == SUITES


@pytest.mark.parametrize("name", SUITES)
def test_every_suite_expands_to_unique_scenarios_inside_its_hall(name):
    suite = load_suite(name)
    scenarios = expand(suite)
    assert len(scenarios) >= 16
    assert len({s.name for s in scenarios}) == len(scenarios)
    hx, hy = (v / 2 for v in suite.scene.hall.size_m)
    for sc in scenarios:
        assert sc.suite == name and sc.max_sim_s == suite.max_sim_s
        for t in sc.scene.trolleys:
            assert abs(t.pose.xy_m[0]) < hx and abs(t.pose.xy_m[1]) < hy
    assert set(suite.ci) <= {s.name for s in scenarios}


def test_ci_runs_at_most_12_scenarios_over_all_suites():
    assert 1 <= sum(len(load_suite(n).ci) for n in SUITES) <= 12


def test_paper_grid_runs_every_placement_of_its_grid():
    suite = load_suite("paper_grid")
    scenarios = expand(suite)
    g = suite.grid
    assert len(scenarios) == len(g.directions_deg) * len(g.distances_m) * len(g.trolley_yaws_deg) == 420
    assert {sc.grid for sc in scenarios} == {(d, r, y) for d in g.directions_deg for r in g.distances_m for y in g.trolley_yaws_deg}
    for sc in scenarios:
        t = sc.scene.trolleys[0].pose
        assert math.isclose(t.yaw_deg, sc.grid[2])
    # every direction is there, out of view at the start included
    assert {sc.grid[0] for sc in scenarios} == set(g.directions_deg)
    assert suite.bars.as_dict() == {"success_rate": 0.98, "lateral_m_p95": 0.02, "longitudinal_m_p95": 0.02, "yaw_deg_p95": 1.0}


def test_grid_in_view_filter_keeps_placements_in_view_and_keeps_their_variants():
    suite = load_suite("paper_grid")
    every = {sc.name: sc for sc in expand(suite)}
    filtered = dataclasses.replace(suite, grid=dataclasses.replace(suite.grid, in_view_only=True))
    kept = expand(filtered)
    g = suite.grid
    start = Pose2(g.robot_start.xy_m[0], g.robot_start.xy_m[1], g.robot_start.yaw)
    assert 0 < len(kept) < len(every)
    for sc in kept:
        t = sc.scene.trolleys[0].pose
        assert keypoints_in_view(start, Pose2(t.xy_m[0], t.xy_m[1], t.yaw)) >= 4
        # a placement is the same scene (variant included) whether or not the filter runs
        assert sc.scene.trolleys[0].variant == every[sc.name].scene.trolleys[0].variant
    # straight ahead every distance and yaw is in view; at 90 deg none is
    assert len([s for s in kept if s.grid[0] == 0.0]) == len(g.distances_m) * len(g.trolley_yaws_deg)
    assert not [s for s in kept if s.grid[0] == 90.0]
    assert len({sc.scene.trolleys[0].variant for sc in every.values()}) == len(g.variants)


def test_keypoints_in_view_ahead_behind_and_beside():
    robot = Pose2(0.0, 0.0, 0.0)
    assert keypoints_in_view(robot, Pose2(5.0, 0.0, 0.3)) == 6
    assert keypoints_in_view(robot, Pose2(-5.0, 0.0, 0.0)) == 0
    assert keypoints_in_view(robot, Pose2(0.0, 5.0, 0.0)) == 0


def test_every_run_of_every_suite_draws_a_seed_of_its_own_the_same_on_every_machine():
    from trolleybot.sim.twin.realism import load_realism, mount_error

    runs = [sc for name in suite_names() for sc in expand(load_suite(name))]
    assert len({sc.seed for sc in runs}) == len(runs)
    assert scenario_seed("faults", "odometry_drift_left_yaw120") == 1475589622  # crc32, not Python's salted hash()
    # so each run has its own camera mounting error, not one shared by the whole suite
    mount = load_realism("d435i").mount_error
    offsets = [mount_error(mount, sc.seed)[:3, 3] for sc in runs[:20]]
    assert len({tuple(np.round(o, 6)) for o in offsets}) == 20


def test_listed_scenarios_repeat_over_target_yaws_and_seeds():
    occ = expand(load_suite("occlusion"))
    walking = [s for s in occ if s.name.startswith("walking_across_")]
    assert [s.scene.trolleys[0].pose.yaw_deg for s in walking] == [0, 60, 120, 180, 240, 300]
    clutter = expand(load_suite("clutter"))
    pair = [s for s in clutter if s.name.startswith("pair_side_by_side_s")]
    assert [s.seed for s in pair] == [scenario_seed("clutter", "pair_side_by_side_s0"), scenario_seed("clutter", "pair_side_by_side_s1")]
    faults = {s.name: s for s in expand(load_suite("faults"))}
    assert faults["odometry_drift_right_yaw000"].faults.odometry_scale == (1.0, 1.02)
    assert faults["nudged_trolley_yaw120"].faults.nudge.dyaw_deg == 25.0


def _write_suite(tmp_path: Path, body: str) -> Path:
    head = (
        "name: bad\ndescription: a test suite\nmax_sim_s: 60.0\n"
        "scene:\n  hall: {size_m: [10.0, 8.0], wall_height_m: 3.0, wall_thickness_m: 0.3, floor_rgba: [0.7, 0.7, 0.7, 1], wall_rgba: [0.9, 0.9, 0.9, 1], floor_tile_m: 0.6}\n"
        "  corral: {pose: {xy_m: [3.0, -3.0], yaw_deg: 0.0}, depth_m: 1.5, width_m: 1.5, rail_height_m: 0.9}\n"
    )
    p = tmp_path / "suite.yaml"
    p.write_text(head + body)
    return p


SCENARIO = "  - name: one\n    robot_start: {xy_m: [-3.0, 0.0], yaw_deg: 0.0}\n    trolleys: [{pose: {xy_m: [XY], yaw_deg: 0.0}, state: idle, variant: steel_blue}]\n"


def test_bad_suite_files_name_what_is_wrong(tmp_path):
    with pytest.raises(ConfigError, match="scenarios.*unknown key"):
        load_suite(_write_suite(tmp_path, "scenarios:\n" + SCENARIO.replace("XY", "1.0, 0.0") + "    speed: 3\n"))
    with pytest.raises(ConfigError, match="outside the hall"):
        expand(load_suite(_write_suite(tmp_path, "scenarios:\n" + SCENARIO.replace("XY", "40.0, 0.0"))))
    with pytest.raises(ConfigError, match="repeat"):
        expand(load_suite(_write_suite(tmp_path, "scenarios:\n" + SCENARIO.replace("XY", "1.0, 0.0") * 2)))
    with pytest.raises(ConfigError, match="ci names scenarios that do not exist"):
        expand(load_suite(_write_suite(tmp_path, "ci: [two]\nscenarios:\n" + SCENARIO.replace("XY", "1.0, 0.0"))))
    with pytest.raises(ConfigError, match="a grid or scenarios"):
        load_suite(_write_suite(tmp_path, ""))
    with pytest.raises(ConfigError, match="no such suite"):
        load_suite("no_such_suite")
    with pytest.raises(ConfigError, match="out of range"):
        load_suite(_write_suite(tmp_path, "bars: {success_rate: 1.5}\nscenarios:\n" + SCENARIO.replace("XY", "1.0, 0.0")))


def _result(name: str, success: bool, err=None, reason: str = "", ttd: float | None = 20.0) -> dict:
    e = None if err is None else {"lateral_m": err[0], "longitudinal_m": err[1], "yaw_deg": err[2]}
    return {
        "suite": "s",
        "name": name,
        "seed": 0,
        "grid": None,
        "success": success,
        "reason": reason,
        "trolley": 0,
        "dock_error": e,
        "dock_attempts": 1,
        "time_to_dock_s": ttd if success else None,
        "collisions": [],
        "sim_time_s": 40.0,
        "wall_time_s": 30.0,
        "frame_ms_median": 20.0,
        "executive_step_ms_p95": {"a": 3.0, "b": 5.0, "c": 4.0}.get(name),  # runs without the figure count out
        "executive_step_ms_max": {"a": 40.0, "b": 90.0, "c": 30.0}.get(name),
    }


def test_summary_figures_against_hand_computed_values():
    results = [
        _result("a", True, (0.01, 0.0, 0.2)),
        _result("b", True, (-0.02, 0.004, -0.8)),
        _result("c", True, (0.005, -0.01, 0.1)),
        _result("d", True, (0.0, 0.002, 0.0)),
        _result("e", False, reason="collision with a person: at t=3.2 s"),
        _result("f", False, reason="collision with a person: at t=9.0 s"),
    ]
    s = summarise("s", results, {"success_rate": 0.6, "lateral_m_p95": 0.02, "yaw_deg_p95": 0.5})
    assert s["runs"] == 6 and s["successes"] == 4 and math.isclose(s["success_rate"], 4 / 6)
    # |lateral| sorted 0, 0.005, 0.01, 0.02: the 95th percentile sits 0.85 of the way from 0.01 to 0.02
    assert math.isclose(s["lateral_m_p95"], 0.0185)
    assert math.isclose(s["lateral_m"]["mean"], 0.035 / 4) and math.isclose(s["lateral_m"]["max"], 0.02)
    assert math.isclose(s["yaw_deg_p95"], 0.2 + 0.85 * 0.6)
    assert s["failures_by_reason"] == {"collision with a person": 2}
    assert [f["name"] for f in s["failures"]] == ["e", "f"] and s["unexplained_failures"] == 0
    assert s["bars"] == {"success_rate": True, "lateral_m_p95": True, "yaw_deg_p95": False}
    assert s["executive_step_ms"] == {"p95_median_over_runs": 4.0, "p95_max_over_runs": 5.0, "max": 90.0}


def _mission_report(held: bool | None) -> dict:
    err = {"lateral_m": 0.001, "longitudinal_m": 0.002, "yaw_deg": 0.1}
    trolley = {"index": 0, "dock_error": err, "dock_attempts": 1, "time_to_dock_s": 30.0, "held": held}
    return {"outcome": "stopped", "collisions": [], "abort_reason": "", "events": [], "trolleys": [trolley], "sim_time_s": 50.0, "wall_time_s": 40.0, "perception": {"frame_ms_median": 20.0}}


def test_a_run_succeeds_only_when_the_gripper_holds_the_trolley_it_docked_to():
    sc = select(expand(load_suite("paper_grid")), limit=1)[0]
    assert result_from_report(sc, _mission_report(True))["success"]
    r = result_from_report(sc, _mission_report(False))  # the robot said held; the gripper holds another one
    assert not r["success"] and r["reason"] == "the gripper holds another trolley than the one docked to (trolley 0)"
    assert not result_from_report(sc, _mission_report(None))["success"]


def test_a_trolley_counts_as_delivered_only_standing_in_a_corral_slot():
    scene, trolley, planning = load_scene("default"), load_trolley(), load_planning()
    slots = corral_slots(scene, trolley, planning)
    assert [slot_holding(s, scene, trolley, planning) for s in slots] == list(range(len(slots)))
    first = slots[0]
    askew = first.compose(Pose2(0.0, 0.0, math.radians(4.0)))
    assert slot_holding(askew, scene, trolley, planning) == 0  # askew but inside: still collected
    c = scene.corral
    corral = Pose2(c.pose.xy_m[0], c.pose.xy_m[1], c.pose.yaw)
    outside = corral.compose(Pose2(-1.0, 0.0, 0.0))  # released in front of the corral's opening
    assert slot_holding(outside, scene, trolley, planning) is None
    across_the_rail = corral.compose(Pose2(corral.inverse().compose(first).x, c.width_m / 2, 0.0))  # on the side rail: half outside
    assert slot_holding(across_the_rail, scene, trolley, planning) is None


def test_repeats_run_each_scenario_with_other_seeds_and_the_report_gives_an_interval_and_a_spread():
    base = select(expand(load_suite("paper_grid")), limit=2)
    reps = repeated(base, 3)
    assert [s.name for s in reps] == [base[0].name, f"{base[0].name}_r1", f"{base[0].name}_r2", base[1].name, f"{base[1].name}_r1", f"{base[1].name}_r2"]
    assert [s.seed for s in reps[:3]] == [base[0].seed, base[0].seed + 1000, base[0].seed + 2000] and reps[1].scene == base[0].scene
    assert repeated(base, 1) == base
    with pytest.raises(ValueError, match="repeats"):
        repeated(base, 0)
    results = [{**_result(s.name, True, (0.001 * k, 0.002, 0.1 * k)), "repeat_of": s.repeat_of} for k, s in enumerate(reps)]
    results[-1] = {**_result(reps[-1].name, False, reason="no trolley found"), "repeat_of": reps[-1].repeat_of}
    s = summarise("paper_grid", results)
    lo, hi = s["success_rate_ci95"]
    assert s["success_rate"] == 5 / 6 and lo < 5 / 6 < hi and lo >= 0.0 and hi <= 1.0
    assert s["repeat_spread"]["scenarios_repeated"] == 2
    assert s["repeat_spread"]["yaw_deg_sd_median"] > 0
    assert wilson_interval(10, 10)[1] == pytest.approx(1.0) and wilson_interval(10, 10)[0] < 1.0 and wilson_interval(0, 0) is None


def test_failure_reasons_from_mission_reports():
    base = {"collisions": [], "abort_reason": "", "events": [], "outcome": "done"}
    assert _reason({**base, "collisions": [{"t": 4.31, "kind": "obstacle"}], "abort_reason": "x"}) == "collision with an obstacle: at t=4.3 s"
    touched = {"t": 4.31, "kind": "trolley", "links": ["reach_arm", "trolley_base"]}
    assert _reason({**base, "collisions": [touched], "abort_reason": "x"}) == "collision with a trolley: at t=4.3 s, our reach_arm on its trolley_base"
    assert _reason({**base, "abort_reason": "sim time limit 150 s reached"}) == "sim time limit 150 s reached"
    gave_up = {**base, "events": [{"event": "trolley_found", "detail": "track 1"}, {"event": "dock_out_of_tolerance", "detail": "trolley given up: +9.0 mm along; 2 retries used"}]}
    assert _reason(gave_up) == "trolley given up after dock_out_of_tolerance: +9.0 mm along; 2 retries used"
    timed_out = {**gave_up, "abort_reason": "sim time limit 150 s reached"}
    assert _reason(timed_out) == "sim time limit 150 s reached; before it, trolley given up after dock_out_of_tolerance: +9.0 mm along; 2 retries used"
    assert _reason(base) == "no trolley found"
    assert reason_key("sim time limit 150 s reached") == "sim time limit # s reached"


def test_the_report_files_and_keys(tmp_path):
    results = [_result("a", True, (0.01, 0.0, 0.2)), _result("b", False, reason="no trolley found")]
    results[0]["grid"] = [0.0, 3.0, 0.0]
    r = write_report(tmp_path, "s", "a suite", results)
    for key in ("success_rate", "lateral_m_p95", "longitudinal_m_p95", "yaw_deg_p95", "runs", "failures"):
        assert key in r
    on_disk = json.loads((tmp_path / "suite.json").read_text())
    assert on_disk["runs"] == 2 and on_disk["failures"] == [{"name": "b", "reason": "no trolley found"}]
    md = (tmp_path / "suite.md").read_text()
    assert "| b | no trolley found |" in md and "1 / 2 runs succeeded" in md
    assert (tmp_path / "suite.png").stat().st_size > 10_000


def _on_disk(tmp_path, sc, provenance: dict) -> None:
    d = tmp_path / "runs" / sc.name
    d.mkdir(parents=True, exist_ok=True)
    (d / RESULT).write_text(json.dumps({**_result(sc.name, True, (0.001, 0.002, 0.1)), "provenance": provenance, "scenario_sha256": scenario_hash(sc)}))


def test_a_suite_resumes_from_the_results_on_disk(tmp_path):
    scenarios = select(expand(load_suite("paper_grid")), limit=3)
    for sc in scenarios[:2]:
        _on_disk(tmp_path, sc, current().as_dict())
    (tmp_path / "runs" / scenarios[2].name).mkdir()
    (tmp_path / "runs" / scenarios[2].name / RESULT).write_text("{not json")  # a run cut short while writing
    assert set(load_results(tmp_path, scenarios)) == {scenarios[0].name, scenarios[1].name}
    # everything selected is done: nothing is run again, and the report is rebuilt from disk
    results = run_suite(scenarios[:2], tmp_path, workers=2, progress=False)
    assert list(results) == [s.name for s in scenarios[:2]]
    code = main(["scenarios", "run", "paper_grid", "--only", scenarios[0].name, scenarios[1].name, "--out", str(tmp_path)])
    assert code == 0
    assert json.loads((tmp_path / "suite.json").read_text())["successes"] == 2
    assert json.loads((tmp_path / "suite.json").read_text())["provenance"]["code_sha256"] == current().code_sha256


@pytest.mark.parametrize(
    "bad",
    ['{"name": "x"}', "[1, 2]", '{"success": "yes"}', "\udcff", '{"not": "a result"}'],
    ids=["fields-missing", "a-list", "wrong-type", "not-utf8", "other-keys"],
)
def test_a_result_file_that_is_not_a_result_is_redone_with_a_warning(tmp_path, bad, capsys):
    scenarios = select(expand(load_suite("paper_grid")), limit=2)
    _on_disk(tmp_path, scenarios[0], current().as_dict())
    d = tmp_path / "runs" / scenarios[1].name
    d.mkdir(parents=True)
    (d / RESULT).write_bytes(bad.encode("utf-8", "surrogateescape"))
    done = load_results(tmp_path, scenarios, current())
    assert set(done) == {scenarios[0].name}
    assert "runs again" in capsys.readouterr().err
    good = json.loads((tmp_path / "runs" / scenarios[0].name / RESULT).read_text())
    assert result_problem(good, scenarios[0].name) == ""
    assert "result of" in result_problem(good, "another")
    assert "dock_error" in result_problem({**good, "dock_error": {"lateral_m": 0.0}}, scenarios[0].name)


@pytest.mark.parametrize("changed", ["config_sha256", "code_sha256", "model_sha256", "scenario", "none recorded"])
def test_a_resume_across_changed_code_config_model_or_scenario_refuses(tmp_path, changed, capsys):
    scenarios = select(expand(load_suite("paper_grid")), limit=1)
    prov = current().as_dict()
    if changed in prov:
        prov[changed] = "0" * 64
    _on_disk(tmp_path, scenarios[0], prov)
    path = tmp_path / "runs" / scenarios[0].name / RESULT
    if changed == "scenario":
        path.write_text(json.dumps({**json.loads(path.read_text()), "scenario_sha256": "0" * 64}))
    if changed == "none recorded":
        path.write_text(json.dumps(_result(scenarios[0].name, True, (0.001, 0.002, 0.1))))
    with pytest.raises(ProvenanceMismatch, match="--fresh"):
        run_suite(scenarios, tmp_path, workers=1, progress=False)
    assert main(["scenarios", "run", "paper_grid", "--only", scenarios[0].name, "--out", str(tmp_path)]) == 2
    assert "--fresh" in capsys.readouterr().err
    assert path.is_file()  # nothing discarded without --fresh


def test_a_worker_with_other_code_runs_nothing_and_the_suite_stops_naming_it(tmp_path, monkeypatch, capsys):
    from trolleybot.sim.suites import runner
    from trolleybot.sim.suites.provenance import WorkerMismatch

    scenarios = select(expand(load_suite("paper_grid")), limit=1)
    prov = current().as_dict()
    # what the worker does with a command's provenance that is not its own code
    out = runner.run_scenario(scenarios[0], provenance={**prov, "code_sha256": "0" * 64})
    assert set(out) == {"mismatch"} and "runs other trolleybot code than the command" in out["mismatch"]
    assert runner.run_scenario(scenarios[0], provenance={**prov, "config_sha256": "1" * 64})["mismatch"].count("configs") == 1
    # configs edited on disk after the worker loaded its code (a mission reads them per scenario): refused too
    runner._loaded_code_digest()
    monkeypatch.setattr(runner, "config_digest", lambda: "2" * 64)
    assert "other trolleybot configs" in runner.run_scenario(scenarios[0], provenance=prov)["mismatch"]
    monkeypatch.undo()
    # a suite whose command started with other code than its (spawned) worker has: it stops at once
    other = dataclasses.replace(current(), code_sha256="0" * 64)
    monkeypatch.setattr(runner, "current", lambda *a, **k: other)
    with pytest.raises(WorkerMismatch, match="install the command's checkout on every worker"):
        run_suite(scenarios, tmp_path, workers=1, progress=False)
    assert not (tmp_path / "runs" / scenarios[0].name / RESULT).exists()  # nothing ran, nothing stored


_POOL_THEN_WAIT = """
import multiprocessing, os, time
from concurrent.futures import ProcessPoolExecutor
from trolleybot.sim.suites.backends import _exit_with_parent

if __name__ == "__main__":
    pool = ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn"), initializer=_exit_with_parent, initargs=(os.getpid(), 0.1))
    print(pool.submit(os.getpid).result(), flush=True)
    pool.submit(time.sleep, 120)  # a scenario still running
    time.sleep(120)
"""


def _running(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except FileNotFoundError:
        return False
    return state != "Z"


@pytest.mark.skipif(not Path("/proc").is_dir(), reason="reads process states from /proc")
def test_a_worker_ends_when_the_suite_process_is_killed(tmp_path):
    script = tmp_path / "pool.py"
    script.write_text(_POOL_THEN_WAIT)
    suite = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True)
    try:
        worker = int(suite.stdout.readline())
        assert _running(worker)
        suite.kill()  # as SIGKILL or an unhandled SIGTERM would: no pool shutdown runs
        suite.wait(10)
        deadline = time.monotonic() + 10
        while _running(worker) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not _running(worker)
    finally:
        suite.kill()


def test_selection_by_name_and_ci():
    scenarios = expand(load_suite("occlusion"))
    assert [s.name for s in select(scenarios, ci=("walking_across_yaw000",))] == ["walking_across_yaw000"]
    with pytest.raises(ValueError, match="no such scenarios"):
        select(scenarios, only=["nope"])
    assert len(select(scenarios, limit=4)) == 4


def test_a_stratified_grid_keeps_every_direction_distance_and_yaw_with_the_full_grids_scenes():
    suite = load_suite("paper_grid")
    every = {sc.name: sc for sc in expand(suite)}
    third = expand(dataclasses.replace(suite, grid=dataclasses.replace(suite.grid, yaws_per_cell=4)))
    g = suite.grid
    assert len(third) == 140
    cells = {}
    for sc in third:
        cells.setdefault(sc.grid[:2], []).append(sc.grid[2])
        assert sc.scene == every[sc.name].scene  # the same placement, variant included
    assert set(cells) == {(d, r) for d in g.directions_deg for r in g.distances_m}
    assert all(len(y) == 4 and len(set(b - a for a, b in zip(sorted(y), sorted(y)[1:], strict=False))) == 1 for y in cells.values())  # evenly spaced
    assert {y for ys in cells.values() for y in ys} == set(g.trolley_yaws_deg)
    for bad in (5, 13):
        with pytest.raises(ConfigError, match="yaws_per_cell"):
            dataclasses.replace(suite.grid, yaws_per_cell=bad)


def test_grid_yaws_on_a_suite_without_a_grid_is_refused_before_anything_runs(tmp_path, capsys):
    from trolleybot.cli import main

    assert main(["scenarios", "run", "clutter", "--grid-yaws", "4", "--out", str(tmp_path)]) == 2
    assert "no grid to stratify" in capsys.readouterr().err and not any(tmp_path.iterdir())
