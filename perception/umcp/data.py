"""Training data: the rendered dataset letterboxed once into a cache, batches and augmentation.

The first use of a split decodes its JPEGs, letterboxes them to the network input and stores them
as one ``uint8`` array in ``DIR/cache/`` (written to a temporary name, then renamed, so an
interrupted run never leaves a half cache). Labels are read from the COCO files each time.

Augmentation (training only, fresh every epoch): horizontal flip that swaps left/right keypoints
and mirrors yaw, exposure / contrast / colour gains, sensor noise and blur. No translation or
scaling: a camera-frame yaw target depends on where the trolley is in the image, so geometric
augmentation would favour one side of the yaw-target ablation.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
import torch

from trolleybot.perception.coco import read_coco
from trolleybot.perception.image_file import read_colour
from trolleybot.perception.letterbox import Letterbox, letterbox_image
from trolleybot.perception.yaw_bins import gaussian_targets, onehot_targets
from trolleybot.settings import FLIP_PAIRS, KEYPOINT_NAMES


@dataclass
class Split:
    """One split in network-input pixels.

    Attributes
    ----------
    images : (N, H, W, 3) uint8 array, RGB, letterboxed
    boxes : list of (M_i, 4) float arrays, xyxy input pixels
    keypoints : list of (M_i, 6, 3) float arrays, (u, v) input pixels and visibility 0/1
    yaw_observation_deg, yaw_camera_deg : list of (M_i,) arrays, degrees
    records : list of the COCO image records; ``annotations`` list of per-image COCO annotations
    letterbox : the mapping from camera image to input
    """

    images: np.ndarray
    boxes: list[np.ndarray]
    keypoints: list[np.ndarray]
    yaw_observation_deg: list[np.ndarray]
    yaw_camera_deg: list[np.ndarray]
    records: list[dict]
    annotations: list[list[dict]]
    letterbox: Letterbox

    def __len__(self) -> int:
        return len(self.records)

    def subset(self, indices: list[int] | np.ndarray) -> Split:
        """The images at ``indices`` (in that order)."""
        idx = [int(i) for i in indices]

        def pick(xs):
            return [xs[i] for i in idx]

        return Split(
            np.asarray(self.images)[idx],
            pick(self.boxes),
            pick(self.keypoints),
            pick(self.yaw_observation_deg),
            pick(self.yaw_camera_deg),
            pick(self.records),
            pick(self.annotations),
            self.letterbox,
        )


def load_split(data_dir: Path, split: str, input_hw: tuple[int, int], limit: int | None = None) -> Split:
    """Load (building the cache on first use) one split at ``input_hw = (H, W)``."""
    data_dir = Path(data_dir)
    records, anns = read_coco(data_dir, split)
    if limit is not None:
        records, anns = records[:limit], anns[:limit]
    if not records:
        raise ValueError(f"{data_dir}: split {split!r} has no images")
    h0, w0 = records[0]["height"], records[0]["width"]
    lb = Letterbox.fit((h0, w0), input_hw)
    cache = data_dir / "cache" / f"{split}_{input_hw[1]}x{input_hw[0]}_{len(records)}.npy"
    if cache.exists():
        images = np.load(cache, mmap_mode="r")
    else:
        cache.parent.mkdir(exist_ok=True)
        images = np.empty((len(records), input_hw[0], input_hw[1], 3), np.uint8)
        for i, r in enumerate(records):
            rgb = read_colour(data_dir / r["file_name"])
            if rgb.shape[:2] != (h0, w0):
                raise ValueError(f"{r['file_name']}: {rgb.shape[1]}x{rgb.shape[0]}, expected {w0}x{h0} like the rest of the split")
            images[i] = letterbox_image(rgb, input_hw)[0]
        # a name of this process's own: several training processes may build the same cache at once
        tmp = cache.with_suffix(f".{os.getpid()}.tmp.npy")
        np.save(tmp, images)
        os.replace(tmp, cache)
    boxes, kpts, yaw_obs, yaw_cam = [], [], [], []
    for a_list in anns:
        b = np.array([a["bbox"] for a in a_list], np.float64).reshape(-1, 4)
        xyxy = np.concatenate((lb.edges_to_input(b[:, :2]), lb.edges_to_input(b[:, :2] + b[:, 2:])), 1)
        k = np.array([a["keypoints"] for a in a_list], np.float64).reshape(-1, len(KEYPOINT_NAMES), 3)
        k[..., :2] = lb.points_to_input(k[..., :2])
        k[..., 2] = (k[..., 2] > 0).astype(np.float64)
        boxes.append(xyxy.astype(np.float32))
        kpts.append(k.astype(np.float32))
        yaw_obs.append(np.array([a["observation_angle_deg"] for a in a_list], np.float64))
        yaw_cam.append(np.array([a["yaw_deg"] for a in a_list], np.float64))
    return Split(images, boxes, kpts, yaw_obs, yaw_cam, records, anns, lb)


FLIP_INDEX = np.arange(len(KEYPOINT_NAMES))
for _a, _b in FLIP_PAIRS:
    FLIP_INDEX[_a], FLIP_INDEX[_b] = _b, _a


def flip_sample(image: np.ndarray, boxes: np.ndarray, kpts: np.ndarray, yaw_deg: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Mirror an input image left-right with its labels.

    The mirror of the scene swaps the trolley's left and right keypoints, and mirrors both yaw
    conventions (camera-frame yaw and observation angle) to their negatives.
    """
    w = image.shape[1]
    image = image[:, ::-1]
    boxes = boxes.copy()
    boxes[:, [0, 2]] = w - boxes[:, [2, 0]]
    kpts = kpts[:, FLIP_INDEX].copy()
    kpts[..., 0] = np.where(kpts[..., 2] > 0, (w - 1) - kpts[..., 0], 0.0)
    return image, boxes, kpts, -yaw_deg


