"""`trolleybot evaluate`: the UMCP paper's tables for an ONNX model on a dataset's test split.

The model runs under onnxruntime exactly as on the robot (letterbox, inference, NMS, yaw decoding).
Yaw is scored in the camera ground frame: a model that predicts the observation angle is converted
with the ray through the trolley's centre from its own keypoints (``geometry``), so every variant
is compared on the quantity the robot uses. Writes ``evaluate.json`` and ``evaluate.md``.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import cv2
import numpy as np
from trolleybot.perception.coco import read_coco
from trolleybot.perception.geometry import (
    FloorCamera,
    GeometryError,
    camera_yaw_from_observation,
)
from trolleybot.perception.metrics import ImageResult, evaluate, match_image
from trolleybot.perception.onnx_model import UmcpOnnx
from trolleybot.perception.postprocess import NmsConfig, RawDetections, postprocess
from trolleybot.perception.yaw_bins import angular_error_deg

from trolleybot.report import command_line, machine_info, versions, write_json
from trolleybot.settings import load_trolley

GROUPS = {
    "visibility": ["vis_gt80", "vis_40_80", "vis_lt40"],
    "count": ["count_1", "count_2", "count_3"],
    "state": ["idle", "occupied"],
}
GROUP_LABELS = {
    "vis_gt80": "> 80 %",
    "vis_40_80": "40-80 %",
    "vis_lt40": "< 40 %",
    "count_1": "one",
    "count_2": "two",
    "count_3": "three",
    "idle": "idle",
    "occupied": "occupied",
    "overall": "overall",
}
EVAL_NMS = NmsConfig(score_threshold=0.001, iou_threshold=0.6, max_detections=20)
RUNTIME_SCORE = 0.25  # precision / recall / PCK / AAE are taken at the runtime's threshold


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
        try:
            yaw[i], _ = camera_yaw_from_observation(camera, float(det.yaw_deg[i]), kpts_image[i], det.keypoints[i, :, 2], prior)
        except GeometryError:
            pass
    return yaw, obs


def run_model(model: UmcpOnnx, data: Path, records: list[dict], anns: list[list[dict]], prior: np.ndarray) -> tuple[list[ImageResult], list[float], list[float]]:
    """Results per image (camera-frame yaw), plus observation-angle errors and per-frame times."""
    results: list[ImageResult] = []
    obs_err: list[float] = []
    times: list[float] = []
    for rec, a_list in zip(records, anns):
        bgr = cv2.imread(str(data / rec["file_name"]), cv2.IMREAD_COLOR)
        if bgr is None:
            raise ValueError(f"{data / rec['file_name']}: missing or unreadable image")
        rgb = cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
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
            m = match_image(boxes, det.scores, result.gt_boxes)[0]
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


def evaluate_model(model_path: Path, data: Path, split: str = "test", threads: int = 2, limit: int | None = None) -> dict:
    """All tables for one model: detection, keypoints and yaw by group, complexity."""
    model = UmcpOnnx(model_path, threads=threads)
    records, anns = read_coco(data, split)
    if limit is not None:
        records, anns = records[:limit], anns[:limit]
    prior = np.array([k.offset_m for k in load_trolley().keypoints])
    results, obs_err, times = run_model(model, data, records, anns, prior)
    groups = [g for gs in GROUPS.values() for g in gs]
    table = evaluate(results, groups, RUNTIME_SCORE)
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


def run_evaluate(model_path: Path, data: Path, out: Path, ablation: list[Path] = (), split: str = "test", threads: int = 2, limit: int | None = None) -> dict:
    """Evaluate the main model (and ablation models), write ``evaluate.json`` and ``evaluate.md``."""
    main = evaluate_model(model_path, data, split, threads, limit)
    rows = []
    for p in [model_path, *ablation]:
        r = main if p == model_path else evaluate_model(p, data, split, threads, limit)
        rows.append({"model": str(p), "variant": r["variant"], **r["design"], "aae_deg": r["groups"]["overall"]["aae_deg"], "observation_aae_deg": r["observation_aae_deg"], "groups_aae_deg": {g: v["aae_deg"] for g, v in r["groups"].items()}})
    o = main["groups"]["overall"]
    c = main["complexity"]
    report = {
        "command": command_line(),
        "machine": machine_info(),
        "versions": versions("onnxruntime", "numpy", "opencv-python-headless"),
        "data": str(data),
        "split": split,
        "overall": {
            "map50_95": o["map50_95"],
            "pck_0_01": o["pck_0_01"],
            "aae_deg": o["aae_deg"],
            "params_m": c["params_m"],
            "gflops": c["gflops"],
            "latency_ms": c["latency"]["median_ms"],
        },
        "main": main,
        "ablation": rows,
    }
    out.mkdir(parents=True, exist_ok=True)
    write_json(out / "evaluate.json", report)
    (out / "evaluate.md").write_text(markdown(report))
    return report


def _f(v: float | None, digits: int = 3) -> str:
    return "n/a" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.{digits}f}"


def markdown(report: dict) -> str:
    """The tables as Markdown."""
    m = report["main"]
    g = m["groups"]
    lines = [
        f"# UMCP evaluation: {Path(m['model']).name} on {report['data']} ({report['split']}, {m['images']} images)",
        "",
        f"Command: `{report['command']}`  ",
        f"Machine: {report['machine']['cpu']}, {report['machine']['cpu_count']} CPUs; "
        + ", ".join(f"{k} {v}" for k, v in report["versions"].items()),
        "",
        (
            f"Variant `{m['variant']}`, input {m['input_hw'][1]}x{m['input_hw'][0]}, yaw target `{m['yaw_target']}`. "
            f"P, R, PCK and AAE at score >= {RUNTIME_SCORE}; mAP over all detections (score >= {EVAL_NMS.score_threshold})."
        ),
        "",
        "## Detection",
        "",
        "| group | scenario | trolleys | P | R | mAP50 | mAP50-95 |",
        "| --- | --- | ---: | ---: | ---: | ---: | ---: |",
    ]
    for family, names in [*GROUPS.items(), ("", ["overall"])]:
        for n in names:
            r = g[n]
            lines.append(f"| {family} | {GROUP_LABELS[n]} | {r['instances']} | {_f(r['precision'])} | {_f(r['recall'])} | {_f(r['map50'])} | {_f(r['map50_95'])} |")
    lines += ["", "## Keypoints: PCK@0.01 of the image diagonal", "", "| visibility | keypoints | PCK@0.01 |", "| --- | ---: | ---: |"]
    for n in [*GROUPS["visibility"], "overall"]:
        lines.append(f"| {GROUP_LABELS[n]} | {g[n]['keypoints']} | {_f(g[n]['pck_0_01'])} |")
    lines += ["", "## Yaw: AAE in the camera ground frame (degrees)", "", "| group | scenario | AAE | p90 |", "| --- | --- | ---: | ---: |"]
    for family, names in [*GROUPS.items(), ("", ["overall"])]:
        for n in names:
            lines.append(f"| {family} | {GROUP_LABELS[n]} | {_f(g[n]['aae_deg'], 2)} | {_f(g[n]['yaw_p90_deg'], 1)} |")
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
