"""UMCP training losses: task-aligned assignment, detection, keypoint and yaw terms.

``L = w_yaw * L_yaw + w_kpt * L_kpt + w_det * L_det`` with the paper's weights 0.01 / 1.0 / 1.0.
Inside the groups the usual YOLO gains balance the parts: ``L_det = 7.5 CIoU + 0.5 BCE + 1.5 DFL``,
``L_kpt = 12 OKS + 1 visibility BCE``. All per-anchor terms are averaged over the assigned
(positive) anchors, so the loss does not depend on the batch size.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import torch
import torch.nn.functional as F

from trolleybot.perception.umcp.model import UMCP, decode_keypoints


@dataclass(frozen=True)
class LossWeights:
    """Loss weights (dimensionless)."""

    yaw: float = 0.01
    kpt: float = 1.0
    det: float = 1.0
    box: float = 7.5
    cls: float = 0.5
    dfl: float = 1.5
    oks: float = 12.0
    kpt_vis: float = 1.0
    kpt_sigma: float = 0.1  # OKS sigma per keypoint, as a fraction of sqrt(box area)
    topk: int = 10  # anchors per trolley in the assignment
    align_alpha: float = 0.5
    align_beta: float = 6.0


def box_ciou(a: torch.Tensor, b: torch.Tensor, eps: float = 1e-7) -> torch.Tensor:
    """Complete IoU of ``xyxy`` boxes broadcast over leading dims, ``(..., 4)`` -> ``(...)``."""
    ax1, ay1, ax2, ay2 = a.unbind(-1)
    bx1, by1, bx2, by2 = b.unbind(-1)
    w1, h1 = ax2 - ax1, (ay2 - ay1).clamp(min=eps)
    w2, h2 = bx2 - bx1, (by2 - by1).clamp(min=eps)
    inter = (torch.minimum(ax2, bx2) - torch.maximum(ax1, bx1)).clamp(min=0) * (torch.minimum(ay2, by2) - torch.maximum(ay1, by1)).clamp(min=0)
    union = w1 * h1 + w2 * h2 - inter + eps
    iou = inter / union
    cw = torch.maximum(ax2, bx2) - torch.minimum(ax1, bx1)
    ch = torch.maximum(ay2, by2) - torch.minimum(ay1, by1)
    c2 = cw**2 + ch**2 + eps
    rho2 = ((bx1 + bx2 - ax1 - ax2) ** 2 + (by1 + by2 - ay1 - ay2) ** 2) / 4
    v = (4 / math.pi**2) * (torch.atan(w2 / h2) - torch.atan(w1 / h1)).pow(2)
    with torch.no_grad():
        alpha = v / (v - iou + (1 + eps))
    return iou - (rho2 / c2 + v * alpha)


@torch.no_grad()
def assign(
    scores: torch.Tensor,
    boxes: torch.Tensor,
    points_px: torch.Tensor,
    gt_boxes: torch.Tensor,
    gt_mask: torch.Tensor,
    topk: int,
    alpha: float,
    beta: float,
) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """Task-aligned assignment (TOOD): each trolley takes the ``topk`` anchors inside its box with the
    best ``score**alpha * IoU**beta``; an anchor claimed twice goes to the trolley it overlaps most.

    Parameters
    ----------
    scores : (B, A) predicted trolley probability
    boxes : (B, A, 4) predicted xyxy, pixels
    points_px : (A, 2) anchor centres, pixels
    gt_boxes : (B, M, 4) xyxy pixels, padded
    gt_mask : (B, M) bool, real trolleys

    Returns
    -------
    fg : (B, A) bool, positive anchors
    gt_index : (B, A) long, the trolley each anchor is assigned to
    target_score : (B, A) soft classification target (alignment normalised per trolley to its best IoU)
    """
    b, a = scores.shape
    m = gt_boxes.shape[1]
    if m == 0:
        z = torch.zeros(b, a, dtype=torch.bool, device=scores.device)
        return z, torch.zeros(b, a, dtype=torch.long, device=scores.device), torch.zeros_like(scores)
    px, py = points_px[:, 0], points_px[:, 1]
    g = gt_boxes[:, :, None, :]  # (B, M, 1, 4)
    inside = (px > g[..., 0] + 1e-9) & (py > g[..., 1] + 1e-9) & (px < g[..., 2] - 1e-9) & (py < g[..., 3] - 1e-9)
    inside = inside & gt_mask[:, :, None]  # (B, M, A)
    iou = box_ciou(gt_boxes[:, :, None, :], boxes[:, None, :, :]).clamp(min=0) * inside
    align = scores[:, None, :].pow(alpha) * iou.pow(beta) * inside
    k = min(topk, a)
    top = align.topk(k, dim=-1).indices  # (B, M, k)
    is_top = torch.zeros_like(inside)
    is_top.scatter_(-1, top, True)
    pos = is_top & inside & (align > 0)
    # an anchor inside several trolleys goes to the one it overlaps most
    multi = pos.sum(1) > 1  # (B, A)
    if multi.any():
        best = iou.argmax(1)  # (B, A)
        one = F.one_hot(best, m).permute(0, 2, 1).bool()
        pos = torch.where(multi[:, None, :], one & inside, pos)
    fg = pos.any(1)
    gt_index = pos.float().argmax(1)
    align = align * pos
    best_align = align.amax(-1, keepdim=True)
    best_iou = (iou * pos).amax(-1, keepdim=True)
    norm = (align * best_iou / (best_align + 1e-9)).amax(1)  # (B, A)
    return fg, gt_index, norm * fg


class UMCPLoss:
    """Callable loss for a batch. ``stage`` picks the terms: 1 = det + kpt, 2 = yaw, 0 = all.

    Every stage-1 term is a sum over the batch divided by a count (target score, visible
    keypoints, keypoint flags). ``mean_over_processes`` (set when several processes each train on
    a share of the batch) averages those counts over the processes, so that with DDP's averaged
    gradients the update equals one process's on the whole batch.
    """

    def __init__(self, model: UMCP, weights: LossWeights = LossWeights(), mean_over_processes: Callable[[torch.Tensor], torch.Tensor] | None = None) -> None:
        self.model = model
        self.w = weights
        self.reg_max = model.widths.reg_max
        self.mean_over_processes = mean_over_processes

    def assign(self, out: dict[str, torch.Tensor], batch: dict[str, torch.Tensor], pred_boxes: torch.Tensor | None = None) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """Task-aligned assignment of the batch's anchors to its trolleys (see ``assign``)."""
        points, stride = out["points"], out["stride"]
        if pred_boxes is None:
            pred_boxes = self.model.head.decode_boxes(out["box_dist"].float(), points, stride)
        return assign(
            out["score_logit"].float().detach().sigmoid(),
            pred_boxes.detach(),
            points * stride,
            batch["boxes"],
            batch["mask"],
            self.w.topk,
            self.w.align_alpha,
            self.w.align_beta,
        )

    def __call__(self, out: dict[str, torch.Tensor], batch: dict[str, torch.Tensor], stage: int = 0) -> tuple[torch.Tensor, dict[str, float]]:
        """Loss and its parts.

        ``batch`` holds ``boxes (B, M, 4)`` xyxy pixels, ``mask (B, M)`` bool, ``keypoints (B, M, 6, 3)``
        (u, v pixels, visibility 0/1) and ``yaw_target (B, M, 360)`` distributions.
        """
        head = self.model.head
        points, stride = out["points"], out["stride"]
        box_dist = out["box_dist"].float()
        pred_boxes = head.decode_boxes(box_dist, points, stride)
        score_logit = out["score_logit"].float()
        fg, gi, target_score = self.assign(out, batch, pred_boxes)
        n_pos = fg.sum()
        vis_all = batch["keypoints"][..., 2][torch.arange(fg.shape[0], device=fg.device)[:, None].expand_as(fg)[fg], gi[fg]] > 0
        # the counts every term divides by; shared by all processes before any branch (a collective)
        counts = torch.stack([target_score.sum().detach(), vis_all.sum().float(), torch.tensor(float(vis_all.numel()), device=fg.device)])
        if self.mean_over_processes is not None:
            counts = self.mean_over_processes(counts)
        score_sum, n_vis, n_flags = counts.clamp(min=1.0).unbind()
        parts: dict[str, torch.Tensor] = {}
        bi = torch.arange(fg.shape[0], device=fg.device)[:, None].expand_as(fg)[fg]
        ai = torch.arange(fg.shape[1], device=fg.device)[None, :].expand_as(fg)[fg]
        gj = gi[fg]
        # a zero that reaches every stage-1 output: a batch (or a process's share of one) without
        # trolleys still gives every parameter a gradient, as DDP needs on every process
        zero = (score_logit.sum() + box_dist.sum() + out["kpt_raw"].float().sum()) * 0.0
        if stage in (0, 1):
            parts["cls"] = F.binary_cross_entropy_with_logits(score_logit, target_score, reduction="sum") / score_sum
            if n_pos > 0:
                weight = target_score[fg]
                tb = batch["boxes"][bi, gj]
                parts["box"] = ((1.0 - box_ciou(pred_boxes[fg], tb)) * weight).sum() / score_sum
                s = stride[ai]
                p = points[ai]
                ltrb = torch.cat((p - tb[:, :2] / s, tb[:, 2:] / s - p), -1).clamp(0, self.reg_max - 1 - 0.01)
                parts["dfl"] = (_dfl(box_dist[bi, ai].view(-1, 4, self.reg_max), ltrb) * weight).sum() / score_sum
                kp = decode_keypoints(out["kpt_raw"][bi, ai].float(), p, s)  # (P, 6, 3)
                tk = batch["keypoints"][bi, gj]
                vis = tk[..., 2] > 0
                d = ((kp[..., :2] - tk[..., :2]) ** 2).sum(-1)
                area = ((tb[:, 2] - tb[:, 0]) * (tb[:, 3] - tb[:, 1])).clamp(min=1.0)
                e = d / ((2 * self.w.kpt_sigma) ** 2 * area[:, None] * 2)
                parts["oks"] = ((1 - torch.exp(-e)) * vis).sum() / n_vis
                parts["kpt_vis"] = F.binary_cross_entropy_with_logits(kp[..., 2], vis.float(), reduction="sum") / n_flags
            else:
                parts["box"] = parts["dfl"] = parts["oks"] = parts["kpt_vis"] = zero
        if stage in (0, 2):
            parts["yaw"] = yaw_loss(out["yaw_logit"], fg, gi, batch["yaw_target"])
        w = self.w
        total = zero
        if stage in (0, 1):
            total = total + w.det * (w.box * parts["box"] + w.cls * parts["cls"] + w.dfl * parts["dfl"])
            total = total + w.kpt * (w.oks * parts["oks"] + w.kpt_vis * parts["kpt_vis"])
        if stage in (0, 2):
            total = total + w.yaw * parts["yaw"]
        return total, {k: float(v.detach()) for k, v in parts.items()} | {"positives": float(n_pos)}


