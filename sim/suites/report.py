"""The report of a scenario suite: ``suite.json``, ``suite.md`` and ``suite.png``.

Errors are the final docking errors of the successful runs (absolute values: lateral and
longitudinal in the trolley's docking frame, m; yaw, deg). p95 is numpy's linear-interpolation
percentile. The figure has the error CDFs and, for grid suites, a heatmap over direction and
distance like the paper's figure (mean position error per cell, success count in each cell).
"""

from __future__ import annotations

import math
import re
from collections import Counter
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from trolleybot.report import atomic_path, report_header, stats, write_json, write_text  # noqa: E402


def _stats(values: list[float]) -> dict:
    return stats(np.abs(np.asarray(values, float)), which=("mean", "p95", "max"))


def reason_key(reason: str) -> str:
    """A failure reason without its numbers and details, to count alike failures together."""
    head = reason.split(":", 1)[0]
    return re.sub(r"\s+", " ", re.sub(r"[-+]?\d+(\.\d+)?", "#", head)).strip()


def summarise(suite: str, results: list[dict], bars: dict[str, float] | None = None) -> dict:
    """The suite's figures from its per-scenario results (see the module docstring)."""
    ok = [r for r in results if r["success"]]
    errs = [r["dock_error"] for r in ok if r["dock_error"]]
    lat = _stats([e["lateral_m"] for e in errs])
    lon = _stats([e["longitudinal_m"] for e in errs])
    yaw = _stats([e["yaw_deg"] for e in errs])
    ttd = [r["time_to_dock_s"] for r in ok if r["time_to_dock_s"] is not None]
    failures = [{"name": r["name"], "reason": r["reason"]} for r in results if not r["success"]]
    summary = {
        "suite": suite,
        "runs": len(results),
        "successes": len(ok),
        "success_rate": len(ok) / len(results) if results else 0.0,
        "success_rate_ci95": wilson_interval(len(ok), len(results)),
        "lateral_m_p95": lat["p95"],
        "longitudinal_m_p95": lon["p95"],
        "yaw_deg_p95": yaw["p95"],
        "lateral_m": lat,
        "longitudinal_m": lon,
        "yaw_deg": yaw,
        "time_to_dock_s": {"mean": float(np.mean(ttd)) if ttd else None, "p95": float(np.percentile(ttd, 95)) if ttd else None},
        "repeat_spread": _spread(results),
        # per run: the executive's step time (ms), 95th percentile and worst (plans included)
        "executive_step_ms": _step_summary(results),
        "failures": failures,
        "failures_by_reason": dict(Counter(reason_key(f["reason"]) for f in failures).most_common()),
        "unexplained_failures": sum(1 for f in failures if not f["reason"]),
    }
    if bars:
        summary["bars"] = check_bars(summary, bars)
    return summary


def wilson_interval(successes: int, runs: int, z: float = 1.959964) -> tuple[float, float] | None:
    """The 95 % Wilson score interval of a success rate (None without runs): unlike the normal
    approximation it stays inside [0, 1] and is honest at 0 or ``runs`` successes."""
    if runs <= 0:
        return None
    p = successes / runs
    den = 1 + z * z / runs
    mid = (p + z * z / (2 * runs)) / den
    half = z * math.sqrt(p * (1 - p) / runs + z * z / (4 * runs * runs)) / den
    return (max(0.0, mid - half), min(1.0, mid + half))


def _spread(results: list[dict]) -> dict:
    """Per scenario run more than once (``--repeats``): the standard deviation of its final
    errors over the repeats, and the median of those over the scenarios."""
    by_base: dict[str, list[dict]] = {}
    for r in results:
        if r["success"] and r["dock_error"]:
            by_base.setdefault(r.get("repeat_of") or r["name"], []).append(r["dock_error"])
    out = {}
    for key in ("lateral_m", "longitudinal_m", "yaw_deg"):
        sd = [float(np.std([e[key] for e in errs], ddof=1)) for errs in by_base.values() if len(errs) > 1]
        out[f"{key}_sd_median"] = float(np.median(sd)) if sd else None
    out["scenarios_repeated"] = sum(len(v) > 1 for v in by_base.values())
    return out


