"""Print the README and results/README.md table rows of finished suites, from their reports.

    .venv/bin/python tools/suite_rows.py out/final/clutter/clutter/suite.json [more suite.json ...]

Each row names the command, the sweep's wall time (when a sweep.json stands beside the suite
folder), the success count with its 95 % interval, the p95 errors, the runs with a collision and
the bar: the suite file's `bars` (paper_grid: 98 % and p95 within 2 cm, 2 cm, 1 deg), with issue
20's 95 % success where the file sets none (clutter, faults, a generated suite).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from trolleybot.config import ConfigError
from trolleybot.sim.suites.scenarios import SuiteBars, load_suite

ISSUE_SUCCESS = 0.95  # issue 20's bar for every suite whose file sets no success rate


def _bar(name: str) -> tuple[float, float | None, float | None, float | None]:
    """(success, lateral m, longitudinal m, yaw deg) p95 limits of the suite ``name``."""
    try:
        b = load_suite(name).bars
    except ConfigError:  # a generated suite has no shipped file
        b = SuiteBars()
    return (b.success_rate if b.success_rate is not None else ISSUE_SUCCESS, b.lateral_m_p95, b.longitudinal_m_p95, b.yaw_deg_p95)


def _pct(v: float) -> str:
    return f"{100 * v:.1f}".rstrip("0").rstrip(".") + " %"


def rows(path: Path) -> tuple[str, str]:
    s = json.loads(path.read_text())
    sweep = path.parent.parent / "sweep.json"
    wall = json.loads(sweep.read_text()).get("wall_time_s") if sweep.is_file() else None
    name = s["suite"]
    lo, hi = s["success_rate_ci95"]
    collided = [r["name"] for r in s["results"] if r.get("collisions")]
    bar = _bar(name)
    met = s["success_rate"] >= bar[0] and not collided
    for value, limit in zip((s["lateral_m_p95"], s["longitudinal_m_p95"], s["yaw_deg_p95"]), bar[1:], strict=True):
        if limit is not None and (value is None or value > limit):
            met = False
    ok = f"{s['successes']} / {s['runs']}, {_pct(s['success_rate'])} ({_pct(lo)[:-2]}-{_pct(hi)})"
    def num(v: float | None, scale: float, unit: str) -> str:  # no successful dock: no p95
        return "-" if v is None else f"{scale * v:.2f} {unit}"

    p95 = f"{num(s['lateral_m_p95'], 100, 'cm')} | {num(s['longitudinal_m_p95'], 100, 'cm')} | {num(s['yaw_deg_p95'], 1, 'deg')}"
    when = f" ({wall:.0f} s)" if wall else ""
    bar_text = f">= {_pct(bar[0])}: {'met' if met else '**not met**'}"
    readme = f"| {name} | `{s['command']}`{when} | {s['runs']} | {ok} | {p95} | {len(collided)} | {bar_text} |"
    fails = "; ".join(f"`{f['name'].split('/')[-1]}` ({f['reason'][:160]})" for f in s["failures"]) or "no failures"
    results = f"| {name} | `{s['command']}`{when} | {ok}; p95 {p95.replace(' | ', ', ')}; {len(collided)} runs with a collision; {fails} |"
    return readme, results


def main(argv: list[str]) -> int:
    if not argv:
        print(__doc__)
        return 2
    for a in argv:
        readme, results = rows(Path(a))
        print(readme)
        print(results)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
