"""The ``trolleybot`` command line.

Each subcommand imports its area lazily, so ``trolleybot --help`` is fast and a missing optional
dependency only affects the subcommand that needs it.

It is over 400 lines because it is the one table of every command, its options and a thin
handler each; the work itself lives in the areas.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path

from trolleybot import __version__
from trolleybot.config import ConfigError
from trolleybot.perception.onnx_model import ModelError
from trolleybot.sim.suites.backends import BackendError

# config/realism.yaml's profiles and the one missions and suites use (sim/twin/realism.py holds
# the same two facts; a test keeps them equal, so --help need not import the twin)
REALISM_PROFILES = ("ideal", "d435i")
MISSION_REALISM = "d435i"

DESCRIPTION = """\
trolleybot: autonomy for robots that collect luggage trolleys at airports.

The PyBullet digital twin runs headless; every command writes its results under --out.
"""

EPILOG = """\
examples:
  trolleybot mission --out out/mission       collect the default scene's trolleys (UMCP in the loop)
  trolleybot demo --out out/demo             drive the default scene, save frames and a plot
  trolleybot dataset render --out data/trolleys --count 12000 --workers 2
  trolleybot dataset show data/trolleys --n 16
  trolleybot train --data data/trolleys --out runs/umcp --ablation
  trolleybot export runs/umcp/best.pt --out models/umcp.onnx
  trolleybot evaluate --data data/trolleys --model models/umcp.onnx --out out/evaluate
  trolleybot bench sim --out out/bench       render / physics / real-time-factor benchmark
  trolleybot bench train --out out/bench     training steps per second, fp32 against bf16 autocast
  trolleybot scenarios run paper_grid --workers 2   docking accuracy over the paper's grid
"""


def _whole(low: int, high: int | None = None):
    """An argparse type: a whole number within ``[low, high]``."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be a whole number, got {text!r}") from None
        if value < low or (high is not None and value > high):
            raise argparse.ArgumentTypeError(f"must be {f'from {low} to {high}' if high is not None else f'{low} or more'}, got {value}")
        return value

    return parse


def _number(low: float, strict: bool = True):
    """An argparse type: a finite number above ``low`` (or from ``low`` when not ``strict``)."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
        if not math.isfinite(value) or value < low or (strict and value == low):
            raise argparse.ArgumentTypeError(f"must be a finite number {'above' if strict else 'of at least'} {low:g}, got {text}")
        return value

    return parse


def _writable_from(path: Path) -> Path | None:
    """The nearest existing folder at or above ``path`` if we may create things in it, else None."""
    for anc in (path, *path.parents):
        if anc.exists():
            return anc if anc.is_dir() and os.access(anc, os.W_OK | os.X_OK) else None
    return None


def _out_folder(text: str) -> str:
    """An argparse type: a folder to write into (it may not exist yet; it must not be a file)."""
    path = Path(text)
    if path.exists() and not path.is_dir():
        raise argparse.ArgumentTypeError(f"{text} is a file; a folder is expected")
    if _writable_from(path) is None:
        raise argparse.ArgumentTypeError(f"{text} cannot be written: no permission, or a file stands where a folder is needed")
    return text


def _out_file(text: str) -> str:
    """An argparse type: a file to write (its folder may not exist yet; it must not be a folder)."""
    path = Path(text)
    if path.is_dir():
        raise argparse.ArgumentTypeError(f"{text} is a folder; a file name is expected")
    if _writable_from(path.parent) is None:
        raise argparse.ArgumentTypeError(f"{text} cannot be written: no permission, or a file stands where a folder is needed")
    return text


def _cmd_demo(args: argparse.Namespace) -> int:
    from trolleybot.sim.missions.demo import run_demo

    summary = run_demo(Path(args.out), args.scene, args.seed)
    print(
        f"demo: {summary['waypoints_reached']}/{summary['waypoints']} waypoints, {summary['distance_m']:.1f} m in "
        f"{summary['sim_time_s']:.1f} s sim / {summary['wall_time_s']:.1f} s wall, odometry error "
        f"{summary['odometry_error_m'] * 100:.1f} cm, {summary['collisions']} collisions; wrote {args.out}/"
    )
    return 0 if summary["waypoints_reached"] == summary["waypoints"] else 1


def _cmd_mission(args: argparse.Namespace) -> int:
    from trolleybot.settings import load_mission
    from trolleybot.sim.missions.mission import run_mission

    scene = args.scene or load_mission().default_scene
    from trolleybot.sim.missions.live import LiveViewError

    live_port = args.live_port if args.live else None
    try:
        report = run_mission(Path(args.out), scene, args.seed, Path(args.model) if args.model else None, max_sim_s=args.max_sim_s, progress=not args.quiet, realism=args.realism, live_port=live_port)
    except LiveViewError as e:
        print(f"trolleybot: {e}", file=sys.stderr)
        return 2
    for t in report["trolleys"]:
        e = t["dock_error"]
        err = f"dock {e['lateral_m'] * 100:+.1f} cm lateral, {e['longitudinal_m'] * 100:+.1f} cm longitudinal, {e['yaw_deg']:+.2f} deg" if e else "not docked"
        print(f"  trolley {t['index']} ({t['variant']}): {'delivered' if t['success'] else 'NOT delivered'}; {err}")
    print(
        f"mission {report['outcome']}: {report['delivered']}/{report['trolleys_in_scene']} delivered, {len(report['collisions'])} collisions, "
        f"{report['sim_time_s']:.1f} s sim / {report['wall_time_s']:.1f} s wall; wrote {args.out}/mission.json" + (f"\nabort reason: {report['abort_reason']}" if report["abort_reason"] else "")
    )
    ok = report["delivered"] == report["trolleys_in_scene"] and not report["collisions"]
    return 0 if ok else 1


def _cmd_scenarios_run(args: argparse.Namespace) -> int:
    from trolleybot.sim.suites.backends import BackendError
    from trolleybot.sim.suites.runner import run_suite_file

    model = Path(args.model) if args.model else None
    try:
        r = _run_suite_file(run_suite_file, args, model)
    except BackendError as e:
        print(f"trolleybot: {e}", file=sys.stderr)
        return 2
    return _suite_summary(args, r)


def _run_suite_file(run_suite_file, args: argparse.Namespace, model: Path | None) -> dict:
    return run_suite_file(
        args.file,
        Path(args.out) if args.out else None,
        args.workers,
        model,
        args.only,
        args.ci,
        args.limit,
        args.fresh,
        repeats=args.repeats,
        realism=args.realism,
        backend=args.backend,
        address=args.address,
        cpus_per_scenario=args.cpus_per_scenario,
        grid_yaws=args.grid_yaws,
    )


def _suite_summary(args: argparse.Namespace, r: dict) -> int:
    """Print a suite report's figures; 0 when its bars (or, on a subset, every run) held."""
    p95 = f"p95 {r['lateral_m_p95'] * 100:.2f} cm lateral, {r['longitudinal_m_p95'] * 100:.2f} cm longitudinal, {r['yaw_deg_p95']:.2f} deg" if r["lateral_m_p95"] is not None else "no successful dock"
    ci = r["success_rate_ci95"]
    print(f"suite {r['suite']}: {r['successes']}/{r['runs']} succeeded ({100 * r['success_rate']:.1f} %, 95 % interval {100 * ci[0]:.1f}-{100 * ci[1]:.1f} %); {p95}")
    for k, n in r["failures_by_reason"].items():
        print(f"  {n} x {k}")
    if "bars" in r:
        print("bars: " + ", ".join(f"{k} {'met' if v else 'NOT met'}" for k, v in r["bars"].items()))
    out = args.out or f"out/scenarios/{r['suite']}"
    print(f"wrote {out}/suite.json, suite.md, suite.png")
    ok = all(r["bars"].values()) if "bars" in r else r["successes"] == r["runs"]
    return 0 if ok else 1


