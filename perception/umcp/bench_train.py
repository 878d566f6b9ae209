"""`trolleybot bench train`: stage-1 training steps per second, fp32 against bf16 autocast.

A step is what ``train_stage1`` does per batch: forward without the yaw branch, the stage-1 loss
(assignment, box, DFL, class, keypoints), backward, gradient clipping and an AdamW update. The
batch is synthetic (noise images, one trolley box per image with six visible keypoints), which
costs the same as rendered images: the network and the loss do not depend on pixel values. The
report says which precision ``--precision auto`` picks on this CPU, so a user can see that the
choice holds here.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import torch

from trolleybot.perception.umcp.loss import UMCPLoss
from trolleybot.perception.umcp.model import build_model
from trolleybot.perception.umcp.precision import NATIVE_BF16_FLAGS, cpu_flags, native_bf16
from trolleybot.perception.umcp.train import stage1_parameters, stage1_step
from trolleybot.perception.yaw_bins import gaussian_targets
from trolleybot.report import report_header, write_json


def synthetic_batch(batch: int, input_hw: tuple[int, int], seed: int = 0) -> dict[str, torch.Tensor]:
    """Noise images ``(B, 3, H, W)`` with one labelled trolley each, in the layout ``make_batch`` returns."""
    rng = np.random.default_rng(seed)
    h, w = input_hw
    images = torch.from_numpy(rng.random((batch, 3, h, w), dtype=np.float32))
    x0 = rng.uniform(0.1, 0.5, batch) * w
    y0 = rng.uniform(0.2, 0.5, batch) * h
    bw, bh = rng.uniform(0.15, 0.4, batch) * w, rng.uniform(0.2, 0.4, batch) * h
    boxes = np.stack((x0, y0, x0 + bw, y0 + bh), 1)[:, None, :].astype(np.float32)
    u = x0[:, None] + bw[:, None] * np.array([0.1, 0.9, 0.2, 0.8, 0.25, 0.75])
    v = y0[:, None] + bh[:, None] * np.array([0.1, 0.1, 0.9, 0.9, 0.8, 0.8])
    kpts = np.stack((u, v, np.ones_like(u)), -1)[:, None].astype(np.float32)
    yaw = rng.uniform(-180.0, 180.0, (batch, 1))
    return {
        "images": images,
        "boxes": torch.from_numpy(boxes),
        "mask": torch.ones(batch, 1, dtype=torch.bool),
        "keypoints": torch.from_numpy(kpts),
        "yaw_target": torch.from_numpy(gaussian_targets(yaw.reshape(-1), 3.0).reshape(batch, 1, -1)),
        "yaw_deg": torch.from_numpy(yaw),
    }


def time_steps(bf16: bool, input_hw: tuple[int, int], batch: int, steps: int, threads: int, seed: int = 0) -> list[float]:
    """Wall seconds of each of ``steps`` stage-1 training steps (the first one included)."""
    torch.set_num_threads(threads)
    torch.manual_seed(seed)
    model = build_model("umcp", input_hw)
    model.train()
    loss_fn = UMCPLoss(model)
    params = stage1_parameters(model)
    optimizer = torch.optim.AdamW(params, lr=1e-3)
    data = synthetic_batch(batch, input_hw, seed)
    times = []
    for _ in range(steps):
        t0 = time.perf_counter()
        stage1_step(model, loss_fn, optimizer, params, data, bf16, "bench train")
        times.append(time.perf_counter() - t0)
    return times


def run_bench_train(out: Path, input_hw: tuple[int, int] = (288, 384), batch: int = 16, steps: int = 4, threads: int = 2) -> dict:
    """Time both precisions and write ``out/train.json``.

    The first step of each precision is a warm-up (allocations, kernel selection) and is left out
    of ``step_s_median`` and ``images_per_s``.
    """
    if steps < 2:
        raise ValueError(f"bench train needs at least 2 steps (the first is a warm-up), got {steps}")
    flags = cpu_flags()
    results = {}
    for name, bf16 in (("fp32", False), ("bf16", True)):
        t = time_steps(bf16, input_hw, batch, steps, threads)
        med = float(np.median(t[1:]))
        results[name] = {"step_s": [round(x, 3) for x in t], "step_s_median": round(med, 3), "images_per_s": round(batch / med, 2)}
    report = {
        **report_header("torch"),
        "input_hw": list(input_hw),
        "batch": batch,
        "threads": threads,
        "native_bf16_flags": sorted(f for f in NATIVE_BF16_FLAGS if f in flags),
        "auto_picks": "bf16" if native_bf16(flags) else "fp32",
        "results": results,
        "bf16_speedup": round(results["fp32"]["step_s_median"] / results["bf16"]["step_s_median"], 2),
    }
    write_json(Path(out) / "train.json", report)
    return report
