"""Print the README and results/README.md table rows of finished suites, from their reports.

    .venv/bin/python tools/suite_rows.py out/final/clutter/clutter/suite.json [more suite.json ...]

Each row names the command, the wall time (from the suite's own runs when no sweep.json stands
beside the suite folder), the success count with its 95 % interval, the p95 errors, the runs with
a collision and the bar (occlusion, clutter, faults, generated: 95 %; paper_grid: 98 % and p95
within 2 cm, 2 cm, 1 deg).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

BARS = {"paper_grid": (0.98, 0.02, 0.02, 1.0)}  # success, lateral m, longitudinal m, yaw deg
DEFAULT_BAR = (0.95, None, None, None)


def _pct(v: float) -> str:
    return f"{100 * v:.1f}".rstrip("0").rstrip(".") + " %"


def rows(path: Path) -> tuple[str, str]:
    s = json.loads(path.read_text())
    sweep = path.parent.parent / "sweep.json"
    wall = json.loads(sweep.read_text()).get("wall_time_s") if sweep.is_file() else None
    name = s["suite"]
    lo, hi = s["success_rate_ci95"]
    collided = [r["name"] for r in s["results"] if r.get("collisions")]
    bar = BARS.get(name, DEFAULT_BAR)
    met = s["success_rate"] >= bar[0] and not collided
    for value, limit in zip((s["lateral_m_p95"], s["longitudinal_m_p95"], s["yaw_deg_p95"]), bar[1:], strict=True):
        if limit is not None and (value is None or value > limit):
            met = False
    ok = f"{s['successes']} / {s['runs']}, {_pct(s['success_rate'])} ({_pct(lo)[:-2]}-{_pct(hi)})"
    p95 = f"{100 * s['lateral_m_p95']:.2f} cm | {100 * s['longitudinal_m_p95']:.2f} cm | {s['yaw_deg_p95']:.2f} deg"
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
