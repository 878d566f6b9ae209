"""`trolleybot mission`: a collection mission in the twin with perception in the loop.

The loop: the twin renders the camera at its rate; ``Perception`` runs the UMCP model (and depth
obstacles) on each frame; the ``MissionExecutive`` turns what the robot senses into a command;
the twin steps. Ground truth is read here only after the fact, for the report: docking errors
against the true trolley pose, collisions, the true trajectory.

Faults (tests, scenario suites) are injected here, never announced to the executive: camera
dropouts, a trolley nudged during the approach, a person stepping into the path.
"""

from __future__ import annotations

import contextlib
import math
import shutil
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from trolleybot.behaviour.executive import ExecutiveConfig, MissionExecutive, RobotState, load_executive
from trolleybot.frames import Pose2
from trolleybot.perception.detector import Detector, ImageError, default_model
from trolleybot.perception.perceive import annotate, to_json
from trolleybot.perception.pipeline import Percept, Perception
from trolleybot.planning.odometry import WheelGyroOdometry, load_odometry
from trolleybot.planning.planner import seed_planners
from trolleybot.planning.poses import dock_pose, slot_holding
from trolleybot.report import report_header, write_image, write_json
from trolleybot.settings import SceneConfig, load_mission, load_planning, load_scene
from trolleybot.sim.missions.bag import MissionBag
from trolleybot.sim.missions.delay import CommandQueue, PerceptQueue
from trolleybot.sim.missions.faults import Dropout, Faults, FaultState, Nudge, PersonInPath, inject
from trolleybot.sim.missions.live import LiveView
from trolleybot.sim.missions.topdown import plot_run
from trolleybot.sim.twin.realism import MISSION_REALISM
from trolleybot.sim.twin.robot import JointTargets
from trolleybot.sim.twin.twin import Command, Twin

__all__ = ["Dropout", "Faults", "Nudge", "PersonInPath", "run_mission"]  # the faults live in faults.py; missions name them here too


@dataclass
class _TrolleyRecord:
    index: int
    found_t: float
    docked_t: float | None = None
    released_t: float | None = None  # the robot's own ``released`` event
    dock_error: dict | None = None
    dock_attempts: int = 0
    held: bool | None = None  # at the robot's ``held`` event, the gripper truly held this trolley


