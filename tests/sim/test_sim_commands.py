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
    assert report["physics_us_per_step"] > 0
    assert report["real_time_factor"] > 0
    assert report["realtime"]["frames"] == 10  # 1 s at 10 Hz
    assert {"machine", "versions", "command"} <= report.keys()


def test_config_error_exits_with_a_message(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: [unclosed\n")
    assert main(["demo", "--scene", str(bad), "--out", str(tmp_path / "out")]) == 2
    assert str(bad) in capsys.readouterr().err
