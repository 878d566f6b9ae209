"""Generated suites: the same for a seed, valid, and nothing in them overlaps."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from trolleybot.cli import main
from trolleybot.sim.suites.generate import TROLLEY_RANGE_M, _staging_xy, generate_suite
from trolleybot.sim.suites.scenarios import expand, load_suite


def test_a_seed_gives_the_same_suite_and_another_seed_another():
    assert generate_suite(11, 12) == generate_suite(11, 12)
    a, b = generate_suite(11, 12), generate_suite(12, 12)
    assert a["scene"] != b["scene"] and a["scenarios"] != b["scenarios"]
    assert generate_suite(11, 5)["scenarios"] == generate_suite(11, 12)["scenarios"][:5]  # scene k depends on (seed, k) only


@pytest.mark.parametrize("seed", range(8))
def test_every_generated_scene_validates_and_nothing_overlaps(seed):
    suite = generate_suite(seed, 40)
    scenarios = expand(load_suite_mapping(suite))
    assert len(scenarios) == 40
    w, d = suite["scene"]["hall"]["size_m"]
    for sc in suite["scenarios"]:
        start = np.array(sc["robot_start"]["xy_m"])
        trolleys = [np.array(t["pose"]["xy_m"]) for t in sc["trolleys"]]
        assert 1 <= len(trolleys) <= 3
        for t in trolleys:
            assert TROLLEY_RANGE_M[0] - 1e-6 <= np.linalg.norm(t - start) <= TROLLEY_RANGE_M[1] + 1e-6
        points = [start, *trolleys, *(np.array(p["xy_m"]) for p in sc["pillars"]), *(np.array(q) for p in sc["people"] for q in p["waypoints_m"])]
        for p in points:
            assert abs(p[0]) < w / 2 and abs(p[1]) < d / 2
        for p, q in itertools.combinations(points, 2):
            assert np.linalg.norm(p - q) > 0.6, (sc["name"], p, q)
        # every trolley can be collected: the robot fits at its staging pose, in the hall and off
        # the pillars, the other trolleys and where people stand
        for t in sc["trolleys"]:
            at = np.array(t["pose"]["xy_m"])
            staging = _staging_xy(at, t["pose"]["yaw_deg"])
            assert w / 2 - abs(staging[0]) > 0.5 and d / 2 - abs(staging[1]) > 0.5, (sc["name"], staging)
            others = [p for p in points if not np.allclose(p, at) and not np.allclose(p, start)]
            walkers = {tuple(q) for p in sc["people"] if p["speed_m_s"] > 0 for q in p["waypoints_m"]}
            assert all(np.linalg.norm(staging - p) > 0.6 for p in others if tuple(p) not in walkers), (sc["name"], staging)


def test_a_trolley_with_its_rear_to_a_near_wall_is_not_drawn():
    """Seed 3141's gen006 before the staging check: a trolley 1.6 m from the hall's +y wall with
    its rear to it; the walls' clearance let it be, and no staging pose fitted behind it."""
    suite = generate_suite(3141, 40)
    half_depth = suite["scene"]["hall"]["size_m"][1] / 2
    assert _staging_xy(np.array([3.761, 7.036]), -113.3)[1] > half_depth - 0.5  # the premise: the robot would stand at the wall
    poses = [t["pose"] for sc in suite["scenarios"] for t in sc["trolleys"]]
    assert {"xy_m": [3.761, 7.036], "yaw_deg": -113.3} not in poses
    assert all(abs(_staging_xy(np.array(p["xy_m"]), p["yaw_deg"])[1]) < half_depth - 0.5 for p in poses)


def load_suite_mapping(suite: dict):
    from trolleybot.config import from_mapping
    from trolleybot.sim.suites.scenarios import SuiteConfig

    return from_mapping(SuiteConfig, suite)


def test_generate_writes_a_suite_file_that_runs_like_any_other(tmp_path, capsys):
    out = tmp_path / "gen.yaml"
    assert main(["scenarios", "generate", "--seed", "3", "--count", "6", "--out", str(out)]) == 0
    suite = load_suite(out)
    assert suite.name == "generated_s3" and len(expand(suite)) == 6 and suite.bars.success_rate == 0.95
    assert "trolleybot scenarios run" in capsys.readouterr().out
    for bad in (["--count", "0", "--out", str(out)], ["--out", str(tmp_path)]):
        with pytest.raises(SystemExit) as info:
            main(["scenarios", "generate", "--seed", "3", *bad])
        assert info.value.code == 2
    assert "is a folder; a file name is expected" in capsys.readouterr().err
    assert not math.isnan(suite.max_sim_s)
