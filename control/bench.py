"""`trolleybot bench plan` and `trolleybot bench dock --oracle`.

- plan: approach plans (robot start to each trolley's staging pose, the other trolleys as
  obstacles) and transport plans (each dock pose to a corral release pose, robot + trolley
  footprint) in the default scene, repeated; the time to drive the approach over paper_grid's
  placements; per choice of state spaces and planner. And the MPC's solve time per step at N = 20
  and 40 over docking runs on the kinematic model.
- dock --oracle: in the twin, the robot starts at a grid of offsets from the staging pose
  (lateral +-0.3 m, yaw +-20 deg) and docks with the true trolley pose as its target (the camera
  off: this measures control alone). Final errors are the robot's pose against the dock pose in the
  dock frame; a run succeeds when it settles within the grasp tolerance without a collision.
"""

from __future__ import annotations

import dataclasses
import math
import time
from pathlib import Path

import numpy as np

from trolleybot.control.controller import MotionController
from trolleybot.control.mpc import load_control
from trolleybot.frames import Pose2
from trolleybot.planning.footprint import robot_footprint, transport_footprint
from trolleybot.planning.planner import Planner, PlannerTimedOut, seed_planners
from trolleybot.planning.poses import (
    corral_entry,
    corral_slots,
    dock_pose,
    release_pose,
    staging_pose,
)
from trolleybot.planning.profile import ProfileLimits, time_parameterise
from trolleybot.planning.world import WorldMap, trolley_obstacle
from trolleybot.report import report_header, stats, write_json
from trolleybot.settings import (
    Pose2Config,
    TrolleyPlacement,
    load_planning,
    load_robot,
    load_scene,
    load_trolley,
)

# (label, overrides of config/planning.yaml); "configured" is the file itself
PLAN_CHOICES: tuple[tuple[str, dict], ...] = (
    ("configured", {}),
    ("reeds_shepp/rrt_connect x1", {"state_spaces": ("reeds_shepp",), "planner": "rrt_connect", "solutions_per_space": 1}),
    ("dubins/rrt_connect x1", {"state_spaces": ("dubins",), "planner": "rrt_connect", "solutions_per_space": 1}),
    ("se2/rrt_connect x1", {"state_spaces": ("se2",), "planner": "rrt_connect", "solutions_per_space": 1}),
    ("reeds_shepp/bit_star x1", {"state_spaces": ("reeds_shepp",), "planner": "bit_star", "solutions_per_space": 1}),
)


def bench_plan(limits: ProfileLimits, repeats: int = 10, scene_name: str = "default", grid_step: int = 3) -> dict:
    """Planning times (ms) for approach and transport plans, and the time to drive the approach,
    per choice of state spaces and planner (:data:`PLAN_CHOICES`).

    - Times: approach plans from the scene's start to each trolley's staging pose (the other
      trolleys as obstacles) and transport plans from each dock pose to a corral release pose, in
      ``scene_name``, ``repeats`` times.
    - Driving: the approach from the robot's start to the staging pose of every ``grid_step``-th
      placement of ``paper_grid`` (the trolley as an obstacle), time-parameterised with
      ``limits`` (the executive's approach limits): ``approach_drive_s`` and ``approach_s_per_m`` (per metre of
      straight line from start to goal). A detour shows here, not in the planning time.

    A plan that finds no path in the planner's time limit (a loaded machine) is a result, counted
    in ``approach_timeouts`` / ``transport_timeouts`` / ``approach_drive_timeouts``; its time is not in the statistics."""
    from trolleybot.sim.suites.scenarios import expand, load_suite  # noqa: PLC0415 - only this bench needs the suites

    scene = load_scene(scene_name)
    robot, trolley, base = load_robot(), load_trolley(), load_planning()
    start = Pose2(scene.robot_start.xy_m[0], scene.robot_start.xy_m[1], scene.robot_start.yaw)
    poses = [Pose2(t.pose.xy_m[0], t.pose.xy_m[1], t.pose.yaw) for t in scene.trolleys]
    slots = corral_slots(scene, trolley, base)
    grid = expand(load_suite("paper_grid"))[::grid_step]
    out = {}
    seed_planners(0)  # once: OMPL takes a seed before its first plan only
    for label, overrides in PLAN_CHOICES:
        c = dataclasses.replace(base, **overrides)
        approach, transport, lengths = [], [], []
        timeouts = {"approach": 0, "transport": 0, "drive": 0}
        for _ in range(repeats):
            for i, p in enumerate(poses):
                others = [trolley_obstacle(q, trolley) for j, q in enumerate(poses) if j != i]
                planner = Planner(WorldMap(scene, others), c)
                try:
                    path = planner.plan(start, staging_pose(p, robot, trolley, c), robot_footprint(robot))
                    approach.append(path.planning_time_s)
                    lengths.append(path.length_m)
                except PlannerTimedOut:
                    timeouts["approach"] += 1
                slot = slots[i % len(slots)]
                # into the corral: a straight drive along its lane, from outside its opening
                finish = slot.inverse().compose(corral_entry(scene)).x * -1 + 0.5
                try:
                    path = planner.plan(dock_pose(p, robot, trolley, c), release_pose(slot, robot, trolley, c), transport_footprint(robot, trolley, c.dock_gap_m), straight_finish_m=finish)
                    transport.append(path.planning_time_s)
                except PlannerTimedOut:
                    timeouts["transport"] += 1
        drive, per_m = [], []
        for sc in grid:
            s0 = Pose2(sc.scene.robot_start.xy_m[0], sc.scene.robot_start.xy_m[1], sc.scene.robot_start.yaw)
            tp = sc.scene.trolleys[0].pose
            p = Pose2(tp.xy_m[0], tp.xy_m[1], tp.yaw)
            goal = staging_pose(p, robot, trolley, c)
            try:
                path = Planner(WorldMap(sc.scene, [trolley_obstacle(p, trolley)]), c).plan(s0, goal, robot_footprint(robot))
            except PlannerTimedOut:
                timeouts["drive"] += 1
                continue
            drive.append(time_parameterise(path.poses, limits, 0.05).duration_s)
            per_m.append(drive[-1] / math.hypot(goal.x - s0.x, goal.y - s0.y))
        out[label] = {
            "approach_ms": stats(approach, scale=1000),
            "transport_ms": stats(transport, scale=1000),
            "approach_length_m_median": float(np.median(lengths)) if lengths else None,
            "approach_drive_s": stats(drive),
            "approach_s_per_m": stats(per_m),
            "approach_timeouts": timeouts["approach"],
            "transport_timeouts": timeouts["transport"],
            "approach_drive_timeouts": timeouts["drive"],
        }
    return out


