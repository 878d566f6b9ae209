"""`trolleybot train`: two-stage UMCP training with checkpoints, resume, early stopping and logs.

Stage 1 trains the whole network except the orientation branch on detection + keypoints. Stage 2
(``stage2.py``) freezes everything stage 1 trained and fits orientation branches on the yaw loss;
with ``ablation`` it trains every registered variant's branch side by side on the same features.

Stage 1 writes, every epoch, ``last.pt`` (model, EMA, optimiser, history: enough to resume),
``best_stage1.pt`` (the EMA weights with the best validation fitness), a row of ``log.csv`` and
``curves.png``. ``best.pt`` is the final model. An interrupted run resumes with ``--resume``.

It is over 400 lines because the stage-1 loop, its validation, checkpointing, time budget and
logging share one run state; the data feed, the loss, the weights file, DDP and stage 2 have
modules of their own.
"""

from __future__ import annotations

import copy
import csv
import json
import math
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import torch

from trolleybot.perception.metrics import ImageResult, evaluate
from trolleybot.perception.postprocess import NmsConfig, postprocess
from trolleybot.perception.umcp.data import Split, TargetSpec, load_split, make_batch
from trolleybot.perception.umcp.distributed import process_group
from trolleybot.perception.umcp.feed import BatchFeed
from trolleybot.perception.umcp.loss import LossWeights, UMCPLoss
from trolleybot.perception.umcp.model import UMCP, VARIANTS, build_model, get_variant
from trolleybot.perception.umcp.precision import autocast_bf16, resolve_device
from trolleybot.perception.umcp.weights import calibrate_batch_norms, save_weights, warm_start_weights
from trolleybot.report import atomic_path, write_text


@dataclass(frozen=True)
class TrainConfig:
    """Training settings (units in comments)."""

    data: str
    out: str
    variant: str = "umcp"
    input_hw: tuple[int, int] = (288, 384)  # pixels (H, W), multiples of 32, 4:3 like the camera
    batch: int = 16
    stage1_epochs: int = 6
    stage2_epochs: int = 3
    lr: float = 2e-3  # peak learning rate, stage 1
    optimizer: str = "adamw"  # "adamw" or "sgd" (Nesterov momentum 0.937, as YOLO trains)
    schedule: str = "cosine"  # "cosine": warm-up then cosine decay; "onecycle": 30 % up, then down
    augment: float = 1.0  # photometric augmentation strength (data.photometric)
    lr_stage2: float = 2e-3
    weight_decay: float = 5e-4
    warmup_iters: int = 300
    patience: int = 3  # epochs without a better validation fitness before the stage stops
    ema_decay: float = 0.999
    seed: int = 0
    threads: int = 2
    bf16: bool | None = None  # bf16 autocast, fp32 master weights; None: on CUDA, and where the CPU has bf16 natively (precision.py)
    device: str = "auto"  # "cpu", "cuda" or "auto" (CUDA where there is one)
    workers: int = 0  # processes building augmented batches; 0: one thread beside the step
    limit_train: int | None = None  # images, for quick runs and tests
    limit_val: int | None = 400
    init: str | None = None  # stage-1 checkpoint to start stage 2 from (skips stage 1)
    stages: tuple[int, ...] = (1, 2)
    ablation: bool = False  # stage 2 also trains every other registered variant's orientation branch
    warm_start: str | None = None  # weights file, ONNX model or checkpoint to start from (a fresh schedule)
    time_budget_min: float | None = None  # time for both stages (stage 1 gets STAGE1_SHARE); None: epochs decide
    budget_clock: str = "wall"  # what the budget counts: "wall" time, or "cpu": this process's CPU time over ``threads``
    loss: LossWeights = field(default_factory=LossWeights)


STAGE1_SHARE = 0.8  # of a time budget: detection and keypoints cost more to learn than the yaw branch


