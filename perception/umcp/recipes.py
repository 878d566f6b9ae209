"""`trolleybot bench recipes`: accuracy per CPU-hour, short training runs of equal time side by side.

Each registered :class:`Recipe` (network variant, input size, batch, learning rate, warm-up, EMA)
trains from scratch for the same budget of CPU time (the process's CPU time over its threads,
so a machine shared with other work does not shorten one recipe's run more than another's) on
the same data and seed (both stages, the budget split as ``trolleybot train`` splits it), is
exported, and is scored on the validation
split it trained against; then every exported model's inference time is measured in one loop,
interleaved, so the latency ratios share the machine's state. ``recipes.json`` and
``recipes.md`` hold the table. A recipe whose ``result.json`` exists is not trained again
(resume after an interruption); ``--fresh`` starts over.
"""

from __future__ import annotations

import json
import shutil
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from trolleybot.report import report_header, write_json, write_text


@dataclass(frozen=True)
class Recipe:
    """One way to train, compared at equal time."""

    name: str
    variant: str = "umcp"
    input_hw: tuple[int, int] = (288, 384)  # pixels (H, W)
    batch: int = 16
    lr: float = 2e-3  # peak
    warmup_iters: int = 300
    ema_decay: float = 0.999
    optimizer: str = "adamw"
    schedule: str = "cosine"
    augment: float = 1.0  # photometric augmentation strength
    description: str = ""


RECIPES: dict[str, Recipe] = {
    r.name: r
    for r in (
        Recipe("paper", description="the paper's network at 384x288, batch 16, AdamW 2e-3, cosine, EMA"),
        Recipe("cpu-first", variant="umcp-cpu", description="area attention at P5 only, lighter keypoint head"),
        Recipe("no-attention", variant="umcp-noattn", description="no area attention, lighter keypoint head"),
        Recipe("cpu-first-320", variant="umcp-cpu", input_hw=(256, 320), description="cpu-first at 320x256 (the 640x480 frame letterboxed to 320x240)"),
        Recipe("paper-320", input_hw=(256, 320), description="the paper's network at 320x256"),
        Recipe("cpu-first-batch8", variant="umcp-cpu", batch=8, lr=1.4e-3, description="cpu-first, batch 8, lr scaled by sqrt(1/2)"),
        Recipe("cpu-first-lr4e-3", variant="umcp-cpu", lr=4e-3, warmup_iters=150, description="cpu-first, higher peak lr, shorter warm-up"),
        Recipe("cpu-first-sgd", variant="umcp-cpu", optimizer="sgd", lr=1e-2, description="cpu-first, SGD with Nesterov momentum"),
        Recipe("cpu-first-onecycle", variant="umcp-cpu", schedule="onecycle", lr=3e-3, description="cpu-first, one-cycle schedule"),
        Recipe("cpu-first-ema9995", variant="umcp-cpu", ema_decay=0.9995, description="cpu-first, slower EMA"),
        Recipe("cpu-first-light-aug", variant="umcp-cpu", augment=0.5, description="cpu-first, photometric augmentation at half strength"),
        Recipe("cpu-first-strong-aug", variant="umcp-cpu", augment=1.5, description="cpu-first, photometric augmentation at 1.5x"),
    )
}


def _latency_ms(models: dict[str, Path], threads: int, rounds: int = 30) -> dict[str, float]:
    """Median onnxruntime time (ms) per model, the models run in turn each round."""
    import onnxruntime as ort

    sessions = {}
    for name, path in models.items():
        opts = ort.SessionOptions()
        opts.intra_op_num_threads = threads
        opts.inter_op_num_threads = 1
        # the sessions take turns: a session's threads spinning while the next one runs would
        # take its cores (two sessions of two spinning threads on two cores doubled every time)
        opts.add_session_config_entry("session.intra_op.allow_spinning", "0")
        sess = ort.InferenceSession(str(path), opts, providers=["CPUExecutionProvider"])
        shape = sess.get_inputs()[0].shape
        sessions[name] = (sess, np.random.default_rng(0).random(shape, dtype=np.float32))
    times: dict[str, list[float]] = {n: [] for n in sessions}
    for r in range(rounds + 3):
        for name, (sess, x) in sessions.items():
            t0 = time.perf_counter()
            sess.run(None, {"images": x})
            if r >= 3:  # warm-up rounds left out
                times[name].append(1000 * (time.perf_counter() - t0))
    return {n: float(np.median(t)) for n, t in times.items()}


def recipes_named(names: list[str] | None) -> list[Recipe]:
    """The registered recipes ``names`` (all of them for None); ``KeyError`` lists the known ones."""
    names = list(names or RECIPES)
    unknown = [n for n in names if n not in RECIPES]
    if unknown:
        raise KeyError(f"unknown recipes {unknown}; known: {', '.join(RECIPES)}")
    return [RECIPES[n] for n in names]


