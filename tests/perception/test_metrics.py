"""Detection AP, PCK, AAE, flips, swaps, box clipping and grouping against hand-computed cases."""

import math

import numpy as np
import pytest

from trolleybot.perception.metrics import (
    ImageResult,
    average_precision,
    boxes_clipped_to_image,
    distance_group,
    evaluate,
    family_groups,
    is_left_right_swap,
    match_image,
    trolley_groups,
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
    assert r["overall"]["pck_0_01_visible"] == pytest.approx(0.5)
    assert r["overall"]["keypoints"] == 4
    assert r["overall"]["keypoints_visible"] == 4
    r = evaluate([_image(7.9, 0.0, 0.0)], [], 0.25)
    assert r["overall"]["pck_0_01"] == pytest.approx(1.0)


def test_pck_visible_leaves_out_an_occluded_keypoint_that_pck_labelled_counts():
    img = _image(0.0, 0.0, 0.0)
    img.gt_keypoints[0, :, 2] = [2, 2, 2, 2, 1, 0]  # front_wheel_left occluded, front_wheel_right out of frame
    img.pred_keypoints[0, 4, 1] += 50.0  # the occluded one far off
    img.pred_keypoints[0, 5, 1] += 50.0  # and the out-of-frame one, which neither counts
    r = evaluate([img], [], 0.25)["overall"]
    assert r["pck_0_01_visible"] == pytest.approx(1.0) and r["keypoints_visible"] == 4
    assert r["pck_0_01"] == pytest.approx(4 / 5) and r["keypoints"] == 5
    # the other way round: the occluded keypoint right, a visible one 9 px off (threshold 8 px)
    img.pred_keypoints[0, 4, 1] -= 50.0
    img.pred_keypoints[0, 0, 0] += 9.0
    r = evaluate([img], [], 0.25)["overall"]
    assert r["pck_0_01_visible"] == pytest.approx(3 / 4)
    assert r["pck_0_01"] == pytest.approx(4 / 5)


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


@pytest.mark.parametrize(("pred_yaw", "flipped"), [(170.0, 1.0), (-170.0, 1.0), (120.0, 0.0), (135.0, 0.0), (float("nan"), 1.0)])
def test_a_yaw_error_beyond_135_degrees_or_no_yaw_is_a_flip(pred_yaw, flipped):
    r = evaluate([_image(0.0, pred_yaw, 0.0)], [], 0.25)["overall"]
    assert r["flip_rate"] == flipped
    assert r["matched"] == 1


def test_flip_rate_is_over_matched_trolleys_at_the_runtime_threshold():
    faint = _image(0.0, 170.0, 0.0)
    faint.pred_scores = np.array([0.1])  # below the runtime threshold: not a matched trolley
    r = evaluate([_image(0.0, 170.0, 0.0), _image(0.0, 120.0, 0.0), faint], [], 0.25)["overall"]
    assert r["matched"] == 2
    assert r["flip_rate"] == pytest.approx(0.5)


def _pair_label(flags: list[int]) -> np.ndarray:
    """(6, 3) label: left/right pairs 40, 10 and 20 px apart, the pairs 100 px apart vertically."""
    k = np.zeros((6, 3))
    k[:, 0] = [100, 140, 100, 110, 100, 120]
    k[:, 1] = [200, 200, 300, 300, 400, 400]
    k[:, 2] = flags
    return k


def test_a_prediction_with_left_and_right_exchanged_is_a_swap():
    gt = _pair_label([2] * 6)
    swapped = gt[[1, 0, 3, 2, 5, 4], :2] + 1.0
    assert is_left_right_swap(swapped, gt) is True
    assert is_left_right_swap(gt[:, :2] + 1.0, gt) is False
    # both keypoints of every pair on the pair's midpoint: as near the label as its mirror, no swap
    midway = (gt[:, :2] + gt[[1, 0, 3, 2, 5, 4], :2]) / 2
    assert is_left_right_swap(midway, gt) is False


def test_a_pair_with_an_occluded_keypoint_is_left_out_of_the_swap_test():
    gt = _pair_label([2, 1, 2, 2, 0, 0])
    pred = gt[:, :2].copy()
    pred[[0, 1]] = pred[[1, 0]]  # the pair with an occluded keypoint exchanged (40 px apart)
    # counted, that pair would make it a swap (80 px direct, 20 px exchanged); the visible pair is right
    assert is_left_right_swap(pred, gt) is False
    assert is_left_right_swap(pred, _pair_label([2, 1, 1, 2, 0, 0])) is None


def test_swap_rate_is_over_matched_trolleys_with_a_visible_pair():
    def image(gt_flags: list[int], order: list[int]) -> ImageResult:
        img = _image(0.0, 0.0, 0.0)
        img.gt_keypoints = _pair_label(gt_flags)[None]
        img.pred_keypoints = img.gt_keypoints[:, order, :2].copy()
        return img

    mirrored = [1, 0, 3, 2, 5, 4]
    results = [image([2] * 6, mirrored), image([2] * 6, list(range(6))), image([2, 1, 1, 2, 1, 2], mirrored)]
    r = evaluate(results, [], 0.25)["overall"]
    assert r["swap_candidates"] == 2
    assert r["swap_rate"] == pytest.approx(0.5)


def test_boxes_are_clipped_to_the_image_edges():
    boxes = np.array([[-5.0, 10.0, 700.0, 500.0], [10.0, -1.0, 20.0, 30.0]])
    assert boxes_clipped_to_image(boxes, 640, 480).tolist() == [[0.0, 10.0, 640.0, 480.0], [10.0, 0.0, 20.0, 30.0]]


def _ann(x: float, family: str | None = None, distance_m: float = 5.0) -> dict:
    """A COCO annotation of a 40 x 80 px trolley at column ``x``."""
    a = {
        "bbox": [x, 100.0, 40.0, 80.0],
        "keypoints": [x + 5, 110.0, 2] * 6,
        "yaw_deg": 0.0,
        "visibility": 1.0,
        "state": "idle",
        "distance_m": distance_m,
    }
    return a if family is None else {**a, "family": family}


def test_a_box_crossing_the_image_border_matches_once_clipped():
    record = {"width": 640, "height": 480}
    # label x 600-640; the prediction runs on to 700: IoU 0.4 unclipped, 1.0 clipped
    r = ImageResult.from_labels(record, [_ann(600.0)], "yaw_deg", np.array([[600.0, 100.0, 700.0, 180.0]]), np.array([0.9]), np.full((1, 6, 2), 605.0), np.zeros(1))
    assert r.pred_boxes.tolist() == [[600.0, 100.0, 640.0, 180.0]]
    m = evaluate([r], [], 0.25)["overall"]
    assert m["recall"] == 1.0 and m["map50"] == pytest.approx(1.0)


@pytest.mark.parametrize(
    ("distance_m", "group"),
    [(0.99, None), (1.0, "dist_1_3"), (2.99, "dist_1_3"), (3.0, "dist_3_6"), (6.0, "dist_6_9"), (9.0, "dist_9_12"), (12.0, "dist_9_12"), (12.01, None), (float("nan"), None)],
)
def test_distance_groups_are_half_open_but_the_farthest_is_closed(distance_m, group):
    assert distance_group(distance_m) == group


def test_trolleys_are_grouped_by_family_and_distance():
    anns = [_ann(0.0, "wide_platform", 2.0), _ann(100.0, "classic_rear_basket", 7.5), _ann(200.0, None, 0.5), _ann(300.0, "classic_rear_basket", 12.0)]
    assert trolley_groups(anns[0]) == {"vis_gt80", "idle", "family_wide_platform", "dist_1_3"}
    assert trolley_groups(anns[2]) == {"vis_gt80", "idle", "family_unknown"}  # no family label, nearer than 1 m
    record = {"width": 640, "height": 480}
    boxes = np.array([[a["bbox"][0], 100.0, a["bbox"][0] + 40.0, 180.0] for a in anns])
    kpts = np.array([np.reshape(a["keypoints"], (6, 3))[:, :2] for a in anns])
    r = ImageResult.from_labels(record, anns, "yaw_deg", boxes, np.full(4, 0.9), kpts, np.zeros(4))
    families = family_groups([r])
    assert families == ["family_classic_rear_basket", "family_unknown", "family_wide_platform"]
    m = evaluate([r], [*families, "dist_1_3", "dist_3_6", "dist_6_9", "dist_9_12"], 0.25)
    assert {g: m[g]["instances"] for g in m} == {
        "overall": 4,
        "family_classic_rear_basket": 2,
        "family_unknown": 1,
        "family_wide_platform": 1,
        "dist_1_3": 1,
        "dist_3_6": 0,
        "dist_6_9": 1,
        "dist_9_12": 1,
    }