def _cmd_scenarios_sweep(args: argparse.Namespace) -> int:
    from trolleybot.sim.suites.backends import BackendError
    from trolleybot.sim.suites.sweep import parse_generated, run_sweep

    generated = [parse_generated(g) for g in args.generated]
    try:
        r = run_sweep(
            args.files,
            Path(args.out),
            generated,
            args.repeats,
            args.workers,
            Path(args.model) if args.model else None,
            args.fresh,
            True,
            args.realism,
            args.backend,
            args.address,
            args.cpus_per_scenario,
        )
    except BackendError as e:
        print(f"trolleybot: {e}", file=sys.stderr)
        return 2
    for row in r["suites"]:
        print(f"  {row['suite']}: {row['successes']}/{row['runs']} succeeded")
    rate = r["scenarios_per_hour"]
    print(f"sweep: {r['successes']}/{r['runs']} succeeded; {r['wall_time_s']:.0f} s wall" + (f", {rate:.1f} scenarios/h" if rate else "") + f"; wrote {args.out}/sweep.json, sweep.md")
    return 0 if r["successes"] == r["runs"] else 1


def _cmd_scenarios_generate(args: argparse.Namespace) -> int:
    from trolleybot.sim.suites.generate import write_generated

    path = write_generated(args.seed, args.count, Path(args.out))
    print(f"wrote {path}: {args.count} scenes from seed {args.seed}; run them with: trolleybot scenarios run {path}")
    return 0


def _cmd_scenarios_list(args: argparse.Namespace) -> int:
    from trolleybot.sim.suites.scenarios import expand, load_suite, suite_names

    for name in suite_names():
        suite = load_suite(name)
        print(f"{name}: {len(expand(suite))} scenarios, CI runs {list(suite.ci)}")
    return 0


def _cmd_ros_launch(args: argparse.Namespace) -> int:
    from trolleybot.launch import Supervisor, node_graph

    specs = node_graph(args.twin, args.scene, args.autostart, args.model or "", args.params, args.live_port if args.live else None)
    print("trolleybot ros launch: " + ", ".join(s.name for s in specs) + " (Ctrl-C stops them all)", flush=True)
    Supervisor(specs).run()
    return 0


def _cmd_bench_sim(args: argparse.Namespace) -> int:
    from trolleybot.sim.twin.bench import run_bench_sim

    report = run_bench_sim(Path(args.out), frames=args.frames, sim_seconds=args.sim_seconds, seed=args.seed, scene=args.scene)
    print(json.dumps({k: report[k] for k in ("render", "physics", "realtime")}, indent=2))
    print(f"wrote {Path(args.out) / 'sim.json'}")
    return 0


def _cmd_dataset_render(args: argparse.Namespace) -> int:
    from trolleybot.sim.dataset.render import DatasetSpec, render_dataset

    spec = DatasetSpec(count=args.count, seed=args.seed, block_size=args.block_size)
    summary = render_dataset(Path(args.out), spec, workers=args.workers, progress=not args.quiet)
    rate = summary["images_per_s"]
    print(f"dataset: {args.count} images in {args.out} ({summary['rendered_now']} rendered now" + (f", {rate:.1f} images/s with {args.workers} workers" if rate else ", nothing left to render") + ")")
    return 0


def _cmd_dataset_check(args: argparse.Namespace) -> int:
    from trolleybot.sim.dataset.check import check_integrity, write_report

    data = Path(args.dir)
    splits = check_integrity(data)
    stats = write_report(data, splits, Path(args.out) if args.out else data / "report")
    a = stats["all"]
    print(
        f"dataset {data}: OK, {a['images']} images, {a['instances']} trolleys, visibility bins {a['visibility_bins']} "
        f"({100 * a['low_visibility_fraction']:.1f}% below 40%), families {a['families']}, distances {a['distance_bins']}; "
        f"report in {args.out or data / 'report'}"
    )
    return 0