def budget_s_of(cfg: TrainConfig) -> float | None:
    return None if cfg.time_budget_min is None else 60.0 * cfg.time_budget_min


def budget_clock(kind: str, threads: int) -> Callable[[], float]:
    """The clock ``time_budget_min`` is counted on, in seconds: ``"wall"`` time, or ``"cpu"``,
    this process's CPU time divided by its ``threads`` (a minute on an idle machine either way;
    on a shared one the CPU clock slows with the share it gets, so runs of equal budget compared
    side by side got equal compute)."""
    if kind == "wall":
        return time.perf_counter
    if kind == "cpu":
        return lambda: time.process_time() / max(1, threads)
    raise ValueError(f"budget_clock must be 'wall' or 'cpu', got {kind!r}")


class EMA:
    """Exponential moving average of the weights, with a warm-up ramp on the decay."""

    def __init__(self, model: torch.nn.Module, decay: float, updates: int = 0) -> None:
        self.module = copy.deepcopy(model).eval()
        for p in self.module.parameters():
            p.requires_grad_(False)
        self.decay = decay
        self.updates = updates

    @torch.no_grad()
    def update(self, model: torch.nn.Module) -> None:
        self.updates += 1
        d = self.decay * (1 - math.exp(-self.updates / 1000))
        msd = model.state_dict()
        for k, v in self.module.state_dict().items():
            if v.dtype.is_floating_point:
                v.mul_(d).add_(msd[k].detach(), alpha=1 - d)
            else:
                v.copy_(msd[k])


def stage1_parameters(model: UMCP) -> list[torch.nn.Parameter]:
    """Everything but the orientation branch (which stage 2 trains)."""
    yaw_ids = {id(p) for p in model.orientation_parameters()}
    for p in model.parameters():
        p.requires_grad_(id(p) not in yaw_ids)
    return [p for p in model.parameters() if p.requires_grad]


def stage1_step(
    model: UMCP,
    loss_fn: UMCPLoss,
    optimizer: torch.optim.Optimizer,
    params: list[torch.nn.Parameter],
    batch: dict[str, torch.Tensor],
    bf16: bool,
    where: str = "stage 1",
) -> tuple[torch.Tensor, dict[str, float]]:
    """One stage-1 update on ``batch``: forward without the yaw branch, loss, backward, clipping, step.

    Returns the loss and its parts; a non-finite loss raises ``FloatingPointError`` naming ``where``.
    """
    with torch.autocast(batch["images"].device.type, dtype=torch.bfloat16, enabled=bf16):
        raw = model(batch["images"], with_yaw=False)
    loss, parts = loss_fn(raw, batch, 1)
    if not torch.isfinite(loss):
        raise FloatingPointError(f"{where}: loss is {float(loss)}; parts {parts}")
    optimizer.zero_grad(set_to_none=True)
    loss.backward()
    torch.nn.utils.clip_grad_norm_(params, 10.0)
    optimizer.step()
    return loss, parts


EVAL_NMS = NmsConfig(score_threshold=0.001)  # keep low-score boxes: AP integrates over all of them


@torch.no_grad()
def predict_split(model: UMCP, split: Split, batch: int = 16, nms: NmsConfig = EVAL_NMS) -> list:
    """Per-image detections (network-input pixels) of a torch model on a split."""
    model.eval()
    device = next(model.parameters()).device
    out = []
    for s in range(0, len(split), batch):
        idx = np.arange(s, min(len(split), s + batch))
        x = torch.from_numpy(np.stack([np.asarray(split.images[i]) for i in idx])).permute(0, 3, 1, 2).to(device).float() / 255.0
        p = model.predict(x)
        arrays = {k: v.float().cpu().numpy() for k, v in p.items()}
        for j in range(len(idx)):
            out.append(postprocess(arrays["boxes"][j], arrays["scores"][j], arrays["keypoints"][j], arrays["yaw_logits"][j], nms))
    return out


