"""Oracle docking in the twin: the controller drives the simulated robot onto the dock pose."""

import pytest

from trolleybot.control.bench import bench_dock_oracle

pytestmark = [pytest.mark.sim, pytest.mark.slow]


def test_docks_from_the_corners_of_the_staging_grid():
    result = bench_dock_oracle(offsets_lateral_m=(-0.3, 0.3), offsets_yaw_deg=(-20.0, 20.0))
    s = result["summary"]
    assert s["runs"] == 4 and s["success_rate"] == 1.0
    assert s["lateral_m_max"] < 0.01 and s["longitudinal_m_max"] < 0.01 and s["yaw_deg_max"] < 0.5
    assert not any(r["collision"] for r in result["runs"])