def photometric(image: np.ndarray, rng: np.random.Generator, strength: float = 1.0) -> np.ndarray:
    """Exposure, contrast, colour gains (white balance), sensor noise, occasional blur (focus or
    motion) and JPEG loss on a uint8 RGB image.

    ``strength`` scales every effect's size and chance (0: none; 1: the default ranges). The
    draws are the same whatever the strength, so strengths compare on the same randomness.
    """
    s = strength
    x = image.astype(np.float32)
    gain = (1 + s * (rng.uniform(0.7, 1.3) - 1)) * (1 + s * (rng.uniform(0.92, 1.08, 3) - 1))
    contrast = 1 + s * (rng.uniform(0.8, 1.2) - 1)
    mean = x.mean()
    x = (x - mean) * contrast + mean
    x = x * gain[None, None, :]
    if rng.random() < min(1.0, 0.5 * s):
        x += rng.normal(0.0, s * rng.uniform(1.0, 6.0), x.shape).astype(np.float32)
    x = np.clip(x, 0, 255).astype(np.uint8)
    u = rng.random()
    if u < 0.15 * s:
        x = cv2.GaussianBlur(x, (0, 0), rng.uniform(0.5, 1.2))
    elif u < 0.25 * s:
        k = int(rng.integers(3, 7))
        kernel = np.zeros((k, k), np.float32)
        kernel[k // 2, :] = 1.0 / k
        if rng.random() < 0.5:
            kernel = kernel.T
        x = cv2.filter2D(x, -1, kernel)
    if rng.random() < min(1.0, 0.3 * s):  # compression of a camera stream sent over the network
        ok, buf = cv2.imencode(".jpg", x, [cv2.IMWRITE_JPEG_QUALITY, int(rng.integers(35, 90))])
        if ok:
            x = cv2.imdecode(buf, cv2.IMREAD_UNCHANGED)
    return x


@dataclass(frozen=True)
class TargetSpec:
    """How yaw labels become targets for a variant."""

    yaw_target: str  # "observation" or "camera"
    yaw_loss: str  # "kl" or "onehot"
    sigma_deg: float


def make_batch(
    split: Split,
    indices: np.ndarray,
    spec: TargetSpec,
    rng: np.random.Generator | list[np.random.Generator] | None,
    uint8_images: bool = False,
    augment: float = 1.0,
) -> dict[str, torch.Tensor]:
    """Tensors for ``indices``; augmented when ``rng`` is given (one generator for the batch, or
    one per image, which makes an image's augmentation independent of its batch-mates), with the
    photometric effects at ``augment`` strength.

    Returns ``images (B, 3, H, W)`` float in [0, 1] (uint8 in [0, 255] with ``uint8_images``,
    for a cheaper hand-over between processes), ``boxes (B, M, 4)``, ``mask (B, M)``,
    ``keypoints (B, M, 6, 3)``, ``yaw_target (B, M, 360)``, ``yaw_deg (B, M)`` (the spec's
    convention) and both conventions as ``yaw_observation_deg`` / ``yaw_camera_deg``.
    """
    imgs, bxs, kps, yaws_obs, yaws_cam = [], [], [], [], []
    rngs = rng if isinstance(rng, list) else [rng] * len(indices)
    if len(rngs) != len(indices):
        raise ValueError(f"{len(rngs)} generators for {len(indices)} images")
    for i, rng in zip(indices, rngs, strict=True):
        img = np.asarray(split.images[i])
        b, k = split.boxes[i], split.keypoints[i]
        y_obs, y_cam = split.yaw_observation_deg[i], split.yaw_camera_deg[i]
        if rng is not None:
            if rng.random() < 0.5:
                img, b, k, y_obs = flip_sample(img, b, k, y_obs)
                y_cam = -y_cam  # both conventions mirror the same way
            img = photometric(img, rng, augment)
        imgs.append(np.ascontiguousarray(img))
        bxs.append(b)
        kps.append(k)
        yaws_obs.append(y_obs)
        yaws_cam.append(y_cam)
    m = max(1, max(len(b) for b in bxs))
    n = len(indices)
    boxes = np.zeros((n, m, 4), np.float32)
    mask = np.zeros((n, m), bool)
    kpts = np.zeros((n, m, len(KEYPOINT_NAMES), 3), np.float32)
    yaw_obs = np.zeros((n, m), np.float64)
    yaw_cam = np.zeros((n, m), np.float64)
    for j, (b, k, yo, yc) in enumerate(zip(bxs, kps, yaws_obs, yaws_cam, strict=True)):
        boxes[j, : len(b)] = b
        mask[j, : len(b)] = True
        kpts[j, : len(k)] = k
        yaw_obs[j, : len(yo)] = yo
        yaw_cam[j, : len(yc)] = yc
    yaw = yaw_obs if spec.yaw_target == "observation" else yaw_cam
    flat = yaw.reshape(-1)
    targets = gaussian_targets(flat, spec.sigma_deg) if spec.yaw_loss == "kl" else onehot_targets(flat)
    images = torch.from_numpy(np.stack(imgs)).permute(0, 3, 1, 2)
    images = images if uint8_images else images.float().div_(255.0)
    return {
        "images": images.contiguous(),
        "boxes": torch.from_numpy(boxes),
        "mask": torch.from_numpy(mask),
        "keypoints": torch.from_numpy(kpts),
        "yaw_target": torch.from_numpy(targets.reshape(n, m, -1)),
        "yaw_deg": torch.from_numpy(yaw),
        "yaw_observation_deg": torch.from_numpy(yaw_obs),
        "yaw_camera_deg": torch.from_numpy(yaw_cam),
    }
