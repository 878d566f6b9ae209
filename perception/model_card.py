"""The model card shipped beside an ONNX model: data, training, metrics and the file's sha256.

The card is written by ``trolleybot evaluate --card``; its ``sha256:`` line is what the runtime
checks the model file against.
"""

from __future__ import annotations

import hashlib
import json
import re
from pathlib import Path

from trolleybot.settings import KEYPOINT_NAMES

SHA_LINE = re.compile(r"^sha256:\s*`?([0-9a-f]{64})`?\s*$", re.MULTILINE)

BARS = {
    "map50_95": (">=", 0.95),
    "pck_0_01": (">=", 0.90),
    "aae_deg": ("<=", 6.0),
    "params_m": ("<=", 3.62),
    "gflops": ("<=", 5.38),
    "latency_ms": ("<=", 15.0),
}


def file_sha256(path: Path) -> str:
    """Hex sha256 of a file."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def card_sha256(card: Path) -> str:
    """The sha256 a model card records; ``ValueError`` naming the card when it has none."""
    text = Path(card).read_text()
    m = SHA_LINE.search(text)
    if not m:
        raise ValueError(f"{card}: no 'sha256: <64 hex digits>' line")
    return m.group(1)


def _meets(key: str, value: float) -> str:
    op, bar = BARS[key]
    ok = value >= bar if op == ">=" else value <= bar
    return f"{op} {bar}: {'met' if ok else 'NOT met'}"


def write_model_card(card: Path, model: Path, report: dict, run_dir: Path | None, data_dir: Path) -> str:
    """Write the Markdown card for ``model`` from an evaluation report and the training run."""
    sha = file_sha256(model)
    manifest = json.loads((data_dir / "dataset.json").read_text()) if (data_dir / "dataset.json").exists() else {}
    summary = json.loads((run_dir / "summary.json").read_text()) if run_dir and (run_dir / "summary.json").exists() else {}
    m = report["main"]
    o = report["overall"]
    spec = manifest.get("spec", {})
    cfg = summary.get("config", {})
    lines = [
        "# UMCP trolley model",
        "",
        (
            f"One network for trolley detection, 6 keypoints ({', '.join(KEYPOINT_NAMES)}) and yaw "
            f"over 360 one-degree bins. Variant `{m['variant']}`, yaw target `{m['yaw_target']}`, static input "
            f"{m['input_hw'][1]}x{m['input_hw'][0]} RGB in [0, 1] (letterboxed)."
        ),
        "",
        f"File: `{model.name}`, {model.stat().st_size} bytes, ONNX opset 17.",
        "",
        f"sha256: `{sha}`",
        "",
        "## Data",
        "",
        (
            f"Synthetic images of the PyBullet twin: `trolleybot dataset render --out {data_dir} --count {spec.get('count', '?')} "
            f"--seed {spec.get('seed', '?')}` (splits by image: {1 - spec.get('val_fraction', 0.1) - spec.get('test_fraction', 0.1):.0%} "
            f"train, {spec.get('val_fraction', 0.1):.0%} val, {spec.get('test_fraction', 0.1):.0%} test). Metrics below are on the "
            f"held-out test split, {m['images']} images."
        ),
        "",
        "## Training",
        "",
        f"`trolleybot train --data {cfg.get('data', data_dir)} --out {cfg.get('out', run_dir)}"
        + (" --ablation" if cfg.get("ablation") else "")
        + f"` (seed {cfg.get('seed', 0)}, batch {cfg.get('batch', '?')}, stage 1 up to {cfg.get('stage1_epochs', '?')} epochs, "
        f"stage 2 up to {cfg.get('stage2_epochs', '?')} epochs; wall time {summary.get('wall_time_s', float('nan')) / 60:.0f} min for the last invocation), then "
        f"`trolleybot export {cfg.get('out', run_dir)}/best.pt --out {model}`.",
        "",
        f"## Metrics ({report['split']} split)",
        "",
        f"Command: `{report['command']}` on {report['machine']['cpu']} ({report['machine']['cpu_count']} CPUs).",
        "",
        "| metric | value | bar |",
        "| --- | ---: | --- |",
        f"| mAP50-95 | {o['map50_95']:.3f} | {_meets('map50_95', o['map50_95'])} |",
        f"| PCK@0.01 | {o['pck_0_01']:.3f} | {_meets('pck_0_01', o['pck_0_01'])} |",
        f"| AAE (deg, camera ground frame) | {o['aae_deg']:.2f} | {_meets('aae_deg', o['aae_deg'])} |",
        f"| parameters (M) | {o['params_m']:.2f} | {_meets('params_m', o['params_m'])} |",
        f"| GFLOPs | {o['gflops']:.2f} | {_meets('gflops', o['gflops'])} |",
        f"| onnxruntime median, 2 threads (ms) | {o['latency_ms']:.1f} | {_meets('latency_ms', o['latency_ms'])} |",
        "",
        "Per-group tables (visibility, count, state) and the ablation: `evaluate.md` of the same command.",
        "",
        "## Ablation (AAE, degrees)",
        "",
        "| variant | OFEM | yaw loss | yaw target | AAE |",
        "| --- | :---: | --- | --- | ---: |",
    ]
    for r in report["ablation"]:
        lines.append(f"| {r['variant']} | {'yes' if r['ofem'] else 'no'} | {r['yaw_loss']} | {r['yaw_target']} | {r['aae_deg']:.2f} |")
    lines += [
        "",
        "## Limits",
        "",
        "Trained on rendered images only; no real-camera data has been seen. Far trolleys (beyond about 10 m) and slivers at the image border are the weakest cases.",
    ]
    Path(card).write_text("\n".join(lines) + "\n")
    return sha
