"""Compact weights files and warm starts: the shipped weights reproduce the shipped model, an
ONNX export gives its weights back, batch-norm calibration keeps the function, and a time budget
stops training in time with a training leg recorded."""

import json
import time

import numpy as np
import pytest

torch = pytest.importorskip("torch")
onnx = pytest.importorskip("onnx")

from trolleybot.perception.onnx_model import UmcpOnnx  # noqa: E402
from trolleybot.perception.umcp.export import export_onnx, torch_outputs  # noqa: E402
from trolleybot.perception.umcp.model import build_model  # noqa: E402
from trolleybot.perception.umcp.weights import (  # noqa: E402
    calibrate_batch_norms,
    load_weights,
    save_weights,
    warm_start_weights,
    weights_from_onnx,
)
from trolleybot.settings import config_path  # noqa: E402

HW = (96, 128)
MODELS = config_path("").parent / "models"


def _images(n: int = 2, hw: tuple[int, int] = HW) -> np.ndarray:
    return np.random.default_rng(3).random((n, 3, *hw), dtype=np.float32)


def _randomised(hw=HW):
    """A model whose batch norms are not at their defaults (as after training)."""
    torch.manual_seed(1)
    model = build_model("umcp", hw)
    with torch.no_grad():
        for m in model.modules():
            if isinstance(m, torch.nn.BatchNorm2d):
                m.running_mean.uniform_(-0.3, 0.3)
                m.running_var.uniform_(0.5, 1.5)
                m.weight.uniform_(0.7, 1.3)
                m.bias.uniform_(-0.2, 0.2)
    return model.eval()


def test_the_shipped_weights_reproduce_the_shipped_model():
    model, ck = load_weights(MODELS / "umcp_weights.pt")
    assert (MODELS / "umcp_weights.pt").stat().st_size < 10e6
    assert ck["legs"] and {"date", "machine", "images_seen", "cpu_hours"} <= set(ck["legs"][0])
    runtime = UmcpOnnx(MODELS / "umcp.onnx")
    x = _images(1, tuple(ck["input_hw"]))
    ref, got = torch_outputs(model, x), runtime.run(x)
    np.testing.assert_allclose(got["scores"], ref["scores"][0], atol=3e-3)
    np.testing.assert_allclose(got["keypoints"][..., :2], ref["keypoints"][0][..., :2], atol=0.5)  # px; fp16 weights
    np.testing.assert_allclose(got["boxes"], ref["boxes"][0], atol=0.5)


def test_weights_come_back_from_an_onnx_export(tmp_path):
    model = _randomised()
    export_onnx(model, tmp_path / "m.onnx", HW)
    back = weights_from_onnx(tmp_path / "m.onnx")
    x = _images(1)
    ref, got = torch_outputs(model, x), torch_outputs(back, x)
    for k in ref:
        np.testing.assert_allclose(got[k], ref[k], atol=1e-3, rtol=1e-4)


def test_a_weights_file_round_trips_in_half_precision_with_its_legs(tmp_path):
    model = _randomised()
    legs = [{"date": "2026-12-16", "images_seen": 10}]
    save_weights(tmp_path / "w.pt", model, HW, legs)
    raw = torch.load(tmp_path / "w.pt", weights_only=True)
    assert all(v.dtype == torch.float16 for v in raw["state"].values() if v.dtype.is_floating_point)
    back, ck = load_weights(tmp_path / "w.pt")
    assert ck["legs"] == legs and ck["input_hw"] == list(HW)
    x = _images(1)
    np.testing.assert_allclose(torch_outputs(back, x)["scores"], torch_outputs(model, x)["scores"], atol=2e-3)
    state, legs_back, calibrate = warm_start_weights(tmp_path / "w.pt")
    assert legs_back == legs and not calibrate and set(state) == set(model.state_dict())


