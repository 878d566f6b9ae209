"""`trolleybot dataset check`: integrity of a rendered dataset and a statistics report."""

from __future__ import annotations

import json
from collections import Counter
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import cv2  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from trolleybot.perception.coco import load_coco
from trolleybot.perception.image_file import colour_problem
from trolleybot.report import atomic_path, write_text
from trolleybot.settings import KEYPOINT_NAMES  # noqa: E402

SPLITS = ("train", "val", "test")
UNSEEN_SPLIT = "unseen_family"  # optional: datasets rendered before build families lack it
VISIBILITY_BINS = ((">80%", 0.8, 1.01), ("40-80%", 0.4, 0.8), ("<40%", 0.0, 0.4))
DISTANCE_BINS = (("1-3 m", 1.0, 3.0), ("3-6 m", 3.0, 6.0), ("6-9 m", 6.0, 9.0), ("9-12 m", 9.0, 12.0 + 1e-9))


class DatasetError(ValueError):
    """A dataset that fails its integrity check; the message lists every problem found."""


def _load_split(data_dir: Path, split: str) -> dict:
    """The split's COCO file through the shared check (``perception.coco.load_coco``)."""
    try:
        return load_coco(data_dir, split)
    except (FileNotFoundError, ValueError) as e:
        raise DatasetError(str(e)) from None


def image_problem(path: Path, width: int, height: int) -> str:
    """Why the image file ``path`` is not a whole, readable image of ``width`` x ``height``, or ""."""
    data = path.read_bytes()
    why = colour_problem(data)
    if why:
        return why
    img = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_COLOR)
    if img is None:
        return "not a readable image"
    if img.shape[:2] != (height, width):
        return f"is {img.shape[1]}x{img.shape[0]} but its record says {width}x{height}"
    return ""


def check_integrity(data_dir: Path) -> dict[str, dict]:
    """Check every split of ``data_dir``; returns the COCO dicts.

    Checks: files exist and are whole images of their recorded size; image and annotation ids unique across splits; splits disjoint;
    annotations point at images of their split; the category lists the 6 keypoints; each
    labelled-visible keypoint lies inside its box; boxes inside the image; values in range; the
    held-out build family (``dataset.json``) never in train / val / test, and the
    ``unseen_family`` split holding that family alone.

    Raises
    ------
    DatasetError
        Listing each problem with the file and the id it concerns.
    """
    problems: list[str] = []
    splits = {s: _load_split(data_dir, s) for s in SPLITS}
    if (data_dir / "annotations" / f"{UNSEEN_SPLIT}.json").is_file():
        splits[UNSEEN_SPLIT] = _load_split(data_dir, UNSEEN_SPLIT)
    held_out = _held_out_family(data_dir)
    seen_images: dict[int, str] = {}
    seen_anns: set[int] = set()
    for split, coco in splits.items():
        path = data_dir / "annotations" / f"{split}.json"
        cats = coco["categories"]
        if len(cats) != 1 or cats[0].get("keypoints") != list(KEYPOINT_NAMES):
            problems.append(f"{path}: categories must be one 'trolley' with keypoints {list(KEYPOINT_NAMES)}")
        sizes = {}
        for img in coco["images"]:
            iid = img.get("id")
            if iid in seen_images:
                problems.append(f"{path}: image id {iid} also in split '{seen_images[iid]}'" if seen_images[iid] != split else f"{path}: image id {iid} repeated")
            seen_images[iid] = split
            sizes[iid] = (img.get("width", 0), img.get("height", 0))
            file = data_dir / str(img.get("file_name", ""))
            if not file.is_file():
                problems.append(f"{path}: image {iid}: file {img.get('file_name')!r} does not exist")
                continue
            why = image_problem(file, *sizes[iid])
            if why:
                problems.append(f"{path}: image {iid}: {img.get('file_name')}: {why}")
        for ann in coco["annotations"]:
            aid = ann.get("id")
            if aid in seen_anns:
                problems.append(f"{path}: annotation id {aid} repeated")
            seen_anns.add(aid)
            iid = ann.get("image_id")
            if iid not in sizes:
                problems.append(f"{path}: annotation {aid}: image_id {iid} is not an image of this split")
                continue
            bbox = ann.get("bbox")
            kps = ann.get("keypoints")
            if not (isinstance(bbox, list) and len(bbox) == 4 and isinstance(kps, list) and len(kps) == 3 * len(KEYPOINT_NAMES)):
                problems.append(f"{path}: annotation {aid}: bbox must have 4 numbers and keypoints {3 * len(KEYPOINT_NAMES)}")
                continue
            x, y, w, h = bbox
            width, height = sizes[iid]
            if w <= 0 or h <= 0 or x < 0 or y < 0 or x + w > width or y + h > height:
                problems.append(f"{path}: annotation {aid}: bbox {bbox} outside the {width}x{height} image")
            for k, (u, v, vis) in enumerate(np.array(kps, dtype=float).reshape(-1, 3)):
                if vis not in (0, 1, 2):
                    problems.append(f"{path}: annotation {aid}: keypoint {KEYPOINT_NAMES[k]} visibility {vis} not in 0/1/2")
                elif vis == 2 and not (x - 2.5 <= u <= x + w + 1.5 and y - 2.5 <= v <= y + h + 1.5):
                    problems.append(f"{path}: annotation {aid}: visible keypoint {KEYPOINT_NAMES[k]} ({u:.1f}, {v:.1f}) outside its box {bbox}")
            vf = ann.get("visibility")
            if not isinstance(vf, (int, float)) or not 0 < vf <= 1.0 + 1e-6:
                problems.append(f"{path}: annotation {aid}: visibility {vf!r} not in (0, 1]")
            if ann.get("state") not in ("idle", "occupied"):
                problems.append(f"{path}: annotation {aid}: state {ann.get('state')!r} not idle/occupied")
            family = ann.get("family")
            if held_out is not None and (family == held_out) != (split == UNSEEN_SPLIT):
                problems.append(f"{path}: annotation {aid}: family {family!r} in split '{split}' (held-out family: {held_out!r})")
    if problems:
        shown = problems[:50] + ([f"... and {len(problems) - 50} more"] if len(problems) > 50 else [])
        raise DatasetError(f"{data_dir}: {len(problems)} problem(s):\n" + "\n".join(shown))
    return splits