def image_results(split: Split, detections: list, yaw_target: str) -> list[ImageResult]:
    """Detections and labels in camera-image pixels, grouped by visibility, count and state.

    The yaw compared is the network's own target (observation angle or camera-frame yaw);
    ``trolleybot evaluate`` converts to camera-frame yaw with the geometry.
    """
    lb = split.letterbox
    results = []
    for i, det in enumerate(detections):
        rec, anns = split.records[i], split.annotations[i]
        boxes = np.concatenate((lb.edges_to_image(det.boxes[:, :2]), lb.edges_to_image(det.boxes[:, 2:])), 1) if len(det) else np.zeros((0, 4))
        kpts = lb.points_to_image(det.keypoints[..., :2]) if len(det) else np.zeros((0, 6, 2))
        key = "observation_angle_deg" if yaw_target == "observation" else "yaw_deg"
        results.append(ImageResult.from_labels(rec, anns, key, boxes, det.scores, kpts, det.yaw_deg))
    return results


GROUPS = ["vis_gt80", "vis_40_80", "vis_lt40", "count_1", "count_2", "count_3", "idle", "occupied"]


def fitness(stage: int, m: dict) -> float:
    """What early stopping and ``best.pt`` maximise."""
    if stage == 1:
        return 0.5 * m["map50_95"] + 0.5 * m["pck_0_01"]
    return -m["aae_deg"]


def _lr_at(it: int, total: int, peak: float, warmup: int, time_fraction: float = 0.0, schedule: str = "cosine") -> float:
    """The learning rate at iteration ``it`` of ``total`` (or with ``time_fraction`` of a time
    budget spent, whichever is further on).

    ``cosine``: linear warm-up over ``warmup`` iterations, then cosine decay to 2 % of ``peak``.
    ``onecycle``: linear rise from 4 % to ``peak`` over the first 30 % of the run, then cosine
    decay to 0.1 %.
    """
    if schedule == "onecycle":
        p = max(it / max(1, total), time_fraction)
        if p < 0.3:
            return peak * (0.04 + 0.96 * p / 0.3)
        return peak * (0.001 + 0.999 * 0.5 * (1 + math.cos(math.pi * min(1.0, (p - 0.3) / 0.7))))
    if it < warmup:
        return peak * (it + 1) / warmup
    frac = max((it - warmup) / max(1, total - warmup), time_fraction)
    return peak * (0.02 + 0.98 * 0.5 * (1 + math.cos(math.pi * min(1.0, frac))))


