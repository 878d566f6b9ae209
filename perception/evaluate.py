"""`trolleybot evaluate`: the UMCP paper's tables for an ONNX model on a dataset's test split.

The model runs under onnxruntime exactly as on the robot (letterbox, inference, NMS, yaw decoding,
boxes clipped to the image). Yaw is scored in the camera ground frame: a model that predicts the
observation angle is converted with the ray through the trolley's centre from its own keypoints
(``geometry``), so every variant is compared on the quantity the robot uses. Tables are by
visibility, trolley count, state, ground distance and build family; when the dataset has an
``unseen_family`` split (a build family never trained on) the same tables are made for it. Writes
``evaluate.json`` and ``evaluate.md``; the metrics are defined in ``metrics``.
"""

from __future__ import annotations

import contextlib
import math
import time
from pathlib import Path

import numpy as np

from trolleybot.perception.coco import UNSEEN_FAMILY_SPLIT, has_split, read_coco
from trolleybot.perception.geometry import (
    FloorCamera,
    GeometryError,
    camera_yaw_from_observation,
)
from trolleybot.perception.image_file import read_colour
from trolleybot.perception.metrics import (
    DISTANCE_GROUPS,
    ImageResult,
    evaluate,
    family_groups,
    match_image,
)
from trolleybot.perception.onnx_model import UmcpOnnx
from trolleybot.perception.postprocess import NmsConfig, RawDetections, postprocess
from trolleybot.perception.yaw_bins import angular_error_deg
from trolleybot.report import report_header, write_json, write_text
from trolleybot.settings import load_trolley

GROUPS = {
    "visibility": ["vis_gt80", "vis_40_80", "vis_lt40"],
    "count": ["count_1", "count_2", "count_3"],
    "state": ["idle", "occupied"],
    "distance": DISTANCE_GROUPS,
}
"""The fixed groups by kind; build-family groups come from the data (``family_<name>``)."""
GROUP_LABELS = {
    "vis_gt80": "> 80 %",
    "vis_40_80": "40-80 %",
    "vis_lt40": "< 40 %",
    "count_1": "one",
    "count_2": "two",
    "count_3": "three",
    "idle": "idle",
    "occupied": "occupied",
    "dist_1_3": "1-3 m",
    "dist_3_6": "3-6 m",
    "dist_6_9": "6-9 m",
    "dist_9_12": "9-12 m",
    "overall": "overall",
}
ACCURACY_KEYS = ("map50", "map50_95", "pck_0_01", "pck_0_01_visible", "aae_deg", "flip_rate", "swap_rate", "recall")
"""The overall figures ``evaluate.json`` reports for the evaluated split and for ``unseen_family``."""
EVAL_NMS = NmsConfig(score_threshold=0.001, iou_threshold=0.6, max_detections=20)
RUNTIME_SCORE = 0.25  # precision / recall / PCK / AAE / flips / swaps are taken at the runtime's threshold