def test_bad_weights_files_are_named(tmp_path):
    with pytest.raises(FileNotFoundError, match="absent.pt"):
        load_weights(tmp_path / "absent.pt")
    (tmp_path / "junk.pt").write_bytes(b"not a torch file")
    with pytest.raises(ValueError, match="junk.pt"):
        load_weights(tmp_path / "junk.pt")
    torch.save({"format": "trolleybot-umcp-weights/1", "variant": "umcp", "input_hw": list(HW), "state": {"x": torch.zeros(1)}, "legs": []}, tmp_path / "wrong.pt")
    with pytest.raises(ValueError, match="do not fit variant 'umcp'"):
        load_weights(tmp_path / "wrong.pt")
    with pytest.raises(ValueError, match="neither"):
        torch.save([1, 2], tmp_path / "list.pt")
        warm_start_weights(tmp_path / "list.pt")


def test_calibrated_batch_norms_keep_the_function_and_match_batch_statistics():
    model = _randomised()
    x = torch.from_numpy(_images(4))
    with torch.no_grad():
        before = model.eval()(x)
    calibrate_batch_norms(model, x)
    with torch.no_grad():
        after = model.eval()(x)
        train_mode = model.train()(x)
    for k in ("box_dist", "score_logit"):
        np.testing.assert_allclose(after[k].numpy(), before[k].numpy(), atol=1e-3, rtol=1e-3)
        # batch statistics of these images are what the batch norms now hold: training mode agrees
        np.testing.assert_allclose(train_mode[k].numpy(), before[k].numpy(), atol=2e-2, rtol=2e-2)


@pytest.mark.slow
def test_a_time_budget_stops_training_in_time_and_records_the_leg(tiny_dataset, tmp_path):
    from trolleybot.cli import main

    run = tmp_path / "run"
    start = time.perf_counter()
    args = ["train", "--data", str(tiny_dataset), "--out", str(run), "--input", "128x96", "--batch", "2", "--stage1-epochs", "50", "--stage2-epochs", "50"]
    args += ["--time-budget-min", "0.5", "--warm-start", str(MODELS / "umcp_weights.pt"), "--export", str(tmp_path / "m.onnx"), "--quiet"]
    # the shipped weights are for 384x288; a warm start at another input size must still load
    assert main(args) == 0
    elapsed = time.perf_counter() - start
    summary = json.loads((run / "summary.json").read_text())
    assert summary["epochs"] < 50
    # validation, saving and export come on top of the budget; 60 s of slack held on an idle 2-core
    # machine, and a suite run sharing the cores doubled it (95 s). Ignoring the budget would take
    # the 50 + 50 epochs, many minutes
    assert elapsed < 30 + 150, f"a 30 s budget took {elapsed:.0f} s (validation, saving and export included)"
    _, ck = load_weights(run / "weights.pt")
    shipped_legs = load_weights(MODELS / "umcp_weights.pt")[1]["legs"]
    assert ck["legs"][:-1] == shipped_legs, "the shipped weights' legs, then this one"
    leg = ck["legs"][-1]
    assert leg["warm_start"] == "umcp_weights.pt" and leg["images_seen"] > 0 and 0 < leg["wall_hours"] < 0.05
    assert (tmp_path / "m.onnx").is_file()


def test_the_cpu_budget_clock_counts_compute_not_waiting():
    from trolleybot.perception.umcp.train import budget_clock

    clock = budget_clock("cpu", threads=2)
    t0 = clock()
    time.sleep(0.3)  # a machine busy with other work: this process gets no CPU
    assert clock() - t0 < 0.05
    # one thread busy for 0.3 s of its own CPU time (not wall time: on a loaded machine it gets less
    # than the wall clock): half of that on a 2-thread budget
    t0, c0 = clock(), time.process_time()
    while time.process_time() - c0 < 0.3:
        pass
    assert 0.1 < clock() - t0 < 0.2
    assert budget_clock("wall", 2) is time.perf_counter
    with pytest.raises(ValueError, match="budget_clock must be"):
        budget_clock("sundial", 2)


