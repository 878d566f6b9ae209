"""`trolleybot dataset show`: a contact sheet of labelled images (boxes, keypoints, yaw arrows)."""

from __future__ import annotations

import math
from pathlib import Path

import cv2
import numpy as np

from trolleybot.perception.coco import load_coco
from trolleybot.report import write_image

# BGR per keypoint: handles red/blue, rear wheels yellow/cyan, front wheels magenta/green
KEYPOINT_COLOURS = ((0, 0, 255), (255, 0, 0), (0, 255, 255), (255, 255, 0), (255, 0, 255), (0, 200, 0))


def draw_annotation(img: np.ndarray, ann: dict, K: np.ndarray, optical2world: np.ndarray, camera_ground_yaw: float) -> None:
    """Draw one COCO annotation onto BGR ``img``: visible-region box, keypoints (filled where
    visible, hollow where occluded), and the trolley's heading as an arrow on the floor."""
    x, y, w, h = ann["bbox"]
    colour = (40, 220, 40) if ann["state"] == "idle" else (40, 140, 255)
    cv2.rectangle(img, (int(x), int(y)), (int(x + w), int(y + h)), colour, 1)
    kps = np.array(ann["keypoints"], dtype=float).reshape(-1, 3)
    for i, (u, v, vis) in enumerate(kps):
        if vis == 2:
            cv2.circle(img, (int(round(u)), int(round(v))), 4, KEYPOINT_COLOURS[i], -1)
        elif vis == 1:
            cv2.circle(img, (int(round(u)), int(round(v))), 4, KEYPOINT_COLOURS[i], 1)
    # heading arrow: from the trolley centre 0.6 m along its yaw, on the floor
    gx, gy = ann["position_in_ground_m"]
    yaw = math.radians(ann["yaw_deg"])
    cam_xy, c, s = optical2world[:2, 3], math.cos(camera_ground_yaw), math.sin(camera_ground_yaw)
    rot = np.array([[c, -s], [s, c]])
    pts_ground = np.array([[gx, gy], [gx + 0.6 * math.cos(yaw), gy + 0.6 * math.sin(yaw)]])
    pts_world = np.column_stack([pts_ground @ rot.T + cam_xy, np.zeros(2)])
    world2optical = np.linalg.inv(optical2world)
    p = pts_world @ world2optical[:3, :3].T + world2optical[:3, 3]
    if (p[:, 2] > 0.1).all():
        uv = (p[:, :2] / p[:, 2:3]) @ K[:2, :2].T + K[:2, 2]
        a, b = (tuple(int(round(v)) for v in q) for q in uv)
        cv2.arrowedLine(img, a, b, (0, 0, 0), 3, tipLength=0.3)
        cv2.arrowedLine(img, a, b, (255, 255, 255), 1, tipLength=0.3)
    label = f"{ann['yaw_deg']:.0f}deg {ann['distance_m']:.1f}m v{ann['visibility']:.2f}"
    cv2.putText(img, label, (int(x), max(10, int(y) - 3)), cv2.FONT_HERSHEY_SIMPLEX, 0.4, colour, 1, cv2.LINE_AA)
    cv2.putText(img, ann.get("family", ""), (int(x), max(22, int(y) + 12)), cv2.FONT_HERSHEY_SIMPLEX, 0.4, colour, 1, cv2.LINE_AA)


def choose_images(images: list[dict], by_image: dict[int, list[dict]], n: int, rng: np.random.Generator, family: str | None = None) -> list[int]:
    """Indices of up to ``n`` images: with ``family``, only images showing that build family;
    without, every family in turn (so each appears on the sheet), then any image."""
    families_of = [{a.get("family", "unknown") for a in by_image.get(img["id"], [])} for img in images]
    order = [int(k) for k in rng.permutation(len(images))]
    if family is not None:
        return [k for k in order if family in families_of[k]][:n]
    pools: dict[str, list[int]] = {}
    for k in order:
        for f in sorted(families_of[k]):
            pools.setdefault(f, []).append(k)
    chosen: list[int] = []
    while len(chosen) < n and any(pools.values()):
        for f in sorted(pools):
            while pools[f] and pools[f][0] in chosen:
                pools[f].pop(0)
            if pools[f] and len(chosen) < n:
                chosen.append(pools[f].pop(0))
    chosen += [k for k in order if k not in chosen][: n - len(chosen)]
    return chosen


def contact_sheet(data_dir: Path, out_path: Path, n: int = 16, split: str = "train", seed: int = 0, columns: int = 4, family: str | None = None) -> Path:
    """Write a PNG grid of ``n`` images of ``split`` with their labels drawn, each trolley named
    by its build family; ``family`` keeps only images that show that family.

    Raises
    ------
    ValueError
        When the split has no images, or none with ``family``.
    """
    coco = load_coco(data_dir, split)
    by_image: dict[int, list[dict]] = {}
    for ann in coco["annotations"]:
        by_image.setdefault(ann["image_id"], []).append(ann)
    images = coco["images"]
    if not images:
        raise ValueError(f"{data_dir}: split {split!r} has no images")
    rng = np.random.default_rng(seed)
    chosen = choose_images(images, by_image, n, rng, family)
    if not chosen:
        raise ValueError(f"{data_dir}: split {split!r} has no image with a trolley of family {family!r}")
    tiles = []
    for k in chosen:
        info = images[int(k)]
        img = cv2.imread(str(data_dir / info["file_name"]))
        if img is None:
            raise ValueError(f"{data_dir / info['file_name']}: cannot read image")
        K = np.array(info["camera"]["K"])
        optical2world = np.array(info["camera"]["optical2world"])
        forward = optical2world[:3, 2]
        ground_yaw = math.atan2(forward[1], forward[0])
        for ann in by_image.get(info["id"], []):
            draw_annotation(img, ann, K, optical2world, ground_yaw)
        cv2.putText(img, f"#{info['id']} n={info['trolley_count']}", (6, 18), cv2.FONT_HERSHEY_SIMPLEX, 0.55, (0, 0, 0), 2, cv2.LINE_AA)
        cv2.putText(img, f"#{info['id']} n={info['trolley_count']}", (6, 18), cv2.FONT_HERSHEY_SIMPLEX, 0.55, (255, 255, 255), 1, cv2.LINE_AA)
        tiles.append(img)
    h, w = tiles[0].shape[:2]
    while len(tiles) % columns:
        tiles.append(np.zeros((h, w, 3), np.uint8))
    rows = [np.hstack(tiles[i : i + columns]) for i in range(0, len(tiles), columns)]
    sheet = np.vstack(rows)
    out_path.parent.mkdir(parents=True, exist_ok=True)
    write_image(out_path, sheet)
    return out_path