def camera_frame_yaw(model: UmcpOnnx, det: RawDetections, kpts_image: np.ndarray, camera: FloorCamera, prior: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each detection's yaw in the camera ground frame, and its observation angle (NaN for a
    camera-yaw model). A detection without a usable keypoint keeps NaN and counts as 180 deg off."""
    yaw = np.full(len(det), np.nan)
    obs = np.full(len(det), np.nan)
    for i in range(len(det)):
        if model.yaw_target == "camera":
            yaw[i] = det.yaw_deg[i]
            continue
        obs[i] = det.yaw_deg[i]
        with contextlib.suppress(GeometryError):  # no usable keypoint: NaN, scored 180 deg off
            yaw[i], _ = camera_yaw_from_observation(camera, float(det.yaw_deg[i]), kpts_image[i], det.keypoints[i, :, 2], prior)
    return yaw, obs


def run_model(model: UmcpOnnx, data: Path, records: list[dict], anns: list[list[dict]], prior: np.ndarray) -> tuple[list[ImageResult], list[float], list[float]]:
    """Results per image (camera-frame yaw), plus observation-angle errors and per-frame times."""
    results: list[ImageResult] = []
    obs_err: list[float] = []
    times: list[float] = []
    for rec, a_list in zip(records, anns, strict=True):
        rgb = read_colour(data / rec["file_name"], (rec["width"], rec["height"]) if "width" in rec and "height" in rec else None)
        t0 = time.perf_counter()
        x, lb = model.preprocess(rgb)
        out = model.run(x)
        det = postprocess(out["boxes"], out["scores"], out["keypoints"], out["yaw_logits"], EVAL_NMS)
        times.append(time.perf_counter() - t0)
        boxes = np.concatenate((lb.edges_to_image(det.boxes[:, :2]), lb.edges_to_image(det.boxes[:, 2:])), 1) if len(det) else np.zeros((0, 4))
        kpts = lb.points_to_image(det.keypoints[..., :2]) if len(det) else np.zeros((0, 6, 2))
        camera = FloorCamera.ground_frame(np.array(rec["camera"]["K"]), np.array(rec["camera"]["optical2world"]))
        keep = det.scores >= RUNTIME_SCORE
        yaw = np.full(len(det), np.nan)
        obs = np.full(len(det), np.nan)
        if keep.any():
            sub = RawDetections(det.boxes[keep], det.scores[keep], det.keypoints[keep], det.yaw_probs[keep], det.yaw_deg[keep], det.yaw_sigma_deg[keep])
            yaw[keep], obs[keep] = camera_frame_yaw(model, sub, kpts[keep], camera, prior)
        # NaN yaw where the geometry gave none: scored 180 deg off
        result = ImageResult.from_labels(rec, a_list, "yaw_deg", boxes, det.scores, kpts, yaw)
        results.append(result)
        if model.yaw_target == "observation" and len(det):
            # matched on the clipped boxes, as the tables are
            m = match_image(result.pred_boxes, det.scores, result.gt_boxes)[0]
            for i in np.flatnonzero(keep & (m >= 0)):
                obs_err.append(float(angular_error_deg(obs[i], a_list[m[i]]["observation_angle_deg"])))
    return results, obs_err, times


def latency(model: UmcpOnnx, runs: int = 100) -> dict:
    """onnxruntime inference latency on a fixed input, ms (after warm-up)."""
    x = np.random.default_rng(0).random((1, 3, *model.input_hw), dtype=np.float32)
    for _ in range(10):
        model.run(x)
    ts = []
    for _ in range(runs):
        t0 = time.perf_counter()
        model.run(x)
        ts.append(1000 * (time.perf_counter() - t0))
    return {"median_ms": float(np.median(ts)), "p90_ms": float(np.percentile(ts, 90)), "runs": runs}


def split_labels(data: Path, split: str, limit: int | None = None) -> tuple[list[dict], list[list[dict]]]:
    """Image records and their annotations of one split (the first ``limit`` images if given).

    Raises ``ValueError`` naming the split and the data folder when no image is left, so that no
    report or card is written from an empty evaluation.
    """
    records, anns = read_coco(data, split)
    if limit is not None:
        records, anns = records[:limit], anns[:limit]
    if not records:
        raise ValueError(f"no images to evaluate in split {split!r} of {data}")
    return records, anns


def split_tables(model: UmcpOnnx, data: Path, records: list[dict], anns: list[list[dict]]) -> tuple[dict[str, dict], list[float], list[float]]:
    """The metrics by group (fixed groups, then the build families present) of one split, the
    observation-angle errors (deg) and the per-frame end-to-end times (s)."""
    prior = np.array([k.offset_m for k in load_trolley().keypoints])
    results, obs_err, times = run_model(model, data, records, anns, prior)
    groups = [*(g for gs in GROUPS.values() for g in gs), *family_groups(results)]
    return evaluate(results, groups, RUNTIME_SCORE), obs_err, times


def evaluate_model(model_path: Path, data: Path, split: str = "test", threads: int = 2, limit: int | None = None) -> dict:
    """All tables for one model: detection, keypoints and yaw by group, complexity."""
    records, anns = split_labels(data, split, limit)
    model = UmcpOnnx(model_path, threads=threads)
    table, obs_err, times = split_tables(model, data, records, anns)
    meta = model.metadata
    return {
        "model": str(model_path),
        "variant": model.variant,
        "yaw_target": model.yaw_target,
        "input_hw": list(model.input_hw),
        "images": len(records),
        "groups": table,
        "observation_aae_deg": float(np.mean(obs_err)) if obs_err else None,
        "design": {
            "ofem": meta.get("trolleybot.ofem") == "true",
            "yaw_loss": meta.get("trolleybot.yaw_loss", "?"),
            "yaw_target": model.yaw_target,
        },
        "complexity": {
            "params_m": float(meta.get("trolleybot.params", "nan")) / 1e6,
            "gflops": float(meta.get("trolleybot.flops", "nan")) / 1e9,
            "latency": latency(model),
            "end_to_end_median_ms": 1000 * float(np.median(times)),
            "threads": threads,
            "providers": model.providers,
        },
    }


def unseen_family_tables(model_path: Path, data: Path, threads: int = 2, limit: int | None = None) -> dict | None:
    """``{"images": n, "groups": tables}`` on the ``unseen_family`` split, ``None`` when the
    dataset has no such split (rendered before build families were held out) or it holds no
    image (a small dataset whose blocks all drew training families)."""
    if not has_split(data, UNSEEN_FAMILY_SPLIT) or not read_coco(data, UNSEEN_FAMILY_SPLIT)[0]:
        return None
    records, anns = split_labels(data, UNSEEN_FAMILY_SPLIT, limit)
    table, _, _ = split_tables(UmcpOnnx(model_path, threads=threads), data, records, anns)
    return {"images": len(records), "groups": table}


def accuracy_summary(overall: dict) -> dict:
    """The ``ACCURACY_KEYS`` figures of one ``"overall"`` group table."""
    return {k: overall[k] for k in ACCURACY_KEYS}


def unseen_family_summary(unseen: dict | None) -> dict | None:
    """The overall figures and image count of ``unseen_family_tables``'s result (``None`` stays)."""
    return None if unseen is None else {**accuracy_summary(unseen["groups"]["overall"]), "images": unseen["images"]}