def train(cfg: TrainConfig, resume: bool = False, progress: bool = True) -> dict:
    """Run (or resume) both stages; returns the summary written to ``summary.json``."""
    out = Path(cfg.out)
    out.mkdir(parents=True, exist_ok=True)
    if not (resume and (out / "config.json").exists()):
        (out / "config.json").write_text(json.dumps(asdict(cfg), indent=2))
    t_start = time.perf_counter()
    cpu_start = time.process_time()
    clock = budget_clock(cfg.budget_clock, cfg.threads)
    if budget_s_of(cfg) is not None and 1 in cfg.stages:
        # the splits' image caches are built (once per input size) before the budget starts:
        # a first run at a size would otherwise spend its budget decoding images
        load_split(Path(cfg.data), "train", cfg.input_hw, cfg.limit_train)
        load_split(Path(cfg.data), "val", cfg.input_hw, cfg.limit_val)
    b_start = clock()
    budget_s = budget_s_of(cfg)
    share = STAGE1_SHARE if 2 in cfg.stages else 1.0
    init = cfg.init
    history: list[dict] = []
    if 1 in cfg.stages and not cfg.init:
        history = train_stage1(cfg, resume, progress, deadline=None if budget_s is None else b_start + share * budget_s, clock=clock)
        init = str(out / "best_stage1.pt")
        ranks = process_group()
        ranks.barrier()
        if not ranks.main:
            return {"rank": ranks.rank}  # stage 2 is small: the first process trains it alone
    final = out / "best_stage1.pt"
    stage2: dict[str, dict] = {}
    if 2 in cfg.stages:
        if init is None or not Path(init).exists():
            raise FileNotFoundError(f"stage 2 needs a stage-1 checkpoint; {init} does not exist")
        from trolleybot.perception.umcp.stage2 import Stage2Config, train_orientation

        trunk = get_variant(cfg.variant).trunk()
        others = [v for v in VARIANTS if v != cfg.variant and VARIANTS[v].trunk() == trunk] if cfg.ablation else []
        s2 = Stage2Config(
            data=cfg.data,
            out=cfg.out,
            init=init,
            variants=(cfg.variant, *others),
            input_hw=cfg.input_hw,
            batch=cfg.batch,
            epochs=cfg.stage2_epochs,
            lr=cfg.lr_stage2,
            weight_decay=cfg.weight_decay,
            seed=cfg.seed,
            threads=cfg.threads,
            bf16=cfg.bf16,
            limit_train=cfg.limit_train,
            limit_val=cfg.limit_val,
            # a warm start carries the main variant's yaw branch too; the ablation's start afresh
            keep_branch=(cfg.variant,) if cfg.warm_start else (),
            device=cfg.device,
        )
        stage2 = train_orientation(s2, resume, progress, deadline=None if budget_s is None else b_start + budget_s, clock=clock)
        final = out / "stage2" / cfg.variant / "best.pt"
    best = torch.load(final, map_location="cpu", weights_only=False)
    s1 = torch.load(init, map_location="cpu", weights_only=False)["metrics"] if init else {}
    # detection and keypoints come from stage 1 (frozen since), yaw from stage 2
    best["metrics"] = {**s1, **{k: best["metrics"][k] for k in ("aae_deg", "yaw_p90_deg")}} if stage2 else best["metrics"]
    leg = training_leg(cfg, history, stage2_images=_stage2_images(out), metrics=best["metrics"], wall_s=time.perf_counter() - t_start, cpu_s=time.process_time() - cpu_start)
    best["legs"] = _warm_legs(out) + [leg]
    torch.save(best, out / "best.pt")
    model = build_model(best["variant"], tuple(best["input_hw"]))
    model.load_state_dict(best["ema"])
    save_weights(out / "weights.pt", model, tuple(best["input_hw"]), best["legs"])
    summary = {
        "config": asdict(cfg),
        "best": best["metrics"],
        "stage2": {k: {"aae_deg": v["aae_deg"]} for k, v in stage2.items()},
        "wall_time_s": time.perf_counter() - t_start,
        "epochs": len(history),
        "legs": best["legs"],
    }
    write_text(out / "summary.json", json.dumps(summary, indent=2, default=float))
    return summary


def training_leg(cfg: TrainConfig, history: list[dict], stage2_images: int, metrics: dict, wall_s: float, cpu_s: float) -> dict:
    """One row of the model's training log: when, where, how much, and what it reached."""
    from datetime import date

    from trolleybot.report import machine_info

    manifest = Path(cfg.data) / "dataset.json"
    spec = json.loads(manifest.read_text()).get("spec", {}) if manifest.is_file() else {}
    machine = machine_info()
    return {
        "date": date.today().isoformat(),
        "machine": f"{machine['cpu']} ({machine['cpu_count']} CPUs)",
        "device": "cpu",
        "precision": "bf16" if any(r.get("bf16") for r in history) else "fp32",
        "data": {"seed": spec.get("seed"), "count": spec.get("count")},
        "input_hw": list(cfg.input_hw),
        "warm_start": Path(cfg.warm_start).name if cfg.warm_start else None,
        "stage1_epochs": round(sum(r.get("epoch_fraction", 1.0) for r in history), 2),
        "images_seen": int(sum(r.get("images", 0) for r in history)) + stage2_images,
        "wall_hours": round(wall_s / 3600, 3),
        "cpu_hours": round(cpu_s / 3600, 3),
        "val": {k: metrics.get(k) for k in ("map50_95", "pck_0_01_visible", "pck_0_01", "aae_deg")},
    }


