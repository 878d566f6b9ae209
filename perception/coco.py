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


def read_coco(data_dir: Path, split: str) -> tuple[list[dict], list[list[dict]]]:
    """Image records (sorted by id) and each image's annotations, for one split.

    Raises ``FileNotFoundError`` when the split has no annotation file and ``ValueError`` when
    its keypoints are not the model's.
    """
    path = annotation_path(data_dir, split)
    if not path.exists():
        raise FileNotFoundError(f"{path}: no annotations for split {split!r} (render the dataset first)")
    coco = json.loads(path.read_text())
    names = coco["categories"][0]["keypoints"]
    if list(names) != list(KEYPOINT_NAMES):
        raise ValueError(f"{path}: keypoints {names} differ from the model's {list(KEYPOINT_NAMES)}")
    records = sorted(coco["images"], key=lambda r: r["id"])
    by_image: dict[int, list[dict]] = {r["id"]: [] for r in records}
    for a in coco["annotations"]:
        by_image[a["image_id"]].append(a)
    return records, [by_image[r["id"]] for r in records]
