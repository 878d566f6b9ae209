"""`trolleybot demo`: drive the robot through a scene's demo route and record what it sees.

The robot follows the route on its own wheel odometry with a go-to-point law (the start pose is
the only thing it is told); ground truth is read only to draw the plot and report odometry drift.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import cv2
import numpy as np

from trolleybot.frames import Pose2, wrap_angle
from trolleybot.report import report_header, write_json
from trolleybot.settings import SceneConfig, load_scene
from trolleybot.sim.missions.topdown import plot_run
from trolleybot.sim.twin.twin import Command, Twin


def go_to_point(pose: Pose2, goal: np.ndarray, v_max: float, omega_max: float) -> tuple[float, float]:
    """Twist (m/s, rad/s) that turns toward ``goal`` ``(2,)`` and drives when roughly facing it."""
    dx, dy = goal[0] - pose.x, goal[1] - pose.y
    heading_error = float(wrap_angle(math.atan2(dy, dx) - pose.yaw))
    omega = max(-omega_max, min(omega_max, 2.0 * heading_error))
    v = v_max * max(0.0, math.cos(heading_error)) ** 4 * min(1.0, math.hypot(dx, dy) / 0.5)
    return v, omega


def run_demo(out: Path, scene_name: str = "default", seed: int = 0, tolerance_m: float = 0.15, timeout_s: float = 120.0) -> dict:
    """Drive the demo route of ``scene_name``; write camera frames, ``topdown.png`` and ``demo.json``."""
    out.mkdir(parents=True, exist_ok=True)
    scene: SceneConfig = load_scene(scene_name)
    if not scene.demo_route_m:
        raise ValueError(f"scene {scene.name!r} has no demo_route_m to drive")
    wall0 = time.perf_counter()
    with Twin() as twin:
        obs = twin.reset(seed, scene)
        start = Pose2(scene.robot_start.xy_m[0], scene.robot_start.xy_m[1], scene.robot_start.yaw)
        route_in_odom = start.inverse().transform_points(np.array(scene.demo_route_m))
        lim = twin.robot_cfg.limits
        frames = [out / "camera_start.png"]
        cv2.imwrite(str(frames[0]), cv2.cvtColor(obs.image.rgb, cv2.COLOR_RGB2BGR))
        gt_path, odom_path = [twin.truth().robot.as_array()], [start.compose(obs.odom).as_array()]
        people_paths: list[list[tuple[float, float]]] = [[] for _ in scene.people]
        wp = 0
        while wp < len(route_in_odom) and obs.t < timeout_s:
            goal = route_in_odom[wp]
            if math.hypot(goal[0] - obs.odom.x, goal[1] - obs.odom.y) < tolerance_m:
                wp += 1
                image = twin.render()
                frames.append(out / f"camera_waypoint_{wp}.png")
                cv2.imwrite(str(frames[-1]), cv2.cvtColor(image.rgb, cv2.COLOR_RGB2BGR))
                print(f"\rdemo: waypoint {wp}/{len(route_in_odom)} at t={obs.t:5.1f} s", end="", flush=True)
                continue
            v, omega = go_to_point(obs.odom, goal, 0.6 * lim.v_max_m_s, 0.8 * lim.omega_max_rad_s)
            obs = twin.step(Command(v, omega))
            truth = twin.truth()
            gt_path.append(truth.robot.as_array())
            odom_path.append(start.compose(obs.odom).as_array())
            for i, p in enumerate(truth.people):
                people_paths[i].append((p.x, p.y))
        for _ in range(10):  # come to rest
            obs = twin.step(Command(0.0, 0.0))
        truth = twin.truth()
        odom_in_map = start.compose(obs.odom)
        plot_run(out / "topdown.png", scene, twin, gt_path, odom_path, people_paths, f"trolleybot demo: scene '{scene.name}', seed {seed}")
        travelled = float(np.sum(np.linalg.norm(np.diff(np.array(gt_path)[:, :2], axis=0), axis=1)))
        summary = {
            **report_header("pybullet", "numpy"),
            "scene": scene.name,
            "seed": seed,
            "renderer": twin.renderer,
            "waypoints_reached": wp,
            "waypoints": len(route_in_odom),
            "sim_time_s": obs.t,
            "wall_time_s": time.perf_counter() - wall0,
            "distance_m": travelled,
            "odometry_error_m": math.hypot(odom_in_map.x - truth.robot.x, odom_in_map.y - truth.robot.y),
            "odometry_yaw_error_deg": math.degrees(abs(float(wrap_angle(odom_in_map.yaw - truth.robot.yaw)))),
            "collisions": len(truth.collisions),
            "frames": [f.name for f in frames],
        }
    print()
    write_json(out / "demo.json", summary)
    return summary