def _step_summary(results: list[dict]) -> dict:
    p95 = [r["executive_step_ms_p95"] for r in results if r.get("executive_step_ms_p95") is not None]
    worst = [r["executive_step_ms_max"] for r in results if r.get("executive_step_ms_max") is not None]
    return {"p95_median_over_runs": float(np.median(p95)) if p95 else None, "p95_max_over_runs": max(p95) if p95 else None, "max": max(worst) if worst else None}


def check_bars(summary: dict, bars: dict[str, float]) -> dict[str, bool]:
    """``bars``: ``success_rate`` (a minimum) and any of the ``*_p95`` keys (maxima)."""
    out = {}
    for key, bound in bars.items():
        value = summary.get(key)
        if value is None:
            out[key] = False
        elif key == "success_rate":
            out[key] = value >= bound
        else:
            out[key] = value <= bound
    return out


def write_report(out: Path, suite: str, description: str, results: list[dict], bars: dict[str, float] | None = None, cost_note: str = "") -> dict:
    """Write ``suite.json``, ``suite.md`` and ``suite.png`` into ``out``; returns the JSON."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    summary = summarise(suite, results, bars)
    wall = [r["wall_time_s"] for r in results if r.get("wall_time_s")]
    sim = [r["sim_time_s"] for r in results if r.get("sim_time_s")]
    report = {
        **report_header("onnxruntime", "pybullet", "ompl", "casadi", "numpy"),
        **summary,
        "sim_time_s_total": float(np.sum(sim)) if sim else 0.0,
        "wall_time_s_total": float(np.sum(wall)) if wall else 0.0,
        # what made the results (each result carries its own; a resume refuses a mismatch)
        "provenance": next((r["provenance"] for r in results if r.get("provenance")), None),
        "results": results,
    }
    write_json(out / "suite.json", report)
    _plot(out / "suite.png", suite, results)
    write_text(out / "suite.md", _markdown(report, description, cost_note))
    return report


def _provenance_line(p: dict | None) -> str:
    if not p:
        return "Provenance: not recorded."
    return f"Provenance: commit {p.get('commit') or 'unknown'}, code {p['code_sha256'][:12]}, configs {p['config_sha256'][:12]}, model {p['model_sha256'][:12]}."


def _interval(ci) -> str:
    return f"; 95 % interval {100 * ci[0]:.1f}-{100 * ci[1]:.1f} %" if ci else ""


def _fmt(v, scale: float = 1.0, digits: int = 2) -> str:
    return "-" if v is None else f"{v * scale:.{digits}f}"


def _markdown(r: dict, description: str, cost_note: str) -> str:
    lines = [
        f"# Scenario suite `{r['suite']}`",
        "",
        description.strip(),
        "",
        f"Command: `{r['command']}` on {r['machine'].get('cpu', 'this machine')}.",
        "",
        _provenance_line(r.get("provenance")),
        "",
        f"**{r['successes']} / {r['runs']} runs succeeded ({100 * r['success_rate']:.1f} %{_interval(r.get('success_rate_ci95'))}).** "
        f"Sim time {r['sim_time_s_total']:.0f} s, worker wall time {r['wall_time_s_total']:.0f} s in all. {cost_note}".rstrip(),
        "",
        "| final docking error (successful runs) | mean | p95 | max |",
        "| --- | ---: | ---: | ---: |",
        f"| lateral (cm) | {_fmt(r['lateral_m']['mean'], 100)} | {_fmt(r['lateral_m']['p95'], 100)} | {_fmt(r['lateral_m']['max'], 100)} |",
        f"| longitudinal (cm) | {_fmt(r['longitudinal_m']['mean'], 100)} | {_fmt(r['longitudinal_m']['p95'], 100)} | {_fmt(r['longitudinal_m']['max'], 100)} |",
        f"| yaw (deg) | {_fmt(r['yaw_deg']['mean'])} | {_fmt(r['yaw_deg']['p95'])} | {_fmt(r['yaw_deg']['max'])} |",
        f"| time to dock (s) | {_fmt(r['time_to_dock_s']['mean'], 1, 1)} | {_fmt(r['time_to_dock_s']['p95'], 1, 1)} | |",
        "",
        f"Executive step (wall ms, 20 Hz control): p95 {_fmt(r['executive_step_ms']['p95_median_over_runs'])} in the median run, "
        f"{_fmt(r['executive_step_ms']['p95_max_over_runs'])} in the worst; slowest step {_fmt(r['executive_step_ms']['max'])} (plans included).",
        "",
    ]
    if "bars" in r:
        lines += ["| bar | met |", "| --- | :---: |"] + [f"| {k} | {'yes' if v else 'NO'} |" for k, v in r["bars"].items()] + [""]
    lines += ["## Failures by reason", ""]
    if r["failures"]:
        lines += ["| reason | runs |", "| --- | ---: |"] + [f"| {k} | {n} |" for k, n in r["failures_by_reason"].items()]
        lines += ["", "| scenario | reason |", "| --- | --- |"] + [f"| {f['name']} | {f['reason']} |" for f in r["failures"]]
    else:
        lines.append("None.")
    lines += ["", "## Runs", "", "| scenario | success | lateral (cm) | longitudinal (cm) | yaw (deg) | time to dock (s) | attempts |", "| --- | :---: | ---: | ---: | ---: | ---: | ---: |"]
    for x in r["results"]:
        e = x["dock_error"] or {}
        lines.append(
            f"| {x['name']} | {'yes' if x['success'] else 'no'} | {_fmt(e.get('lateral_m'), 100)} | {_fmt(e.get('longitudinal_m'), 100)} | "
            f"{_fmt(e.get('yaw_deg'))} | {_fmt(x['time_to_dock_s'], 1, 1)} | {x['dock_attempts']} |"
        )
    lines += ["", "![errors](suite.png)", ""]
    return "\n".join(lines)


def _plot(path: Path, suite: str, results: list[dict]) -> None:
    grid = [r for r in results if r.get("grid")]
    ncols = 4 if grid else 3
    fig, axes = plt.subplots(1, ncols, figsize=(4.2 * ncols, 3.8))
    errs = [r["dock_error"] for r in results if r["success"] and r["dock_error"]]
    panels = zip(("lateral_m", "longitudinal_m", "yaw_deg"), (100, 100, 1), ("|lateral| (cm)", "|longitudinal| (cm)", "|yaw| (deg)"), strict=True)
    for ax, (key, scale, label) in zip(axes, panels, strict=False):  # a grid suite's 4th axis is its heatmap
        v = np.sort(np.abs([e[key] for e in errs])) * scale
        if len(v):
            ax.step(v, np.arange(1, len(v) + 1) / len(v), where="post")
        ax.set_xlabel(label)
        ax.set_ylabel("fraction of successful runs")
        ax.set_ylim(0, 1.02)
        ax.grid(alpha=0.3)
    if grid:
        ax = axes[3]
        dirs = sorted({r["grid"][0] for r in grid})
        dists = sorted({r["grid"][1] for r in grid})
        cell = np.full((len(dists), len(dirs)), np.nan)
        for i, d in enumerate(dists):
            for j, a in enumerate(dirs):
                here = [r for r in grid if r["grid"][0] == a and r["grid"][1] == d]
                e = [math.hypot(r["dock_error"]["lateral_m"], r["dock_error"]["longitudinal_m"]) for r in here if r["success"] and r["dock_error"]]
                if e:
                    cell[i, j] = 100 * float(np.mean(e))
                if here:
                    ax.text(j, i, f"{sum(r['success'] for r in here)}/{len(here)}", ha="center", va="center", fontsize=7)
        im = ax.imshow(cell, origin="lower", cmap="viridis", aspect="auto")
        ax.set_xticks(range(len(dirs)), [f"{a:.0f}" for a in dirs])
        ax.set_yticks(range(len(dists)), [f"{d:.1f}" for d in dists])
        ax.set_xlabel("direction from the camera (deg)")
        ax.set_ylabel("distance (m)")
        fig.colorbar(im, ax=ax, label="mean position error (cm)")
        ax.set_title("successes / runs per cell", fontsize=9)
    fig.suptitle(f"trolleybot scenario suite '{suite}': final docking error CDFs" + (" and grid" if grid else ""))
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110)
    plt.close(fig)
