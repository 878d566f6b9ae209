"""`trolleybot perceive IMAGE [--depth FILE]`: one frame through the whole perception chain.

Detect, localise (UMCP geometry) and, where a depth map is given and the trolley is close, refine on
the rear plane. Prints JSON and writes an annotated PNG. Also ``bench perceive``: the per-frame
latency of that chain, and of the depth obstacle step beside it, on rendered frames.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import cv2
import numpy as np

from trolleybot.camera_model import PinholeCamera
from trolleybot.perception.detector import Detection, Detector, ImageError
from trolleybot.perception.image_file import read_colour
from trolleybot.perception.localise import TrolleyPose, localise
from trolleybot.perception.obstacles import ObstacleConfig, depth_obstacles, floor_plane, sample_points
from trolleybot.perception.rear_plane import (
    RearPlaneResult,
    check_depth,
    refine_rear_plane,
)
from trolleybot.report import report_header, write_json
from trolleybot.settings import KEYPOINT_NAMES, load_camera, load_robot


def camera_from_file(path: Path) -> PinholeCamera:
    """The camera of ``path`` (a file in ``config/camera.yaml``'s format) on the robot's mount."""
    return PinholeCamera.from_config(load_camera(path), load_robot().camera_mount)


def default_camera() -> PinholeCamera:
    """The robot's camera from config (intrinsics and mount)."""
    return PinholeCamera.from_config(load_camera(), load_robot().camera_mount)


def read_image(path: Path) -> np.ndarray:
    """An RGB uint8 image from a file; ``ImageError`` naming the file when it cannot be read
    whole (``image_file.read_colour``)."""
    return read_colour(path)


def read_depth(path: Path) -> np.ndarray:
    """Depth in metres from ``.npy`` (float, metres) or a 16-bit PNG (millimetres, 0 = no return)."""
    path = Path(path)
    if not path.is_file():
        raise ImageError(f"{path}: no such depth file")
    if path.suffix == ".npy":
        try:
            d = np.load(path, allow_pickle=False)
        except (ValueError, EOFError, OSError) as e:  # not an .npy, cut short, or a pickle
            raise ImageError(f"{path}: not a numpy depth array: {e}") from e
        if not isinstance(d, np.ndarray):
            raise ImageError(f"{path}: not a numpy depth array but a {type(d).__name__}")
        if d.dtype.kind != "f":
            raise ImageError(f"{path}: depth .npy must hold float metres, got {d.dtype}")
        return d.astype(np.float32)
    raw = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
    if raw is None or raw.dtype != np.uint16 or raw.ndim != 2:
        raise ImageError(f"{path}: depth PNG must be single-channel 16-bit millimetres")
    d = raw.astype(np.float32) / 1000.0
    d[raw == 0] = np.nan
    return d


def perceive(image: np.ndarray, detector: Detector, camera: PinholeCamera, depth: np.ndarray | None = None) -> tuple[list[Detection], list[TrolleyPose | None], list[RearPlaneResult | None]]:
    """Detections, their keypoint poses (None where the geometry gave none) and rear-plane results.

    The image must be of the camera's size: the geometry reads pixels through its intrinsics, and
    an image of another size (or resized) would put trolleys where they are not."""
    h, w = image.shape[:2]
    if (w, h) != (camera.width, camera.height):
        raise ImageError(f"the image is {w}x{h} but the camera model is {camera.width}x{camera.height}: give the camera of this image (perceive --camera FILE, a camera.yaml for it)")
    if depth is not None:
        check_depth(depth, camera)
        if image.shape[:2] != depth.shape:
            raise ImageError(f"depth is {depth.shape[1]}x{depth.shape[0]} but the image is {image.shape[1]}x{image.shape[0]}")
    dets = detector.detect(image)
    poses: list[TrolleyPose | None] = []
    refined: list[RearPlaneResult | None] = []
    for d in dets:
        p = localise([d], camera)
        poses.append(p[0] if p else None)
        refined.append(refine_rear_plane(depth, d, p[0], camera) if (depth is not None and p) else None)
    return dets, poses, refined


def to_json(dets: list[Detection], poses: list, refined: list) -> list[dict]:
    """JSON-ready records, one per detection."""
    out = []
    for d, p, r in zip(dets, poses, refined, strict=True):
        best = r.pose if (r is not None and r.used) else p
        out.append(
            {
                "box_xyxy_px": [round(float(v), 1) for v in d.box],
                "score": round(d.score, 4),
                "keypoints": {n: {"uv_px": [round(float(u), 1), round(float(v), 1)], "conf": round(float(c), 3)} for n, (u, v), c in zip(KEYPOINT_NAMES, d.keypoints, d.keypoint_conf, strict=True)},
                "yaw_deg": round(d.yaw_deg, 2),
                "yaw_sigma_deg": round(d.yaw_sigma_deg, 2),
                "yaw_target": d.yaw_target,
                "pose_base_link": None
                if best is None
                else {
                    "x_m": round(best.x_m, 4),
                    "y_m": round(best.y_m, 4),
                    "yaw_deg": round(math.degrees(best.yaw_rad), 2),
                    "method": best.method,
                    "covariance": np.round(best.covariance, 6).tolist(),
                },
                "keypoint_pose": None if p is None else {"x_m": round(p.x_m, 4), "y_m": round(p.y_m, 4), "yaw_deg": round(math.degrees(p.yaw_rad), 2)},
                "rear_plane": None if r is None else {"used": r.used, "reason": r.reason, "inlier_ratio": round(r.inlier_ratio, 3), "points": r.points},
            }
        )
    return out


def annotate(image: np.ndarray, records: list[dict]) -> np.ndarray:
    """The image (BGR for writing) with boxes, keypoints and poses drawn."""
    img = cv2.cvtColor(image, cv2.COLOR_RGB2BGR)
    for rec in records:
        x0, y0, x1, y1 = (round(v) for v in rec["box_xyxy_px"])
        cv2.rectangle(img, (x0, y0), (x1, y1), (0, 200, 255), 2)
        for k in rec["keypoints"].values():
            if k["conf"] >= 0.5:
                cv2.circle(img, (round(k["uv_px"][0]), round(k["uv_px"][1])), 4, (255, 80, 0), -1)
        p = rec["pose_base_link"]
        text = f"{rec['score']:.2f}" + (f" x{p['x_m']:.2f} y{p['y_m']:.2f} {p['yaw_deg']:.0f}deg {p['method']}" if p else "")
        cv2.putText(img, text, (x0, max(12, y0 - 5)), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (0, 0, 0), 3)
        cv2.putText(img, text, (x0, max(12, y0 - 5)), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (255, 255, 255), 1)
    return img


def _time_frames(detector: Detector, images: list[np.ndarray], cam) -> dict[str, dict[str, float]]:
    """Per-stage median / p90 ms of detect + localise over ``images`` (after one warm-up pass)."""
    times: dict[str, list[float]] = {"preprocess": [], "inference": [], "decode": [], "geometry": [], "total": []}
    for i, rgb in enumerate(images * 2):
        parts: dict[str, float] = {}
        t0 = time.perf_counter()
        dets = detector.detect(rgb, parts)
        t1 = time.perf_counter()
        localise(dets, cam)
        t2 = time.perf_counter()
        if i < len(images):
            continue  # the first pass warms up
        for k, v in parts.items():
            times[k].append(v)
        times["geometry"].append(t2 - t1)
        times["total"].append(t2 - t0)
    return {k: {"median_ms": 1000 * float(np.median(v)), "p90_ms": 1000 * float(np.percentile(v, 90))} for k, v in times.items()}


def _time_obstacles(depths: list[np.ndarray], cam: PinholeCamera) -> dict[str, dict[str, float]]:
    """Median / p90 ms of the depth obstacle step over ``depths`` and, within it, of the floor
    fit (``floor_plane`` on the step's samples), after one warm-up pass; the default config."""
    cfg = ObstacleConfig()
    times: dict[str, list[float]] = {"obstacles": [], "floor_plane": []}
    for i, depth in enumerate(depths * 2):
        t0 = time.perf_counter()
        depth_obstacles(depth, cam, cfg)
        t1 = time.perf_counter()
        pts = sample_points(depth, cam, cfg)
        t2 = time.perf_counter()
        floor_plane(pts, cfg)
        t3 = time.perf_counter()
        if i >= len(depths):
            times["obstacles"].append(t1 - t0)
            times["floor_plane"].append(t3 - t2)
    return {k: {"median_ms": 1000 * float(np.median(v)), "p90_ms": 1000 * float(np.percentile(v, 90))} for k, v in times.items()}


def run_bench_perceive(
    out: Path,
    images: list[np.ndarray],
    depths: list[np.ndarray],
    cam: PinholeCamera,
    model: Path | None = None,
    threads: int = 2,
    spinning: bool = True,
    sweep: bool = False,
) -> dict:
    """Latency of detect + localise per frame of ``images`` (RGB ``(H, W, 3)``, taken by ``cam``;
    the CLI renders them from the twin's default scene; render excluded), and of the depth
    obstacle step on their ``depths`` (``(H, W)`` metres), which runs on every frame beside it.

    With ``sweep``, every combination of 1 / 2 threads and spinning on / off is timed too, in
    turn over the same frames, so the settings can be chosen by measurement on this machine.
    """
    if len(depths) != len(images):
        raise ValueError(f"{len(images)} images but {len(depths)} depth maps")
    detector = Detector(model, threads=threads, spinning=spinning)
    stats = _time_frames(detector, images, cam)
    depth_stats = _time_obstacles(depths, cam)
    settings = []
    if sweep:
        for t in (1, 2):
            for spin in (True, False):
                d = Detector(model, threads=t, spinning=spin)
                s = _time_frames(d, images, cam)
                settings.append({"session_options": d.model.session_options, "median_ms": s["total"]["median_ms"], "p90_ms": s["total"]["p90_ms"], "inference_median_ms": s["inference"]["median_ms"]})
    report = {
        **report_header("onnxruntime", "numpy", "opencv-python-headless"),
        "model": str(detector.model.path),
        "providers": detector.model.providers,
        "session_options": detector.model.session_options,
        "frames": len(images),
        "per_frame": stats,
        "median_ms": stats["total"]["median_ms"],
        "p90_ms": stats["total"]["p90_ms"],
        "depth": depth_stats,
        "sweep": settings,
    }
    write_json(out / "perceive.json", report)
    return report