def _cmd_dataset_pack(args: argparse.Namespace) -> int:
    from trolleybot.sim.dataset.pack import pack_dataset, parse_limits

    h, w = _parse_hw(args.input)
    r = pack_dataset(Path(args.dir), Path(args.out), (w, h), parse_limits(args.limit), args.quality)
    print(f"packed {r['images']} into {r['out']}: {r['bytes'] / 1e6:.1f} MB")
    return 0


def _cmd_dataset_show(args: argparse.Namespace) -> int:
    from trolleybot.sim.dataset.show import contact_sheet

    data = Path(args.dir)
    out = Path(args.out) if args.out else data / f"contact_sheet_{args.split}.png"
    contact_sheet(data, out, n=args.n, split=args.split, seed=args.seed, family=args.family)
    print(f"wrote {out}")
    return 0


def _needs_training_extra(command: str, e: ImportError) -> int:
    print(f"trolleybot {command}: needs the training extra (pip install -e '.[train]'): {e}", file=sys.stderr)
    return 2


def _cmd_train(args: argparse.Namespace) -> int:
    try:
        from trolleybot.perception.umcp.train import TrainConfig, train
    except ImportError as e:
        return _needs_training_extra("train", e)
    h, w = _parse_hw(args.input)
    cfg = TrainConfig(
        data=args.data,
        out=args.out,
        variant=args.variant,
        input_hw=(h, w),
        batch=args.batch,
        stage1_epochs=args.stage1_epochs,
        stage2_epochs=args.stage2_epochs,
        seed=args.seed,
        init=args.init,
        stages=tuple(int(s) for s in args.stages.split(",")),
        limit_train=args.limit_train,
        ablation=args.ablation,
        warm_start=args.warm_start,
        lr=args.lr,
        bf16={"auto": None, "bf16": True, "fp32": False}[args.precision],
        time_budget_min=args.time_budget_min,
        budget_clock=args.budget_clock,
        patience=args.patience,
        optimizer=args.optimizer,
        schedule=args.schedule,
        augment=args.augment,
        device=args.device,
        workers=args.workers,
    )
    if args.time_budget_min is not None and not args.time_budget_min > 0:
        raise ValueError(f"--time-budget-min must be > 0, got {args.time_budget_min}")
    summary = train(cfg, resume=args.resume, progress=not args.quiet)
    if "rank" in summary:
        return 0  # a torchrun process other than the first: it reports nothing of its own
    best = summary["best"]
    print(
        f"train: {summary['epochs']} epochs in {summary['wall_time_s'] / 60:.1f} min; best val mAP50-95 {best['map50_95']:.3f}, "
        f"PCK@0.01 {best['pck_0_01']:.3f} (visible {best.get('pck_0_01_visible', float('nan')):.3f}), AAE {best['aae_deg']:.2f} deg; "
        f"wrote {args.out}/best.pt and the compact {args.out}/weights.pt"
    )
    if args.export:
        from trolleybot.perception.umcp.export import checkpoint_legs, export_onnx, load_checkpoint

        best = Path(args.out) / "best.pt"
        facts = export_onnx(load_checkpoint(best), Path(args.export), cfg.input_hw, checkpoint_legs(best))
        print(f"exported {facts['path']} (sha256 {facts['sha256'][:12]}...)")
    return 0


def _cmd_weights(args: argparse.Namespace) -> int:
    try:
        from trolleybot.perception.umcp.weights import load_weights, save_weights, weights_from_onnx
    except ImportError as e:
        return _needs_training_extra("weights", e)
    if args.weights_cmd == "from-onnx":
        legs = []
        if args.legs:
            legs = json.loads(Path(args.legs).read_text())
            if not isinstance(legs, list) or not all(isinstance(leg, dict) for leg in legs):
                raise ValueError(f"{args.legs}: expected a JSON list of training legs (objects)")
        model = weights_from_onnx(Path(args.model))
        out = save_weights(Path(args.out), model, tuple(json.loads(_onnx_meta(Path(args.model))["trolleybot.input_hw"])), legs)
        print(f"wrote {out} ({out.stat().st_size / 1e6:.1f} MB, {len(legs)} training legs)")
        return 0
    _, ck = load_weights(Path(args.file))
    print(json.dumps({"variant": ck["variant"], "input_hw": ck["input_hw"], "legs": ck["legs"]}, indent=2))
    return 0


def _onnx_meta(path: Path) -> dict[str, str]:
    import onnx

    return {p.key: p.value for p in onnx.load(str(path), load_external_data=False).metadata_props}


