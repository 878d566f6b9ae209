"""`trolleybot evaluate`'s report and the model card: the unseen-family split, empty splits, and the
new figures in evaluate.md and the card (no model needed: the tables are built from hand cases)."""

import json

import numpy as np
import pytest

from trolleybot.perception.evaluate import (
    ACCURACY_KEYS,
    GROUPS,
    markdown,
    run_evaluate,
    unseen_family_summary,
    unseen_family_tables,
)
from trolleybot.perception.metrics import ImageResult, evaluate, family_groups
from trolleybot.perception.model_card import write_model_card
from trolleybot.settings import KEYPOINT_NAMES


def _write_split(data, split: str, images: list[dict], anns: list[dict]) -> None:
    (data / "annotations").mkdir(parents=True, exist_ok=True)
    coco = {"images": images, "annotations": anns, "categories": [{"id": 1, "name": "trolley", "keypoints": list(KEYPOINT_NAMES)}]}
    (data / "annotations" / f"{split}.json").write_text(json.dumps(coco))


def test_an_empty_split_raises_before_anything_is_written(tmp_path):
    data, out = tmp_path / "data", tmp_path / "eval"
    _write_split(data, "test", [], [])
    with pytest.raises(ValueError, match=f"no images to evaluate in split 'test' of {data}"):
        run_evaluate(tmp_path / "absent.onnx", data, out)
    assert not out.exists()


def test_a_missing_or_empty_unseen_family_split_is_null(tmp_path):
    data = tmp_path / "data"
    _write_split(data, "test", [{"id": 1, "file_name": "images/1.jpg", "width": 640, "height": 480}], [])
    assert unseen_family_tables(tmp_path / "absent.onnx", data) is None
    assert unseen_family_summary(None) is None
    _write_split(data, "unseen_family", [], [])
    assert unseen_family_tables(tmp_path / "absent.onnx", data) is None


def _tables() -> dict[str, dict]:
    """Group tables of one image: two trolleys of different families, 2 and 7 m away; the second
    one's prediction is yaw-flipped and has its occluded front_wheel_left 50 px off."""
    anns, boxes, kpts = [], [], []
    for x, family, dist in ((100.0, "classic_rear_basket", 2.0), (300.0, "wide_platform", 7.0)):
        k = np.zeros((6, 3))
        k[:, 0] = x + np.arange(6) * 6
        k[:, 1] = 150.0
        k[:, 2] = 2
        anns.append({"bbox": [x, 100.0, 40.0, 80.0], "keypoints": k.ravel().tolist(), "yaw_deg": 0.0, "visibility": 0.9, "state": "idle", "family": family, "distance_m": dist})
        boxes.append([x, 100.0, x + 40.0, 180.0])
        kpts.append(k[:, :2].copy())
    anns[1]["keypoints"][4 * 3 + 2] = 1
    kpts[1][4, 1] += 50.0
    r = ImageResult.from_labels({"width": 640, "height": 480}, anns, "yaw_deg", np.array(boxes), np.array([0.9, 0.8]), np.array(kpts), np.array([0.0, 170.0]))
    return evaluate([r], [*(g for gs in GROUPS.values() for g in gs), *family_groups([r])], 0.25)


def test_the_unseen_family_summary_holds_the_accuracy_figures():
    s = unseen_family_summary({"images": 1, "groups": _tables()})
    assert set(s) == {*ACCURACY_KEYS, "images"} == {"map50", "map50_95", "pck_0_01", "pck_0_01_visible", "aae_deg", "flip_rate", "swap_rate", "recall", "images"}
    assert s["images"] == 1
    assert s["pck_0_01_visible"] == pytest.approx(1.0)
    assert s["pck_0_01"] == pytest.approx(11 / 12)
    assert s["flip_rate"] == pytest.approx(0.5)
    assert s["aae_deg"] == pytest.approx(85.0)
    assert s["swap_rate"] == 0.0


