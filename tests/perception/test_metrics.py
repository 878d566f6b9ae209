"""Detection AP, PCK and AAE against hand-computed cases."""

import math

import numpy as np
import pytest
from trolleybot.perception.metrics import (
    ImageResult,
    average_precision,
    evaluate,
    match_image,
)


def test_average_precision_of_a_toy_ranking():
    # 3 trolleys; predictions by score: TP, FP, TP, then the third is never found.
    # recall 1/3 at precision 1, recall 2/3 at precision 2/3 (envelope), recall 1 never reached.
    tp = np.array([1, 0, 1])
    scores = np.array([0.9, 0.8, 0.7])
    ap = average_precision(tp, scores, n_gt=3)
    grid = np.linspace(0, 1, 101)
    expected = np.mean([1.0 if r <= 1 / 3 else 2 / 3 if r <= 2 / 3 else 0.0 for r in grid])
    assert ap == pytest.approx(expected)


def test_perfect_and_empty_cases():
    assert average_precision(np.array([1, 1]), np.array([0.9, 0.5]), 2) == pytest.approx(1.0)
    assert average_precision(np.zeros(0), np.zeros(0), 2) == 0.0
    assert math.isnan(average_precision(np.zeros(0), np.zeros(0), 0))


def test_match_is_greedy_by_score_and_one_to_one():
    gt = np.array([[0, 0, 10, 10], [20, 0, 30, 10]], float)
    pred = np.array([[0, 0, 10, 10], [1, 0, 11, 10], [20, 0, 30, 10]], float)
    m = match_image(pred, np.array([0.5, 0.9, 0.8]), gt, thresholds=np.array([0.5, 0.95]))
    # the higher-scored near-duplicate takes trolley 0 at IoU 0.5, but not at 0.95
    assert m[0].tolist() == [-1, 0, 1]
    assert m[1].tolist() == [0, -1, 1]


def _image(pred_kpt_offset: float, pred_yaw: float, gt_yaw: float) -> ImageResult:
    gt_k = np.zeros((1, 6, 3))
    gt_k[0, :, 0] = np.arange(6) * 10 + 100
    gt_k[0, :, 1] = 200
    gt_k[0, :, 2] = [2, 2, 2, 2, 0, 0]  # two keypoints not visible
    pred_k = gt_k[..., :2].copy()
    pred_k[0, :2, 0] += pred_kpt_offset  # two visible keypoints off by the offset
    return ImageResult(
        np.array([[90, 150, 170, 250]], float),
        np.array([0.9]),
        pred_k,
        np.array([pred_yaw]),
        np.array([[90, 150, 170, 250]], float),
        gt_k,
        np.array([gt_yaw]),
        [{"vis_gt80", "idle"}],
        {"count_1"},
        800.0,
    )


def test_pck_counts_visible_keypoints_within_one_percent_of_the_diagonal():
    # diagonal 800 px: 8 px threshold; 2 of the 4 visible keypoints are 9 px off
    r = evaluate([_image(9.0, 0.0, 0.0)], ["vis_gt80"], 0.25)
    assert r["overall"]["pck_0_01"] == pytest.approx(0.5)
    assert r["overall"]["keypoints"] == 4
    r = evaluate([_image(7.9, 0.0, 0.0)], [], 0.25)
    assert r["overall"]["pck_0_01"] == pytest.approx(1.0)


def test_aae_wraps_and_groups_split_instances():
    results = [_image(0.0, 359.0, 1.0), _image(0.0, -170.0, 170.0)]
    results[1].gt_groups = [{"vis_lt40", "occupied"}]
    r = evaluate(results, ["vis_gt80", "vis_lt40", "idle", "occupied"], 0.25)
    assert r["overall"]["aae_deg"] == pytest.approx((2.0 + 20.0) / 2)
    assert r["vis_gt80"]["aae_deg"] == pytest.approx(2.0)
    assert r["occupied"]["aae_deg"] == pytest.approx(20.0)
    assert r["vis_lt40"]["instances"] == 1
    assert r["overall"]["map50_95"] == pytest.approx(1.0)
    assert r["overall"]["precision"] == 1.0 and r["overall"]["recall"] == 1.0


def test_a_false_positive_lowers_precision_and_a_miss_lowers_recall():
    img = _image(0.0, 0.0, 0.0)
    img.pred_boxes = np.array([[90, 150, 170, 250], [300, 300, 340, 340]], float)
    img.pred_scores = np.array([0.9, 0.95])
    img.pred_keypoints = np.repeat(img.pred_keypoints, 2, axis=0)
    img.pred_yaw_deg = np.zeros(2)
    miss = _image(0.0, 0.0, 0.0)
    miss.pred_boxes, miss.pred_scores = np.zeros((0, 4)), np.zeros(0)
    miss.pred_keypoints, miss.pred_yaw_deg = np.zeros((0, 6, 2)), np.zeros(0)
    r = evaluate([img, miss], [], 0.25)["overall"]
    assert r["precision"] == pytest.approx(0.5)
    assert r["recall"] == pytest.approx(0.5)


def test_a_detection_without_yaw_counts_as_180_degrees_off():
    r = evaluate([_image(0.0, float("nan"), 10.0)], [], 0.25)
    assert r["overall"]["aae_deg"] == pytest.approx(180.0)
