"""Numbers on the command line are checked where they are parsed: a clear one-line error and
exit 2, never a run that quietly does something else (issue 21's cases among them)."""

from __future__ import annotations

import pytest

from trolleybot.cli import main


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["scenarios", "run", "paper_grid", "--limit", "-1"], "argument --limit: must be 1 or more, got -1"),
        (["scenarios", "run", "paper_grid", "--workers", "0"], "argument --workers: must be 1 or more, got 0"),
        (["scenarios", "run", "paper_grid", "--repeats", "0"], "argument --repeats: must be 1 or more, got 0"),
        (["mission", "--max-sim-s", "nan"], "argument --max-sim-s: must be a finite number above 0, got nan"),
        (["mission", "--max-sim-s", "-5"], "argument --max-sim-s: must be a finite number above 0, got -5"),
        (["mission", "--seed", "x"], "argument --seed: must be a whole number, got 'x'"),
        (["dataset", "show", "data/trolleys", "--n", "0"], "argument --n: must be 1 or more, got 0"),
        (["dataset", "render", "--out", "x", "--count", "0"], "argument --count: must be 1 or more, got 0"),
        (["dataset", "render", "--out", "x", "--count", "5", "--seed", "-3"], "argument --seed: must be 0 or more, got -3"),
        (["dataset", "pack", "data/trolleys", "--out", "x", "--quality", "101"], "argument --quality: must be from 1 to 100, got 101"),
        (["evaluate", "--data", "data/trolleys", "--limit", "0"], "argument --limit: must be 1 or more, got 0"),
        (["train", "--data", "d", "--out", "o", "--time-budget-min", "inf"], "argument --time-budget-min: must be a finite number above 0, got inf"),
        (["train", "--data", "d", "--out", "o", "--augment", "-1"], "argument --augment: must be a finite number of at least 0, got -1"),
        (["scenarios", "generate", "--seed", "1", "--count", "-2", "--out", "x.yaml"], "argument --count: must be 1 or more, got -2"),
    ],
)
def test_a_number_out_of_its_range_is_refused_at_parse_time(argv, message, capsys):
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    assert message in capsys.readouterr().err


def test_an_out_that_cannot_be_written_is_refused_at_parse_time(tmp_path, capsys):
    a_file = tmp_path / "taken"
    a_file.write_text("keep me")
    for argv, message in (
        (["mission", "--out", str(a_file)], "is a file; a folder is expected"),
        (["dataset", "render", "--out", str(a_file / "data"), "--count", "5"], "cannot be written"),
        (["scenarios", "run", "faults", "--out", str(a_file)], "is a file; a folder is expected"),
        (["dataset", "show", str(tmp_path), "--out", str(tmp_path)], "is a folder; a file name is expected"),
    ):
        with pytest.raises(SystemExit) as info:
            main(argv)
        assert info.value.code == 2 and message in capsys.readouterr().err
    assert a_file.read_text() == "keep me"


def test_mission_without_a_scene_takes_the_default_scene_of_mission_yaml(monkeypatch, tmp_path):
    import trolleybot.sim.missions.mission as mission_module
    from trolleybot.settings import load_mission

    seen = {}

    def fake_run(out, scene, seed, model, **kwargs):
        seen["scene"] = scene
        return {"trolleys": [], "outcome": "done", "delivered": 0, "trolleys_in_scene": 0, "collisions": [], "sim_time_s": 0.0, "wall_time_s": 0.0, "abort_reason": ""}

    monkeypatch.setattr(mission_module, "run_mission", fake_run)
    main(["mission", "--out", str(tmp_path / "m")])
    assert seen["scene"] == load_mission().default_scene
    main(["mission", "--scene", "one_trolley", "--out", str(tmp_path / "m")])
    assert seen["scene"] == "one_trolley"


def test_an_out_where_nothing_may_be_written_is_refused(tmp_path, monkeypatch, capsys):
    import os

    monkeypatch.setattr(os, "access", lambda path, mode: False)  # a read-only place (root may write anywhere)
    with pytest.raises(SystemExit) as info:
        main(["mission", "--out", str(tmp_path / "m")])
    assert info.value.code == 2 and "cannot be written" in capsys.readouterr().err
