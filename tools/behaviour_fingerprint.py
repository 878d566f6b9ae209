"""Behaviour fingerprint: the CI scenario subset and the four twin missions, outcomes and errors.

A refactor of the executive must not change what the robot does. This runs the same seeds
before and after and compares: same outcome, same events, same delivered count, final dock
errors within 2 mm / 0.2 deg.

    python tools/behaviour_fingerprint.py run --out before.json
    python tools/behaviour_fingerprint.py compare before.json after.json
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import tempfile
from pathlib import Path

MISSIONS = {
    # name: (start xy, seed, max sim s, faults, stop event) as in tests/e2e/test_mission.py
    "one_trolley": ((1.0, -1.0), 0, 200, "none", None),
    "dropout": ((-2.0, -1.0), 1, 120, "dropout", "held"),
    "nudge": ((-2.0, -1.0), 2, 150, "nudge", "held"),
    "person_in_path": ((-2.0, -1.0), 3, 150, "person", "held"),
}


def _mission_scene(start_xy, people=()):
    from trolleybot.settings import Pose2Config, TrolleyPlacement, load_scene

    base = load_scene("default")
    return dataclasses.replace(
        base, name="one_trolley", trolleys=(TrolleyPlacement(Pose2Config((4.0, -1.5), 0.0), "idle", "steel_blue"),), people=people, robot_start=Pose2Config(start_xy, 0.0), demo_route_m=()
    )


def _faults(kind: str):
    from trolleybot.sim.missions.mission import Dropout, Faults, Nudge, PersonInPath

    return {
        "none": Faults(),
        "dropout": Faults(dropouts=(Dropout(start_s=15.0, duration_s=1.0),)),
        "nudge": Faults(nudge=Nudge(after_s=1.5, dx_m=0.3, dy_m=0.5, dyaw_deg=25.0)),
        "person": Faults(person=PersonInPath(index=0, after_s=2.0, ahead_m=1.3, hold_s=5.0)),
    }[kind]


def _summary(report: dict) -> dict:
    errs = [t.get("dock_error") for t in report.get("trolleys", [])]
    return {
        "outcome": report.get("outcome", "done" if report.get("success") else "failed"),
        "delivered": report.get("delivered"),
        "events": [e["event"] for e in report.get("events", [])],
        "dock_errors": errs if errs else [report.get("dock_error")],
        "collisions": len(report.get("collisions", [])),
    }


def run(out: Path) -> None:
    from trolleybot.settings import load_scene
    from trolleybot.sim.missions.mission import run_mission
    from trolleybot.sim.suites.runner import run_suite
    from trolleybot.sim.suites.scenarios import expand, load_suite, suite_names

    result = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, (xy, seed, max_s, fault, stop) in MISSIONS.items():
            people = ()
            if fault == "person":
                base = load_scene("default")
                people = (dataclasses.replace(base.people[0], waypoints_m=((-6.0, 5.0),), speed_m_s=0.0),)
            report = run_mission(Path(tmp) / name, _mission_scene(xy, people), seed=seed, max_sim_s=max_s, faults=_faults(fault), progress=False, stop_event=stop, bag=False)
            result[f"mission/{name}"] = _summary(report)
            print(name, result[f"mission/{name}"]["outcome"], flush=True)
        picked = []
        for suite_name in suite_names():
            suite = load_suite(suite_name)
            picked += [s for s in expand(suite) if s.name in suite.ci]
        runs = run_suite(picked, Path(tmp) / "suite", workers=2, progress=False)
        for name, r in runs.items():
            result[f"scenario/{name}"] = _summary(r)
    out.write_text(json.dumps(result, indent=1))
    print(f"wrote {out}: {len(result)} runs")


def _close(a, b, mm: float = 2.0, deg: float = 0.2) -> bool:
    if a is None or b is None:
        return a == b
    return abs(a["lateral_m"] - b["lateral_m"]) * 1000 <= mm and abs(a["longitudinal_m"] - b["longitudinal_m"]) * 1000 <= mm and abs(a["yaw_deg"] - b["yaw_deg"]) <= deg


def compare(before: Path, after: Path) -> int:
    a, b = json.loads(before.read_text()), json.loads(after.read_text())
    bad = 0
    for name in sorted(set(a) | set(b)):
        x, y = a.get(name), b.get(name)
        if x is None or y is None:
            print(f"{name}: only in {'after' if x is None else 'before'}")
            bad += 1
            continue
        same = x["outcome"] == y["outcome"] and x["delivered"] == y["delivered"] and x["events"] == y["events"] and x["collisions"] == y["collisions"]
        close = len(x["dock_errors"]) == len(y["dock_errors"]) and all(_close(p, q) for p, q in zip(x["dock_errors"], y["dock_errors"], strict=True))
        print(f"{name}: {'same' if same and close else 'DIFFERENT'} ({x['outcome']}, {len(x['events'])} events, errors {x['dock_errors']} -> {y['dock_errors']})")
        bad += not (same and close)
    print(f"{len(set(a) | set(b)) - bad} of {len(set(a) | set(b))} runs unchanged")
    return 1 if bad else 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("--out", type=Path, required=True)
    c = sub.add_parser("compare")
    c.add_argument("before", type=Path)
    c.add_argument("after", type=Path)
    args = ap.parse_args(argv)
    if args.cmd == "run":
        run(args.out)
        return 0
    return compare(args.before, args.after)


if __name__ == "__main__":
    sys.exit(main())