def run_mission(
    out: Path,
    scene: SceneConfig | str = "default",
    seed: int = 0,
    model: Path | None = None,
    max_sim_s: float = 600.0,
    faults: Faults = Faults(),  # noqa: B008
    progress: bool = True,
    executive: ExecutiveConfig | None = None,
    stop_event: str | None = None,
    bag: bool = True,
    threads: int = 2,
    realism: str = MISSION_REALISM,
    live_port: int | None = None,
) -> dict:
    """Run one mission; writes ``mission.json``, ``trajectory.png`` and camera snapshots to ``out``.

    ``stop_event`` ends the run after the first event of that name (tests that need only the
    docking, say); the outcome is then ``stopped``. ``bag`` records the run as a ROS 2 bag
    (MCAP) in ``out/bag`` (see ``bag.py`` for its topics). ``threads``: onnxruntime's intra-op
    threads (parallel runs share the cores). ``executive``: default ``config/executive.yaml``.
    ``realism``: the twin's profile (``config/realism.yaml``); with ``d435i`` the depth is a
    stereo camera's, the camera's mounting is off by a per-run error, and percepts and commands
    arrive late by the profile's latencies (percepts carried to the present on odometry).
    ``live_port``: serve the run to Foxglove on this port while it runs (``live.py``; 0: any
    free port, printed).
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    _clear_previous_run(out)
    interrupted = False
    scene = load_scene(scene) if isinstance(scene, str) else scene
    wall0 = time.perf_counter()
    live = progress and sys.stdout.isatty()  # the per-step line only on a terminal; events always
    executive = executive or load_executive()  # a bad file fails here, before the twin starts
    detector = Detector(model, threads=threads)
    timing = load_mission().timing
    seed_planners(seed)
    with Twin(realism=realism) as twin:
        twin.segmentation = False  # ground truth here is poses, never a frame's labels
        obs = twin.reset(seed, scene)
        odometry = WheelGyroOdometry(load_odometry())  # the robot's odometry: wheel travel, the gyro's heading
        odom = odometry.update(obs.t, obs.odom, obs.odom_twist, obs.gyro_z)
        in_flight = PerceptQueue(twin.realism.perception_latency_s)
        to_motors = CommandQueue(twin.realism.command_latency_steps, Command(0.0, 0.0))
        if faults.odometry_scale != (1.0, 1.0):
            twin.set_odometry_scale(*faults.odometry_scale)
        start = Pose2(scene.robot_start.xy_m[0], scene.robot_start.xy_m[1], scene.robot_start.yaw)
        perception = Perception(detector, twin.camera_model)
        mission = MissionExecutive(scene, start, twin.robot_cfg, twin.trolley_cfg, load_planning(), 1.0 / timing.control_rate_hz, executive)
        plan_cfg = load_planning()
        records: dict[int, _TrolleyRecord] = {}
        current: _TrolleyRecord | None = None
        fs = FaultState()
        gt_path, odom_path = [], []
        people_paths: list[list[tuple[float, float]]] = [[] for _ in scene.people]
        snaps: list[str] = []
        frames = rejected = dropped = 0
        net_ms: list[float] = []
        step_ms: list[tuple[float, bool]] = []  # the executive's step (wall ms) and whether it had a percept
        seen_events = 0
        localisation_error: list[dict] = []  # the executive's map pose against the truth, at each event
        net_frame, net_percept = None, None  # the newest frame the network ran on, and its percept
        stopped = False
        viewer = None
        if live_port is not None:
            viewer = LiveView(scene, twin.robot_cfg, twin.trolley_cfg, twin.camera_model.optical2base, port=live_port)
            print(f"mission: live view at {viewer.url} (Foxglove: Open connection)", flush=True)
        with MissionBag(out / "bag") if bag else contextlib.nullcontext() as recorder, viewer if viewer is not None else contextlib.nullcontext():
            try:
                while not mission.done and not stopped and obs.t < max_sim_s:
                    percept = shown = None
                    if obs.image is not None:
                        if any(d.start_s <= obs.t < d.start_s + d.duration_s for d in faults.dropouts):
                            dropped += 1
                        else:
                            try:
                                detect = mission.wants_network(obs.t)
                                fresh = perception.process(obs.t, obs.image.rgb, obs.image.depth, detect=detect, cue=mission.panel_cue(odom) if detect else None)
                                frames += 1
                                if "inference" in fresh.timings_ms:
                                    net_ms.append(fresh.timings_ms["total"])
                                shown = fresh
                                if fresh.network:
                                    net_frame, net_percept = obs.image, fresh  # what a snapshot shows: a frame and what the network saw in it
                                in_flight.push(fresh, odom)
                            except ImageError as e:  # a bad frame is skipped and counted, never acted on
                                rejected += 1
                                print(f"\nmission: frame at t={obs.t:.2f} s rejected: {e}", file=sys.stderr)
                    percept = in_flight.pop(obs.t, odom)
                    j = obs.joints
                    robot = RobotState(obs.t, odom, odometry.twist, (j.lift_m, j.reach_m, j.gripper_m), obs.grasp)
                    t_step = time.perf_counter()
                    cmd = mission.step(robot, percept)
                    step_ms.append((1e3 * (time.perf_counter() - t_step), percept is not None))
                    seen = mission.telemetry()
                    joints = JointTargets(*cmd.joints) if cmd.joints is not None else None
                    if recorder is not None:
                        recorder.odom(robot.t, robot.odom, robot.twist)
                        recorder.cmd_vel(robot.t, cmd.v, cmd.omega)
                        if obs.image is not None:
                            recorder.image(robot.t, obs.image.rgb)
                        if percept is not None:
                            recorder.trolleys(robot.t, list(seen.tracks_odom))
                    twin.camera_enabled = mission.wants_frames()  # the twin renders only frames of use
                    frame = obs.image
                    obs = twin.step(to_motors.pass_on(Command(cmd.v, cmd.omega, joints)))
                    odom = odometry.update(obs.t, obs.odom, obs.odom_twist, obs.gyro_z)
                    truth = twin.truth()
                    if viewer is not None:
                        viewer.publish(obs.t, frame.rgb if frame is not None else None, shown if shown is not None and shown.network else None, truth, seen, mission.pose_in_map(odom))
                    if recorder is not None:
                        recorder.ground_truth(obs.t, truth.robot)
                    gt_path.append(truth.robot.as_array())
                    odom_path.append(start.compose(odom).as_array())
                    for i, p in enumerate(truth.people):
                        people_paths[i].append((p.x, p.y))
                    inject(twin, seen, faults, fs, obs.t)
                    # events of this step: progress line, records, snapshots
                    for ev in seen.events[seen_events:]:
                        err = truth.robot.inverse().compose(mission.pose_in_map(odom))
                        localisation_error.append({"t": round(ev.t, 2), "event": ev.event, "position_m": round(math.hypot(err.x, err.y), 3), "yaw_deg": round(math.degrees(err.yaw), 2)})
                        if recorder is not None:
                            recorder.event(ev.t, ev.as_dict())
                        if progress:
                            line = f"[{ev.t:7.2f} s] {ev.source.value:>9} -> {ev.target.value:<9} {ev.event}: {ev.detail}"
                            print(("\r" + line[:150].ljust(150)) if live else line, flush=True)
                        if ev.event == "trolley_found":
                            current = None
                            _snapshot(out, f"found_{len(snaps):02d}", net_frame, net_percept, snaps)
                        if ev.event in ("refined", "target_lost"):
                            _snapshot(out, f"refined_{len(snaps):02d}", net_frame, net_percept, snaps)
                        if ev.event in ("docked", "dock_out_of_tolerance"):
                            truth = twin.truth()
                            idx, err = _dock_error(twin, truth, plan_cfg)
                            current = records.setdefault(idx, _TrolleyRecord(idx, _found_time(seen.events)))
                            current.dock_attempts += 1
                            if ev.event == "docked":
                                current.docked_t, current.dock_error = ev.t, err
                        if ev.event == "held" and current is not None:
                            current.held = twin.truth().held_trolley == current.index
                        if ev.event == "released" and current is not None:
                            current.released_t = ev.t
                            current = None
                        stopped = stopped or ev.event == stop_event
                    seen_events = len(seen.events)
                    if live:
                        print(f"\r[{obs.t:7.2f} s] {seen.state.value:<9} delivered {seen.delivered}  wall {time.perf_counter() - wall0:6.1f} s", end="", flush=True)
            except KeyboardInterrupt:  # Ctrl-C: stop the robot, keep what the run has, say so
                interrupted = True
        if interrupted:
            mission.abort(obs.t, "interrupted (Ctrl-C)")
        elif not mission.done and not stopped:
            mission.abort(obs.t, f"sim time limit {max_sim_s:.0f} s reached")
        for _ in range(10):  # come to rest
            obs = twin.step(Command(0.0, 0.0))
        truth = twin.truth()
        if live:
            print()
        wall = time.perf_counter() - wall0
        trolleys = []
        for i, t in enumerate(truth.trolleys):
            r = records.get(i)
            # delivered: released by the robot and truly standing in a corral slot at the end
            slot = slot_holding(t.pose, scene, twin.trolley_cfg, plan_cfg) if r and r.released_t is not None else None
            trolleys.append(
                {
                    "index": i,
                    "variant": t.variant,
                    "state": t.state,
                    "success": slot is not None,
                    "released": bool(r and r.released_t is not None),
                    "slot": slot,
                    "held": r.held if r else None,
                    "dock_error": r.dock_error if r else None,
                    "dock_attempts": r.dock_attempts if r else 0,
                    "time_to_dock_s": (r.docked_t - r.found_t) if r and r.docked_t is not None else None,
                    "time_to_deliver_s": (r.released_t - r.found_t) if slot is not None else None,
                    "final_pose": {"x_m": t.pose.x, "y_m": t.pose.y, "yaw_deg": math.degrees(t.pose.yaw)},
                }
            )
        title = f"trolleybot mission: scene '{scene.name}', seed {seed}: {sum(t['success'] for t in trolleys)}/{len(trolleys)} delivered"
        plot_run(out / "trajectory.png", scene, twin, gt_path, odom_path, people_paths, title)
        final = mission.telemetry()
        report = {
            **report_header("onnxruntime", "pybullet", "ompl", "casadi", "ruckig", "numpy"),
            "scene": scene.name,
            "seed": seed,
            "renderer": twin.renderer,
            "realism": realism,
            "model": str(model or default_model()),
            "outcome": "interrupted" if interrupted else ("stopped" if stopped and not final.done else final.state.value),
            "abort_reason": final.abort_reason,
            "delivered": sum(t["success"] for t in trolleys),
            "trolleys_in_scene": len(trolleys),
            "trolleys": trolleys,
            "collisions": [{"t": c.t, "kind": c.kind, "body": c.body, "point_m": list(c.point_m), "mover": c.mover, "links": list(c.links)} for c in truth.collisions],
            "odometry_error_m": math.hypot(*(np.array(odom_path[-1][:2]) - np.array(gt_path[-1][:2]))) if gt_path else 0.0,
            "odometry_yaw_error_deg": abs(math.degrees(math.atan2(math.sin(odom_path[-1][2] - gt_path[-1][2]), math.cos(odom_path[-1][2] - gt_path[-1][2])))) if gt_path else 0.0,
            "gyro_offset_deg_s": round(math.degrees(odometry.offset_rad_s), 4) if odometry.offset_known else None,  # as the robot last took it, standing
            "sim_time_s": obs.t,
            "wall_time_s": wall,
            "perception": {
                "frames": frames,
                "frames_rejected": rejected,
                "frames_dropped_by_fault": dropped,
                "network_frames": len(net_ms),
                "frame_ms_median": float(np.median(net_ms)) if net_ms else None,
            },
            "executive": _step_stats(step_ms),
            "faults": fs.log,
            "relocalisations": list(final.relocalisations),
            "localisation_error": localisation_error,
            "events": [e.as_dict() for e in final.events],
            "snapshots": snaps,
            "bag": "bag" if bag else None,
        }
    write_json(out / "mission.json", report)
    if interrupted:
        raise KeyboardInterrupt  # the report is written; the caller still learns of the interrupt
    return report


def _clear_previous_run(out: Path) -> None:
    """Remove what an earlier mission left in ``out`` (its report, plot, snapshots and bag), so
    nothing of it stands beside this run's files."""
    for pattern in ("mission.json", "trajectory.png", "camera_*.png"):
        for p in out.glob(pattern):
            p.unlink()
    if (out / "bag").is_dir():
        shutil.rmtree(out / "bag")