def yaw_loss(yaw_logit: torch.Tensor, fg: torch.Tensor, gt_index: torch.Tensor, yaw_target: torch.Tensor) -> torch.Tensor:
    """Soft cross-entropy of the positive anchors' yaw logits against their trolleys' target
    distributions (``(B, A, 360)``, ``(B, A)``, ``(B, A)``, ``(B, M, 360)``), mean over anchors.

    Against a circular Gaussian this is the paper's KL loss up to a constant; against a one-hot
    target it is plain cross-entropy.
    """
    if not fg.any():
        return yaw_logit.sum() * 0.0
    bi = torch.arange(fg.shape[0], device=fg.device)[:, None].expand_as(fg)[fg]
    ai = torch.arange(fg.shape[1], device=fg.device)[None, :].expand_as(fg)[fg]
    logp = F.log_softmax(yaw_logit[bi, ai].float(), -1)
    return -(yaw_target[bi, gt_index[fg]] * logp).sum(-1).mean()


def _dfl(pred: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """Distribution focal loss: cross-entropy to the two bins around each target distance.

    ``pred (P, 4, reg_max)`` logits, ``target (P, 4)`` distances in grid units -> ``(P,)``.
    """
    left = target.long()
    right = left + 1
    wl = right.float() - target
    wr = 1 - wl
    logp = F.log_softmax(pred, -1)
    loss = -(logp.gather(-1, left[..., None])[..., 0] * wl + logp.gather(-1, right[..., None])[..., 0] * wr)
    return loss.mean(-1)