def _report(unseen: dict | None) -> dict:
    g = _tables()
    main = {
        "model": "m.onnx",
        "variant": "umcp",
        "yaw_target": "observation",
        "input_hw": [384, 512],
        "images": 1,
        "groups": g,
        "complexity": {"params_m": 3.1, "gflops": 5.0, "latency": {"median_ms": 9.0, "p90_ms": 10.0}, "end_to_end_median_ms": 12.0, "threads": 2},
    }
    overall = {**unseen_family_summary({"images": 1, "groups": g}), "params_m": 3.1, "gflops": 5.0, "latency_ms": 9.0}
    del overall["images"]
    return {
        "command": "trolleybot evaluate",
        "machine": {"cpu": "cpu", "cpu_count": 2},
        "versions": {"numpy": "2"},
        "data": "data",
        "split": "test",
        "overall": {**overall, "unseen_family": unseen_family_summary(unseen)},
        "main": main,
        "unseen_family": unseen,
        "ablation": [{"variant": "umcp", "ofem": True, "yaw_loss": "kl", "yaw_target": "observation", "aae_deg": 85.0, "observation_aae_deg": None}],
    }


def test_evaluate_md_has_family_and_distance_rows_both_pcks_and_the_unseen_section():
    md = markdown(_report(None))
    assert "| family | classic_rear_basket | 1 |" in md
    assert "| distance | 6-9 m | 1 |" in md
    # visible keypoints, PCK visible, labelled keypoints, PCK labelled, swap candidates, swap rate
    assert "|  | overall | 11 | 1.000 | 12 | 0.917 | 2 | 0.000 |" in md
    assert "| family | wide_platform | 5 | 1.000 | 6 | 0.833 | 1 | 0.000 |" in md
    # matched, AAE, p90 (linear between 0 and 170 deg), flip rate
    assert "|  | overall | 2 | 85.00 | 153.0 | 0.500 |" in md
    assert "n/a: the dataset has no `unseen_family` split." in md
    with_unseen = markdown(_report({"images": 1, "groups": _tables()}))
    assert "### Detection" in with_unseen and "n/a: the dataset" not in with_unseen


def test_the_card_shows_both_pcks_flips_swaps_and_the_unseen_bars(tmp_path):
    model = tmp_path / "m.onnx"
    model.write_bytes(b"onnx")
    card = tmp_path / "m.md"
    write_model_card(card, model, _report(None), None, tmp_path)
    text = card.read_text()
    assert "| PCK@0.01, visible keypoints (v = 2, the paper's) | 1.000 | >= 0.9: met |" in text
    assert "| PCK@0.01, labelled keypoints (v > 0: visible or occluded) | 0.917 | no bar |" in text
    assert "| yaw flips (error > 135 deg) | 50.0 % | no bar |" in text
    assert "| left/right keypoint swaps | 0.0 % | no bar |" in text
    assert "| AP50 | n/a | >= 0.95: n/a |" in text
    assert "nan" not in text.lower()
    write_model_card(card, model, _report({"images": 1, "groups": _tables()}), None, tmp_path)
    text = card.read_text()
    assert "| AP50-95 | 1.000 | >= 0.85: met |" in text
    assert "| yaw flips (error > 135 deg) | 50.0 % | <= 2 %: NOT met |" in text
    assert "| AAE (deg, camera ground frame) | 85.00 | <= 10.0: NOT met |" in text


def test_a_card_rewritten_without_a_training_run_keeps_how_the_model_was_made(tmp_path):
    model = tmp_path / "m.onnx"
    model.write_bytes(b"onnx")
    card = tmp_path / "m.md"
    card.write_text(
        "# UMCP trolley model\n\n## Data\n\nRendered with seed 2026.\n\n## Training\n\nSix epochs on a Xeon.\n\n"
        "## Metrics (test split)\n\nold figures\n\n## Ablation (AAE, degrees)\n\n| umcp | 16.33 |\n\n## Limits\n\nnone\n"
    )
    write_model_card(card, model, _report(None), None, tmp_path)
    text = card.read_text()
    assert "## Data\n\nRendered with seed 2026.\n\n## Training\n\nSix epochs on a Xeon.\n" in text
    assert "| umcp | 16.33 |" in text and "old figures" not in text
    assert "| PCK@0.01, visible keypoints (v = 2, the paper's) | 1.000 |" in text
