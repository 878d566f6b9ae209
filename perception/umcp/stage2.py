"""Stage 2: orientation branches trained on the frozen stage-1 network, several variants at once.

Every variant starts from the same stage-1 weights and keeps them frozen, so the shared part of
the forward pass (backbone, neck, box / score / keypoint heads and the keypoint features the
orientation branch fuses) is computed once per batch and the anchors are assigned once. Each
variant then runs only its own orientation branch, with its own yaw targets (observation angle or
camera-frame yaw; circular Gaussian or one-hot) and optimiser. The ablation is therefore measured on
identical features, batches and augmentation.

Writes ``OUT/stage2/<variant>/best.pt`` per variant, ``OUT/stage2/last.pt`` (resume),
``OUT/stage2/log.csv`` and ``OUT/stage2/curves.png``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from trolleybot.perception.metrics import evaluate
from trolleybot.perception.umcp.data import TargetSpec, load_split, make_batch
from trolleybot.perception.umcp.feed import to_device
from trolleybot.perception.umcp.loss import LossWeights, UMCPLoss, yaw_loss
from trolleybot.perception.umcp.model import (
    STRIDES,
    UMCP,
    build_model,
    get_variant,
    make_anchors,
)
from trolleybot.perception.umcp.precision import autocast_bf16, resolve_device
from trolleybot.perception.yaw_bins import gaussian_targets, onehot_targets
from trolleybot.report import atomic_path


@dataclass(frozen=True)
class Stage2Config:
    """Stage-2 settings."""

    data: str
    out: str
    init: str  # stage-1 checkpoint (best_stage1.pt)
    variants: tuple[str, ...] = ("umcp",)
    input_hw: tuple[int, int] = (288, 384)
    batch: int = 16
    epochs: int = 3
    lr: float = 2e-3
    weight_decay: float = 5e-4
    warmup_iters: int = 50
    patience: int = 2
    ema_decay: float = 0.999
    seed: int = 0
    threads: int = 2
    bf16: bool | None = None  # bf16 autocast; None: where the CPU has bf16 natively (precision.py)
    limit_train: int | None = None
    limit_val: int | None = 400
    keep_branch: tuple[str, ...] = ()  # variants whose orientation branch starts from ``init`` (a warm start), not afresh
    device: str = "auto"  # "cpu", "cuda" or "auto"


def _branch_modules(model: UMCP) -> list[torch.nn.Module]:
    return [model.head.yaw_feat, model.head.yaw_enhance, model.head.yaw_out]


def _variant_model(name: str, shared: dict[str, torch.Tensor], input_hw: tuple[int, int], seed: int, keep_branch: bool = False) -> UMCP:
    torch.manual_seed(seed)
    model = build_model(name, input_hw)
    own = model.state_dict()
    yaw_keys = set() if keep_branch else {k for k in own if k.startswith(("head.yaw_feat", "head.yaw_enhance", "head.yaw_out"))}
    model.load_state_dict({k: v for k, v in shared.items() if k in own and k not in yaw_keys}, strict=False)
    model.eval()
    for p in model.parameters():
        p.requires_grad_(False)
    for m in _branch_modules(model):
        for p in m.parameters():
            p.requires_grad_(True)
    return model


def _targets(batch: dict[str, torch.Tensor], yaw_obs: torch.Tensor, yaw_cam: torch.Tensor, name: str) -> torch.Tensor:
    v = get_variant(name)
    yaw = (yaw_obs if v.yaw_target == "observation" else yaw_cam).numpy().reshape(-1)
    t = gaussian_targets(yaw, v.yaw_sigma_deg) if v.yaw_loss == "kl" else onehot_targets(yaw)
    return torch.from_numpy(t.reshape(*batch["mask"].shape, -1))


def train_orientation(cfg: Stage2Config, resume: bool = False, progress: bool = True, deadline: float | None = None, clock: Callable[[], float] = time.perf_counter) -> dict[str, dict]:
    """Train the orientation branch of each variant in ``cfg.variants``; returns their best val metrics.

    ``deadline`` (seconds on ``clock``: ``train.budget_clock``) ends training early: the epoch under way stops,
    is validated and saved, and no further epoch starts. At least 20 iterations run, so that every
    variant has a branch to save.
    """
    from tqdm import tqdm

    from trolleybot.perception.umcp.train import (
        EMA,
        GROUPS,
        image_results,
        predict_split,
        write_csv,
    )

    torch.set_num_threads(cfg.threads)
    dev = resolve_device(cfg.device)
    bf16 = autocast_bf16(cfg.bf16, dev)
    out = Path(cfg.out) / "stage2"
    out.mkdir(parents=True, exist_ok=True)
    init = torch.load(cfg.init, map_location="cpu", weights_only=False)
    shared = init["ema"]
    names = list(cfg.variants)
    models = {n: _variant_model(n, shared, cfg.input_hw, cfg.seed, n in cfg.keep_branch).to(dev) for n in names}
    base = models[names[0]]
    emas = {n: EMA(m, cfg.ema_decay) for n, m in models.items()}
    params = {n: [p for p in m.parameters() if p.requires_grad] for n, m in models.items()}
    opts = {n: torch.optim.AdamW(params[n], lr=cfg.lr, weight_decay=cfg.weight_decay) for n in names}
    state = {"epoch": 0, "iter": 0, "images": 0, "history": [], "best": {n: math.inf for n in names}, "bad": {n: 0 for n in names}, "done": {n: False for n in names}}
    if resume and (out / "last.pt").exists():
        ck = torch.load(out / "last.pt", map_location="cpu", weights_only=False)
        for n in names:
            models[n].load_state_dict(ck["models"][n])
            emas[n] = EMA(models[n], cfg.ema_decay, ck["ema_updates"][n])
            emas[n].module.load_state_dict(ck["emas"][n])
            opts[n].load_state_dict(ck["opts"][n])
        state = ck["state"]
    train_split = load_split(Path(cfg.data), "train", cfg.input_hw, cfg.limit_train)
    val_split = load_split(Path(cfg.data), "val", cfg.input_hw, cfg.limit_val)
    loss_helper = UMCPLoss(base, LossWeights())
    # the batch builder needs one target spec; the per-variant targets are rebuilt from the raw yaw
    spec = TargetSpec("observation", "kl", 3.0)
    iters = len(train_split) // cfg.batch
    total = iters * cfg.epochs
    results: dict[str, dict] = {}
    out_of_time = False
    while state["epoch"] < cfg.epochs and not all(state["done"].values()) and not out_of_time:
        rng = np.random.default_rng([cfg.seed, 2, state["epoch"]])
        order = rng.permutation(len(train_split))
        for n in names:
            for m in _branch_modules(models[n]):
                m.train()
        active = [n for n in names if not state["done"][n]]
        sums = {n: 0.0 for n in active}
        pool = ThreadPoolExecutor(1)
        pending = pool.submit(_batch_pair, train_split, order[: cfg.batch], spec, rng)
        t0 = time.perf_counter()
        bar = tqdm(range(iters), disable=not progress, desc=f"stage 2 epoch {state['epoch'] + 1}/{cfg.epochs}", unit="it")
        done = 0
        for k in bar:
            if deadline is not None and clock() > deadline and done >= 20:
                out_of_time = True
                break
            batch, yaw_obs, yaw_cam = pending.result()
            batch = to_device(batch, dev)
            if k + 1 < iters:
                pending = pool.submit(_batch_pair, train_split, order[(k + 1) * cfg.batch : (k + 2) * cfg.batch], spec, rng)
            lr = cfg.lr * min(1.0, (state["iter"] + 1) / cfg.warmup_iters) * (0.02 + 0.98 * 0.5 * (1 + math.cos(math.pi * min(1.0, state["iter"] / total))))
            with torch.no_grad(), torch.autocast(dev.type, dtype=torch.bfloat16, enabled=bf16):
                feats = base.backbone(batch["images"])
                sh = base.head.shared_features(feats)
            points, stride = make_anchors([f.shape[2:] for f in feats], STRIDES)
            sh_out = {"box_dist": sh["box_dist"], "score_logit": sh["score_logit"], "points": points, "stride": stride}
            fg, gi, _ = loss_helper.assign(sh_out, batch)
            for n in active:
                with torch.autocast(dev.type, dtype=torch.bfloat16, enabled=bf16):
                    logits = models[n].head.yaw_logits(feats, sh["kfeats"])
                loss = LossWeights().yaw * yaw_loss(logits, fg, gi, _targets(batch, yaw_obs, yaw_cam, n).to(dev))
                if not torch.isfinite(loss):
                    raise FloatingPointError(f"stage 2 {n}: yaw loss is {float(loss)}")
                for g in opts[n].param_groups:
                    g["lr"] = lr
                opts[n].zero_grad(set_to_none=True)
                loss.backward()
                opts[n].step()
                emas[n].update(models[n])
                sums[n] += float(loss.detach()) / LossWeights().yaw
            state["iter"] += 1
            state["images"] = state.get("images", 0) + len(batch["images"])
            done += 1
            if k % 10 == 0:
                bar.set_postfix({n[:10]: f"{sums[n] / (k + 1):.3f}" for n in active})
        bar.close()
        pool.shutdown(cancel_futures=True)
        train_time = time.perf_counter() - t0
        state["epoch"] += 1
        for n in active:
            v = get_variant(n)
            metrics = evaluate(image_results(val_split, predict_split(emas[n].module, val_split), v.yaw_target), GROUPS, 0.25)["overall"]
            row = {
                "variant": n,
                "epoch": state["epoch"],
                "epoch_fraction": round(done / iters, 3),
                "lr": lr,
                "train_yaw": sums[n] / max(done, 1),
                "train_s": round(train_time, 1),
                "val_aae_deg": metrics["aae_deg"],
                "val_yaw_p90_deg": metrics["yaw_p90_deg"],
            }
            state["history"].append(row)
            aae = float(np.nan_to_num(metrics["aae_deg"], nan=1e9))  # nothing detected: worst, but kept
            if aae < state["best"][n]:
                state["best"][n], state["bad"][n] = aae, 0
                (out / n).mkdir(exist_ok=True)
                ema_state = {k: v.cpu() for k, v in emas[n].module.state_dict().items()}
                torch.save({"ema": ema_state, "variant": n, "input_hw": cfg.input_hw, "stage": 2, "metrics": metrics, "init": str(cfg.init)}, out / n / "best.pt")
            else:
                state["bad"][n] += 1
                state["done"][n] = state["bad"][n] >= cfg.patience
            if progress:
                print(f"stage 2 {n} epoch {state['epoch']}: yaw loss {row['train_yaw']:.3f}, val AAE {metrics['aae_deg']:.2f} deg (p90 {metrics['yaw_p90_deg']:.1f})", flush=True)
        tmp = out / "last.pt.tmp"
        torch.save(
            {
                "models": {n: {k: v.cpu() for k, v in models[n].state_dict().items()} for n in names},
                "emas": {n: {k: v.cpu() for k, v in emas[n].module.state_dict().items()} for n in names},
                "ema_updates": {n: emas[n].updates for n in names},
                "opts": {n: opts[n].state_dict() for n in names},
                "state": state,
            },
            tmp,
        )
        tmp.replace(out / "last.pt")
        write_csv(out / "log.csv", state["history"])
        _plot(out / "curves.png", state["history"], names)
    for n in names:
        results[n] = torch.load(out / n / "best.pt", map_location="cpu", weights_only=False)["metrics"]
    return results


def _batch_pair(split, idx, spec, rng):
    """A batch plus both yaw conventions (flipped with the images)."""
    b = make_batch(split, idx, spec, rng)
    return b, b["yaw_observation_deg"], b["yaw_camera_deg"]


def _plot(path: Path, history: list[dict], names: list[str]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.6))
    for n in names:
        rows = [r for r in history if r["variant"] == n]
        ax.plot([r["epoch"] for r in rows], [r["val_aae_deg"] for r in rows], marker="o", label=n)
    ax.set_xlabel("stage-2 epoch")
    ax.set_ylabel("validation AAE (deg)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=90)
    plt.close(fig)

