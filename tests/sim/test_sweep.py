"""`scenarios sweep`: suites and generated suites x repeats as one run, a report per suite and one across them."""

from __future__ import annotations

import dataclasses
import json

import pytest

from trolleybot.cli import main
from trolleybot.sim.suites.generate import write_generated
from trolleybot.sim.suites.provenance import current, scenario_hash
from trolleybot.sim.suites.runner import RESULT, repeated
from trolleybot.sim.suites.scenarios import expand, load_suite
from trolleybot.sim.suites.sweep import parse_generated, run_sweep


def _done(out, suite, repeats: int, failing: str = "") -> list[str]:
    """Results on disk for every scenario of ``suite`` as a sweep names them (nothing to run)."""
    names = []
    prov = current().as_dict()
    for sc in repeated([dataclasses.replace(s, name=f"{suite.name}/{s.name}") for s in expand(suite)], repeats):
        ok = sc.name != failing
        result = {
            "suite": suite.name, "name": sc.name, "seed": sc.seed, "grid": None, "repeat_of": sc.repeat_of, "success": ok,
            "reason": "" if ok else "no trolley found", "trolley": 0 if ok else None,
            "dock_error": {"lateral_m": 0.004, "longitudinal_m": -0.003, "yaw_deg": 0.3} if ok else None, "dock_attempts": 1,
            "time_to_dock_s": 30.0 if ok else None, "collisions": [], "sim_time_s": 40.0, "wall_time_s": 30.0, "frame_ms_median": 20.0,
            "provenance": prov, "scenario_sha256": scenario_hash(sc),
        }  # fmt: skip
        d = out / "runs" / sc.name
        d.mkdir(parents=True, exist_ok=True)
        (d / RESULT).write_text(json.dumps(result))
        names.append(sc.name)
    return names


def test_a_sweep_reports_each_suite_and_all_of_them(tmp_path):
    generated_path = write_generated(7, 2, tmp_path / "generated_7_2.yaml")  # what the sweep writes, the same per seed
    generated = load_suite(generated_path)
    clutter = load_suite("clutter")
    names = _done(tmp_path, clutter, 2, failing="clutter/beside_a_pillar_s0_r1") + _done(tmp_path, generated, 2)
    r = run_sweep(["clutter"], tmp_path, generated=[(7, 2)], repeats=2, progress=False)
    assert [row["suite"] for row in r["suites"]] == ["clutter", generated.name]
    assert r["runs"] == len(names) == 2 * (len(expand(clutter)) + 2) and r["successes"] == r["runs"] - 1
    assert r["scenarios_run_now"] == 0 and r["scenarios_per_hour"] is None  # everything was on disk
    lo, hi = r["success_rate_ci95"]
    assert lo < r["success_rate"] < hi
    for suite in ("clutter", generated.name):
        report = json.loads((tmp_path / suite / "suite.json").read_text())
        assert report["runs"] == r["suites"][0 if suite == "clutter" else 1]["runs"]
        assert (tmp_path / suite / "suite.png").is_file()
    md = (tmp_path / "sweep.md").read_text()
    assert "| clutter | 32 |" in md and "| **all** |" in md


def test_a_generated_spec_is_seed_colon_count():
    assert parse_generated("424242:40") == (424242, 40)
    for bad in ("40", "a:b", "1:0", "-1:5"):
        with pytest.raises(ValueError, match="SEED:COUNT|seed >= 0"):
            parse_generated(bad)


def test_the_cli_refuses_a_sweep_of_nothing_and_a_suite_named_twice(tmp_path, capsys):
    assert main(["scenarios", "sweep", "--out", str(tmp_path)]) == 2
    assert "at least one suite" in capsys.readouterr().err
    assert main(["scenarios", "sweep", "clutter", "clutter", "--out", str(tmp_path)]) == 2
    assert "named twice" in capsys.readouterr().err