def _stage2_images(out: Path) -> int:
    path = out / "stage2" / "last.pt"
    if not path.exists():
        return 0
    return int(torch.load(path, map_location="cpu", weights_only=False)["state"].get("images", 0))


def _warm_legs(out: Path) -> list[dict]:
    path = out / "warm_start_legs.json"
    return json.loads(path.read_text()) if path.exists() else []


def train_stage1(cfg: TrainConfig, resume: bool = False, progress: bool = True, deadline: float | None = None, clock: Callable[[], float] = time.perf_counter) -> list[dict]:
    """Stage 1 (detection + keypoints), resumable per epoch; returns the epoch history.

    ``deadline`` (seconds on ``clock``, see :func:`budget_clock`) ends the stage early: the
    epoch under way stops at the next iteration, is validated and saved, and counts as a
    partial epoch.
    """
    from tqdm import tqdm

    stage = 1
    torch.set_num_threads(cfg.threads)
    torch.manual_seed(cfg.seed)
    out = Path(cfg.out)
    variant = get_variant(cfg.variant)
    spec = TargetSpec(variant.yaw_target, variant.yaw_loss, variant.yaw_sigma_deg)
    dev = resolve_device(cfg.device)
    bf16 = autocast_bf16(cfg.bf16, dev)
    ranks = process_group()
    channels_last = dev.type == "cuda"  # convolutions on tensor cores want NHWC; on the CPU it did not help
    if progress and ranks.main:
        print(f"stage 1: {'bf16 autocast' if bf16 else 'fp32'} on {dev}" + (f", {ranks.world} processes" if ranks.world > 1 else ""), flush=True)
    train_split = load_split(Path(cfg.data), "train", cfg.input_hw, cfg.limit_train)
    val_split = load_split(Path(cfg.data), "val", cfg.input_hw, cfg.limit_val)
    model = build_model(cfg.variant, cfg.input_hw)
    state = {"stage_index": 0, "epoch": 0, "best": -math.inf, "bad_epochs": 0, "history": [], "iter": 0}
    ema_updates, ema_state, optimizer_state = 0, None, None
    if resume and (out / "last.pt").exists():
        ck = torch.load(out / "last.pt", map_location="cpu", weights_only=False)
        model.load_state_dict(ck["model"])
        ema_updates, ema_state = ck["ema_updates"], ck["ema"]
        state = ck["state"]
        optimizer_state = ck["optimizer"]
    elif cfg.warm_start:
        weights, legs, needs_calibration = warm_start_weights(Path(cfg.warm_start))
        model.load_state_dict(weights)
        if needs_calibration:
            idx = np.random.default_rng([cfg.seed, 99]).choice(len(train_split), size=min(32, len(train_split)), replace=False)
            calibrate_batch_norms(model, make_batch(train_split, np.sort(idx), spec, None)["images"])
        if ranks.main:
            (out / "warm_start_legs.json").write_text(json.dumps(legs, indent=2))
        ema_updates = 10_000  # the weights are trained: no EMA warm-up
    model.to(dev)
    if channels_last:
        model.to(memory_format=torch.channels_last)
    ema = EMA(model, cfg.ema_decay, ema_updates)
    if ema_state is not None:
        ema.module.load_state_dict(ema_state)
    loss_fn = UMCPLoss(model, cfg.loss, ranks.mean_tensor if ranks.world > 1 else None)
    if state["stage_index"] > 0:
        return state["history"]  # stage 1 finished before
    params = stage1_parameters(model)
    # DDP averages the gradients of the processes; the plain model stays what EMA and saving see
    step_model = model
    if ranks.world > 1:
        step_model = torch.nn.parallel.DistributedDataParallel(model, device_ids=[dev.index] if dev.type == "cuda" else None)
    if cfg.optimizer == "sgd":
        optimizer = torch.optim.SGD(params, lr=cfg.lr, momentum=0.937, nesterov=True, weight_decay=cfg.weight_decay)
    elif cfg.optimizer == "adamw":
        optimizer = torch.optim.AdamW(params, lr=cfg.lr, weight_decay=cfg.weight_decay, betas=(0.9, 0.999))
    else:
        raise ValueError(f"optimizer must be 'adamw' or 'sgd', got {cfg.optimizer!r}")
    if cfg.schedule not in ("cosine", "onecycle"):
        raise ValueError(f"schedule must be 'cosine' or 'onecycle', got {cfg.schedule!r}")
    if optimizer_state is not None:
        optimizer.load_state_dict(optimizer_state)
    iters_per_epoch = len(train_split) // cfg.batch
    total_iters = iters_per_epoch * cfg.stage1_epochs
    t_stage = clock()
    while state["epoch"] < cfg.stage1_epochs:
        model.train()
        # one permutation per epoch and a seed per batch: a resumed run draws the same batches as
        # an uninterrupted one, with any number of workers or processes
        order = np.random.default_rng([cfg.seed, stage, state["epoch"]]).permutation(len(train_split))
        batches = [order[k * cfg.batch : (k + 1) * cfg.batch] for k in range(iters_per_epoch)]
        positions = [np.arange(cfg.batch)[ranks.rank :: ranks.world] for _ in batches]
        feed = BatchFeed(
            train_split,
            spec,
            [b[p] for b, p in zip(batches, positions, strict=True)],
            [(cfg.seed, stage, state["epoch"], k) for k in range(iters_per_epoch)],
            positions,
            cfg.workers,
            dev,
            channels_last,
            cfg.augment,
        )
        sums: dict[str, float] = {}
        bar = tqdm(feed, total=iters_per_epoch, disable=not progress or not ranks.main, desc=f"stage 1 epoch {state['epoch'] + 1}/{cfg.stage1_epochs}", unit="it")
        t0 = time.perf_counter()
        done = 0
        for k, batch in enumerate(bar):
            if ranks.agree(deadline is not None and clock() > deadline):
                break
            for gparam in optimizer.param_groups:
                spent = 0.0 if deadline is None else (clock() - t_stage) / max(1e-9, deadline - t_stage)
                gparam["lr"] = _lr_at(state["iter"], total_iters, cfg.lr, cfg.warmup_iters, spent, cfg.schedule)
            loss, parts = stage1_step(step_model, loss_fn, optimizer, params, batch, bf16, f"stage 1 epoch {state['epoch'] + 1} iteration {k}")
            ema.update(model)
            state["iter"] += 1
            done += 1
            for name, v in parts.items():
                sums[name] = sums.get(name, 0.0) + v
            sums["loss"] = sums.get("loss", 0.0) + float(loss.detach())
            if k % 10 == 0:
                bar.set_postfix(loss=f"{sums['loss'] / (k + 1):.3f}")
        bar.close()
        feed.close()
        train_time = time.perf_counter() - t0
        out_of_time = done < iters_per_epoch
        if done == 0:
            state = {**state, "stage_index": 1}  # no time left for another epoch: stage 1 ends here
            if ranks.main:
                _save_last(out, model, ema, None, state)
            break
        sums = ranks.mean(sums)
        # every process keeps the same EMA (DDP keeps the weights equal); the first validates and
        # saves, the others take its verdict
        metrics = evaluate(image_results(val_split, predict_split(ema.module, val_split), variant.yaw_target), GROUPS, 0.25)["overall"] if ranks.main else {}
        metrics = ranks.share(metrics)
        state["epoch"] += 1
        row = {
            "stage": stage,
            "epoch": state["epoch"],
            "lr": optimizer.param_groups[0]["lr"],
            "train_s": round(train_time, 1),
            "images_per_s": round(done * cfg.batch / train_time, 2),
            "device": dev.type,
            "processes": ranks.world,
            "images": done * cfg.batch,
            "epoch_fraction": round(done / iters_per_epoch, 3),
            "bf16": bf16,
            **{f"train_{k}": v / done for k, v in sums.items()},
            **{f"val_{k}": metrics[k] for k in ("precision", "recall", "map50", "map50_95", "pck_0_01", "pck_0_01_visible", "aae_deg")},
        }
        state["history"].append(row)
        fit = float(np.nan_to_num(fitness(stage, metrics), nan=-1e9))
        improved = fit > state["best"]
        if improved:
            state["best"], state["bad_epochs"] = fit, 0
            if ranks.main:
                torch.save({"ema": _cpu(ema.module.state_dict()), "variant": cfg.variant, "input_hw": cfg.input_hw, "stage": stage, "metrics": metrics}, out / "best_stage1.pt")
        else:
            state["bad_epochs"] += 1
        stop = state["bad_epochs"] >= cfg.patience or state["epoch"] >= cfg.stage1_epochs or out_of_time
        if stop:
            state = {**state, "stage_index": 1}
        if ranks.main:
            _save_last(out, model, ema, None if stop else optimizer, state)
            _write_log(out, state["history"])
        ranks.barrier()
        if progress and ranks.main:
            print(
                f"stage 1 epoch {row['epoch']}: loss {row['train_loss']:.3f}, val mAP50-95 {metrics['map50_95']:.3f}, "
                f"PCK {metrics['pck_0_01']:.3f}, {row['images_per_s']} img/s" + (" (best)" if improved else ""),
                flush=True,
            )
        if stop:
            break
    return state["history"]


