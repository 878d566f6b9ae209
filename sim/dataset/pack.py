"""`trolleybot dataset pack`: a rendered dataset shrunk to travel (to a machine that cannot render).

An accelerator machine lent for minutes has PyTorch but not PyBullet (no wheel for its Python),
and what travels to it is capped (tens of MB). A pack keeps the first ``limit`` images of each
split, each frame scaled to the network input (640x480 -> 384x288 is exactly 0.6, so the
letterbox there is the identity and nothing is lost but pixels the network never sees) and saved
as JPEG; boxes, keypoints, distances and the camera matrix are scaled with it. The result is a
dataset folder like any other: ``dataset check``, ``train`` and ``evaluate`` read it as they read
the original.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import cv2
import numpy as np

from trolleybot.perception.image_file import read_colour


def _scaled_annotation(ann: dict, s: float) -> dict:
    out = dict(ann)
    x, y, w, h = ann["bbox"]
    out["bbox"] = [x * s, y * s, w * s, h * s]
    kps = np.array(ann["keypoints"], float).reshape(-1, 3)
    kps[:, :2] *= s
    out["keypoints"] = [float(v) if k % 3 != 2 else int(v) for k, v in enumerate(kps.ravel())]
    out["area"] = ann["area"] * s * s
    return out


def pack_dataset(data: Path, out: Path, input_wh: tuple[int, int] = (384, 288), limits: dict[str, int] | None = None, quality: int = 85) -> dict:
    """Write the pack of ``data`` into ``out``; returns counts and size.

    Raises
    ------
    ValueError
        When ``out`` exists and is not empty, when a split's frames are not of the input's
        aspect ratio, or when an image is missing.
    """
    data, out = Path(data), Path(out)
    if out.exists() and any(out.iterdir()):
        raise ValueError(f"{out}: not empty; pack into a new folder")
    limits = limits or {}
    (out / "images").mkdir(parents=True)
    (out / "annotations").mkdir()
    counts = {}
    for path in sorted((data / "annotations").glob("*.json")):
        split = path.stem
        coco = json.loads(path.read_text())
        images = sorted(coco["images"], key=lambda r: r["id"])[: limits.get(split, len(coco["images"]))]
        keep = {r["id"] for r in images}
        packed_images = []
        for rec in images:
            w, h = rec["width"], rec["height"]
            s = input_wh[0] / w
            if not math.isclose(h * s, input_wh[1], rel_tol=1e-6):
                raise ValueError(f"{data}: image {rec['id']} is {w}x{h}, not of the aspect of {input_wh[0]}x{input_wh[1]}")
            bgr = cv2.cvtColor(read_colour(data / rec["file_name"], (w, h)), cv2.COLOR_RGB2BGR)
            small = cv2.resize(bgr, input_wh, interpolation=cv2.INTER_AREA)
            cv2.imwrite(str(out / rec["file_name"]), small, [cv2.IMWRITE_JPEG_QUALITY, quality])
            K = np.array(rec["camera"]["K"], float)
            K[:2] *= s
            packed_images.append({**rec, "width": input_wh[0], "height": input_wh[1], "camera": {**rec["camera"], "K": K.tolist()}})
        s = input_wh[0] / images[0]["width"] if images else 1.0
        anns = [_scaled_annotation(a, s) for a in coco["annotations"] if a["image_id"] in keep]
        info = {**coco.get("info", {}), "packed_from": str(data), "packed_input": list(input_wh), "jpeg_quality": quality}
        (out / "annotations" / path.name).write_text(json.dumps({**coco, "info": info, "images": packed_images, "annotations": anns}))
        counts[split] = len(packed_images)
    if (data / "dataset.json").exists():
        manifest = json.loads((data / "dataset.json").read_text())
        manifest["packed"] = {"from": str(data), "input": list(input_wh), "quality": quality, "images": counts}
        (out / "dataset.json").write_text(json.dumps(manifest, indent=2) + "\n")
    size = sum(f.stat().st_size for f in out.rglob("*") if f.is_file())
    return {"images": counts, "bytes": size, "out": str(out)}


def parse_limits(items: list[str] | None) -> dict[str, int]:
    """``["train=3000", "val=300"]`` -> ``{"train": 3000, "val": 300}``; ``ValueError`` naming a bad item."""
    limits = {}
    for item in items or []:
        split, _, n = item.partition("=")
        if not split or not n.isdigit():
            raise ValueError(f"--limit expects SPLIT=N, e.g. train=3000; got {item!r}")
        limits[split] = int(n)
    return limits
