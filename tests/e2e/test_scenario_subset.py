"""The CI subset of the scenario suites: real docking runs, perception in the loop, in workers."""

from __future__ import annotations

import json

import pytest

from trolleybot.sim.suites.report import write_report
from trolleybot.sim.suites.runner import run_suite
from trolleybot.sim.suites.scenarios import expand, load_suite, suite_names

pytestmark = [pytest.mark.slow, pytest.mark.sim]


def test_the_ci_subset_of_every_suite_docks_within_the_bars(tmp_path):
    picked = []
    for name in suite_names():
        suite = load_suite(name)
        picked += [s for s in expand(suite) if s.name in suite.ci]
    assert len(picked) <= 12
    results = run_suite(picked, tmp_path, workers=2, progress=False)  # one pool for all suites
    assert list(results) == [s.name for s in picked]
    for sc in picked:
        r = results[sc.name]
        assert r["success"], (sc.name, r["reason"])
        e = r["dock_error"]
        assert abs(e["lateral_m"]) <= 0.02 and abs(e["longitudinal_m"]) <= 0.02 and abs(e["yaw_deg"]) <= 1.0, (sc.name, e)
        assert r["collisions"] == [] and r["time_to_dock_s"] > 0
        assert (tmp_path / "runs" / sc.name / "mission.json").is_file()
    # the person on the line of sight hides the whole trolley: the first turn finds nothing, and
    # the trolley was found from a step aside, not given up for "none left"
    events = json.loads((tmp_path / "runs" / "standing_on_line_yaw000" / "mission.json").read_text())["events"]
    assert [e["event"] for e in events[:2]] == ["view_blocked", "trolley_found"], events[:2]
    report = write_report(tmp_path / "report", "ci", "CI subset", list(results.values()))
    assert report["success_rate"] == 1.0 and report["runs"] == len(picked)
    assert json.loads((tmp_path / "report" / "suite.json").read_text())["lateral_m_p95"] <= 0.02
