"""Detection, keypoint and yaw metrics as in the UMCP paper's tables (numpy only).

- Detection: precision and recall at the runtime's score threshold; AP as the area under the
  101-point interpolated precision-recall curve (COCO), at IoU 0.50 (mAP50) and averaged over IoU
  0.50:0.05:0.95 (mAP50-95). One class, so mAP = AP. Predicted boxes are clipped to the image
  before matching, as the runtime reports them.
- Matched trolleys: the trolleys that a prediction with score >= the runtime threshold matches at
  IoU >= 0.5. PCK, AAE, flip rate and swap rate are taken over them.
- Keypoints: PCK@0.01, the fraction of keypoints of matched trolleys that lie within 1 % of the
  image diagonal of their label, in two forms. ``pck_0_01_visible`` is the paper's: over visible
  keypoints (COCO flag v == 2), counted in ``keypoints_visible``. ``pck_0_01`` is over labelled
  keypoints (v > 0: visible or occluded, not out of frame), counted in ``keypoints``.
- Yaw: AAE, the mean absolute wrapped yaw error of matched trolleys, degrees; a prediction
  without a yaw (NaN) counts as 180 deg off. ``flip_rate`` is the fraction of matched trolleys
  whose absolute yaw error exceeds 135 deg (so a NaN yaw is a flip), over ``matched``.
- Left/right swaps: ``swap_rate`` is the fraction of the matched trolleys with at least one
  left/right pair whose two keypoints are both visible (v == 2), counted in ``swap_candidates``,
  whose predicted keypoints are nearer the label with left and right exchanged than the label
  itself: over those pairs, the summed pixel distance with left and right exchanged is strictly
  smaller than the summed pixel distance as labelled.

Groups: a group is a subset of the ground-truth trolleys (by visibility, state, build family,
ground distance) or of the images (by trolley count). A prediction matched to a trolley outside the
group is ignored for it; an unmatched prediction counts as a false positive of every group present
in its image (there is no telling which trolley it would have been).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from trolleybot.perception.postprocess import iou_matrix
from trolleybot.perception.yaw_bins import angular_error_deg
from trolleybot.settings import KEYPOINT_NAMES

IOU_THRESHOLDS = np.round(np.arange(0.5, 0.951, 0.05), 2)
PCK_FRACTION = 0.01  # of the image diagonal
FLIP_DEG = 135.0  # a yaw error beyond this is a front/back flip, not an imprecise estimate
LEFT_RIGHT_PAIRS = tuple((i, KEYPOINT_NAMES.index(n.replace("_left", "_right"))) for i, n in enumerate(KEYPOINT_NAMES) if n.endswith("_left"))
"""Indices ``(left, right)`` into ``KEYPOINT_NAMES`` of the mirrored keypoints."""
DISTANCE_BINS_M = ((1.0, 3.0), (3.0, 6.0), (6.0, 9.0), (9.0, 12.0))
"""Ground-distance groups, m: ``[lo, hi)``, the last one ``[9, 12]`` closed."""
DISTANCE_GROUPS = [f"dist_{lo:.0f}_{hi:.0f}" for lo, hi in DISTANCE_BINS_M]
UNKNOWN_FAMILY = "unknown"  # datasets rendered before build families were labelled


def visibility_group(v: float) -> str:
    """The paper's visibility bins: > 80 %, 40-80 %, < 40 %."""
    return "vis_gt80" if v > 0.8 else "vis_40_80" if v >= 0.4 else "vis_lt40"


def distance_group(distance_m: float) -> str | None:
    """The ground-distance group of a trolley ``distance_m`` (m) from the camera, ``None`` outside
    1-12 m (or NaN)."""
    for (lo, hi), name in zip(DISTANCE_BINS_M, DISTANCE_GROUPS, strict=True):
        if lo <= distance_m < hi:
            return name
    # the farthest bin is closed: a trolley at exactly 12 m is in it
    return DISTANCE_GROUPS[-1] if distance_m == DISTANCE_BINS_M[-1][1] else None


def family_group(family: str) -> str:
    """The group name of a trolley build family."""
    return f"family_{family}"


def family_groups(results: list[ImageResult]) -> list[str]:
    """The family groups present among the labelled trolleys of ``results``, sorted."""
    return sorted({g for r in results for gs in r.gt_groups for g in gs if g.startswith("family_")})


def boxes_clipped_to_image(boxes: np.ndarray, width: float, height: float) -> np.ndarray:
    """``boxes (N, 4)`` xyxy pixel edges clipped to an image of ``width`` x ``height`` pixels.

    The runtime clips its boxes the same way (``Detector.detect`` in ``perception/detector.py``),
    so the metrics score what the robot receives.
    """
    out = np.array(boxes, np.float64).reshape(-1, 4)
    out[:, [0, 2]] = np.clip(out[:, [0, 2]], 0, width)
    out[:, [1, 3]] = np.clip(out[:, [1, 3]], 0, height)
    return out