def _cpu(state: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
    """A state dict with every tensor on the CPU: checkpoints load on any machine."""
    return {k: v.detach().cpu() for k, v in state.items()}


def _save_last(out: Path, model: UMCP, ema: EMA, optimizer: torch.optim.Optimizer | None, state: dict) -> None:
    tmp = out / "last.pt.tmp"
    opt = optimizer.state_dict() if optimizer is not None else None
    torch.save({"model": _cpu(model.state_dict()), "ema": _cpu(ema.module.state_dict()), "ema_updates": ema.updates, "optimizer": opt, "state": state}, tmp)
    tmp.replace(out / "last.pt")


def write_csv(path: Path, rows: list[dict]) -> None:
    """Rows of dicts to CSV (columns: the union of keys; stage / epoch / variant first)."""
    keys = sorted({k for row in rows for k in row}, key=lambda k: (not k.startswith(("stage", "epoch", "variant")), k))
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)


def _write_log(out: Path, history: list[dict]) -> None:
    write_csv(out / "log.csv", history)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(13, 3.6))
    x = np.arange(1, len(history) + 1)
    for name in ("train_box", "train_cls", "train_dfl", "train_oks", "train_kpt_vis", "train_yaw"):
        ys = [row.get(name, np.nan) for row in history]
        if not all(np.isnan(ys)):
            axes[0].plot(x, ys, marker="o", label=name[6:])
    axes[0].set_title("training loss parts")
    axes[0].set_yscale("log")
    axes[0].legend(fontsize=7)
    for name in ("val_map50_95", "val_pck_0_01"):
        axes[1].plot(x, [row[name] for row in history], marker="o", label=name[4:])
    axes[1].set_title("validation")
    axes[1].legend(fontsize=7)
    axes[2].plot(x, [row["val_aae_deg"] for row in history], marker="o")
    axes[2].set_title("validation AAE (deg)")
    for ax in axes:
        ax.set_xlabel("epoch (both stages)")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    with atomic_path(out / "curves.png") as tmp:
        fig.savefig(tmp, dpi=90)
    plt.close(fig)
