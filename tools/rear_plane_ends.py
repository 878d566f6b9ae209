"""Which end of a trolley does the rear-plane fit accept? Rendered views, with and without the
grasp-bar test.

The robot stands still; a trolley (idle or loaded, the configured build in its colour variants)
stands 0.7-1.6 m from the lens (panel face, or the near end for front views), up to 0.2 m aside,
turned up to 40 deg off the viewing ray, rear or front towards the camera. The fit starts from
the hypothesis that the near end is the rear (the truth for rear views, a half turn off for front
views: the network's mistake that sends the robot to a trolley's front), 5 cm and 8 deg off.
Each view is fitted twice: as shipped, and with ``grasp_bar_check`` switched off. A fit of a
front view is a false panel.

    .venv/bin/python tools/rear_plane_ends.py --seed 0 --views 80 --out out/rear_plane_ends.json

Prints one line per view and the counts per (state, end); writes them as JSON with the command.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
from pathlib import Path

import numpy as np

import trolleybot.perception.rear_plane as rear_plane
from trolleybot.perception.detector import Detection
from trolleybot.perception.localise import TrolleyPose
from trolleybot.report import report_header
from trolleybot.settings import Pose2Config, TrolleyPlacement, load_scene, load_trolley
from trolleybot.sim.twin.twin import Twin

ROBOT = (-7.5, 0.0)


def _scene(x: float, y: float, yaw_deg: float, state: str, variant: str):
    return dataclasses.replace(
        load_scene("default"),
        name="rear_plane_ends",
        trolleys=(TrolleyPlacement(Pose2Config((x, y), yaw_deg), state, variant),),
        people=(),
        robot_start=Pose2Config(ROBOT, 0.0),
        demo_route_m=(),
    )


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--views", type=int, default=80, help="views, cycling idle/loaded and rear/front")
    ap.add_argument("--realism", default="d435i")
    ap.add_argument("--out", type=Path, default=None, help="JSON report")
    args = ap.parse_args()

    trolley = load_trolley()
    twin = Twin(realism=args.realism)
    cam = twin.camera_model
    face = -trolley.panel_rear_face_x_m()
    cam_x = cam.optical2base[0, 3]
    variants = [v.name for v in trolley.variants]
    rng = np.random.default_rng(args.seed)
    shipped_check = rear_plane.grasp_bar_check
    counts: dict[str, dict[str, int]] = {}
    try:
        for i in range(args.views):
            state, end = ("idle", "occupied")[i % 2], ("rear", "front")[(i // 2) % 2]
            d, lat, yaw = float(rng.uniform(0.7, 1.6)), float(rng.uniform(-0.2, 0.2)), float(rng.uniform(-40.0, 40.0))
            placed = yaw + (180.0 if end == "front" else 0.0)
            twin.reset(int(rng.integers(1_000_000)), _scene(ROBOT[0] + cam_x + d + face, ROBOT[1] + lat, placed, state, variants[i % len(variants)]))
            image, truth = twin.render(), twin.truth()
            rel = truth.robot.inverse().compose(truth.trolleys[0].pose)
            rows, cols = np.nonzero(twin.frame_truth().render.segmentation == truth.trolleys[0].body)
            det = Detection(np.array([cols.min(), rows.min(), cols.max() + 1, rows.max() + 1], float), 0.9, np.zeros((6, 2)), np.zeros(6), np.full(360, 1 / 360), 0.0, 5.0, "observation")
            turn = math.pi if end == "front" else 0.0
            guess = TrolleyPose(rel.x + rng.normal(0, 0.05), rel.y + rng.normal(0, 0.05), rel.yaw + turn + math.radians(rng.normal(0, 8)), np.diag([0.03**2, 0.03**2, 0.05**2]), "umcp", 6, 0.9)
            shipped = rear_plane.refine_rear_plane(image.depth, det, guess, cam)
            rear_plane.grasp_bar_check = lambda *a, **k: ""  # noqa: ARG005 - the test switched off
            try:
                without = rear_plane.refine_rear_plane(image.depth, det, guess, cam)
            finally:
                rear_plane.grasp_bar_check = shipped_check
            c = counts.setdefault(f"{state} {end}", {"views": 0, "fitted_without_bar_test": 0, "fitted": 0})
            c["views"] += 1
            c["fitted_without_bar_test"] += int(without.used)
            c["fitted"] += int(shipped.used)
            err = ""
            if shipped.used:
                dyaw = math.degrees(math.remainder(shipped.pose.yaw_rad - rel.yaw, 2 * math.pi))
                err = f" error {math.hypot(shipped.pose.x_m - rel.x, shipped.pose.y_m - rel.y) * 100:.1f} cm {dyaw:+.1f} deg"
            print(f"{state:8s} {end:5s} {d:.2f} m {lat:+.2f} m {yaw:+4.0f} deg: without {without.used!s:5s} shipped {shipped.used!s:5s}{err} {shipped.reason}", flush=True)
    finally:
        twin.close()
    for k, c in counts.items():
        print(f"{k}: {c['views']} views, fitted {c['fitted_without_bar_test']} without the grasp-bar test, {c['fitted']} with it")
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        report = {**report_header("numpy", "pybullet", "opencv-python-headless"), "seed": args.seed, "realism": args.realism, "counts": counts}
        args.out.write_text(json.dumps(report, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
