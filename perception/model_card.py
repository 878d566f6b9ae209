"""The model card shipped beside an ONNX model: data, training, metrics and the file's sha256.

The card is written by ``trolleybot evaluate --card``; its ``sha256:`` line is what the runtime
checks the model file against.
"""

from __future__ import annotations

import hashlib
import json
import math
import re
from pathlib import Path

from trolleybot.report import write_text
from trolleybot.settings import KEYPOINT_NAMES

SHA_LINE = re.compile(r"^sha256:\s*`?([0-9a-f]{64})`?\s*$", re.MULTILINE)

BARS = {
    "map50_95": (">=", 0.95),
    "pck_0_01_visible": (">=", 0.90),
    "aae_deg": ("<=", 6.0),
    "params_m": ("<=", 3.62),
    "gflops": ("<=", 5.38),
    "latency_ms": ("<=", 15.0),
}
"""What the model must reach on the evaluated (test) split: ``(comparison, bar)`` per figure."""
UNSEEN_FAMILY_BARS = {
    "map50": (">=", 0.95),
    "map50_95": (">=", 0.85),
    "pck_0_01_visible": (">=", 0.80),
    "aae_deg": ("<=", 10.0),
    "flip_rate": ("<=", 0.02),
}
"""What the model must reach on the ``unseen_family`` split (a build family never trained on)."""
RATE_KEYS = {"flip_rate", "swap_rate"}  # fractions, shown as percentages
DIGITS = {"aae_deg": 2, "params_m": 2, "gflops": 2, "latency_ms": 1}  # 3 for the rest
TEST_ROWS = (
    ("map50_95", "mAP50-95"),
    ("pck_0_01_visible", "PCK@0.01, visible keypoints (v = 2, the paper's)"),
    ("pck_0_01", "PCK@0.01, labelled keypoints (v > 0: visible or occluded)"),
    ("aae_deg", "AAE (deg, camera ground frame)"),
    ("flip_rate", "yaw flips (error > 135 deg)"),
    ("swap_rate", "left/right keypoint swaps"),
    ("params_m", "parameters (M)"),
    ("gflops", "GFLOPs"),
    ("latency_ms", "onnxruntime median, 2 threads (ms)"),
)
UNSEEN_FAMILY_ROWS = (
    ("map50", "AP50"),
    ("map50_95", "AP50-95"),
    ("pck_0_01_visible", "PCK@0.01, visible keypoints"),
    ("aae_deg", "AAE (deg, camera ground frame)"),
    ("flip_rate", "yaw flips (error > 135 deg)"),
)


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


def _missing(value: float | None) -> bool:
    return value is None or math.isnan(value)


def _shown(key: str, value: float | None) -> str:
    """A figure as the card prints it: rates in percent, ``n/a`` when there is none."""
    if _missing(value):
        return "n/a"
    return f"{100 * value:.1f} %" if key in RATE_KEYS else f"{value:.{DIGITS.get(key, 3)}f}"


def _meets(bars: dict[str, tuple[str, float]], key: str, value: float | None) -> str:
    """The bar of ``key`` and whether ``value`` reaches it (``n/a`` without a value)."""
    if key not in bars:
        return "no bar"
    op, bar = bars[key]
    text = f"{op} {100 * bar:g} %" if key in RATE_KEYS else f"{op} {bar}"
    if _missing(value):
        return f"{text}: n/a"
    ok = value >= bar if op == ">=" else value <= bar
    return f"{text}: {'met' if ok else 'NOT met'}"


def _minutes(seconds: float | None) -> str:
    return "n/a" if _missing(seconds) else f"{seconds / 60:.0f} min"


def metric_rows(figures: dict | None, rows: tuple[tuple[str, str], ...], bars: dict[str, tuple[str, float]]) -> list[str]:
    """Markdown table rows ``| label | value | bar |``; every value ``n/a`` when ``figures`` is None."""
    figures = figures or {}
    return [f"| {label} | {_shown(key, figures.get(key))} | {_meets(bars, key, figures.get(key))} |" for key, label in rows]


