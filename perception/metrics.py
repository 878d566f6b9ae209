"""Detection, keypoint and yaw metrics as in the UMCP paper's tables (numpy only).

- Detection: precision and recall at the runtime's score threshold; AP as the area under the
  101-point interpolated precision-recall curve (COCO), at IoU 0.50 (mAP50) and averaged over IoU
  0.50:0.05:0.95 (mAP50-95). One class, so mAP = AP.
- Keypoints: PCK@0.01, the fraction of ground-truth-visible keypoints of detected trolleys (IoU >= 0.5
  match) that lie within 1 % of the image diagonal of their label.
- Yaw: AAE, the mean absolute wrapped yaw error of detected trolleys, degrees.

Groups: a group is a subset of the ground-truth trolleys (by visibility, state) or of the images
(by trolley count). A prediction matched to a trolley outside the group is ignored for it; an
unmatched prediction counts as a false positive of every group present in its image (there is no
telling which trolley it would have been).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from trolleybot.perception.postprocess import iou_matrix
from trolleybot.perception.yaw_bins import angular_error_deg

IOU_THRESHOLDS = np.round(np.arange(0.5, 0.951, 0.05), 2)


def visibility_group(v: float) -> str:
    """The paper's visibility bins: > 80 %, 40-80 %, < 40 %."""
    return "vis_gt80" if v > 0.8 else "vis_40_80" if v >= 0.4 else "vis_lt40"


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


@dataclass
class ImageResult:
    """Predictions and labels of one image, in camera-image pixels.

    Attributes
    ----------
    pred_boxes (N, 4), pred_scores (N,), pred_keypoints (N, 6, 2), pred_yaw_deg (N,)
    gt_boxes (M, 4), gt_keypoints (M, 6, 3) with visibility, gt_yaw_deg (M,)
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
        labelled yaw to compare with (``yaw_deg`` or ``observation_angle_deg``)."""
        return cls(
            boxes,
            scores,
            keypoints,
            yaw_deg,
            np.array([[a["bbox"][0], a["bbox"][1], a["bbox"][0] + a["bbox"][2], a["bbox"][1] + a["bbox"][3]] for a in anns], float).reshape(-1, 4),
            np.array([a["keypoints"] for a in anns], float).reshape(-1, 6, 3),
            np.array([a[yaw_key] for a in anns], float),
            [{visibility_group(a["visibility"]), a["state"]} for a in anns],
            {f"count_{len(anns)}"},
            math.hypot(record["width"], record["height"]),
        )


def evaluate(results: list[ImageResult], groups: list[str], score_threshold: float) -> dict[str, dict]:
    """The metrics per group (and ``"overall"``): P, R, mAP50, mAP50-95, PCK@0.01, AAE and counts."""
    matches = [match_image(r.pred_boxes, r.pred_scores, r.gt_boxes) for r in results]
    report = {}
    for g in ["overall", *groups]:
        report[g] = _group_metrics(results, matches, g, score_threshold)
    return report


def _in_group(r: ImageResult, j: int, g: str) -> bool:
    return g == "overall" or g in r.image_groups or g in r.gt_groups[j]


def _group_metrics(results: list[ImageResult], matches: list[np.ndarray], g: str, score_threshold: float) -> dict:
    n_gt = 0
    scores: list[float] = []
    tps: list[np.ndarray] = []  # per prediction, per threshold
    pck_hits = pck_total = 0
    yaw_err: list[float] = []
    for r, mt in zip(results, matches):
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
                vis = r.gt_keypoints[j50, :, 2] > 0
                d = np.hypot(*(r.pred_keypoints[i, :, :2] - r.gt_keypoints[j50, :, :2]).T)
                pck_hits += int((d[vis] <= 0.01 * r.diagonal_px).sum())
                pck_total += int(vis.sum())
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
        "pck_0_01": pck_hits / pck_total if pck_total else float("nan"),
        "keypoints": pck_total,
        "aae_deg": float(np.mean(yaw_err)) if yaw_err else float("nan"),
        "yaw_p90_deg": float(np.percentile(yaw_err, 90)) if yaw_err else float("nan"),
    }

