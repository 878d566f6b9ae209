"""The UMCP network: a YOLOv12-n-style backbone and neck with detection, keypoint and yaw heads.

One forward pass gives, for every anchor point of the three pyramid levels (strides 8, 16, 32):

- a box as a distribution over ``reg_max`` distances to each side (DFL), decoded to ``xyxy``;
- a trolley score;
- 6 keypoints as ``(u, v, visibility)``;
- 360 one-degree yaw logits from the orientation branch, which fuses its own features with the
  keypoint head's features and then enhances them with OFEM.

Variants (the ablations of the paper plus the yaw-target choice) are registered by name in
``VARIANTS``; ``build_model(name)`` makes one.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import torch
from torch import nn

from trolleybot.perception.umcp.blocks import OFEM, A2C2f, C3k2, Conv, Projection
from trolleybot.perception.yaw_bins import YAW_BINS

NUM_KEYPOINTS = 6
STRIDES = (8, 16, 32)


@dataclass(frozen=True)
class Variant:
    """One registered network variant.

    Attributes
    ----------
    name : str
        Registry name.
    ofem : bool
        Orientation branch enhanced by OFEM (False: the same projection conv without attention).
    yaw_loss : str
        ``"kl"``: soft cross-entropy against a circular Gaussian of ``yaw_sigma_deg``;
        ``"onehot"``: cross-entropy against the ground-truth bin.
    yaw_target : str
        ``"observation"``: yaw relative to the viewing ray through the trolley (converted to the
        camera ground frame by geometry); ``"camera"``: yaw in the camera ground frame directly.
    yaw_sigma_deg : float
        Standard deviation of the circular Gaussian target, degrees.
    attention : tuple of bool
        Area attention in the backbone's P4 and P5 stages (False: the same R-ELAN stage with
        convolution blocks, as in the neck). Attention over P4's 432 tokens (at 384x288) costs a
        CPU more than its FLOPs say.
    kpt_width : int
        Hidden width of the keypoint head (``Widths.kpt`` for the paper's network).
    """

    name: str
    ofem: bool = True
    yaw_loss: str = "kl"
    yaw_target: str = "observation"
    yaw_sigma_deg: float = 3.0
    attention: tuple[bool, bool] = (True, True)
    kpt_width: int = 48
    description: str = ""

    def trunk(self) -> tuple:
        """What stage 1 trains differently: variants with equal trunks share a stage-1 network
        (the orientation-branch ablation trains side by side on it)."""
        return (self.attention, self.kpt_width)

    def __post_init__(self) -> None:
        if self.yaw_loss not in ("kl", "onehot"):
            raise ValueError(f"variant {self.name}: yaw_loss must be 'kl' or 'onehot', got {self.yaw_loss!r}")
        if self.yaw_target not in ("observation", "camera"):
            raise ValueError(f"variant {self.name}: yaw_target must be 'observation' or 'camera', got {self.yaw_target!r}")
        if not self.yaw_sigma_deg > 0:
            raise ValueError(f"variant {self.name}: yaw_sigma_deg must be > 0, got {self.yaw_sigma_deg}")


VARIANTS: dict[str, Variant] = {
    v.name: v
    for v in (
        Variant("umcp", description="full model: OFEM + circular-Gaussian KL loss, observation-angle target"),
        Variant("baseline", ofem=False, yaw_loss="onehot", description="YOLOv12-based baseline: one-hot yaw, no OFEM"),
        Variant("ofem", ofem=True, yaw_loss="onehot", description="baseline + OFEM (one-hot yaw)"),
        Variant("umcp-camera-yaw", yaw_target="camera", description="full model predicting camera-frame yaw directly"),
        Variant("umcp-cpu", attention=(False, True), kpt_width=32, description="CPU-first: area attention at P5 only, a lighter keypoint head; OFEM and KL yaw kept"),
        Variant("umcp-noattn", attention=(False, False), kpt_width=32, description="no area attention at all, lighter keypoint head; OFEM and KL yaw kept"),
    )
}


def get_variant(name: str) -> Variant:
    """The registered variant ``name``; a ``KeyError`` lists the known ones."""
    try:
        return VARIANTS[name]
    except KeyError:
        raise KeyError(f"unknown UMCP variant {name!r}; known: {', '.join(VARIANTS)}") from None


@dataclass(frozen=True)
class Widths:
    """Channel widths of the n scale: stem, P2, P3, P4, P5."""

    stem: int = 16
    p2: int = 32
    p3: int = 64
    p4: int = 128
    p5: int = 256
    reg_max: int = 16
    kpt: int = 48  # keypoint head hidden width
    yaw: int = 64  # orientation branch width


class Backbone(nn.Module):
    """Backbone and PAN neck; returns the P3, P4, P5 feature maps. ``attention`` switches the P4
    and P5 stages' area attention."""

    def __init__(self, w: Widths, attention: tuple[bool, bool] = (True, True)) -> None:
        super().__init__()
        self.stem = nn.Sequential(
            Conv(3, w.stem, 3, 2),
            Conv(w.stem, w.p2, 3, 2),
            C3k2(w.p2, w.p3, 1, c3k=False, e=0.25, shortcut=False),
        )
        self.down3 = nn.Sequential(Conv(w.p3, w.p3, 3, 2), C3k2(w.p3, w.p4, 1, c3k=False, e=0.25, shortcut=False))
        self.down4 = nn.Sequential(Conv(w.p4, w.p4, 3, 2), A2C2f(w.p4, w.p4, 2, attention=attention[0], area=4))
        self.down5 = nn.Sequential(Conv(w.p4, w.p5, 3, 2), A2C2f(w.p5, w.p5, 2, attention=attention[1], area=1))
        self.up = nn.Upsample(scale_factor=2, mode="nearest")
        self.top4 = A2C2f(w.p5 + w.p4, w.p4, 1, attention=False)
        self.top3 = A2C2f(w.p4 + w.p4, w.p3, 1, attention=False)
        self.bot4_down = Conv(w.p3, w.p3, 3, 2)
        self.bot4 = A2C2f(w.p3 + w.p4, w.p4, 1, attention=False)
        self.bot5_down = Conv(w.p4, w.p4, 3, 2)
        self.bot5 = C3k2(w.p4 + w.p5, w.p5, 1, c3k=True)
        self.channels = (w.p3, w.p4, w.p5)

    def forward(self, x: torch.Tensor) -> list[torch.Tensor]:
        x2 = self.stem(x)  # stride 4
        c3 = self.down3(x2)  # stride 8
        c4 = self.down4(c3)  # stride 16
        c5 = self.down5(c4)  # stride 32
        t4 = self.top4(torch.cat((self.up(c5), c4), 1))
        p3 = self.top3(torch.cat((self.up(t4), c3), 1))
        p4 = self.bot4(torch.cat((self.bot4_down(p3), t4), 1))
        p5 = self.bot5(torch.cat((self.bot5_down(p4), c5), 1))
        return [p3, p4, p5]


def make_anchors(shapes: list[tuple[int, int]], strides: tuple[int, ...], device: torch.device | None = None) -> tuple[torch.Tensor, torch.Tensor]:
    """Anchor points at cell centres, in grid units of their level, and each anchor's stride.

    Returns
    -------
    points : (A, 2) tensor, ``(x, y)``
    stride : (A, 1) tensor, pixels per grid unit
    """
    points, stride = [], []
    for (h, w), s in zip(shapes, strides, strict=True):
        sy, sx = torch.meshgrid(torch.arange(h, device=device) + 0.5, torch.arange(w, device=device) + 0.5, indexing="ij")
        points.append(torch.stack((sx, sy), -1).view(-1, 2))
        stride.append(torch.full((h * w, 1), float(s), device=device))
    return torch.cat(points).float(), torch.cat(stride)


class Head(nn.Module):
    """Decoupled anchor-free head: box (DFL), score, keypoints and yaw per anchor."""

    def __init__(self, ch: tuple[int, ...], w: Widths, variant: Variant) -> None:
        super().__init__()
        self.reg_max = w.reg_max
        c2 = max(16, ch[0] // 4, 4 * w.reg_max)
        c3 = max(ch[0], 16)
        self.box = nn.ModuleList(nn.Sequential(Conv(c, c2, 3), Conv(c2, c2, 3), nn.Conv2d(c2, 4 * w.reg_max, 1)) for c in ch)
        self.cls = nn.ModuleList(
            nn.Sequential(Conv(c, c, 3, g=c), Conv(c, c3, 1), Conv(c3, c3, 3, g=c3), Conv(c3, c3, 1), nn.Conv2d(c3, 1, 1)) for c in ch
        )
        self.kpt_feat = nn.ModuleList(nn.Sequential(Conv(c, w.kpt, 3), Conv(w.kpt, w.kpt, 3)) for c in ch)
        self.kpt_out = nn.ModuleList(nn.Conv2d(w.kpt, 3 * NUM_KEYPOINTS, 1) for _ in ch)
        self.yaw_feat = nn.ModuleList(Conv(c, w.yaw, 3) for c in ch)
        enhance = OFEM if variant.ofem else Projection
        self.yaw_enhance = nn.ModuleList(enhance(w.yaw + w.kpt, w.yaw) for _ in ch)
        self.yaw_out = nn.ModuleList(nn.Conv2d(w.yaw, YAW_BINS, 1) for _ in ch)
        self.register_buffer("dfl_bins", torch.arange(w.reg_max, dtype=torch.float32), persistent=False)

    def init_biases(self, image_hw: tuple[int, int]) -> None:
        """Start with few confident anchors and unit box distances (YOLO practice)."""
        for box, cls, s in zip(self.box, self.cls, STRIDES, strict=True):
            box[-1].bias.data[:] = 1.0
            cells = (image_hw[0] / s) * (image_hw[1] / s)
            cls[-1].bias.data[:] = math.log(5.0 / cells)

    def forward(self, feats: list[torch.Tensor]) -> dict[str, torch.Tensor]:
        """Raw outputs flattened over anchors: ``box_dist (B, A, 4*reg_max)``, ``score_logit (B, A)``,
        ``kpt_raw (B, A, 6, 3)``, ``yaw_logit (B, A, 360)``; plus the level shapes."""
        out = self.shared_features(feats)
        out["yaw_logit"] = self.yaw_logits(feats, out.pop("kfeats"))
        return out

    def yaw_logits(self, feats: list[torch.Tensor], kfeats: list[torch.Tensor]) -> torch.Tensor:
        """The orientation branch: own features fused with the keypoint features, enhanced, then
        360 bin logits per anchor, ``(B, A, 360)``."""
        yaw = []
        for i, (x, kf) in enumerate(zip(feats, kfeats, strict=True)):
            fused = torch.cat((self.yaw_feat[i](x), kf), 1)
            yaw.append(self.yaw_out[i](self.yaw_enhance[i](fused)).flatten(2))
        return torch.cat(yaw, 2).transpose(1, 2)

    def shared_features(self, feats: list[torch.Tensor]) -> dict[str, torch.Tensor | list[torch.Tensor]]:
        """Everything but the yaw logits, plus the keypoint features the orientation branch fuses."""
        box, cls, kpt, kfeats = [], [], [], []
        for i, x in enumerate(feats):
            box.append(self.box[i](x).flatten(2))
            cls.append(self.cls[i](x).flatten(2))
            kf = self.kpt_feat[i](x)
            kfeats.append(kf)
            kpt.append(self.kpt_out[i](kf).flatten(2))
        b = feats[0].shape[0]
        return {
            "box_dist": torch.cat(box, 2).transpose(1, 2),
            "score_logit": torch.cat(cls, 2)[:, 0],
            "kpt_raw": torch.cat(kpt, 2).transpose(1, 2).reshape(b, -1, NUM_KEYPOINTS, 3),
            "kfeats": kfeats,
        }

    def decode_boxes(self, box_dist: torch.Tensor, points: torch.Tensor, stride: torch.Tensor) -> torch.Tensor:
        """DFL expectation to ``xyxy`` in pixels. ``box_dist (B, A, 4*reg_max)`` -> ``(B, A, 4)``."""
        b, a, _ = box_dist.shape
        dist = box_dist.view(b, a, 4, self.reg_max).softmax(-1) @ self.dfl_bins  # (B, A, 4) grid units
        lt, rb = dist[..., :2], dist[..., 2:]
        return torch.cat((points - lt, points + rb), -1) * stride


def decode_keypoints(kpt_raw: torch.Tensor, points: torch.Tensor, stride: torch.Tensor) -> torch.Tensor:
    """``(B, A, 6, 3)`` raw -> ``(u, v)`` pixels and the visibility logit (unchanged)."""
    uv = (kpt_raw[..., :2] * 2.0 + (points[:, None, :] - 0.5)) * stride[:, None, :]
    return torch.cat((uv, kpt_raw[..., 2:]), -1)


class UMCP(nn.Module):
    """The whole network. ``forward`` returns raw training outputs; ``predict`` decoded ones."""

    def __init__(self, variant: Variant, widths: Widths = Widths(), image_hw: tuple[int, int] = (288, 384)) -> None:
        super().__init__()
        self.variant = variant
        widths = dataclasses.replace(widths, kpt=variant.kpt_width)
        self.widths = widths
        self.backbone = Backbone(widths, variant.attention)
        self.head = Head(self.backbone.channels, widths, variant)
        self.head.init_biases(image_hw)

    def forward(self, images: torch.Tensor, with_yaw: bool = True) -> dict[str, torch.Tensor]:
        """``images (B, 3, H, W)`` float in [0, 1], H and W multiples of 32.

        ``with_yaw=False`` skips the orientation branch (stage 1 does not train it).
        """
        feats = self.backbone(images)
        if with_yaw:
            out = self.head(feats)
        else:
            out = self.head.shared_features(feats)
            out.pop("kfeats")
        points, stride = make_anchors([f.shape[2:] for f in feats], STRIDES, images.device)
        out["points"], out["stride"] = points, stride
        return out

    def predict(self, images: torch.Tensor) -> dict[str, torch.Tensor]:
        """Decoded outputs per anchor (what the ONNX model returns).

        Returns
        -------
        dict with ``boxes (B, A, 4)`` xyxy pixels of the input, ``scores (B, A)`` in [0, 1],
        ``keypoints (B, A, 6, 3)`` as (u, v) pixels and visibility in [0, 1], and
        ``yaw_logits (B, A, 360)`` (softmax gives the yaw distribution over one-degree bins).
        """
        out = self.forward(images)
        kpts = decode_keypoints(out["kpt_raw"], out["points"], out["stride"])
        return {
            "boxes": self.head.decode_boxes(out["box_dist"], out["points"], out["stride"]),
            "scores": out["score_logit"].sigmoid(),
            "keypoints": torch.cat((kpts[..., :2], kpts[..., 2:].sigmoid()), -1),
            "yaw_logits": out["yaw_logit"],
        }

    def orientation_parameters(self) -> list[nn.Parameter]:
        """Parameters of the orientation branch (trained alone in stage 2)."""
        mods = [self.head.yaw_feat, self.head.yaw_enhance, self.head.yaw_out]
        return [p for m in mods for p in m.parameters()]


def build_model(name: str = "umcp", image_hw: tuple[int, int] = (288, 384), widths: Widths | None = None) -> UMCP:
    """A freshly initialised network of the registered variant ``name``."""
    return UMCP(get_variant(name), widths or Widths(), image_hw)