def match_image(pred_boxes: np.ndarray, pred_scores: np.ndarray, gt_boxes: np.ndarray, thresholds: np.ndarray = IOU_THRESHOLDS) -> np.ndarray:
    """Greedy COCO matching of one image's predictions to its trolleys.

    Predictions are taken best score first; each takes the unmatched trolley it overlaps most, if
    that IoU reaches the threshold.

    Returns
    -------
    (T, N) int array: index of the matched trolley per IoU threshold and prediction, -1 if none.
    """
    n, m = len(pred_scores), len(gt_boxes)
    out = -np.ones((len(thresholds), n), dtype=int)
    if n == 0 or m == 0:
        return out
    iou = iou_matrix(pred_boxes, gt_boxes)
    order = np.argsort(-np.asarray(pred_scores), kind="stable")
    for t, thr in enumerate(thresholds):
        taken = np.zeros(m, bool)
        for i in order:
            cand = np.where(taken, -1.0, iou[i])
            j = int(np.argmax(cand))
            if cand[j] >= thr:
                taken[j] = True
                out[t, i] = j
    return out


def average_precision(tp: np.ndarray, scores: np.ndarray, n_gt: int) -> float:
    """COCO 101-point interpolated AP from per-prediction TP flags and scores."""
    if n_gt == 0:
        return float("nan")
    if len(tp) == 0:
        return 0.0
    order = np.argsort(-scores, kind="stable")
    tp = np.asarray(tp, float)[order]
    ctp, cfp = np.cumsum(tp), np.cumsum(1 - tp)
    recall = ctp / n_gt
    precision = ctp / np.maximum(ctp + cfp, 1e-12)
    # precision envelope: the best precision at this recall or beyond
    precision = np.maximum.accumulate(precision[::-1])[::-1]
    grid = np.linspace(0, 1, 101)
    idx = np.searchsorted(recall, grid, side="left")
    return float(np.mean([precision[i] if i < len(precision) else 0.0 for i in idx]))


def is_left_right_swap(pred_uv: np.ndarray, gt_keypoints: np.ndarray) -> bool | None:
    """Whether one trolley's predicted keypoints fit its label better with left and right exchanged.

    Parameters
    ----------
    pred_uv : (6, 2) predicted keypoints, image pixels, ``KEYPOINT_NAMES`` order
    gt_keypoints : (6, 3) labelled (u, v) pixels and COCO visibility flag

    Returns
    -------
    ``None`` when no left/right pair has both keypoints visible (v == 2); otherwise whether, summed
    over those pairs, the pixel distance to the exchanged label is strictly below that to the label.
    """
    pairs = [(a, b) for a, b in LEFT_RIGHT_PAIRS if gt_keypoints[a, 2] == 2 and gt_keypoints[b, 2] == 2]
    if not pairs:
        return None
    left, right = np.array(pairs).T
    gt = gt_keypoints[:, :2]
    direct = np.hypot(*(pred_uv[left] - gt[left]).T).sum() + np.hypot(*(pred_uv[right] - gt[right]).T).sum()
    swapped = np.hypot(*(pred_uv[left] - gt[right]).T).sum() + np.hypot(*(pred_uv[right] - gt[left]).T).sum()
    return bool(swapped < direct)


@dataclass
class ImageResult:
    """Predictions and labels of one image, in camera-image pixels.

    Attributes
    ----------
    pred_boxes (N, 4) xyxy pixel edges, pred_scores (N,), pred_keypoints (N, 6, 2), pred_yaw_deg (N,)
    gt_boxes (M, 4), gt_keypoints (M, 6, 3) with COCO visibility flag, gt_yaw_deg (M,)
    gt_groups : list of M sets of group names each trolley belongs to
    image_groups : set of group names the image belongs to
    diagonal_px : image diagonal in pixels
    """

    pred_boxes: np.ndarray
    pred_scores: np.ndarray
    pred_keypoints: np.ndarray
    pred_yaw_deg: np.ndarray
    gt_boxes: np.ndarray
    gt_keypoints: np.ndarray
    gt_yaw_deg: np.ndarray
    gt_groups: list[set[str]]
    image_groups: set[str]
    diagonal_px: float

    @classmethod
    def from_labels(cls, record: dict, anns: list[dict], yaw_key: str, boxes: np.ndarray, scores: np.ndarray, keypoints: np.ndarray, yaw_deg: np.ndarray) -> ImageResult:
        """Predictions (image pixels) with the COCO labels of their image; ``yaw_key`` picks the
        labelled yaw to compare with (``yaw_deg`` or ``observation_angle_deg``).

        ``boxes`` are clipped to the image (``record["width"]``, ``record["height"]``). Each trolley
        is grouped by visibility, state, build family (``"unknown"`` where the label has none) and
        ground distance (none outside 1-12 m or without ``distance_m``).
        """
        return cls(
            boxes_clipped_to_image(boxes, record["width"], record["height"]),
            scores,
            keypoints,
            yaw_deg,
            np.array([[a["bbox"][0], a["bbox"][1], a["bbox"][0] + a["bbox"][2], a["bbox"][1] + a["bbox"][3]] for a in anns], float).reshape(-1, 4),
            np.array([a["keypoints"] for a in anns], float).reshape(-1, 6, 3),
            np.array([a[yaw_key] for a in anns], float),
            [trolley_groups(a) for a in anns],
            {f"count_{len(anns)}"},
            math.hypot(record["width"], record["height"]),
        )


