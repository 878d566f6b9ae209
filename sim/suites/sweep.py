"""`trolleybot scenarios sweep`: several suites (files, names, generated seeds) x repeats as one run.

Every scenario of every suite goes to one scheduler (the process pool or Ray, ``backends.py``), so
the workers stay busy across suites; one progress bar with an ETA covers them all. A scenario is
named ``<suite>/<name>`` (its folder ``OUT/runs/<suite>/<name>``), so the sweep resumes, refuses
results of other code or configs, and takes ``--repeats`` as ``scenarios run`` does. Each suite
gets its report in ``OUT/<suite>/`` (``suite.{json,md,png}``) and the sweep one across them,
``OUT/sweep.{json,md}``: per suite and overall, runs, successes with the 95 % interval, p95 errors,
bars, and the sweep's throughput in scenarios per hour.
"""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path

from trolleybot.report import report_header, write_json, write_text
from trolleybot.sim.suites.report import summarise, wilson_interval, write_report
from trolleybot.sim.suites.runner import repeated, run_suite
from trolleybot.sim.suites.scenarios import expand, load_suite
from trolleybot.sim.twin.realism import MISSION_REALISM


def parse_generated(spec: str) -> tuple[int, int]:
    """``"SEED:COUNT"`` -> (seed, count)."""
    try:
        seed, count = (int(v) for v in spec.split(":"))
    except ValueError as e:
        raise ValueError(f"a generated suite is SEED:COUNT (two whole numbers), got {spec!r}") from e
    if seed < 0 or count < 1:
        raise ValueError(f"a generated suite needs a seed >= 0 and a count >= 1, got {spec!r}")
    return seed, count


def run_sweep(
    suites: list[str],
    out: Path,
    generated: list[tuple[int, int]] = (),
    repeats: int = 1,
    workers: int = 2,
    model: Path | None = None,
    fresh: bool = False,
    progress: bool = True,
    realism: str = MISSION_REALISM,
    backend: str = "process",
    address: str | None = None,
    cpus_per_scenario: float | None = None,
) -> dict:
    """Run ``suites`` (names or YAML paths) and the ``generated`` (seed, count) suites, each
    scenario ``repeats`` times, and write every report; returns the sweep's."""
    from trolleybot.sim.suites.generate import write_generated

    out = Path(out)
    paths: list[str | Path] = list(suites)
    for seed, count in generated:
        paths.append(write_generated(seed, count, out / f"generated_{seed}_{count}.yaml"))
    if not paths:
        raise ValueError("a sweep needs at least one suite or generated suite")
    loaded = [load_suite(p) for p in paths]
    names = [s.name for s in loaded]
    if len(set(names)) != len(names):
        raise ValueError(f"suites named twice in one sweep: {sorted({n for n in names if names.count(n) > 1})}")
    per_suite = {s.name: repeated([dataclasses.replace(sc, name=f"{s.name}/{sc.name}") for sc in expand(s)], repeats) for s in loaded}
    everything = [sc for scs in per_suite.values() for sc in scs]
    existing = 0 if fresh else sum((out / "runs" / sc.name / "result.json").is_file() for sc in everything)
    t0 = time.perf_counter()
    results = run_suite(everything, out, workers, model, fresh, progress, realism, backend, address, cpus_per_scenario)
    wall = time.perf_counter() - t0
    rows = []
    for s in loaded:
        mine = [results[sc.name] for sc in per_suite[s.name]]
        report = write_report(out / s.name, s.name, s.description, mine, s.bars.as_dict(), f"Part of a sweep of {len(loaded)} suites x {repeats} seeds ({backend}).")
        rows.append({k: report.get(k) for k in ("suite", "runs", "successes", "success_rate", "success_rate_ci95", "lateral_m_p95", "longitudinal_m_p95", "yaw_deg_p95", "bars")})
    runs = sum(r["runs"] for r in rows)
    ok = sum(r["successes"] for r in rows)
    overall = summarise("sweep", list(results.values()))
    done_now = len(everything) - existing
    sweep = {
        **report_header("onnxruntime", "pybullet"),
        "backend": backend,
        "address": address,
        "workers": workers,
        "repeats": repeats,
        "realism": realism,
        "suites": rows,
        "runs": runs,
        "successes": ok,
        "success_rate": ok / runs if runs else None,
        "success_rate_ci95": wilson_interval(ok, runs),
        "lateral_m_p95": overall["lateral_m_p95"],
        "longitudinal_m_p95": overall["longitudinal_m_p95"],
        "yaw_deg_p95": overall["yaw_deg_p95"],
        "wall_time_s": wall,
        "scenarios_run_now": done_now,
        "scenarios_per_hour": 3600.0 * done_now / wall if wall > 0 and done_now else None,
    }
    write_json(out / "sweep.json", sweep)
    write_text(out / "sweep.md", markdown(sweep))
    return sweep


def _pct(v) -> str:
    return "n/a" if v is None else f"{100 * v:.1f} %"


def _ci(ci) -> str:
    return "n/a" if not ci else f"{100 * ci[0]:.1f}-{100 * ci[1]:.1f} %"


def _cm(v) -> str:
    return "n/a" if v is None else f"{100 * v:.2f}"


def markdown(sweep: dict) -> str:
    m = sweep["machine"]
    lines = [
        f"# Sweep: {len(sweep['suites'])} suites x {sweep['repeats']} seeds",
        "",
        f"Command: `{sweep['command']}`  ",
        f"Machine: {m['cpu']}, {m['cpu_count']} CPUs; backend {sweep['backend']}"
        + (f" at {sweep['address']}" if sweep["address"] else f", {sweep['workers']} workers")
        + f"; realism {sweep['realism']}.",
        "",
        "| suite | runs | success | 95 % interval | p95 lateral (cm) | p95 longitudinal (cm) | p95 yaw (deg) | bars |",
        "| --- | ---: | ---: | --- | ---: | ---: | ---: | --- |",
    ]
    for r in sweep["suites"]:
        bars = ", ".join(f"{k} {'met' if v else 'NOT met'}" for k, v in (r.get("bars") or {}).items()) or "-"
        yaw = "n/a" if r["yaw_deg_p95"] is None else f"{r['yaw_deg_p95']:.2f}"
        lines.append(f"| {r['suite']} | {r['runs']} | {_pct(r['success_rate'])} | {_ci(r['success_rate_ci95'])} | {_cm(r['lateral_m_p95'])} | {_cm(r['longitudinal_m_p95'])} | {yaw} | {bars} |")
    yaw = "n/a" if sweep["yaw_deg_p95"] is None else f"{sweep['yaw_deg_p95']:.2f}"
    lines.append(f"| **all** | {sweep['runs']} | {_pct(sweep['success_rate'])} | {_ci(sweep['success_rate_ci95'])} | {_cm(sweep['lateral_m_p95'])} | {_cm(sweep['longitudinal_m_p95'])} | {yaw} | |")
    rate = sweep["scenarios_per_hour"]
    lines += ["", f"Wall time {sweep['wall_time_s']:.0f} s; {'n/a' if rate is None else f'{rate:.1f}'} scenarios per hour (the ones run now)."]
    return "\n".join(lines) + "\n"