def bench_mpc(horizons: tuple[int, ...] = (20, 40), runs: int = 6) -> dict:
    """Solve time per step (ms) of docking runs on the kinematic unicycle."""
    out = {}
    for n in horizons:
        ctrl = MotionController(dataclasses.replace(load_control().mpc, horizon=n))
        times, fallbacks = [], 0
        for r in range(runs):
            lat = -0.3 + 0.6 * r / max(1, runs - 1)
            yaw = math.radians(-20 + 40 * ((r * 7) % runs) / max(1, runs - 1))
            ctrl.stop()
            ctrl.dock((0.0, 0.0, 0.0))
            x, y, th, v, w = -0.75, lat, yaw, 0.0, 0.0
            for k in range(200):
                tw = ctrl.step(k * 0.05, (x, y, th), (v, w))
                if ctrl.last_error is None:
                    times.append(ctrl.last_solve_s)
                    fallbacks += ctrl.last_solver != ctrl.cfg.solver
                v, w = tw.v, tw.omega
                x, y, th = x + v * math.cos(th) * 0.05, y + v * math.sin(th) * 0.05, th + w * 0.05
        out[f"n{n}"] = {**{f"solve_ms_{k}": v for k, v in stats(times, scale=1000).items() if k != "n"}, "solves": len(times), "fallbacks": fallbacks}
    return out


LATERAL_OFFSETS_M = tuple(float(v) for v in np.linspace(-0.3, 0.3, 7))
YAW_OFFSETS_DEG = tuple(float(v) for v in np.linspace(-20.0, 20.0, 8))