def unseen_family_lines(unseen: dict | None) -> list[str]:
    """The card's section on the ``unseen_family`` split (``report["overall"]["unseen_family"]``)."""
    intro = (
        f"Split `unseen_family`, {unseen['images']} images whose trolleys are all of one build family never used in training."
        if unseen is not None
        else "n/a: the dataset has no `unseen_family` split (a build family held out of training)."
    )
    return ["## Unseen build family", "", intro, "", "| metric | value | bar |", "| --- | ---: | --- |", *metric_rows(unseen, UNSEEN_FAMILY_ROWS, UNSEEN_FAMILY_BARS)]


def _relative(value) -> str:
    """A path under the working directory as a relative one (cards are read from the repository)."""
    path = Path(str(value))
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve())) if path.is_absolute() else str(value)
    except ValueError:
        return str(value)


def card_sections(text: str) -> dict[str, str]:
    """``{"## Title": body}`` of a Markdown card's level-2 sections, bodies without their title."""
    sections: dict[str, str] = {}
    title = None
    for line in text.splitlines():
        if line.startswith("## "):
            title = line.strip()
            sections[title] = ""
        elif title is not None:
            sections[title] += line + "\n"
    return {k: v.strip("\n") for k, v in sections.items()}


def model_legs(model: Path) -> list[dict] | None:
    """The training legs behind ``model``: from its metadata (``trolleybot.training_legs``, written
    by export), else from the weights file beside it (``umcp.onnx`` -> ``umcp_weights.pt``) for a
    model exported before legs were kept; None without either.

    The weights file is the training carried across machines and may be ahead of the model, which
    is why the model's own metadata comes first.
    """
    import onnxruntime

    try:
        meta = onnxruntime.InferenceSession(str(model), providers=["CPUExecutionProvider"]).get_modelmeta().custom_metadata_map
    except Exception:  # noqa: BLE001 - not an ONNX file: no metadata to read
        meta = {}
    if "trolleybot.training_legs" in meta:
        return json.loads(meta["trolleybot.training_legs"])
    path = model.with_name(f"{model.stem}_weights.pt")
    if not path.is_file():
        return None
    try:
        import torch
    except ImportError:
        return None
    ck = torch.load(path, map_location="cpu", weights_only=True)
    return list(ck.get("legs", [])) if isinstance(ck, dict) else None


def _cell(value) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "n/a"
    return f"{value:.3f}" if isinstance(value, float) else str(value)


