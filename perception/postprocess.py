"""From the network's per-anchor outputs to detections: score threshold, NMS, yaw decoding.

numpy only; the ONNX runtime and the training-time validation both use it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from trolleybot.perception.yaw_bins import decode, softmax


@dataclass(frozen=True)
class NmsConfig:
    """Detection filtering."""

    score_threshold: float = 0.25  # [0, 1]
    iou_threshold: float = 0.6  # [0, 1], boxes overlapping more are one trolley
    max_detections: int = 20


@dataclass
class RawDetections:
    """Detections of one image in network-input pixels.

    Attributes
    ----------
    boxes : (N, 4) xyxy pixels
    scores : (N,) in [0, 1]
    keypoints : (N, 6, 3) (u, v) pixels and visibility confidence in [0, 1]
    yaw_probs : (N, 360) yaw distribution over one-degree bins
    yaw_deg : (N,) yaw estimate (degrees, in the network's yaw convention)
    yaw_sigma_deg : (N,) its spread
    """

    boxes: np.ndarray
    scores: np.ndarray
    keypoints: np.ndarray
    yaw_probs: np.ndarray
    yaw_deg: np.ndarray
    yaw_sigma_deg: np.ndarray

    def __len__(self) -> int:
        return len(self.scores)


def iou_matrix(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """IoU between ``xyxy`` boxes, ``(N, 4) x (M, 4) -> (N, M)``."""
    a = np.asarray(a, np.float64).reshape(-1, 4)
    b = np.asarray(b, np.float64).reshape(-1, 4)
    lt = np.maximum(a[:, None, :2], b[None, :, :2])
    rb = np.minimum(a[:, None, 2:], b[None, :, 2:])
    inter = np.prod(np.clip(rb - lt, 0, None), axis=2)
    area_a = np.prod(a[:, 2:] - a[:, :2], axis=1)
    area_b = np.prod(b[:, 2:] - b[:, :2], axis=1)
    return inter / np.maximum(area_a[:, None] + area_b[None, :] - inter, 1e-12)


def nms(boxes: np.ndarray, scores: np.ndarray, iou_threshold: float) -> np.ndarray:
    """Greedy non-maximum suppression; indices of kept boxes, best first."""
    order = np.argsort(-scores, kind="stable")
    keep = []
    while order.size:
        i = order[0]
        keep.append(i)
        if order.size == 1:
            break
        iou = iou_matrix(boxes[i : i + 1], boxes[order[1:]])[0]
        order = order[1:][iou <= iou_threshold]
    return np.array(keep, dtype=int)


def postprocess(boxes: np.ndarray, scores: np.ndarray, keypoints: np.ndarray, yaw_logits: np.ndarray, cfg: NmsConfig = NmsConfig()) -> RawDetections:
    """Filter one image's anchors (``(A, 4)``, ``(A,)``, ``(A, 6, 3)``, ``(A, 360)``) to detections."""
    cand = np.flatnonzero(scores >= cfg.score_threshold)
    if cand.size:
        # cap the candidates first, so a flat score map cannot make NMS quadratic in the anchors
        cand = cand[np.argsort(-scores[cand], kind="stable")[: 30 * cfg.max_detections]]
        keep = cand[nms(boxes[cand], scores[cand], cfg.iou_threshold)][: cfg.max_detections]
    else:
        keep = cand
    probs = softmax(yaw_logits[keep]) if keep.size else np.zeros((0, yaw_logits.shape[-1]))
    yaw, sigma = decode(probs) if keep.size else (np.zeros(0), np.zeros(0))
    return RawDetections(
        boxes[keep].astype(np.float64),
        scores[keep].astype(np.float64),
        keypoints[keep].astype(np.float64),
        probs,
        yaw,
        sigma,
    )
