"""Reading the rendered dataset's COCO files (numpy-free, torch-free)."""

from __future__ import annotations

import json
from pathlib import Path

from trolleybot.settings import KEYPOINT_NAMES

UNSEEN_FAMILY_SPLIT = "unseen_family"
"""The split of images whose trolleys are all of one build family never used in training (absent
from datasets rendered before families were held out)."""


def annotation_path(data_dir: Path, split: str) -> Path:
    """The COCO keypoints file of one split, ``data_dir/annotations/{split}.json``."""
    return Path(data_dir) / "annotations" / f"{split}.json"


def has_split(data_dir: Path, split: str) -> bool:
    """Whether the dataset in ``data_dir`` has an annotation file for ``split``."""
    return annotation_path(data_dir, split).is_file()


def load_coco(data_dir: Path, split: str) -> dict:
    """The COCO annotation file of ``split``, checked for the shape every reader relies on: a
    JSON object with ``images``, ``annotations`` and a non-empty ``categories`` list, images and
    annotations that are objects with their ids.

    Raises ``FileNotFoundError`` (no such split: render the dataset first) and ``ValueError``
    naming the file and what is wrong."""
    path = annotation_path(data_dir, split)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no annotations for split {split!r} (render the dataset first, or check the folder)")
    try:
        coco = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise ValueError(f"{path}: not valid JSON ({e})") from None
    if not isinstance(coco, dict):
        raise ValueError(f"{path}: a COCO file is a JSON object, this one is a {type(coco).__name__}")
    for key in ("images", "annotations", "categories"):
        if not isinstance(coco.get(key), list):
            raise ValueError(f"{path}: '{key}' must be a list")
    if not coco["categories"] or not isinstance(coco["categories"][0], dict) or not isinstance(coco["categories"][0].get("keypoints"), list):
        raise ValueError(f"{path}: 'categories' must hold the trolley with its keypoint names")
    ids = {"images": "id", "annotations": "image_id"}
    for key, field in ids.items():
        bad = next((i for i, r in enumerate(coco[key]) if not isinstance(r, dict) or not isinstance(r.get(field), int)), None)
        if bad is not None:
            raise ValueError(f"{path}: {key}[{bad}] is not an object with an integer '{field}'")
    known = {r["id"] for r in coco["images"]}
    stray = next((a["image_id"] for a in coco["annotations"] if a["image_id"] not in known), None)
    if stray is not None:
        raise ValueError(f"{path}: an annotation points at image {stray}, which the file does not list")
    return coco


def read_coco(data_dir: Path, split: str) -> tuple[list[dict], list[list[dict]]]:
    """Image records (sorted by id) and each image's annotations, for one split.

    Raises ``FileNotFoundError`` when the split has no annotation file and ``ValueError`` when
    its keypoints are not the model's.
    """
    coco = load_coco(data_dir, split)
    path = annotation_path(data_dir, split)
    names = coco["categories"][0]["keypoints"]
    if list(names) != list(KEYPOINT_NAMES):
        raise ValueError(f"{path}: keypoints {names} differ from the model's {list(KEYPOINT_NAMES)}")
    records = sorted(coco["images"], key=lambda r: r["id"])
    by_image: dict[int, list[dict]] = {r["id"]: [] for r in records}
    for a in coco["annotations"]:
        by_image[a["image_id"]].append(a)
    return records, [by_image[r["id"]] for r in records]
