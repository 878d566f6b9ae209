"""`trolleybot demo` and `trolleybot bench sim` end to end, through the CLI entry point."""

from __future__ import annotations

import json

import cv2
import pytest

from trolleybot.cli import main

pytestmark = [pytest.mark.sim, pytest.mark.slow]


def test_demo_drives_the_default_route_and_writes_its_outputs(tmp_path):
    assert main(["demo", "--out", str(tmp_path)]) == 0
    summary = json.loads((tmp_path / "demo.json").read_text())
    assert summary["waypoints_reached"] == summary["waypoints"] == 4
    assert summary["collisions"] == 0
    assert summary["distance_m"] > 5.0
    # odometry over ~9 m with the shipped noise: a few cm, not tens
    assert summary["odometry_error_m"] < 0.10
    for name in summary["frames"] + ["topdown.png"]:
        image = cv2.imread(str(tmp_path / name))
        assert image is not None and image.std() > 10, name


def test_bench_sim_writes_the_report_keys(tmp_path):
    assert main(["bench", "sim", "--out", str(tmp_path), "--frames", "2", "--sim-seconds", "1"]) == 0
    report = json.loads((tmp_path / "sim.json").read_text())
    assert report["render_ms_per_frame"] > 0
    assert [r["realism"] for r in report["render"][:2]] == ["ideal", "d435i"] and all(r["median_ms"] > 0 for r in report["render"])
    assert report["physics_us_per_step"] > 0
    assert report["real_time_factor"] > 0
    assert report["realtime"]["frames"] == 10  # 1 s at 10 Hz
    assert {"machine", "versions", "command"} <= report.keys()


def test_config_error_exits_with_a_message(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: [unclosed\n")
    assert main(["demo", "--scene", str(bad), "--out", str(tmp_path / "out")]) == 2
    assert str(bad) in capsys.readouterr().err


@pytest.mark.sim
def test_a_mission_stopped_with_ctrl_c_leaves_its_own_partial_report_and_nothing_of_the_last_run(tmp_path, monkeypatch):
    import json as _json

    from trolleybot.behaviour.executive import MissionExecutive
    from trolleybot.sim.missions.mission import run_mission

    (tmp_path / "mission.json").write_text('{"outcome": "done", "from": "the last run"}')
    (tmp_path / "camera_found_00.png").write_bytes(b"old")
    real_step, calls = MissionExecutive.step, []

    def step(self, robot, percept):
        calls.append(robot.t)
        if len(calls) == 20:
            raise KeyboardInterrupt
        return real_step(self, robot, percept)

    monkeypatch.setattr(MissionExecutive, "step", step)
    with pytest.raises(KeyboardInterrupt):
        run_mission(tmp_path, "one_trolley", seed=0, max_sim_s=30, progress=False)
    report = _json.loads((tmp_path / "mission.json").read_text())
    assert report["outcome"] == "interrupted" and report["abort_reason"] == "interrupted (Ctrl-C)"
    assert "from" not in report and not (tmp_path / "camera_found_00.png").exists()
    assert (tmp_path / "trajectory.png").is_file() and report["sim_time_s"] < 2.0
