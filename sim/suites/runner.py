"""`trolleybot scenarios run`: each scenario of a suite in its own worker process, resumable.

A scenario runs the mission loop (``run_mission``) from the first scan until the grasp holds,
then stops. Its result, ``runs/<name>/result.json`` in the output folder, is written when the
run ends, so a suite interrupted anywhere resumes with the scenarios that have none; the report
(``suite_report.py``) is rebuilt from all results at the end.
"""

from __future__ import annotations

import dataclasses
import functools
import json
import os
import shutil
import socket
import sys
import tempfile
import time
import traceback
from pathlib import Path

from tqdm import tqdm

from trolleybot.report import atomic_path, write_json
from trolleybot.sim.suites.provenance import Provenance, WorkerMismatch, check_resume, code_digests, config_digest, current, scenario_hash
from trolleybot.sim.suites.scenarios import Scenario
from trolleybot.sim.twin.realism import MISSION_REALISM

RESULT = "result.json"


def _reason(report: dict) -> str:
    """Why a run did not end with a held trolley and no collision, in words."""
    if report["collisions"]:
        c = report["collisions"][0]
        article = "an" if c["kind"][0] in "aeiou" else "a"
        parts = ", our {} on its {}".format(*c["links"]) if c.get("links") else ""  # results before the link pair have none
        return f"collision with {article} {c['kind']}: at t={c['t']:.1f} s{parts}"
    docked = [t for t in report.get("trolleys", []) if t["dock_error"] is not None]
    if report["outcome"] == "stopped" and docked and docked[-1].get("held") is not True:
        return f"the gripper holds another trolley than the one docked to (trolley {docked[-1]['index']})"
    gave_up = next((ev for ev in reversed(report["events"]) if "given up" in ev["detail"]), None)
    why = f"trolley given up after {gave_up['event']}: {gave_up['detail'].split('given up: ', 1)[-1]}" if gave_up else ""
    if report.get("abort_reason"):
        # a time limit after a give-up (the trolley taken again, as the only one left) is that give-up's story
        return f"{report['abort_reason']}; before it, {why}" if why else report["abort_reason"]
    if why:
        return why
    if not any(ev["event"] == "trolley_found" for ev in report["events"]):
        return "no trolley found"
    return f"ended in {report['outcome']} without a grasp"


def _identity(sc: Scenario) -> dict:
    """What names a scenario's result: suite, name, seed, grid place, the scenario it repeats."""
    return {"suite": sc.suite, "name": sc.name, "seed": sc.seed, "grid": list(sc.grid) if sc.grid is not None else None, "repeat_of": sc.repeat_of}


def result_from_report(sc: Scenario, report: dict) -> dict:
    """The per-scenario result kept for the suite report."""
    held = report["outcome"] == "stopped"
    docked = [t for t in report["trolleys"] if t["dock_error"] is not None]
    dock = docked[-1] if docked else None
    # the robot's own "held" is not enough: the gripper must hold the trolley it docked to
    success = held and not report["collisions"] and dock is not None and dock.get("held") is True
    return {
        **_identity(sc),
        "success": success,
        "reason": "" if success else _reason(report),
        "trolley": dock["index"] if dock else None,
        "dock_error": dock["dock_error"] if dock else None,
        "dock_attempts": dock["dock_attempts"] if dock else 0,
        "time_to_dock_s": dock["time_to_dock_s"] if dock else None,
        "collisions": report["collisions"],
        "sim_time_s": report["sim_time_s"],
        "wall_time_s": report["wall_time_s"],
        "frame_ms_median": report["perception"]["frame_ms_median"],
        "executive_step_ms_p95": report.get("executive", {}).get("step_ms_p95"),
        "executive_step_ms_max": report.get("executive", {}).get("step_ms_max"),
    }