def trolley_groups(ann: dict) -> set[str]:
    """The groups of one COCO annotation: visibility, state, family and distance (when in range)."""
    groups = {visibility_group(ann["visibility"]), ann["state"], family_group(ann.get("family") or UNKNOWN_FAMILY)}
    dist = distance_group(float(ann.get("distance_m", math.nan)))
    return groups if dist is None else groups | {dist}


def evaluate(results: list[ImageResult], groups: list[str], score_threshold: float) -> dict[str, dict]:
    """The metrics per group (and ``"overall"``); keys as in the module docstring plus counts."""
    matches = [match_image(r.pred_boxes, r.pred_scores, r.gt_boxes) for r in results]
    report = {}
    for g in ["overall", *groups]:
        report[g] = _group_metrics(results, matches, g, score_threshold)
    return report


def _in_group(r: ImageResult, j: int, g: str) -> bool:
    return g == "overall" or g in r.image_groups or g in r.gt_groups[j]


def _rate(hits: int, total: int) -> float:
    return hits / total if total else float("nan")


def _group_metrics(results: list[ImageResult], matches: list[np.ndarray], g: str, score_threshold: float) -> dict:
    n_gt = 0
    scores: list[float] = []
    tps: list[np.ndarray] = []  # per prediction, per threshold
    pck_hits = pck_total = pck_vis_hits = pck_vis_total = 0
    swaps = swap_candidates = 0
    yaw_err: list[float] = []
    for r, mt in zip(results, matches, strict=True):
        image_in = g == "overall" or g in r.image_groups
        gt_in = np.array([_in_group(r, j, g) for j in range(len(r.gt_boxes))], bool)
        if not image_in and not gt_in.any():
            continue
        n_gt += int(gt_in.sum())
        for i in range(len(r.pred_scores)):
            j50 = mt[0, i]
            if j50 >= 0 and not gt_in[j50]:
                continue  # matched to a trolley of another group
            scores.append(float(r.pred_scores[i]))
            tps.append(np.array([mt[t, i] >= 0 and gt_in[mt[t, i]] for t in range(len(IOU_THRESHOLDS))]))
            if j50 >= 0 and r.pred_scores[i] >= score_threshold:
                flags = r.gt_keypoints[j50, :, 2]
                near = np.hypot(*(r.pred_keypoints[i, :, :2] - r.gt_keypoints[j50, :, :2]).T) <= PCK_FRACTION * r.diagonal_px
                pck_hits += int(near[flags > 0].sum())
                pck_total += int((flags > 0).sum())
                pck_vis_hits += int(near[flags == 2].sum())
                pck_vis_total += int((flags == 2).sum())
                swap = is_left_right_swap(r.pred_keypoints[i, :, :2], r.gt_keypoints[j50])
                if swap is not None:
                    swap_candidates += 1
                    swaps += int(swap)
                e = float(angular_error_deg(r.pred_yaw_deg[i], r.gt_yaw_deg[j50]))
                yaw_err.append(e if np.isfinite(e) else 180.0)  # no yaw at all: as far off as can be
    s = np.array(scores)
    tp = np.array(tps).reshape(-1, len(IOU_THRESHOLDS))
    aps = [average_precision(tp[:, t], s, n_gt) for t in range(len(IOU_THRESHOLDS))]
    kept = s >= score_threshold
    tp50 = tp[:, 0] if len(tp) else np.zeros(0, bool)
    n_kept = int(kept.sum())
    return {
        "instances": n_gt,
        "precision": float(tp50[kept].sum() / n_kept) if n_kept else float("nan"),
        "recall": float(tp50[kept].sum() / n_gt) if n_gt else float("nan"),
        "map50": aps[0],
        "map50_95": float(np.mean(aps)) if n_gt else float("nan"),
        "pck_0_01": _rate(pck_hits, pck_total),
        "keypoints": pck_total,
        "pck_0_01_visible": _rate(pck_vis_hits, pck_vis_total),
        "keypoints_visible": pck_vis_total,
        "matched": len(yaw_err),
        "aae_deg": float(np.mean(yaw_err)) if yaw_err else float("nan"),
        "yaw_p90_deg": float(np.percentile(yaw_err, 90)) if yaw_err else float("nan"),
        "flip_rate": _rate(int((np.array(yaw_err) > FLIP_DEG).sum()), len(yaw_err)),
        "swap_rate": _rate(swaps, swap_candidates),
        "swap_candidates": swap_candidates,
    }