def legs_lines(legs: list[dict] | None) -> list[str]:
    """The card's training log: one row per leg, the learning curve across machines."""
    if not legs:
        return []
    lines = [
        "## Training legs",
        "",
        "Every invocation of `trolleybot train` behind this model's weights, oldest first. "
        "Validation figures are on the leg's own dataset's validation split.",
        "",
        "| # | date | machine | precision | data seed | warm start | stage-1 epochs | images seen | wall h | CPU h | val mAP50-95 | val PCK visible | val AAE (deg) |",
        "| ---: | --- | --- | --- | ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for k, leg in enumerate(legs, 1):
        val, data = leg.get("val", {}), leg.get("data", {})
        lines.append(
            f"| {k} | {leg.get('date')} | {leg.get('machine')} | {leg.get('precision')} | {_cell(data.get('seed'))} | {leg.get('warm_start') or 'none'} | "
            f"{_cell(leg.get('stage1_epochs'))} | {_cell(leg.get('images_seen'))} | {_cell(leg.get('wall_hours'))} | {_cell(leg.get('cpu_hours'))} | "
            f"{_cell(val.get('map50_95'))} | {_cell(val.get('pck_0_01_visible'))} | {_cell(val.get('aae_deg'))} |"
        )
    return lines + [""]


def write_model_card(card: Path, model: Path, report: dict, run_dir: Path | None, data_dir: Path) -> str:
    """Write the Markdown card for ``model`` from an evaluation report and the training run.

    Without a training run (``run_dir`` None, e.g. an existing model scored on a new dataset),
    the card keeps what its previous version says of the model's training data and training,
    and of the ablation when no ablation model was evaluated now: those describe how the model
    was made, which a new evaluation does not change.
    """
    sha = file_sha256(model)
    manifest = json.loads((data_dir / "dataset.json").read_text()) if (data_dir / "dataset.json").exists() else {}
    summary = json.loads((run_dir / "summary.json").read_text()) if run_dir and (run_dir / "summary.json").exists() else {}
    previous = card_sections(Path(card).read_text()) if Path(card).is_file() and not summary else {}
    m = report["main"]
    o = report["overall"]
    spec = manifest.get("spec", {})
    cfg = summary.get("config", {})
    render = f"`trolleybot dataset render --out {data_dir} --count {spec.get('count', '?')} --seed {spec.get('seed', '?')}`"
    data_text = previous.get("## Data") or (
        f"Synthetic images of the PyBullet twin: {render} (splits by image: {1 - spec.get('val_fraction', 0.1) - spec.get('test_fraction', 0.1):.0%} "
        f"train, {spec.get('val_fraction', 0.1):.0%} val, {spec.get('test_fraction', 0.1):.0%} test)."
    )
    flags = [f"--{k.replace('_', '-')} {_relative(cfg[k])}" for k in ("warm_start", "time_budget_min", "lr") if cfg.get(k) is not None]
    training_text = previous.get("## Training") or (
        f"`trolleybot train --data {_relative(cfg.get('data', data_dir))} --out {_relative(cfg.get('out', run_dir))}"
        + (" --ablation" if cfg.get("ablation") else "")
        + "".join(f" {f}" for f in flags)
        + f"` (seed {cfg.get('seed', 0)}, batch {cfg.get('batch', '?')}, stage 1 up to {cfg.get('stage1_epochs', '?')} epochs, "
        f"stage 2 up to {cfg.get('stage2_epochs', '?')} epochs; wall time {_minutes(summary.get('wall_time_s'))} for the last invocation), then "
        f"`trolleybot export {_relative(cfg.get('out', run_dir))}/best.pt --out {model}`."
    )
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
        data_text,
        "",
        "## Training",
        "",
        training_text,
        "",
        *legs_lines(model_legs(model)),
        f"## Metrics ({report['split']} split)",
        "",
        f"Evaluated on {render}: split `{report['split']}`, {m['images']} images.",
        "",
        f"Command: `{report['command']}` on {report['machine']['cpu']} ({report['machine']['cpu_count']} CPUs).",
        "",
        "| metric | value | bar |",
        "| --- | ---: | --- |",
        *metric_rows(o, TEST_ROWS, BARS),
        "",
        *unseen_family_lines(o.get("unseen_family")),
        "",
        "Per-group tables (visibility, count, state, ground distance, build family; the same for the unseen family): "
        f"`{model.stem}_evaluate.md` beside this card, the `evaluate.md` of the same command.",
        "",
        "## Ablation (AAE, degrees)",
        "",
    ]
    if len(report["ablation"]) < 2 and "## Ablation (AAE, degrees)" in previous:
        lines.append(previous["## Ablation (AAE, degrees)"])
    else:
        if len(report["ablation"]) < 2:
            lines += ["Only the shipped variant was evaluated: `train --ablation` and `evaluate --ablation` give the others.", ""]
        lines += ["| variant | OFEM | yaw loss | yaw target | AAE |", "| --- | :---: | --- | --- | ---: |"]
        for r in report["ablation"]:
            lines.append(f"| {r['variant']} | {'yes' if r['ofem'] else 'no'} | {r['yaw_loss']} | {r['yaw_target']} | {_shown('aae_deg', r['aae_deg'])} |")
    lines += [
        "",
        "## Limits",
        "",
        "Trained on rendered images only; no real-camera data has been seen. Far trolleys (beyond about 10 m) and slivers at the image border are the weakest cases.",
    ]
    write_text(card, "\n".join(lines) + "\n")
    return sha