def run_evaluate(model_path: Path, data: Path, out: Path, ablation: list[Path] = (), split: str = "test", threads: int = 2, limit: int | None = None) -> dict:
    """Evaluate the main model (and ablation models), write ``evaluate.json`` and ``evaluate.md``.

    The main model is also evaluated on the ``unseen_family`` split when the dataset has one
    (``limit`` caps both splits). Raises ``ValueError`` before writing anything when a split to evaluate has no image.
    """
    main = evaluate_model(model_path, data, split, threads, limit)
    unseen = {"images": main["images"], "groups": main["groups"]} if split == UNSEEN_FAMILY_SPLIT else unseen_family_tables(model_path, data, threads, limit)
    rows = []
    for p in [model_path, *ablation]:
        r = main if p == model_path else evaluate_model(p, data, split, threads, limit)
        rows.append(
            {
                "model": str(p),
                "variant": r["variant"],
                **r["design"],
                "aae_deg": r["groups"]["overall"]["aae_deg"],
                "observation_aae_deg": r["observation_aae_deg"],
                "groups_aae_deg": {g: v["aae_deg"] for g, v in r["groups"].items()},
            }
        )
    c = main["complexity"]
    report = {
        **report_header("onnxruntime", "numpy", "opencv-python-headless"),
        "data": str(data),
        "split": split,
        "overall": {
            **accuracy_summary(main["groups"]["overall"]),
            "params_m": c["params_m"],
            "gflops": c["gflops"],
            "latency_ms": c["latency"]["median_ms"],
            "unseen_family": unseen_family_summary(unseen),
        },
        "main": main,
        "unseen_family": unseen,
        "ablation": rows,
    }
    out.mkdir(parents=True, exist_ok=True)
    write_json(out / "evaluate.json", report)
    write_text(out / "evaluate.md", markdown(report))
    return report


def _f(v: float | None, digits: int = 3) -> str:
    return "n/a" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.{digits}f}"


def _group_rows(groups: dict[str, dict]) -> list[tuple[str, str, str]]:
    """``(kind, label, name)`` of each group of a table, fixed kinds first, then build families,
    then overall."""
    rows = [(kind, GROUP_LABELS[n], n) for kind, names in GROUPS.items() for n in names]
    rows += [("family", n.removeprefix("family_"), n) for n in sorted(groups) if n.startswith("family_")]
    return [*rows, ("", "overall", "overall")]


