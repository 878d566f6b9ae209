"""Overfitting 8 rendered images: the loss falls and the model finds the trolleys; then the same
model through ONNX export (parity with torch) and ``trolleybot evaluate``."""

import json

import numpy as np
import pytest

torch = pytest.importorskip("torch")
onnx = pytest.importorskip("onnx")

from trolleybot.perception.metrics import evaluate
from trolleybot.perception.umcp.data import TargetSpec, load_split, make_batch
from trolleybot.perception.umcp.loss import UMCPLoss
from trolleybot.perception.umcp.model import build_model
from trolleybot.perception.umcp.precision import resolve_bf16
from trolleybot.perception.umcp.train import GROUPS, image_results, predict_split

HW = (192, 256)

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def overfit(tiny_dataset):
    torch.manual_seed(0)
    torch.set_num_threads(2)
    full = load_split(tiny_dataset, "train", HW)
    # images whose trolleys are all at least 12 px (input) across: slivers at the border are not
    # what an 8-image overfit can show
    ok = [i for i, b in enumerate(full.boxes) if len(b) and ((b[:, 2:] - b[:, :2]) >= 12).all()]
    assert len(ok) >= 6, "the tiny dataset should hold images with trolleys"
    split = full.subset(ok[:8])
    model = build_model("umcp", HW)
    loss_fn = UMCPLoss(model)
    opt = torch.optim.AdamW(model.parameters(), lr=4e-3, weight_decay=0.0)
    batch = make_batch(split, np.arange(len(split)), TargetSpec("observation", "kl", 3.0), None)
    losses = []
    # 70 steps left PCK@0.01 at 0.58-0.6+: a one-pixel change of two renders (the robot's URDF) flipped
    # it; 100 steps give 0.83 for 4 s more
    for _ in range(100):
        model.train()
        with torch.autocast("cpu", dtype=torch.bfloat16, enabled=resolve_bf16(None)):
            out = model(batch["images"])
        loss, _ = loss_fn(out, batch, 0)
        opt.zero_grad()
        loss.backward()
        opt.step()
        losses.append(float(loss.detach()))
    # 100 steps are too few for BN running averages: recompute them on the batch
    for m in model.modules():
        if isinstance(m, torch.nn.BatchNorm2d):
            m.reset_running_stats()
            m.momentum = None
    with torch.no_grad():
        model.train()(batch["images"])
    model.eval()
    return model, split, losses


def test_loss_falls_and_the_model_finds_the_trolleys(overfit):
    model, split, losses = overfit
    assert np.mean(losses[-10:]) < 0.2 * np.mean(losses[:5])
    r = evaluate(image_results(split, predict_split(model, split), "observation"), GROUPS, 0.25)["overall"]
    assert r["recall"] >= 0.8 and r["precision"] >= 0.8
    assert r["map50"] >= 0.8
    assert r["pck_0_01"] >= 0.6
    assert r["aae_deg"] < 15.0


def test_onnx_export_matches_torch_and_carries_its_metadata(overfit, tmp_path):
    from trolleybot.perception.onnx_model import UmcpOnnx
    from trolleybot.perception.umcp.export import export_onnx, torch_outputs

    model, split, _ = overfit
    facts = export_onnx(model, tmp_path / "m.onnx", HW)
    proto = onnx.load(str(tmp_path / "m.onnx"))
    onnx.checker.check_model(proto)
    assert proto.opset_import[0].version >= 17
    meta = {p.key: p.value for p in proto.metadata_props}
    assert json.loads(meta["trolleybot.input_hw"]) == list(HW)
    assert meta["trolleybot.yaw_bins"] == "360"
    assert json.loads(meta["trolleybot.keypoint_names"])[0] == "handle_left"
    assert len(facts["sha256"]) == 64
    runtime = UmcpOnnx(tmp_path / "m.onnx")
    x = (np.asarray(split.images[0]).transpose(2, 0, 1)[None] / 255.0).astype(np.float32)
    ref = torch_outputs(model, x)
    got = runtime.run(x)
    assert got["boxes"].shape == ref["boxes"].shape[1:]
    np.testing.assert_allclose(got["boxes"], ref["boxes"][0], atol=2e-2)
    np.testing.assert_allclose(got["scores"], ref["scores"][0], atol=1e-4)
    np.testing.assert_allclose(got["keypoints"], ref["keypoints"][0], atol=2e-2)
    np.testing.assert_allclose(got["yaw_logits"], ref["yaw_logits"][0], atol=2e-3, rtol=1e-3)


def test_evaluate_reports_the_tables_for_the_onnx_model(overfit, tiny_dataset, tmp_path):
    from trolleybot.perception.evaluate import run_evaluate
    from trolleybot.perception.umcp.export import export_onnx

    model, _, _ = overfit
    export_onnx(model, tmp_path / "m.onnx", HW)
    report = run_evaluate(tmp_path / "m.onnx", tiny_dataset, tmp_path / "eval", ablation=[tmp_path / "m.onnx"], split="train")
    o = report["overall"]
    assert set(o) == {"map50", "map50_95", "pck_0_01", "pck_0_01_visible", "aae_deg", "flip_rate", "swap_rate", "recall", "params_m", "gflops", "latency_ms", "unseen_family"}
    # the whole train split: the 8 overfit images and a few the model has not fitted
    assert o["map50_95"] > 0.3 and o["pck_0_01"] > 0.3
    assert 2.0 < o["params_m"] <= 3.62 and 0 < o["gflops"] < 5.38 and o["latency_ms"] > 0
    assert len(report["ablation"]) == 2 and report["ablation"][0]["ofem"] is True
    saved = json.loads((tmp_path / "eval" / "evaluate.json").read_text())
    assert saved["overall"] == o
    md = (tmp_path / "eval" / "evaluate.md").read_text()
    for heading in ("## Detection", "## Keypoints", "## Yaw", "## Complexity", "## Ablation"):
        assert heading in md


def test_train_cli_writes_checkpoints_logs_and_resumes(tiny_dataset, tmp_path):
    import csv

    from trolleybot.cli import main

    run = tmp_path / "run"
    args = ["train", "--data", str(tiny_dataset), "--out", str(run), "--input", "128x96", "--batch", "4", "--stage1-epochs", "2", "--stage2-epochs", "1", "--ablation", "--quiet"]
    assert main(args) == 0
    for name in ("last.pt", "best_stage1.pt", "best.pt", "log.csv", "curves.png", "summary.json", "config.json", "stage2/log.csv", "stage2/curves.png"):
        assert (run / name).is_file(), name
    for variant in ("umcp", "baseline", "ofem", "umcp-camera-yaw"):
        assert (run / "stage2" / variant / "best.pt").is_file(), variant
    rows = list(csv.DictReader((run / "log.csv").read_text().splitlines()))
    assert [r["epoch"] for r in rows] == ["1", "2"]
    assert {"train_box", "train_oks", "val_map50_95", "val_pck_0_01"} <= set(rows[0])
    stamp = (run / "best_stage1.pt").stat().st_mtime
    # a resumed run finds both stages done and does not train again
    assert main([*args, "--resume"]) == 0
    assert (run / "best_stage1.pt").stat().st_mtime == stamp
    assert len(list(csv.DictReader((run / "log.csv").read_text().splitlines()))) == 2
    assert main(["export", str(run / "best.pt"), "--out", str(tmp_path / "m.onnx")]) == 0
    assert (tmp_path / "m.onnx").is_file()