def _parse_hw(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise ValueError(f"--input must be WIDTHxHEIGHT, e.g. 384x288; got {text!r}") from None
    if w % 32 or h % 32 or w <= 0 or h <= 0:
        raise ValueError(f"--input {text}: width and height must be positive multiples of 32")
    return h, w


def _cmd_export(args: argparse.Namespace) -> int:
    try:
        from trolleybot.perception.umcp.export import checkpoint_legs, export_onnx, load_checkpoint
    except ImportError as e:
        return _needs_training_extra("export", e)
    model = load_checkpoint(Path(args.checkpoint))
    hw = _parse_hw(args.input) if args.input else tuple(int(v) for v in model_input_hw(Path(args.checkpoint)))
    facts = export_onnx(model, Path(args.out), hw, checkpoint_legs(Path(args.checkpoint)))
    print(json.dumps(facts, indent=2))
    return 0


def model_input_hw(checkpoint: Path) -> tuple[int, int]:
    import torch

    return tuple(torch.load(checkpoint, map_location="cpu", weights_only=False)["input_hw"])


def _cmd_evaluate(args: argparse.Namespace) -> int:
    from trolleybot.perception.evaluate import run_evaluate

    report = run_evaluate(Path(args.model), Path(args.data), Path(args.out), [Path(p) for p in args.ablation], args.split, args.threads, args.limit)
    if args.card:
        from trolleybot.perception.model_card import write_model_card

        sha = write_model_card(Path(args.card), Path(args.model), report, Path(args.run) if args.run else None, Path(args.data))
        # the per-group tables the card points to travel with it
        tables = Path(args.card).with_name(f"{Path(args.model).stem}_evaluate.md")
        from trolleybot.report import write_text

        write_text(tables, (Path(args.out) / "evaluate.md").read_text())
        print(f"wrote {args.card} (sha256 {sha[:12]}...) and {tables}")
    o = report["overall"]
    u = o.get("unseen_family")
    print(
        f"evaluate: mAP50-95 {o['map50_95']:.3f}, PCK@0.01 visible {o['pck_0_01_visible']:.3f} (labelled {o['pck_0_01']:.3f}), "
        f"AAE {o['aae_deg']:.2f} deg, flips {100 * o['flip_rate']:.1f} %"
        + (f"; unseen family AP50 {u['map50']:.3f}, AP50-95 {u['map50_95']:.3f}, AAE {u['aae_deg']:.2f} deg" if u else "")
        + f"; {o['params_m']:.2f} M params, {o['gflops']:.2f} GFLOPs, {o['latency_ms']:.1f} ms median; wrote {args.out}/evaluate.md"
    )
    return 0


def _cmd_perceive(args: argparse.Namespace) -> int:
    from trolleybot.perception.detector import Detector
    from trolleybot.perception.perceive import (
        annotate,
        camera_from_file,
        default_camera,
        perceive,
        read_depth,
        read_image,
        to_json,
    )

    image = read_image(Path(args.image))
    depth = read_depth(Path(args.depth)) if args.depth else None
    detector = Detector(args.model)
    camera = camera_from_file(Path(args.camera)) if args.camera else default_camera()
    records = to_json(*perceive(image, detector, camera, depth))
    print(json.dumps({"image": args.image, "trolleys": records}, indent=2))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    png = out / (Path(args.image).stem + "_perceived.png")
    from trolleybot.report import write_image

    write_image(png, annotate(image, records))
    print(f"wrote {png}", file=sys.stderr)
    return 0


def _cmd_bench_localise(args: argparse.Namespace) -> int:
    from trolleybot.perception.bench_localise import ROBOT, run_bench_localise
    from trolleybot.sim.twin.views import TrolleyViews

    with TrolleyViews(ROBOT, args.seed) as views:
        report = run_bench_localise(Path(args.out), views, Path(args.model) if args.model else None)
    print(json.dumps({"methods": {k: {m: v.get(m) for m in ("localised", "views", "mae_m", "rmse_m", "yaw_mae_deg")} for k, v in report["methods"].items()}, "bars": report["bars"]}, indent=2))
    print(f"wrote {Path(args.out) / 'localise.json'}")
    return 0


def _cmd_bench_perceive(args: argparse.Namespace) -> int:
    from trolleybot.perception.perceive import run_bench_perceive
    from trolleybot.sim.twin.views import drive_frames

    images, depths, cam = drive_frames(args.frames, args.seed)
    report = run_bench_perceive(Path(args.out), images, depths, cam, Path(args.model) if args.model else None, args.threads, not args.no_spinning, args.sweep)
    print(json.dumps({"session_options": report["session_options"], "per_frame": report["per_frame"], "depth": report["depth"], "sweep": report["sweep"]}, indent=2))
    print(f"wrote {Path(args.out) / 'perceive.json'}")
    return 0


def _cmd_bench_backends(args: argparse.Namespace) -> int:
    from trolleybot.sim.suites.backends import BackendError
    from trolleybot.sim.suites.bench import run_bench_backends

    try:
        report = run_bench_backends(Path(args.out), args.suite, args.count, tuple(args.workers), realism=args.realism)
    except BackendError as e:
        print(f"trolleybot: {e}", file=sys.stderr)
        return 2
    for r in report["runs"]:
        print(f"  {r['backend']:>7} x {r['workers']}: {r['scenarios']} scenarios in {r['wall_s']:.0f} s, {r['scenarios_per_hour']:.1f} per hour")
    for w, ratio in report["ray_over_process"].items():
        print(f"  {w} workers: Ray {ratio:.3f}x the process pool; same outcomes: {report['same_outcomes'][w]}")
    print(f"wrote {Path(args.out) / 'backends.json'}")
    return 0


def _cmd_bench_recipes(args: argparse.Namespace) -> int:
    try:
        from trolleybot.perception.umcp.recipes import recipes_named, run_recipes
    except ImportError as e:
        return _needs_training_extra("bench recipes", e)
    try:
        recipes = recipes_named(args.recipes)
    except KeyError as e:
        raise ValueError(e.args[0]) from None
    report = run_recipes(Path(args.data), Path(args.out), args.minutes, recipes, args.seed, args.threads, args.fresh)
    for row in report["recipes"]:
        v = row["val"]
        ms = "no model kept" if row["inference_ms"] is None else f"{row['inference_ms']:.1f} ms"
        print(f"{row['recipe']['name']}: val mAP50-95 {v['map50_95']:.3f}, PCK visible {v['pck_0_01_visible']:.3f}, AAE {v['aae_deg']:.1f} deg, {ms}")
    print(f"wrote {Path(args.out) / 'recipes.md'}")
    return 0


def _cmd_bench_train(args: argparse.Namespace) -> int:
    try:
        from trolleybot.perception.umcp.bench_train import run_bench_train
    except ImportError as e:
        return _needs_training_extra("bench train", e)
    report = run_bench_train(Path(args.out), _parse_hw(args.input), args.batch, args.steps)
    r = report["results"]
    print(
        f"stage-1 training step, {args.input}, batch {args.batch}: fp32 {r['fp32']['images_per_s']} img/s, "
        f"bf16 autocast {r['bf16']['images_per_s']} img/s (x{report['bf16_speedup']}); --precision auto picks {report['auto_picks']} here"
    )
    print(f"wrote {Path(args.out) / 'train.json'}")
    return 0


def _cmd_bench_plan(args: argparse.Namespace) -> int:
    from trolleybot.behaviour.executive_config import load_executive
    from trolleybot.control.bench import run_bench_plan

    report = run_bench_plan(Path(args.out), load_executive().approach_limits, args.repeats)
    print(json.dumps({"plan": {k: v for k, v in report["plan"].items() if k != "by_choice"}, "mpc": report["mpc"]}, indent=2))
    print(f"wrote {Path(args.out) / 'plan.json'}")
    return 0


def _cmd_bench_dock(args: argparse.Namespace) -> int:
    if not args.oracle:
        print("trolleybot bench dock: only --oracle (true trolley pose as target) is a bench of control alone; docking with perception in the loop is measured by the scenario suites", file=sys.stderr)
        return 2
    from trolleybot.control.bench import run_bench_dock

    report = run_bench_dock(Path(args.out), args.seed)
    print(json.dumps(report["dock"], indent=2))
    print(f"wrote {Path(args.out) / 'dock.json'}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="trolleybot", description=DESCRIPTION, epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"trolleybot {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    mission = sub.add_parser("mission", help="collect every trolley of a scene in the twin, UMCP perception in the loop; write mission.json, a trajectory plot and camera snapshots")
    mission.add_argument("--scene", default=None, help="scene name in config/scenes or a YAML path (default: mission.yaml's default_scene, 'default', embedded in the package)")
    mission.add_argument("--seed", type=_whole(0), default=0, help="random seed (default: 0)")
    mission.add_argument("--out", type=_out_folder, default="out/mission", help="report folder (default: out/mission)")
    mission.add_argument("--model", default=None, help="ONNX model with its card beside it (default: the shipped models/umcp.onnx)")
    mission.add_argument("--max-sim-s", type=_number(0.0), default=900.0, help="abort after this much sim time (default: 900)")
    mission.add_argument("--quiet", action="store_true", help="no live progress line")
    mission.add_argument("--realism", default=MISSION_REALISM, choices=REALISM_PROFILES, help=f"how kind the twin is (config/realism.yaml; default: {MISSION_REALISM})")
    mission.add_argument("--live", action="store_true", help="serve the run to Foxglove as it runs (camera and detections, 3D scene, plan, true and estimated pose, state); live extra")
    mission.add_argument("--live-port", type=_whole(0), default=8765, help="the live view's WebSocket port (default: 8765, Foxglove's; 0: any free port)")
    mission.set_defaults(func=_cmd_mission)

    demo = sub.add_parser("demo", help="drive the robot through a scene in the twin; write camera frames and a top-down plot")
    demo.add_argument("--scene", default="default", help="scene name in config/scenes or a YAML path (default: default)")
    demo.add_argument("--seed", type=_whole(0), default=0, help="random seed (default: 0)")
    demo.add_argument("--out", type=_out_folder, default="out/demo", help="output folder (default: out/demo)")
    demo.set_defaults(func=_cmd_demo)

    dataset = sub.add_parser("dataset", help="render and inspect the synthetic trolley dataset")
    dataset_sub = dataset.add_subparsers(dest="dataset", metavar="ACTION", required=True)
    render = dataset_sub.add_parser("render", help="render labelled images (COCO keypoints); resumable, deterministic per seed")
    render.add_argument("--out", type=_out_folder, required=True, help="dataset folder (e.g. data/trolleys)")
    render.add_argument("--count", type=_whole(1), required=True, help="number of images")
    render.add_argument("--seed", type=_whole(0), default=0, help="random seed (default: 0)")
    render.add_argument("--workers", type=_whole(1), default=2, help="worker processes (default: 2)")
    render.add_argument("--block-size", type=_whole(1), default=50, help="images per staged scene (default: 50)")
    render.add_argument("--quiet", action="store_true", help="no progress bar")
    render.set_defaults(func=_cmd_dataset_render)
    check = dataset_sub.add_parser("check", help="integrity check and a statistics report (Markdown + PNG histograms)")
    check.add_argument("dir", help="dataset folder")
    check.add_argument("--out", type=_out_folder, default=None, help="report folder (default: DIR/report)")
    check.set_defaults(func=_cmd_dataset_check)
    pack = dataset_sub.add_parser("pack", help="a copy that travels: frames scaled to the network input, the first N images per split")
    pack.add_argument("dir", help="dataset folder")
    pack.add_argument("--out", type=_out_folder, required=True, help="new folder for the pack")
    pack.add_argument("--input", default="384x288", help="WIDTHxHEIGHT the frames are scaled to (default: 384x288)")
    pack.add_argument("--limit", nargs="*", default=None, help="SPLIT=N: keep the first N images of a split (default: all)")
    pack.add_argument("--quality", type=_whole(1, 100), default=85, help="JPEG quality (default: 85)")
    pack.set_defaults(func=_cmd_dataset_pack)
    show = dataset_sub.add_parser("show", help="contact sheet PNG with boxes, keypoints and yaw arrows")
    show.add_argument("dir", help="dataset folder")
    show.add_argument("--n", type=_whole(1), default=16, help="images on the sheet (default: 16)")
    show.add_argument("--split", default="train", choices=["train", "val", "test", "unseen_family"])
    show.add_argument("--seed", type=_whole(0), default=0, help="which images (default: 0)")
    show.add_argument("--family", default=None, help="only images with a trolley of this build family (default: every family in turn)")
    show.add_argument("--out", type=_out_file, default=None, help="PNG path (default: DIR/contact_sheet_SPLIT.png)")
    show.set_defaults(func=_cmd_dataset_show)

    tr = sub.add_parser("train", help="train the UMCP network (two stages, checkpoints every epoch, --resume)")
    tr.add_argument("--data", required=True, help="dataset folder from 'dataset render'")
    tr.add_argument("--out", type=_out_folder, default="runs/umcp", help="run folder: checkpoints, log.csv, curves.png (default: runs/umcp)")
    tr.add_argument("--variant", default="umcp", help="registered variant: umcp, baseline, ofem, umcp-camera-yaw (default: umcp)")
    tr.add_argument("--input", default="384x288", help="network input WIDTHxHEIGHT, multiples of 32 (default: 384x288)")
    tr.add_argument("--batch", type=_whole(1), default=16)
    tr.add_argument("--stage1-epochs", type=_whole(1), default=6, help="most epochs of stage 1, detection + keypoints (default: 6)")
    tr.add_argument("--stage2-epochs", type=_whole(1), default=3, help="most epochs of stage 2, yaw (default: 3)")
    tr.add_argument("--stages", default="1,2", help="stages to run (default: 1,2)")
    tr.add_argument("--init", default=None, help="stage-1 checkpoint to start stage 2 from (ablations)")
    tr.add_argument(
        "--warm-start",
        default=None,
        help="start from these weights with a fresh schedule: a weights file (models/umcp_weights.pt), an exported .onnx or a checkpoint",
    )
    tr.add_argument("--device", default="auto", choices=["auto", "cpu", "cuda"], help="training device; auto: CUDA where there is one (default: auto)")
    tr.add_argument("--workers", type=_whole(0), default=0, help="processes building augmented batches; 0: one thread beside the step (default: 0)")
    tr.add_argument("--optimizer", default="adamw", choices=["adamw", "sgd"], help="stage-1 optimiser (default: adamw)")
    tr.add_argument("--schedule", default="cosine", choices=["cosine", "onecycle"], help="stage-1 learning-rate schedule (default: cosine)")
    tr.add_argument("--augment", type=_number(0.0, strict=False), default=1.0, help="photometric augmentation strength, 0 for none (default: 1)")
    tr.add_argument("--patience", type=_whole(1), default=3, help="epochs without a better validation fitness before a stage stops (default: 3)")
    tr.add_argument("--time-budget-min", type=_number(0.0), default=None, help="minutes for both stages (stage 1 gets 80 %%); stops in time")
    tr.add_argument("--budget-clock", default="wall", choices=["wall", "cpu"], help="what --time-budget-min counts: wall time, or CPU time over --threads (fair on a shared machine; default: wall)")
    tr.add_argument("--export", default=None, help="export the trained model to this ONNX file at the end")
    tr.add_argument("--lr", type=_number(0.0), default=2e-3, help="stage-1 peak learning rate, AdamW (default: 2e-3)")
    tr.add_argument(
        "--precision",
        default="auto",
        choices=["auto", "bf16", "fp32"],
        help="bf16 autocast or fp32; auto: bf16 only where the CPU has it in hardware (AVX512-BF16, AMX), it is several times slower emulated (default: auto)",
    )
    tr.add_argument("--ablation", action="store_true", help="stage 2 also trains the other variants' orientation branches (ablation)")
    tr.add_argument("--limit-train", type=_whole(1), default=None, help="use only the first N training images")
    tr.add_argument("--seed", type=_whole(0), default=0)
    tr.add_argument("--resume", action="store_true", help="continue from OUT/last.pt")
    tr.add_argument("--quiet", action="store_true", help="no progress bar")
    tr.set_defaults(func=_cmd_train)

    wt = sub.add_parser("weights", help="compact weights files that carry training across machines (models/umcp_weights.pt)")
    wt_sub = wt.add_subparsers(dest="weights_cmd", required=True)
    wfo = wt_sub.add_parser("from-onnx", help="recover torch weights from an exported model (folded batch norms come back exact)")
    wfo.add_argument("model", help="exported .onnx model")
    wfo.add_argument("--out", type=_out_file, required=True, help="weights file to write")
    wfo.add_argument("--legs", default=None, help="JSON list of the training legs that made the model")
    wfo.set_defaults(func=_cmd_weights)
    wsh = wt_sub.add_parser("show", help="print a weights file's variant, input and training legs")
    wsh.add_argument("file", help="weights file")
    wsh.set_defaults(func=_cmd_weights)

    ex = sub.add_parser("export", help="export a checkpoint to static-shape ONNX (opset 17) with metadata")
    ex.add_argument("checkpoint", help="training checkpoint, e.g. runs/umcp/best.pt")
    ex.add_argument("--out", type=_out_file, default="models/umcp.onnx", help="ONNX path (default: models/umcp.onnx)")
    ex.add_argument("--input", default=None, help="input WIDTHxHEIGHT (default: the training input)")
    ex.set_defaults(func=_cmd_export)

    ev = sub.add_parser("evaluate", help="the paper's tables for an ONNX model on a dataset split (Markdown + JSON)")
    ev.add_argument("--data", required=True, help="dataset folder")
    ev.add_argument("--model", default="models/umcp.onnx", help="ONNX model (default: models/umcp.onnx)")
    ev.add_argument("--out", type=_out_folder, default="out/evaluate", help="report folder (default: out/evaluate)")
    ev.add_argument("--ablation", nargs="*", default=[], help="more ONNX models for the ablation table")
    ev.add_argument("--split", default="test", choices=["train", "val", "test"])
    ev.add_argument("--threads", type=_whole(1), default=2, help="onnxruntime threads (default: 2)")
    ev.add_argument("--limit", type=_whole(1), default=None, help="only the first N images")
    ev.add_argument("--card", default=None, help="also write the model card here (e.g. models/umcp.md)")
    ev.add_argument("--run", default=None, help="training run folder for the card (e.g. runs/umcp)")
    ev.set_defaults(func=_cmd_evaluate)

    pc = sub.add_parser("perceive", help="one image (and depth) through detection, localisation and rear-plane refinement")
    pc.add_argument("image", help="RGB image file (PNG or JPEG), the robot camera's size")
    pc.add_argument("--depth", default=None, help="depth: .npy float metres or 16-bit PNG millimetres")
    pc.add_argument("--model", default=None, help="ONNX model (default: the shipped models/umcp.onnx)")
    pc.add_argument("--out", type=_out_folder, default="out/perceive", help="folder for the annotated PNG (default: out/perceive)")
    pc.add_argument("--camera", default=None, help="the camera of the image: a file in config/camera.yaml's format (default: the robot's 640x480 camera)")
    pc.set_defaults(func=_cmd_perceive)

    sc = sub.add_parser("scenarios", help="scenario suites of docking accuracy (config/scenarios)")
    sc_sub = sc.add_subparsers(dest="scenarios", metavar="ACTION", required=True)
    scr = sc_sub.add_parser("run", help="run a suite's scenarios in parallel workers (resumable); report as JSON, Markdown and PNG")
    scr.add_argument("file", help="a shipped suite's name (paper_grid, occlusion, clutter, faults) or a suite YAML file")
    scr.add_argument("--workers", type=_whole(1), default=2, help="parallel worker processes (default: 2)")
    scr.add_argument("--out", type=_out_folder, default=None, help="output folder (default: out/scenarios/<suite>)")
    scr.add_argument("--model", default=None, help="ONNX model (default: the shipped one)")
    scr.add_argument("--only", nargs="+", default=None, metavar="NAME", help="run only these scenarios")
    scr.add_argument("--ci", action="store_true", help="run only the suite's CI subset")
    scr.add_argument("--limit", type=_whole(1), default=None, help="run only the first N selected scenarios")
    scr.add_argument("--fresh", action="store_true", help="discard earlier results in --out instead of resuming")
    scr.add_argument("--realism", default=MISSION_REALISM, choices=REALISM_PROFILES, help=f"how kind the twin is (config/realism.yaml; default: {MISSION_REALISM})")
    scr.add_argument("--backend", default="process", choices=["process", "ray"], help="how scenarios are scheduled: a local process pool, or Ray tasks (the cluster extra; default: process)")
    scr.add_argument("--address", default=None, help="with --backend ray: a running cluster ('auto', or ray://HOST:PORT); default: a local Ray of --workers CPUs")
    scr.add_argument("--cpus-per-scenario", type=_number(0.0), default=None, help="CPUs (and onnxruntime threads) per scenario (default: cores // workers)")
    scr.add_argument("--repeats", type=_whole(1), default=1, help="run each scenario with this many seeds; the report gives the success rate's 95 %% interval and the errors' spread (default: 1)")
    scr.add_argument("--grid-yaws", type=_whole(1), default=None, metavar="K", help="run a grid suite stratified: K of its yaws per direction and distance (paper_grid: 4 gives 140 of 420)")
    scr.set_defaults(func=_cmd_scenarios_run)
    sw = sc_sub.add_parser("sweep", help="several suites (and generated ones) x repeats as one run: one scheduler, one progress bar with an ETA, one report across them")
    sw.add_argument("files", nargs="*", metavar="FILE", help="suite names or YAML paths")
    sw.add_argument("--generated", nargs="+", default=[], metavar="SEED:COUNT", help="generated suites to add (scenarios generate --seed SEED --count COUNT)")
    sw.add_argument("--repeats", type=_whole(1), default=1, help="run each scenario with this many seeds (default: 1)")
    sw.add_argument("--workers", type=_whole(1), default=2, help="parallel workers (default: 2)")
    sw.add_argument("--out", type=_out_folder, default="out/sweep", help="output folder (default: out/sweep)")
    sw.add_argument("--model", default=None, help="ONNX model (default: the shipped one)")
    sw.add_argument("--fresh", action="store_true", help="discard earlier results in --out instead of resuming")
    sw.add_argument("--realism", default=MISSION_REALISM, choices=REALISM_PROFILES, help=f"how kind the twin is (default: {MISSION_REALISM})")
    sw.add_argument("--backend", default="process", choices=["process", "ray"], help="a local process pool, or Ray tasks (default: process)")
    sw.add_argument("--address", default=None, help="with --backend ray: a running cluster ('auto', or ray://HOST:PORT)")
    sw.add_argument("--cpus-per-scenario", type=_number(0.0), default=None, help="CPUs (and onnxruntime threads) per scenario (default: cores // workers)")
    sw.set_defaults(func=_cmd_scenarios_sweep)
    scg = sc_sub.add_parser("generate", help="a suite of random scenes (another hall, the robot anywhere, 1-3 trolleys, pillars, people), the same for the same seed")
    scg.add_argument("--seed", type=_whole(0), required=True, help="the draw's seed")
    scg.add_argument("--count", type=_whole(1), default=40, help="scenes (default: 40)")
    scg.add_argument("--out", type=_out_file, required=True, help="the suite file to write (YAML)")
    scg.set_defaults(func=_cmd_scenarios_generate)
    scl = sc_sub.add_parser("list", help="the shipped suites and their scenario counts")
    scl.set_defaults(func=_cmd_scenarios_list)

    ros = sub.add_parser("ros", help="the ROS 2 node graph")
    ros_sub = ros.add_subparsers(dest="ros", metavar="ACTION", required=True)
    rl = ros_sub.add_parser("launch", help="start the nodes, each its own process: logs forwarded, crashed nodes respawned, all stopped on Ctrl-C / SIGTERM")
    rl.add_argument("--twin", action="store_true", help="also start the twin bridge (the digital twin as the robot)")
    rl.add_argument("--scene", default="default", help="scene: the map for the mission node and, with --twin, the twin's world (default: default)")
    rl.add_argument("--autostart", action="store_true", help="start a mission for every trolley at once instead of waiting for a CollectTrolleys goal on trolleybot/collect_trolleys")
    rl.add_argument("--model", default=None, help="ONNX model (default: the shipped one)")
    rl.add_argument("--params", default=None, metavar="FILE", help="ROS parameters file for every node (default: the shipped config/ros/params.yaml)")
    rl.add_argument("--live", action="store_true", help="also serve the graph's topics to Foxglove (the live extra): open ws://127.0.0.1:PORT in Foxglove")
    rl.add_argument("--live-port", type=int, default=8765, metavar="PORT", help="the live view's WebSocket port (default: 8765)")
    rl.set_defaults(func=_cmd_ros_launch)

    bench = sub.add_parser("bench", help="benchmarks that write JSON reports")
    bench_sub = bench.add_subparsers(dest="bench", metavar="BENCH", required=True)
    bpl = bench_sub.add_parser("plan", help="OMPL planning times (approach, transport) and MPC solve times at N=20/40")
    bpl.add_argument("--out", type=_out_folder, default="out/bench", help="output folder (default: out/bench)")
    bpl.add_argument("--repeats", type=_whole(1), default=10, help="plans per trolley and state space (default: 10)")
    bpl.set_defaults(func=_cmd_bench_plan)
    bd = bench_sub.add_parser("dock", help="docking in the twin from a grid of staging offsets (needs --oracle)")
    bd.add_argument("--oracle", action="store_true", help="target the true trolley pose (control alone, camera off)")
    bd.add_argument("--out", type=_out_folder, default="out/bench", help="output folder (default: out/bench)")
    bd.add_argument("--seed", type=_whole(0), default=0)
    bd.set_defaults(func=_cmd_bench_dock)
    bl = bench_sub.add_parser("localise", help="the paper's localisation grid in the twin: MAE / RMSE per method")
    bl.add_argument("--out", type=_out_folder, default="out/bench", help="output folder (default: out/bench)")
    bl.add_argument("--model", default=None, help="ONNX model (default: the shipped one)")
    bl.add_argument("--seed", type=_whole(0), default=0)
    bl.set_defaults(func=_cmd_bench_localise)
    bp = bench_sub.add_parser("perceive", help="per-frame perception latency (preprocess, inference, decode, geometry)")
    bp.add_argument("--out", type=_out_folder, default="out/bench", help="output folder (default: out/bench)")
    bp.add_argument("--model", default=None, help="ONNX model (default: the shipped one)")
    bp.add_argument("--frames", type=_whole(1), default=60)
    bp.add_argument("--seed", type=_whole(0), default=0)
    bp.add_argument("--threads", type=_whole(1), default=2, help="onnxruntime intra-op threads (default: 2)")
    bp.add_argument("--no-spinning", action="store_true", help="session.intra_op.allow_spinning = 0: idle threads sleep instead of spinning")
    bp.add_argument("--sweep", action="store_true", help="also time 1 and 2 threads with spinning on and off, in turn")
    bp.set_defaults(func=_cmd_bench_perceive)
    btr = bench_sub.add_parser("train", help="UMCP stage-1 training steps: fp32 against bf16 autocast on this CPU")
    btr.add_argument("--out", type=_out_folder, default="out/bench", help="output folder for train.json (default: out/bench)")
    btr.add_argument("--input", default="384x288", help="network input WIDTHxHEIGHT (default: 384x288)")
    btr.add_argument("--batch", type=_whole(1), default=16)
    btr.add_argument("--steps", type=_whole(1), default=4, help="steps per precision, the first a warm-up (default: 4)")
    btr.set_defaults(func=_cmd_bench_train)
    bbk = bench_sub.add_parser("backends", help="scenarios per hour on the process pool and on Ray, 1 and 2 workers, the same scenarios fresh on each")
    bbk.add_argument("--out", type=_out_folder, default="out/bench_backends", help="output folder (default: out/bench_backends)")
    bbk.add_argument("--suite", default="paper_grid", help="suite whose first --count scenarios run (default: paper_grid)")
    bbk.add_argument("--count", type=_whole(1), default=4, help="scenarios per configuration (default: 4)")
    bbk.add_argument("--workers", type=_whole(1), nargs="+", default=[1, 2], help="worker counts (default: 1 2)")
    bbk.add_argument("--realism", default=MISSION_REALISM, choices=REALISM_PROFILES, help=f"twin profile (default: {MISSION_REALISM})")
    bbk.set_defaults(func=_cmd_bench_backends)
    brc = bench_sub.add_parser("recipes", help="accuracy per CPU-hour: registered training recipes for equal time each, scored side by side")
    brc.add_argument("--data", required=True, help="dataset folder from 'dataset render'")
    brc.add_argument("--out", type=_out_folder, default="out/recipes", help="output folder: one run per recipe, recipes.{json,md} (default: out/recipes)")
    brc.add_argument("--minutes", type=_number(0.0), default=15.0, help="minutes of training per recipe, counted in CPU time over --threads (default: 15)")
    brc.add_argument("--recipes", nargs="+", default=None, help="recipe names (default: all registered)")
    brc.add_argument("--threads", type=_whole(1), default=2)
    brc.add_argument("--seed", type=_whole(0), default=0)
    brc.add_argument("--fresh", action="store_true", help="discard earlier results in --out instead of resuming")
    brc.set_defaults(func=_cmd_bench_recipes)
    sim = bench_sub.add_parser("sim", help="twin: render ms per frame, physics us per step, real-time factor")
    sim.add_argument("--out", type=_out_folder, default="out/bench", help="output folder for sim.json (default: out/bench)")
    sim.add_argument("--frames", type=_whole(1), default=30, help="frames to time per renderer (default: 30)")
    sim.add_argument("--sim-seconds", type=_number(0.0), default=20.0, help="sim time for the real-time factor (default: 20)")
    sim.add_argument("--scene", default="default", help="scene (default: default)")
    sim.add_argument("--seed", type=_whole(0), default=0)
    sim.set_defaults(func=_cmd_bench_sim)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except ModelError as e:
        print(f"trolleybot: model error: {e}", file=sys.stderr)
        return 2
    except ConfigError as e:
        print(f"trolleybot: config error: {e}", file=sys.stderr)
        return 2
    except BackendError as e:
        print(f"trolleybot: scenario backend: {e}", file=sys.stderr)
        return 2
    except (ValueError, FileNotFoundError) as e:
        print(f"trolleybot: {e}", file=sys.stderr)
        return 2
    except OSError as e:  # a place that cannot be written or read: name it, no traceback
        where = f"{e.filename}: " if e.filename else ""
        print(f"trolleybot: {where}{e.strerror or e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("trolleybot: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