def bench_dock_oracle(offsets_lateral_m: tuple[float, ...] = LATERAL_OFFSETS_M, offsets_yaw_deg: tuple[float, ...] = YAW_OFFSETS_DEG, timeout_s: float = 25.0, seed: int = 0) -> dict:
    """Docking runs in the twin onto the true trolley pose; results per run and summarised."""
    from trolleybot.sim.twin.twin import Command, Twin

    robot_cfg, trolley_cfg, plan_cfg = load_robot(), load_trolley(), load_planning()
    trolley_pose = Pose2(0.0, 0.0, 0.0)
    base = load_scene("default")
    scene = dataclasses.replace(
        base,
        name="bench_dock",
        pillars=(),
        benches=(),
        people=(),
        trolleys=(TrolleyPlacement(Pose2Config((trolley_pose.x, trolley_pose.y), 0.0), "idle", "steel_blue"),),
        robot_start=Pose2Config((-3.0, 0.0), 0.0),
        demo_route_m=(),
    )
    stage = staging_pose(trolley_pose, robot_cfg, trolley_cfg, plan_cfg)
    tol = robot_cfg.manipulator.grasp_tolerance_m
    runs = []
    with Twin() as twin:
        twin.camera_enabled = False
        twin.reset(seed, scene)
        for lat in offsets_lateral_m:
            for yaw in offsets_yaw_deg:
                start = stage.compose(Pose2(0.0, float(lat), math.radians(float(yaw))))
                twin.place_trolley(0, trolley_pose)
                twin.place_robot(start)
                ctrl = MotionController()
                t, settled, collided = 0.0, 0.0, False
                t_start = twin.truth().t
                n_before = len(twin.truth().collisions)
                twist = (0.0, 0.0)
                while t < timeout_s:
                    truth = twin.truth()
                    target = dock_pose(truth.trolleys[0].pose, robot_cfg, trolley_cfg, plan_cfg)
                    ctrl.dock((target.x, target.y, target.yaw))
                    r = truth.robot
                    cmd = ctrl.step(t, (r.x, r.y, r.yaw), twist)
                    obs = twin.step(Command(cmd.v, cmd.omega))
                    twist = obs.odom_twist
                    t = obs.t - t_start
                    after = twin.truth()
                    collided = collided or len(after.collisions) > n_before
                    err = target.inverse().compose(after.robot)
                    near = abs(err.x) < tol and abs(err.y) < tol
                    settled = settled + 0.05 if (near and abs(cmd.v) < 0.01 and abs(cmd.omega) < 0.02) else 0.0
                    if settled >= 1.0:
                        break
                truth = twin.truth()
                target = dock_pose(truth.trolleys[0].pose, robot_cfg, trolley_cfg, plan_cfg)
                err = target.inverse().compose(truth.robot)
                ok = settled >= 1.0 and abs(err.x) <= tol and abs(err.y) <= tol and abs(math.degrees(err.yaw)) <= 1.0 and not collided
                runs.append(
                    {
                        "lateral_offset_m": float(lat),
                        "yaw_offset_deg": float(yaw),
                        "longitudinal_m": err.x,
                        "lateral_m": err.y,
                        "yaw_deg": math.degrees(err.yaw),
                        "time_s": t,
                        "success": bool(ok),
                        "collision": bool(collided),
                    }
                )
    e = np.array([[abs(r["lateral_m"]), abs(r["longitudinal_m"]), abs(r["yaw_deg"])] for r in runs])
    summary = {"runs": len(runs), "success_rate": float(np.mean([r["success"] for r in runs]))}
    for i, name in enumerate(("lateral_m", "longitudinal_m", "yaw_deg")):
        summary[f"{name}_mean"] = float(e[:, i].mean())
        summary[f"{name}_p95"] = float(np.percentile(e[:, i], 95))
        summary[f"{name}_max"] = float(e[:, i].max())
    summary["time_s_median"] = float(np.median([r["time_s"] for r in runs]))
    return {"summary": summary, "runs": runs}


def run_bench_plan(out: Path, limits: ProfileLimits, repeats: int = 10) -> dict:
    t0 = time.perf_counter()
    plan = bench_plan(limits, repeats)
    mpc = bench_mpc()
    cfg = load_planning()
    chosen = plan["configured"]
    report = {
        **report_header("ompl", "casadi", "ruckig", "numpy"),
        "plan": {
            "configured": f"{'+'.join(cfg.state_spaces)}/{cfg.planner} x{cfg.solutions_per_space}",
            "approach_ms_median": chosen["approach_ms"]["median"],
            "approach_ms_p90": chosen["approach_ms"]["p90"],
            "transport_ms_median": chosen["transport_ms"]["median"],
            "transport_ms_p90": chosen["transport_ms"]["p90"],
            "approach_drive_s_median": chosen["approach_drive_s"]["median"],
            "approach_drive_s_p90": chosen["approach_drive_s"]["p90"],
            "approach_drive_s_max": chosen["approach_drive_s"]["max"],
            "by_choice": plan,
        },
        "mpc": mpc,
        "wall_time_s": time.perf_counter() - t0,
    }
    write_json(out / "plan.json", report)
    return report


def run_bench_dock(out: Path, seed: int = 0) -> dict:
    t0 = time.perf_counter()
    dock = bench_dock_oracle(seed=seed)
    s = dock["summary"]
    report = {
        **report_header("casadi", "pybullet", "numpy"),
        "mode": "oracle (true trolley pose as the dock target; camera off)",
        "dock": {"success_rate": s["success_rate"], "lateral_m_p95": s["lateral_m_p95"], "longitudinal_m_p95": s["longitudinal_m_p95"], "yaw_deg_p95": s["yaw_deg_p95"], **s},
        "runs": dock["runs"],
        "wall_time_s": time.perf_counter() - t0,
    }
    write_json(out / "dock.json", report)
    return report
