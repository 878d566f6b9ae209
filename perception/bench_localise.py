"""`trolleybot bench localise`: the paper's localisation grid in the twin, per method.

Grid (UMCP paper, real experiment): the robot stands still with its camera along +x; test points
lie on directions 0-90 deg (every 15 deg) at 3, 4.5, 6, 7.5 and 9 m; at each point the trolley is
turned through 12 headings (every 30 deg). Views whose trolley is not in the camera's frame are
skipped. Every view is rendered, detected by the ONNX model and localised by the UMCP geometry and
by EPnP on the same keypoints. Errors use the paper's formulas:

    MAE  = mean(|dx| + |dy|)          RMSE = sqrt(mean(dx^2 + dy^2))

A second, docking-range set (0.8-1.5 m, rear panel towards the camera) measures the rear-plane
refinement from the rendered depth against the keypoint pose it starts from.

Writes ``localise.json`` (``methods.<name>.mae_m``, ``.rmse_m``, ``.yaw_mae_deg``), ``localise.md``
and ``localise.png`` (mean estimate per test point joined to its ground truth).
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Protocol

import numpy as np

from trolleybot.camera_model import PinholeCamera
from trolleybot.frames import Pose2
from trolleybot.perception.detector import Detection, Detector
from trolleybot.perception.localise import TrolleyPose, localise, localise_epnp
from trolleybot.perception.rear_plane import refine_rear_plane
from trolleybot.report import atomic_path, report_header, write_json, write_text

ROBOT = Pose2(-9.0, -6.0, 0.0)  # a corner of the default hall, looking along the long side
DIRECTIONS_DEG = tuple(range(0, 91, 15))
DISTANCES_M = (3.0, 4.5, 6.0, 7.5, 9.0)
HEADINGS_DEG = tuple(range(0, 360, 30))
DOCK_DISTANCES_M = (0.8, 1.0, 1.25, 1.5)
DOCK_BEARINGS_DEG = (-8.0, 0.0, 8.0)
DOCK_YAWS_DEG = (-20.0, -10.0, 0.0, 10.0, 20.0)  # trolley heading relative to the viewing ray


def _best(dets: list[Detection]) -> Detection | None:
    return max(dets, key=lambda d: d.score) if dets else None


def _err(p: TrolleyPose, truth: Pose2) -> tuple[float, float, float]:
    dyaw = math.degrees(math.atan2(math.sin(p.yaw_rad - truth.yaw), math.cos(p.yaw_rad - truth.yaw)))
    return p.x_m - truth.x, p.y_m - truth.y, dyaw


def _summary(errs: list[tuple[float, float, float]], views: int) -> dict:
    if not errs:
        return {"views": views, "localised": 0, "mae_m": None, "rmse_m": None, "yaw_mae_deg": None}
    e = np.array(errs)
    return {
        "views": views,
        "localised": len(e),
        "mae_m": float(np.mean(np.abs(e[:, 0]) + np.abs(e[:, 1]))),
        "rmse_m": float(np.sqrt(np.mean(e[:, 0] ** 2 + e[:, 1] ** 2))),
        "yaw_mae_deg": float(np.mean(np.abs(e[:, 2]))),
        "position_p90_m": float(np.percentile(np.hypot(e[:, 0], e[:, 1]), 90)),
        "position_max_m": float(np.max(np.hypot(e[:, 0], e[:, 1]))),
        "yaw_max_deg": float(np.max(np.abs(e[:, 2]))),
    }


class ViewSource(Protocol):
    """Where the views come from (the twin's ``TrolleyViews``): a robot standing at ``robot``
    (map) with ``camera``, and the trolley placed and rendered anywhere."""

    robot: Pose2
    camera: PinholeCamera

    def keypoints_in_image(self, trolley_map: Pose2) -> int: ...

    def render(self, trolley_map: Pose2): ...  # .rgb, .depth, .truth (base_link)


def run_bench_localise(out: Path, views_source: ViewSource, model: Path | None = None, headings_deg: tuple[float, ...] = HEADINGS_DEG) -> dict:
    """Run both sets on views from ``views_source`` (robot at ``ROBOT``) and write the reports into ``out``."""
    detector = Detector(model)
    per_method: dict[str, list] = {"umcp": [], "epnp": []}
    points: dict[tuple[int, float], dict[str, list]] = {}
    views = 0
    missed = 0
    t0 = time.perf_counter()
    src = views_source
    cam = src.camera
    cam_xy = src.robot.transform_points(cam.optical2base[None, :2, 3])[0]
    for direction in DIRECTIONS_DEG:
        for dist in DISTANCES_M:
            a = math.radians(direction)
            xy = cam_xy + dist * np.array([math.cos(a), math.sin(a)])
            for heading in headings_deg:
                truth_map = Pose2(float(xy[0]), float(xy[1]), math.radians(heading))
                if src.keypoints_in_image(truth_map) < 4:
                    continue  # at least 4 keypoints in the frame
                views += 1
                image = src.render(truth_map)
                truth = image.truth
                det = _best(detector.detect(image.rgb))
                if det is None:
                    missed += 1
                    continue
                key = (direction, dist)
                points.setdefault(key, {"truth": [truth.x, truth.y], "umcp": [], "epnp": []})
                for name, fn in (("umcp", localise), ("epnp", localise_epnp)):
                    poses = fn([det], cam)
                    if poses:
                        e = _err(poses[0], truth)
                        per_method[name].append(e)
                        points[key][name].append([poses[0].x_m, poses[0].y_m])
    dock, dock_full, dock_start, refused = [], [], [], []
    partial_axis_m: list[float] = []  # partial fits: error along the trolley's axis (what they refine)
    dock_views = 0
    for dist in DOCK_DISTANCES_M:
        for bearing in DOCK_BEARINGS_DEG:
            for rel_yaw in DOCK_YAWS_DEG:
                b = math.radians(bearing)
                xy = cam_xy + dist * np.array([math.cos(b), math.sin(b)])
                truth_map = Pose2(float(xy[0]), float(xy[1]), b + math.radians(rel_yaw))
                dock_views += 1
                image = src.render(truth_map)
                truth = image.truth
                det = _best(detector.detect(image.rgb))
                poses = localise([det], cam) if det is not None else []
                if not poses:
                    refused.append("no detection" if det is None else "no keypoint pose")
                    continue
                result = refine_rear_plane(image.depth, det, poses[0], cam)
                dock_start.append(_err(poses[0], truth))
                if result.used:
                    dock.append(_err(result.pose, truth))
                    if result.lateral_from_plane:
                        dock_full.append(dock[-1])
                    else:
                        ex, ey, _ = dock[-1]
                        partial_axis_m.append(abs(ex * math.cos(truth.yaw) + ey * math.sin(truth.yaw)))
                else:
                    refused.append(result.reason)
    methods = {
        "umcp": _summary(per_method["umcp"], views),
        "epnp": _summary(per_method["epnp"], views),
        "rear_plane": {**_summary(dock, dock_views), "refused": refused},
        # fits that saw both side edges of the panel: distance, lateral position and yaw all from
        # depth (the others keep the keypoint lateral position); the only ones docking uses
        "rear_plane_full_width": _summary(dock_full, dock_views),
        # the panel wider than the view (camera within ~0.7 m of it) or cut by the image border:
        # distance and yaw from depth, the lateral position stays the keypoint estimate
        "rear_plane_partial": {
            "fits": len(partial_axis_m),
            "axis_error_mae_m": float(np.mean(partial_axis_m)) if partial_axis_m else None,
            "axis_error_max_m": float(np.max(partial_axis_m)) if partial_axis_m else None,
        },
        "umcp_at_dock_range": _summary(dock_start, dock_views),
    }
    u, p = methods["umcp"]["mae_m"], methods["epnp"]["mae_m"]
    report = {
        **report_header("onnxruntime", "numpy", "opencv-python-headless", "pybullet"),
        "model": str(detector.model.path),
        "grid": {"directions_deg": list(DIRECTIONS_DEG), "distances_m": list(DISTANCES_M), "headings_deg": list(headings_deg), "views_in_frame": views, "views_missed": missed},
        "dock_set": {"distances_m": list(DOCK_DISTANCES_M), "bearings_deg": list(DOCK_BEARINGS_DEG), "relative_yaws_deg": list(DOCK_YAWS_DEG), "views": dock_views},
        "methods": methods,
        "bars": {
            "umcp_mae_le_0_10_m": u is not None and u <= 0.10,
            "umcp_mae_le_half_epnp": u is not None and p is not None and u <= 0.5 * p,
            # a refined pose is one whose position and yaw both come from the panel (both edges
            # seen): the docking uses only those; partial fits are reported above
            "rear_plane_within_2cm_1deg": bool(dock_full) and methods["rear_plane_full_width"]["position_max_m"] <= 0.02 and methods["rear_plane_full_width"]["yaw_max_deg"] <= 1.0,
        },
        "wall_time_s": time.perf_counter() - t0,
    }
    out.mkdir(parents=True, exist_ok=True)
    write_json(out / "localise.json", report)
    write_text(out / "localise.md", _markdown(report))
    _plot(out / "localise.png", points)
    return report


def _markdown(r: dict) -> str:
    def f(v, d=3):
        return "n/a" if v is None else f"{v:.{d}f}"

    lines = [
        "# Localisation benchmark (twin)",
        "",
        (
            f"Command: `{r['command']}`; model `{r['model']}`; {r['grid']['views_in_frame']} grid views in frame "
            f"({r['grid']['views_missed']} without a detection), {r['dock_set']['views']} docking-range views."
        ),
        "",
        "| method | set | localised | MAE (m) | RMSE (m) | yaw MAE (deg) | p90 position (m) | max position (m) | max yaw (deg) |",
        "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for name, label in (("umcp", "grid"), ("epnp", "grid"), ("umcp_at_dock_range", "dock"), ("rear_plane", "dock"), ("rear_plane_full_width", "dock")):
        m = r["methods"][name]
        lines.append(
            f"| {name} | {label} | {m['localised']}/{m['views']} | {f(m['mae_m'])} | {f(m['rmse_m'])} | {f(m['yaw_mae_deg'], 2)} | "
            f"{f(m.get('position_p90_m'))} | {f(m.get('position_max_m'))} | {f(m.get('yaw_max_deg'), 2)} |"
        )
    lines += ["", "Bars: " + ", ".join(f"{k}: {'met' if v else 'NOT met'}" for k, v in r["bars"].items())]
    return "\n".join(lines) + "\n"


def _plot(path: Path, points: dict) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.5, 6))
    colours = {"umcp": "tab:red", "epnp": "tab:blue"}
    for i, ((_, _), p) in enumerate(sorted(points.items())):
        t = np.array(p["truth"])
        ax.plot(*t, "ko", ms=4, label="ground truth" if i == 0 else None)
        for name, c in colours.items():
            if p[name]:
                m = np.mean(p[name], axis=0)
                ax.plot([t[0], m[0]], [t[1], m[1]], "-", color=c, lw=1)
                ax.plot(*m, "x", color=c, ms=5, label=f"{name} mean estimate" if i == 0 else None)
    ax.plot(0, 0, "k^", ms=9, label="robot")
    ax.set_xlabel("x in base_link (m)")
    ax.set_ylabel("y in base_link (m)")
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title("mean centre estimate per test point (all headings)")
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110)
    plt.close(fig)
