"""The CI subset of the scenario suites: real docking runs, perception in the loop, in workers."""

from __future__ import annotations

import json

import pytest

from trolleybot.sim.suites.report import write_report
from trolleybot.sim.suites.runner import run_suite
from trolleybot.sim.suites.scenarios import expand, load_suite, suite_names

pytestmark = [pytest.mark.slow, pytest.mark.sim]


def test_the_ci_subset_of_every_suite_docks_within_the_bars(tmp_path):
    """Each CI scenario docks and holds without a collision, within its own suite's error bars
    (paper_grid's: 2 cm / 2 cm / 1 deg; the fault and occlusion suites set a success bar only)."""
    picked, bars = [], {}
    for name in suite_names():
        suite = load_suite(name)
        picked += [s for s in expand(suite) if s.name in suite.ci]
        bars[name] = suite.bars
    assert len(picked) <= 12
    results = run_suite(picked, tmp_path, workers=2, progress=False)  # one pool for all suites
    assert list(results) == [s.name for s in picked]
    for sc in picked:
        r = results[sc.name]
        assert r["success"], (sc.name, r["reason"])
        e, b = r["dock_error"], bars[sc.suite]
        for key, bar in (("lateral_m", b.lateral_m_p95), ("longitudinal_m", b.longitudinal_m_p95), ("yaw_deg", b.yaw_deg_p95)):
            assert bar is None or abs(e[key]) <= bar, (sc.name, key, e)
        assert r["collisions"] == [] and r["time_to_dock_s"] > 0
        assert (tmp_path / "runs" / sc.name / "mission.json").is_file()
    # the person on the line of sight hides the whole trolley: the first turn finds nothing, and
    # the trolley was found from a step aside, not given up for "none left"
    events = json.loads((tmp_path / "runs" / "standing_on_line_yaw000" / "mission.json").read_text())["events"]
    assert [e["event"] for e in events[:2]] == ["view_blocked", "trolley_found"], events[:2]
    report = write_report(tmp_path / "report", "ci", "CI subset", list(results.values()))
    assert report["success_rate"] == 1.0 and report["runs"] == len(picked)
    assert json.loads((tmp_path / "report" / "suite.json").read_text())["lateral_m_p95"] <= 0.02