def group_tables(groups: dict[str, dict], level: str = "##") -> list[str]:
    """The detection, keypoint and yaw tables of one split's groups, as Markdown lines under
    headings of ``level``."""
    rows = _group_rows(groups)
    lines = [
        f"{level} Detection",
        "",
        "| group | scenario | trolleys | P | R | mAP50 | mAP50-95 |",
        "| --- | --- | ---: | ---: | ---: | ---: | ---: |",
    ]
    for kind, label, n in rows:
        r = groups[n]
        lines.append(f"| {kind} | {label} | {r['instances']} | {_f(r['precision'])} | {_f(r['recall'])} | {_f(r['map50'])} | {_f(r['map50_95'])} |")
    lines += [
        "",
        f"{level} Keypoints: PCK@0.01 of the image diagonal, and left/right swaps",
        "",
        "PCK@0.01 visible (the paper's) is over visible keypoints (v = 2); PCK@0.01 labelled over visible and occluded ones (v > 0). "
        "Swap rate: matched trolleys with a fully visible left/right pair whose keypoints fit the label better mirrored.",
        "",
        "| group | scenario | visible keypoints | PCK@0.01 visible | labelled keypoints | PCK@0.01 labelled | swap candidates | swap rate |",
        "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for kind, label, n in rows:
        r = groups[n]
        lines.append(
            f"| {kind} | {label} | {r['keypoints_visible']} | {_f(r['pck_0_01_visible'])} | {r['keypoints']} | {_f(r['pck_0_01'])} | {r['swap_candidates']} | {_f(r['swap_rate'])} |"
        )
    lines += [
        "",
        f"{level} Yaw: AAE in the camera ground frame (degrees), and flips (error > 135 deg)",
        "",
        "| group | scenario | matched | AAE | p90 | flip rate |",
        "| --- | --- | ---: | ---: | ---: | ---: |",
    ]
    for kind, label, n in rows:
        r = groups[n]
        lines.append(f"| {kind} | {label} | {r['matched']} | {_f(r['aae_deg'], 2)} | {_f(r['yaw_p90_deg'], 1)} | {_f(r['flip_rate'])} |")
    return lines


def markdown(report: dict) -> str:
    """The tables as Markdown."""
    m = report["main"]
    unseen = report["unseen_family"]
    lines = [
        f"# UMCP evaluation: {Path(m['model']).name} on {report['data']} ({report['split']}, {m['images']} images)",
        "",
        f"Command: `{report['command']}`  ",
        f"Machine: {report['machine']['cpu']}, {report['machine']['cpu_count']} CPUs; "
        + ", ".join(f"{k} {v}" for k, v in report["versions"].items()),
        "",
        (
            f"Variant `{m['variant']}`, input {m['input_hw'][1]}x{m['input_hw'][0]}, yaw target `{m['yaw_target']}`. "
            f"P, R, PCK, AAE, flips and swaps at score >= {RUNTIME_SCORE}; mAP over all detections (score >= {EVAL_NMS.score_threshold}). "
            "Predicted boxes are clipped to the image, as the runtime clips them. Distance groups are by ground distance from the camera; "
            "trolleys nearer than 1 m or beyond 12 m count in overall only."
        ),
        "",
        *group_tables(m["groups"]),
        "",
        f"## Unseen build family ({UNSEEN_FAMILY_SPLIT} split)",
        "",
    ]
    if unseen is None:
        lines.append(f"n/a: the dataset has no `{UNSEEN_FAMILY_SPLIT}` split.")
    else:
        lines += [f"{unseen['images']} images whose trolleys are all of one build family never used in training.", "", *group_tables(unseen["groups"], "###")]
    c = m["complexity"]
    lines += [
        "",
        "## Complexity",
        "",
        "| params (M) | GFLOPs | onnxruntime median (ms) | p90 (ms) | end to end median (ms) | threads |",
        "| ---: | ---: | ---: | ---: | ---: | ---: |",
        f"| {_f(c['params_m'], 2)} | {_f(c['gflops'], 2)} | {_f(c['latency']['median_ms'], 1)} | {_f(c['latency']['p90_ms'], 1)} | {_f(c['end_to_end_median_ms'], 1)} | {c['threads']} |",
        "",
        "## Ablation (orientation branch; same stage-1 network, same batches)",
        "",
        "| variant | OFEM | yaw loss | yaw target | AAE (deg) | observation-angle AAE (deg) |",
        "| --- | :---: | --- | --- | ---: | ---: |",
    ]
    for r in report["ablation"]:
        lines.append(f"| {r['variant']} | {'yes' if r['ofem'] else 'no'} | {r['yaw_loss']} | {r['yaw_target']} | {_f(r['aae_deg'], 2)} | {_f(r['observation_aae_deg'], 2)} |")
    return "\n".join(lines) + "\n"