def test_the_card_logs_every_training_leg_of_the_weights_beside_the_model(tmp_path):
    from trolleybot.perception.model_card import write_model_card

    model = tmp_path / "m.onnx"
    model.write_bytes(b"onnx")
    first = {"date": "2026-12-14", "machine": "Xeon (2 CPUs)", "precision": "bf16", "data": {"seed": 2026}, "stage1_epochs": 6, "images_seen": 71200}
    second = {"date": "2026-12-16", "machine": "EPYC (2 CPUs)", "precision": "fp32", "data": {"seed": 2026}, "warm_start": "umcp_weights.pt", "stage1_epochs": 2.5}
    legs = [
        {**first, "wall_hours": 1.8, "cpu_hours": 3.6, "val": {"map50_95": 0.781}},
        {**second, "images_seen": 24000, "wall_hours": 1.2, "cpu_hours": 2.3, "val": {"map50_95": 0.80, "pck_0_01_visible": 0.7, "aae_deg": 12.5}},
    ]
    save_weights(tmp_path / "m_weights.pt", _randomised(), HW, legs)
    report = {
        "main": {"variant": "umcp", "yaw_target": "observation", "input_hw": list(HW), "images": 3},
        "overall": {"map50_95": 0.5},
        "split": "test",
        "command": "trolleybot evaluate",
        "machine": {"cpu": "cpu", "cpu_count": 2},
        "ablation": [],
    }
    write_model_card(tmp_path / "m.md", model, report, None, tmp_path)
    text = (tmp_path / "m.md").read_text()
    assert "## Training legs" in text
    assert "| 1 | 2026-12-14 | Xeon (2 CPUs) | bf16 | 2026 | none | 6 | 71200 | 1.800 | 3.600 | 0.781 | n/a | n/a |" in text
    assert "| 2 | 2026-12-16 | EPYC (2 CPUs) | fp32 | 2026 | umcp_weights.pt | 2.500 | 24000 |" in text


def test_an_exported_model_carries_its_legs_ahead_of_the_weights_beside_it(tmp_path):
    from trolleybot.perception.model_card import model_legs

    model = _randomised()
    export_onnx(model, tmp_path / "m.onnx", HW, legs=[{"date": "2026-12-16", "images_seen": 5}])
    save_weights(tmp_path / "m_weights.pt", model, HW, [{"date": "2026-12-17"}, {"date": "2026-12-18"}])
    assert model_legs(tmp_path / "m.onnx") == [{"date": "2026-12-16", "images_seen": 5}]
    export_onnx(model, tmp_path / "old.onnx", HW)  # exported before legs were kept
    save_weights(tmp_path / "old_weights.pt", model, HW, [{"date": "2026-12-14"}])
    assert model_legs(tmp_path / "old.onnx") == [{"date": "2026-12-14"}]


@pytest.mark.slow
def test_recipes_train_for_equal_time_and_resume(tiny_dataset, tmp_path):
    import dataclasses

    from trolleybot.perception.umcp.recipes import RECIPES, run_recipes

    tiny = [dataclasses.replace(RECIPES[n], input_hw=HW, batch=2, warmup_iters=5) for n in ("paper", "cpu-first")]
    report = run_recipes(tiny_dataset, tmp_path / "r", 0.15, tiny, threads=1)
    assert [row["recipe"]["name"] for row in report["recipes"]] == ["paper", "cpu-first"]
    for row in report["recipes"]:
        assert row["stage1_images"] > 0 and row["inference_ms"] > 0 and 0 < row["wall_hours"] < 0.02
        assert row["val"]["map50_95"] is not None
    assert "| cpu-first | umcp-cpu | 128x96 |" in (tmp_path / "r" / "recipes.md").read_text()
    stamp = (tmp_path / "r" / "paper" / "result.json").stat().st_mtime
    run_recipes(tiny_dataset, tmp_path / "r", 0.15, tiny, threads=1)  # resumes: nothing retrained
    assert (tmp_path / "r" / "paper" / "result.json").stat().st_mtime == stamp