def run_scenario(sc: Scenario, model: Path | dict[str, bytes] | None = None, threads: int = 1, provenance: dict | None = None, realism: str = MISSION_REALISM) -> dict:
    """Run one scenario in a folder of its own and return ``{"result": ..., "files": {path: bytes}}``:
    its result, with ``provenance`` (what made it) and the scenario's own hash, and every file
    of the run (mission report, trajectory, snapshots), for the caller to store (:func:`store`).
    An exception becomes a failed result with the error as its reason.

    ``model``: an ONNX path, or ``{file name: bytes}`` of the model and its card (what a Ray
    worker on another machine gets through the object store); None: the shipped model.
    The worker function of both backends (``backends.py``). A worker whose code or configs are
    not those ``provenance`` names (a cluster node with another checkout, a file edited since the
    command started) runs nothing and returns ``{"mismatch": why}`` instead."""
    from trolleybot.sim.missions.mission import run_mission  # in the worker: keeps the parent light

    if provenance is not None:
        # code as this process imported it; configs as they are now: a mission reads them anew
        # for each scenario, so an edit since the command started would otherwise run unnoticed
        mine = {"code_sha256": _loaded_code_digest(), "config_sha256": config_digest()}
        differs = [{"code_sha256": "code", "config_sha256": "configs"}[key] for key, digest in mine.items() if provenance.get(key) != digest]
        if differs:
            digests = "; ".join(f"{key} {mine[key][:12]} here, {str(provenance.get(key))[:12]} in the command" for key in mine)
            return {"mismatch": f"a worker on {socket.gethostname()} runs other trolleybot {' and '.join(differs)} than the command ({digests})"}
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="trolleybot-scenario-") as tmp:
        out = Path(tmp) / "run"
        out.mkdir()
        if isinstance(model, dict):
            for name, data in model.items():
                (Path(tmp) / name).write_bytes(data)
            model = Path(tmp) / next(n for n in model if n.endswith(".onnx"))
        try:
            report = run_mission(
                out, scene=sc.scene, seed=sc.seed, model=model, max_sim_s=sc.max_sim_s, faults=sc.faults, progress=False, stop_event="held", bag=False, threads=threads, realism=realism
            )
            result = result_from_report(sc, report)
        except Exception as e:  # noqa: BLE001 - one broken scenario must not end the suite
            (out / "error.txt").write_text(traceback.format_exc())
            result = failed_result(sc, f"error: {type(e).__name__}: {e}", time.perf_counter() - t0)
        files = {str(p.relative_to(out)): p.read_bytes() for p in sorted(out.rglob("*")) if p.is_file()}
    result["provenance"], result["scenario_sha256"] = provenance, scenario_hash(sc)
    return {"result": result, "files": files}


@functools.cache
def _loaded_code_digest() -> str:
    """This process's code digest, taken once: what it loaded, not what a later edit left on
    disk (a long-lived worker runs the code it imported; its configs are checked as they are on
    disk, per scenario)."""
    return code_digests()[0]


def failed_result(sc: Scenario, reason: str, wall_s: float = 0.0) -> dict:
    """The result of a scenario that did not run to its end (an error, a lost worker)."""
    return {
        **_identity(sc),
        "success": False,
        "reason": reason,
        "trolley": None,
        "dock_error": None,
        "dock_attempts": 0,
        "time_to_dock_s": None,
        "collisions": [],
        "sim_time_s": None,
        "wall_time_s": wall_s,
        "frame_ms_median": None,
    }


def store(out: Path, output: dict) -> dict:
    """Write a :func:`run_scenario` output into ``out`` (the scenario's folder); the result
    last, since its presence marks the scenario done. Returns the result."""
    out.mkdir(parents=True, exist_ok=True)
    for rel, data in output["files"].items():
        path = out / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        with atomic_path(path) as tmp:
            tmp.write_bytes(data)
    write_json(out / RESULT, output["result"])
    return output["result"]


RESULT_FIELDS = {  # what the report reads of a result, and its type
    "name": str,
    "success": bool,
    "reason": str,
    "dock_error": (dict, type(None)),
    "dock_attempts": int,
    "time_to_dock_s": (int, float, type(None)),
    "collisions": list,
    "sim_time_s": (int, float, type(None)),
    "wall_time_s": (int, float),
}
ERROR_FIELDS = ("lateral_m", "longitudinal_m", "yaw_deg")


def result_problem(result, name: str) -> str:
    """Why ``result`` (read from disk) is not a result of scenario ``name``, or "" when it is."""
    if not isinstance(result, dict):
        return f"not a JSON object but a {type(result).__name__}"
    for key, kind in RESULT_FIELDS.items():
        if key not in result:
            return f"no '{key}'"
        if not isinstance(result[key], kind) or (kind is int and isinstance(result[key], bool)):
            return f"'{key}' is {result[key]!r}"
    if result["name"] != name:
        return f"it is the result of '{result['name']}'"
    e = result["dock_error"]
    if e is not None and not all(isinstance(e.get(k), (int, float)) and not isinstance(e.get(k), bool) for k in ERROR_FIELDS):
        return f"'dock_error' lacks {', '.join(ERROR_FIELDS)}"
    return ""


