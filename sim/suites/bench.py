"""`trolleybot bench backends`: scenarios per hour on the process pool and on Ray, side by side.

The same scenarios run fresh on each (backend, workers) configuration in turn, interleaved
configuration by configuration within one command, so the ratios share the machine's state; the
JSON report holds each configuration's wall time, scenarios per hour, and Ray's against the
pool's at equal workers (what the Ray backend's overhead costs, measured).
"""

from __future__ import annotations

import time
from pathlib import Path

from trolleybot.report import report_header, write_json
from trolleybot.sim.suites.runner import run_suite, select
from trolleybot.sim.suites.scenarios import expand, load_suite
from trolleybot.sim.twin.realism import MISSION_REALISM


def run_bench_backends(out: Path, suite: str = "paper_grid", count: int = 4, workers: tuple[int, ...] = (1, 2), backends: tuple[str, ...] = ("process", "ray"), realism: str = MISSION_REALISM) -> dict:
    """Run the first ``count`` scenarios of ``suite`` on every backend x workers; write ``backends.json``."""
    scenarios = select(expand(load_suite(suite)), limit=count)
    out = Path(out)
    rows = []
    for w in workers:
        for backend in backends:
            t0 = time.perf_counter()
            results = run_suite(scenarios, out / f"{backend}_{w}", workers=w, fresh=True, progress=False, realism=realism, backend=backend)
            wall = time.perf_counter() - t0
            rows.append(
                {
                    "backend": backend,
                    "workers": w,
                    "scenarios": len(results),
                    "successes": sum(r["success"] for r in results.values()),
                    "wall_s": wall,
                    "scenarios_per_hour": 3600.0 * len(results) / wall,
                    "outcomes": {n: (r["success"], r["reason"]) for n, r in results.items()},
                }
            )
    by = {(r["backend"], r["workers"]): r for r in rows}
    ratios = {w: by[("ray", w)]["scenarios_per_hour"] / by[("process", w)]["scenarios_per_hour"] for w in workers if ("ray", w) in by and ("process", w) in by}
    same = {w: by[("ray", w)]["outcomes"] == by[("process", w)]["outcomes"] for w in ratios}
    report = {
        **report_header("ray", "onnxruntime", "pybullet"),
        "suite": suite,
        "scenarios": [s.name for s in scenarios],
        "realism": realism,
        "runs": rows,
        "ray_over_process": ratios,
        "same_outcomes": same,
    }
    write_json(out / "backends.json", report)
    return report
