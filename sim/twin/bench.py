"""`trolleybot bench sim`: render time, physics step time and real-time factor of the twin."""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path

import numpy as np

from trolleybot.report import report_header, stats, write_json
from trolleybot.settings import load_camera
from trolleybot.sim.twin.twin import Command, Twin


def _stats_ms(samples_s: list[float]) -> dict[str, float]:
    return stats(samples_s, scale=1e3, suffix="_ms", which=("median", "p90", "n"))


def bench_render(renderer: str, frames: int, seed: int, scene: str, realism: str = "ideal") -> dict:
    """Time full RGB + depth + segmentation renders, including the sensor models of the
    ``realism`` profile (``d435i``: the stereo depth model and the colour effects)."""
    camera = dataclasses.replace(load_camera(), renderer=renderer)
    with Twin(camera=camera, realism=realism) as twin:
        twin.reset(seed, scene)
        twin.render()  # first frame pays for uploading textures
        samples = []
        for _ in range(frames):
            t0 = time.perf_counter()
            twin.render()
            samples.append(time.perf_counter() - t0)
        return {"renderer": twin.renderer, "realism": realism, **_stats_ms(samples)}


def bench_physics(steps: int, seed: int, scene: str) -> dict:
    """Time single 240 Hz physics steps of the scene with the robot driving."""
    with Twin() as twin:
        twin.reset(seed, scene)
        ep = twin._episode()
        samples = []
        for i in range(steps):
            ep.robot.apply_twist(0.4, 0.3 * np.sin(i / 100), twin.physics_dt)
            t0 = time.perf_counter()
            twin.client.stepSimulation()
            samples.append(time.perf_counter() - t0)
        a = np.array(samples) * 1e6
        return {"median_us": float(np.median(a)), "p90_us": float(np.percentile(a, 90)), "n": steps, "physics_rate_hz": twin.timing.physics_rate_hz}


def bench_realtime(sim_seconds: float, seed: int, scene: str) -> dict:
    """Real-time factor of full control steps (physics, people, odometry, camera at its rate)."""
    with Twin() as twin:
        twin.reset(seed, scene)
        steps = int(round(sim_seconds / twin.control_dt))
        frames = 0
        t0 = time.perf_counter()
        for i in range(steps):
            obs = twin.step(Command(0.4, 0.4 * np.sin(i / 40)))
            frames += obs.image is not None
        wall = time.perf_counter() - t0
        return {
            "sim_time_s": steps * twin.control_dt,
            "wall_time_s": wall,
            "real_time_factor": steps * twin.control_dt / wall,
            "camera_rate_hz": twin.camera_cfg.rate_hz,
            "frames": frames,
            "renderer": twin.renderer,
        }


def run_bench_sim(out: Path, frames: int = 30, physics_steps: int = 2400, sim_seconds: float = 20.0, seed: int = 0, scene: str = "default") -> dict:
    """Run the three measurements and write ``out/sim.json``."""
    renders = [bench_render("auto", frames, seed, scene), bench_render("auto", frames, seed, scene, realism="d435i")]
    if renders[0]["renderer"] != "tiny":
        renders.append(bench_render("tiny", frames, seed, scene))
    report = {
        **report_header("pybullet", "numpy"),
        "scene": scene,
        "image_px": [load_camera().width_px, load_camera().height_px],
        "render": renders,
        "render_ms_per_frame": renders[0]["median_ms"],
        "physics": bench_physics(physics_steps, seed, scene),
        "realtime": bench_realtime(sim_seconds, seed, scene),
    }
    report["physics_us_per_step"] = report["physics"]["median_us"]
    report["real_time_factor"] = report["realtime"]["real_time_factor"]
    write_json(out / "sim.json", report)
    return report
