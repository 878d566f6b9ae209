"""Reports are written whole or not at all, and the shared figures helper."""

from __future__ import annotations

import json

import pytest

from trolleybot.report import stats, write_json, write_text


def test_a_report_is_replaced_whole_and_a_failed_write_keeps_the_old_one(tmp_path, monkeypatch):
    path = tmp_path / "sub" / "report.json"
    write_json(path, {"a": 1})
    write_json(path, {"a": 2})
    assert json.loads(path.read_text()) == {"a": 2}
    import pathlib

    def broken(self, text, *args, **kwargs):  # the disk fills up halfway through
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(pathlib.Path, "write_text", broken)
    with pytest.raises(OSError, match="No space"):
        write_text(path, "{half")
    monkeypatch.undo()
    assert json.loads(path.read_text()) == {"a": 2}
    assert [p.name for p in path.parent.iterdir()] == ["report.json"]  # no temporary file left


def test_stats_figures_and_the_empty_case():
    s = stats([1.0, 2.0, 3.0, 4.0], scale=10.0, suffix="_ms", which=("median", "mean", "p50", "max", "n"))
    assert s == {"median_ms": 25.0, "mean_ms": 25.0, "p50_ms": 25.0, "max_ms": 40.0, "n": 4}
    assert stats([]) == {"median": None, "p90": None, "max": None, "n": 0}
    with pytest.raises(ValueError, match="unknown figure"):
        stats([1.0], which=("mode",))


def test_an_image_and_a_plot_are_written_whole(tmp_path):
    import numpy as np

    from trolleybot.report import atomic_path, write_image

    png = write_image(tmp_path / "a.png", np.zeros((4, 5, 3), np.uint8))
    assert png.read_bytes()[:4] == b"\x89PNG" and sorted(p.name for p in tmp_path.iterdir()) == ["a.png"]
    with pytest.raises(OSError, match="nothing was written"), atomic_path(tmp_path / "b.png"):
        pass
    with pytest.raises(RuntimeError), atomic_path(tmp_path / "a.png") as tmp:
        tmp.write_bytes(b"half")
        raise RuntimeError("the plot failed halfway")
    assert png.read_bytes()[:4] == b"\x89PNG" and sorted(p.name for p in tmp_path.iterdir()) == ["a.png"]