def _held_out_family(data_dir: Path) -> str | None:
    """The held-out build family named in ``dataset.json`` (None for older datasets)."""
    manifest = data_dir / "dataset.json"
    if not manifest.is_file():
        return None
    try:
        families = json.loads(manifest.read_text()).get("families")
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise DatasetError(f"{manifest}: not valid JSON: {e}") from None
    return families.get("held_out") if isinstance(families, dict) else None


def dataset_stats(splits: dict[str, dict]) -> dict:
    """Counts per split and over all: images, instances, visibility bins, states, trolley counts,
    build families and distance bins."""
    out = {}
    for name, anns, images in [(s, c["annotations"], c["images"]) for s, c in splits.items()] + [
        ("all", [a for c in splits.values() for a in c["annotations"]], [i for c in splits.values() for i in c["images"]])
    ]:
        vis = np.array([a["visibility"] for a in anns]) if anns else np.zeros(0)
        out[name] = {
            "images": len(images),
            "instances": len(anns),
            "visibility_bins": {label: int(((vis >= lo) & (vis < hi)).sum()) for label, lo, hi in VISIBILITY_BINS},
            "low_visibility_fraction": float((vis < 0.4).mean()) if len(vis) else 0.0,
            "states": {s: sum(a["state"] == s for a in anns) for s in ("idle", "occupied")},
            "trolley_count": {str(n): sum(i["trolley_count"] == n for i in images) for n in range(4)},
            "families": dict(sorted(Counter(a.get("family", "unknown") for a in anns).items())),
            "distance_bins": {label: sum(lo <= a["distance_m"] < hi for a in anns) for label, lo, hi in DISTANCE_BINS},
        }
    return out


def write_report(data_dir: Path, splits: dict[str, dict], out_dir: Path) -> dict:
    """Write ``stats.md``, ``stats.json`` and ``stats.png`` (histograms) into ``out_dir``."""
    out_dir.mkdir(parents=True, exist_ok=True)
    stats = dataset_stats(splits)
    anns = [a for c in splits.values() for a in c["annotations"]]
    images = [i for c in splits.values() for i in c["images"]]
    fig, axes = plt.subplots(2, 3, figsize=(14, 7.5))
    axes[0, 0].hist([a["distance_m"] for a in anns], bins=24, range=(0, 12.5), color="tab:blue")
    axes[0, 0].set_title("distance (m)")
    axes[0, 1].hist([a["yaw_deg"] for a in anns], bins=36, range=(-180, 180), color="tab:orange")
    axes[0, 1].set_title("yaw in the camera ground frame (deg)")
    axes[0, 2].hist([a["observation_angle_deg"] for a in anns], bins=36, range=(-180, 180), color="tab:brown")
    axes[0, 2].set_title("observation angle (deg)")
    bins = stats["all"]["visibility_bins"]
    axes[1, 0].bar(list(bins), list(bins.values()), color="tab:green")
    axes[1, 0].set_title("visibility fraction")
    counts = stats["all"]["trolley_count"]
    axes[1, 1].bar(list(counts), list(counts.values()), color="tab:purple")
    axes[1, 1].set_title("trolleys per image")
    states = stats["all"]["states"]
    axes[1, 2].bar(list(states), list(states.values()), color="tab:gray")
    axes[1, 2].set_title("state")
    fig.suptitle(f"{data_dir}: {len(images)} images, {len(anns)} trolleys")
    fig.tight_layout()
    with atomic_path(out_dir / "stats.png") as tmp:
        fig.savefig(tmp, dpi=90)
    plt.close(fig)
    lines = [f"# Dataset {data_dir}", "", "| split | images | trolleys | >80% | 40-80% | <40% | <40% share | idle | occupied | 0/1/2/3 per image |", "|---|---|---|---|---|---|---|---|---|---|"]
    for name, s in stats.items():
        vb, st, tc = s["visibility_bins"], s["states"], s["trolley_count"]
        lines.append(
            f"| {name} | {s['images']} | {s['instances']} | {vb['>80%']} | {vb['40-80%']} | {vb['<40%']} | "
            f"{100 * s['low_visibility_fraction']:.1f}% | {st['idle']} | {st['occupied']} | {'/'.join(str(tc[k]) for k in '0123')} |"
        )
    families = sorted({f for st in stats.values() for f in st["families"]})
    lines += ["", "## Trolleys per build family", "", "| split | " + " | ".join(families) + " |", "|---|" + "---|" * len(families)]
    lines += [f"| {name} | " + " | ".join(str(st["families"].get(f, 0)) for f in families) + " |" for name, st in stats.items()]
    lines += ["", "## Trolleys per distance", "", "| split | " + " | ".join(label for label, _, _ in DISTANCE_BINS) + " |", "|---|" + "---|" * len(DISTANCE_BINS)]
    lines += [f"| {name} | " + " | ".join(str(st["distance_bins"][label]) for label, _, _ in DISTANCE_BINS) + " |" for name, st in stats.items()]
    lines += ["", "![histograms](stats.png)", ""]
    write_text(out_dir / "stats.md", "\n".join(lines))
    write_text(out_dir / "stats.json", json.dumps(stats, indent=2) + "\n")
    return stats