def load_results(out: Path, scenarios: list[Scenario], now: Provenance | None = None) -> dict[str, dict]:
    """Results already in ``out/runs`` for these scenarios, by name. Unreadable ones, and ones
    that are not a result (fields missing or of another type), are redone with a warning.

    With ``now``, a result made by other code, configs, model or scenario definition raises
    ``ProvenanceMismatch``: a resume must not mix them into one report."""
    done = {}
    for sc in scenarios:
        p = out / "runs" / sc.name / RESULT
        if p.is_file():
            try:
                result = json.loads(p.read_text())
            except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
                print(f"warning: {p} is not readable JSON ({type(e).__name__}): the scenario runs again", file=sys.stderr)
                continue
            why = result_problem(result, sc.name)
            if why:
                print(f"warning: {p} is not a result ({why}): the scenario runs again", file=sys.stderr)
                continue
            if now is not None:
                check_resume(p, result, now, scenario_hash(sc))
            done[sc.name] = result
    return done


def run_suite(
    scenarios: list[Scenario],
    out: Path,
    workers: int = 2,
    model: Path | None = None,
    fresh: bool = False,
    progress: bool = True,
    realism: str = MISSION_REALISM,
    backend: str = "process",
    address: str | None = None,
    cpus_per_scenario: float | None = None,
) -> dict[str, dict]:
    """Run every scenario that has no result in ``out`` yet, ``workers`` at a time, on
    ``backend`` (``"process"``: a local pool of spawned processes; ``"ray"``: Ray tasks, a local
    Ray of ``workers`` CPUs or the cluster at ``address``, see ``backends.py``).

    Each scenario gets ``cpus_per_scenario`` onnxruntime threads (default ``cpu_count // workers``).
    Results are written as each scenario finishes; on Ctrl-C the outstanding ones are cancelled
    and the finished ones kept. Returns all results by name, in the scenarios' order. Results on
    disk from other code, configs or model raise ``ProvenanceMismatch`` unless ``fresh``.
    """
    from trolleybot.sim.suites.backends import BackendError, ProcessBackend, RayBackend

    out = Path(out)
    if fresh and (out / "runs").exists():
        shutil.rmtree(out / "runs")
    now = current(model, realism)
    results = load_results(out, scenarios, now)
    todo = {sc.name: sc for sc in scenarios if sc.name not in results}
    cpus = cpus_per_scenario or max(1, (os.cpu_count() or 1) // max(1, workers))
    threads = max(1, int(cpus))
    bar = tqdm(total=len(scenarios), initial=len(results), desc=scenarios[0].suite if scenarios else "scenarios", unit="run", disable=not progress)
    if todo:
        if backend == "process":
            runner, model_arg = ProcessBackend(workers), model
        elif backend == "ray":
            runner = RayBackend(address, cpus, num_cpus=None if address else max(1, workers) * int(cpus))
            model_arg = runner.put(_model_files(model)) if model is not None else None
        else:
            raise ValueError(f"backend must be 'process' or 'ray', got {backend!r}")
        calls = {name: (sc, model_arg, threads, now.as_dict(), realism) for name, sc in todo.items()}
        finished = runner.run(run_scenario, calls)
        try:
            for name, output in finished:
                sc = todo[name]
                if isinstance(output, dict) and "mismatch" in output:
                    raise WorkerMismatch(f"{output['mismatch']}: install the command's checkout on every worker; the {len(results)} results so far are kept in {out / 'runs'}")
                if isinstance(output, BaseException):  # the task failed outside the scenario (run_scenario catches its own)
                    what = "worker lost" if type(output).__name__ in ("WorkerCrashedError", "NodeDiedError") else "task failed"
                    first = (str(output).splitlines() or [""])[0][:200]
                    output = {"result": failed_result(sc, f"error: {what}: {type(output).__name__}: {first}"), "files": {}}
                    output["result"]["provenance"], output["result"]["scenario_sha256"] = now.as_dict(), scenario_hash(sc)
                results[name] = store(out / "runs" / name, output)
                ok = sum(r["success"] for r in results.values())
                bar.set_postfix_str(f"{ok}/{len(results)} ok")
                bar.update(1)
        except BackendError as e:
            raise BackendError(f"{e}; the {len(results)} results so far are kept in {out / 'runs'}: run again to resume") from e
        finally:  # Ctrl-C included: the outstanding tasks are cancelled, the finished kept
            finished.close()
            if backend == "ray":
                runner.close()
    bar.close()
    return {sc.name: results[sc.name] for sc in scenarios}


def _model_files(model: Path) -> dict[str, bytes]:
    """The model and its card, by file name, for workers that cannot read this disk."""
    model = Path(model)
    files = {model.name: model.read_bytes()}
    card = model.with_suffix(".md")
    if card.is_file():
        files[card.name] = card.read_bytes()
    return files


REPEAT_SEED_STEP = 1000  # repeat k runs with seed + k * 1000: far from the suites' own seeds


def repeated(scenarios: list[Scenario], repeats: int) -> list[Scenario]:
    """Each scenario ``repeats`` times with other seeds: the first as it is, then
    ``<name>_r<k>`` with seed ``seed + k * REPEAT_SEED_STEP`` (the walkers, noise and sampling
    differ; the scene does not), each naming the one it repeats."""
    if repeats < 1:
        raise ValueError(f"--repeats must be 1 or more, got {repeats}")
    out = []
    for sc in scenarios:
        out.append(sc)
        out += [dataclasses.replace(sc, name=f"{sc.name}_r{k}", seed=sc.seed + k * REPEAT_SEED_STEP, repeat_of=sc.name) for k in range(1, repeats)]
    return out


def select(scenarios: list[Scenario], only: list[str] | None = None, ci: tuple[str, ...] | None = None, limit: int | None = None) -> list[Scenario]:
    """The scenarios to run: those named in ``only`` or ``ci`` (when given), then the first ``limit``."""
    picked = scenarios
    if only:
        unknown = sorted(set(only) - {s.name for s in scenarios})
        if unknown:
            raise ValueError(f"no such scenarios in the suite: {unknown}")
        picked = [s for s in picked if s.name in only]
    if ci is not None:
        picked = [s for s in picked if s.name in ci]
    return picked[:limit] if limit is not None else picked


def run_suite_file(
    name_or_path: str | Path,
    out: Path | None = None,
    workers: int = 2,
    model: Path | None = None,
    only: list[str] | None = None,
    ci: bool = False,
    limit: int | None = None,
    fresh: bool = False,
    progress: bool = True,
    repeats: int = 1,
    realism: str = MISSION_REALISM,
    backend: str = "process",
    address: str | None = None,
    cpus_per_scenario: float | None = None,
    grid_yaws: int | None = None,
) -> dict:
    """Load a suite, run the selected scenarios (resuming), write the report into ``out``.

    The report covers the selected scenarios; bars are checked only on a full run (a subset's
    figures say little about the suite). ``grid_yaws`` runs a grid suite stratified: that many
    of its trolley yaws at each direction and distance (``GridConfig.yaws_per_cell``), all
    directions, distances and yaws still present; the bars are checked on it, and the report's
    note says it was stratified.
    """
    from trolleybot.sim.suites.report import write_report
    from trolleybot.sim.suites.scenarios import expand, load_suite

    suite = load_suite(name_or_path)
    if grid_yaws is not None:
        if suite.grid is None:
            raise ValueError(f"suite '{suite.name}' has no grid to stratify (--grid-yaws)")
        suite = dataclasses.replace(suite, grid=dataclasses.replace(suite.grid, yaws_per_cell=grid_yaws))
    scenarios = expand(suite)
    picked = select(scenarios, only, suite.ci if ci else None, limit)
    if not picked:
        raise ValueError(f"suite '{suite.name}': nothing selected to run")
    picked = repeated(picked, repeats)
    out = Path(out) if out is not None else Path("out/scenarios") / suite.name
    t0 = time.perf_counter()
    results = run_suite(picked, out, workers, model, fresh, progress, realism, backend, address, cpus_per_scenario)
    full = len(picked) == len(scenarios) * repeats
    where = f"{workers} workers" if backend == "process" else f"Ray at {address}" if address else f"a local Ray of {workers} workers"
    part = f" (stratified: {grid_yaws} of {len(suite.grid.trolley_yaws_deg)} trolley yaws at each direction and distance)" if grid_yaws is not None else ""
    note = f"This run: {len(picked) // repeats} of {len(scenarios)} scenarios{part} x {repeats} seeds, {where}, {time.perf_counter() - t0:.0f} s wall."
    return write_report(out, suite.name, suite.description, list(results.values()), suite.bars.as_dict() if full else None, note)