def run_recipes(data: Path, out: Path, minutes: float, recipes: list[Recipe], seed: int = 0, threads: int = 2, fresh: bool = False, limit_val: int | None = 400) -> dict:
    """Train each of ``recipes`` for ``minutes``, score it, and write ``recipes.{json,md}`` into ``out``.

    Raises
    ------
    ValueError
        For a budget that is not positive, or recipe names that repeat.
    """
    from trolleybot.perception.umcp.export import checkpoint_legs, export_onnx, load_checkpoint
    from trolleybot.perception.umcp.train import TrainConfig, train

    if not minutes > 0:
        raise ValueError(f"minutes must be > 0, got {minutes}")
    if len({r.name for r in recipes}) != len(recipes):
        raise ValueError(f"recipe names repeat: {[r.name for r in recipes]}")
    out = Path(out)
    if fresh and out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for r in recipes:
        run = out / r.name
        done = run / "result.json"
        if not done.exists():
            if run.exists():
                shutil.rmtree(run)  # a run cut short: its time budget is spent, start it again
            cfg = TrainConfig(
                data=str(data),
                out=str(run),
                variant=r.variant,
                input_hw=r.input_hw,
                batch=r.batch,
                lr=r.lr,
                warmup_iters=r.warmup_iters,
                ema_decay=r.ema_decay,
                optimizer=r.optimizer,
                schedule=r.schedule,
                augment=r.augment,
                seed=seed,
                threads=threads,
                stage1_epochs=10_000,
                stage2_epochs=10_000,
                patience=10_000,
                limit_val=limit_val,
                time_budget_min=minutes,
                budget_clock="cpu",
            )
            summary = train(cfg, progress=False)
            best = run / "best.pt"
            export_onnx(load_checkpoint(best), run / "model.onnx", r.input_hw, checkpoint_legs(best))
            history = [json.loads(json.dumps(h)) for h in _stage1_log(run)]
            seen = sum(h.get("images", 0) for h in history)
            train_s = sum(h.get("train_s", 0.0) for h in history)
            leg = summary["legs"][-1]
            result = {
                "recipe": asdict(r),
                "val": {k: summary["best"].get(k) for k in ("map50", "map50_95", "pck_0_01_visible", "pck_0_01", "aae_deg", "flip_rate")},
                "stage1_images": seen,
                "train_images_per_s": seen / train_s if train_s else None,
                "wall_hours": leg["wall_hours"],
                "cpu_hours": leg["cpu_hours"],
            }
            write_json(done, result)
        rows.append(json.loads(done.read_text()))
    # the models timed together; a recipe resumed from a kept result.json alone (models/recipes)
    # has no model here to time: its latency is not guessed
    models = {row["recipe"]["name"]: out / row["recipe"]["name"] / "model.onnx" for row in rows}
    latency = _latency_ms({n: p for n, p in models.items() if p.is_file()}, threads)
    for row in rows:
        row["inference_ms"] = latency.get(row["recipe"]["name"])
    report = {
        **report_header("torch", "onnxruntime", "numpy"),
        "data": str(data),
        "minutes_each": minutes,
        "seed": seed,
        "threads": threads,
        "recipes": rows,
    }
    write_json(out / "recipes.json", report)
    write_text(out / "recipes.md", markdown(report))
    return report


def _stage1_log(run: Path) -> list[dict]:
    import csv

    path = run / "log.csv"
    if not path.exists():
        return []
    with open(path, newline="") as f:
        return [{k: float(v) if k in ("images", "train_s") and v else v for k, v in row.items()} for row in csv.DictReader(f)]


def _f(v, digits: int = 3) -> str:
    return "n/a" if v is None or (isinstance(v, float) and np.isnan(v)) else f"{v:.{digits}f}"


def markdown(report: dict) -> str:
    """The table: validation accuracy after equal time, throughput and inference time."""
    m = report["machine"]
    lines = [
        f"# Accuracy per CPU-hour: {report['minutes_each']:g} min of CPU time ({report['threads']} threads) of training each",
        "",
        f"Command: `{report['command']}`  ",
        f"Machine: {m['cpu']}, {m['cpu_count']} CPUs; " + ", ".join(f"{k} {v}" for k, v in report["versions"].items()),
        "",
        f"Data `{report['data']}`, seed {report['seed']}, {report['threads']} threads; each recipe from scratch, both stages "
        "(80 % of the time to detection and keypoints), the budget counted in the training process's CPU time over its threads, "
        "scored on the validation split. Inference: onnxruntime median, the models timed in turn.",
        "",
        "| recipe | variant | input | batch | optimiser, schedule | lr | augment | val mAP50-95 | val PCK visible | val AAE (deg) | train img/s | images seen | CPU h | inference (ms) |",
        "| --- | --- | --- | ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for row in report["recipes"]:
        r, v = row["recipe"], row["val"]
        lines.append(
            f"| {r['name']} | {r['variant']} | {r['input_hw'][1]}x{r['input_hw'][0]} | {r['batch']} | {r['optimizer']}, {r['schedule']} | {r['lr']:g} | "
            f"{r['augment']:g} | {_f(v['map50_95'])} | "
            f"{_f(v['pck_0_01_visible'])} | {_f(v['aae_deg'], 1)} | {_f(row['train_images_per_s'], 1)} | {row['stage1_images']} | "
            f"{_f(row['cpu_hours'], 2)} | {_f(row['inference_ms'], 1)} |"
        )
    return "\n".join(lines) + "\n"