def _step_stats(step_ms: list[tuple[float, bool]]) -> dict:
    """Wall time of the executive's steps (ms): all of them (plans included) and those given a
    percept (tracking, the obstacle memory, the dock-way checks)."""
    all_ms = np.array([m for m, _ in step_ms])
    with_frame = np.array([m for m, f in step_ms if f])
    if not len(all_ms):
        return {"steps": 0, "step_ms_median": None, "step_ms_p95": None, "step_ms_max": None, "frame_step_ms_median": None}
    return {
        "steps": len(all_ms),
        "step_ms_median": float(np.median(all_ms)),
        "step_ms_p95": float(np.percentile(all_ms, 95)),
        "step_ms_max": float(all_ms.max()),
        "frame_step_ms_median": float(np.median(with_frame)) if len(with_frame) else None,
    }


def _found_time(events) -> float:
    for ev in reversed(events):
        if ev.event == "trolley_found":
            return ev.t
    return 0.0


def _dock_error(twin: Twin, truth, plan_cfg) -> tuple[int, dict]:
    """The trolley docked at (nearest to the robot's front) and the robot's error in its dock frame."""
    best, best_err = 0, None
    for t in truth.trolleys:
        target = dock_pose(t.pose, twin.robot_cfg, twin.trolley_cfg, plan_cfg)
        err = target.inverse().compose(truth.robot)
        if best_err is None or math.hypot(err.x, err.y) < math.hypot(best_err.x, best_err.y):
            best, best_err = t.index, err
    return best, {"lateral_m": best_err.y, "longitudinal_m": best_err.x, "yaw_deg": math.degrees(best_err.yaw)}


def _snapshot(out: Path, name: str, image, percept: Percept | None, snaps: list[str]) -> None:
    if image is None or percept is None:
        return
    records = to_json(list(percept.detections), list(percept.poses), [None] * len(percept.poses))
    path = out / f"camera_{name}.png"
    write_image(path, annotate(image.rgb, records))
    snaps.append(path.name)
