"""The Ray backend runs the process pool's scenario function: the same seeds give the same
outcomes and final errors, and a Ray worker killed mid-scenario loses no finished result (its
scenario is run again by Ray, or reported failed with the reason)."""

from __future__ import annotations

import os
import signal
import threading
import time
from pathlib import Path

import pytest

pytest.importorskip("ray", reason="the cluster extra: pip install 'trolleybot[cluster]'")

from trolleybot.sim.suites.backends import BackendError, RayBackend  # noqa: E402
from trolleybot.sim.suites.runner import RESULT, run_suite  # noqa: E402
from trolleybot.sim.suites.scenarios import expand, load_suite  # noqa: E402

pytestmark = [pytest.mark.sim, pytest.mark.slow]

# the shortest dock of the paper's grid: 3 m straight ahead, the trolley square (one scenario
# keeps the test's cost at three missions: the pool's, Ray's killed one and its retry)
NAMES = ("dir000_d03.0_yaw000",)


def _scenarios():
    return [s for s in expand(load_suite("paper_grid")) if s.name in NAMES]


def _ray_workers() -> list[int]:
    """PIDs of Ray worker processes running a scenario now."""
    pids = []
    for p in Path("/proc").iterdir():
        if p.name.isdigit():
            try:
                if (p / "cmdline").read_bytes().startswith(b"ray::run_scenario"):
                    pids.append(int(p.name))
            except OSError:
                continue
    return pids


def test_ray_gives_the_process_pools_outcomes_and_a_killed_worker_loses_nothing(tmp_path):
    scenarios = _scenarios()
    assert [s.name for s in scenarios] == list(NAMES)
    pool = run_suite(scenarios, tmp_path / "pool", workers=2, progress=False)
    killed: list[int] = []

    def kill_one() -> None:  # mid-scenario: a worker that has run for a while
        t0 = time.monotonic()
        while time.monotonic() - t0 < 300 and not killed:
            pids = _ray_workers()
            if pids and time.monotonic() - t0 > 20:
                os.kill(pids[0], signal.SIGKILL)
                killed.append(pids[0])
            time.sleep(0.5)

    killer = threading.Thread(target=kill_one, daemon=True)
    killer.start()
    ray = run_suite(scenarios, tmp_path / "ray", workers=2, progress=False, backend="ray")
    killer.join(timeout=1)
    assert killed, "no Ray worker was seen running a scenario"
    for name in NAMES:
        assert (tmp_path / "ray" / "runs" / name / RESULT).is_file()
        a, b = pool[name], ray[name]
        assert not b["reason"].startswith("error: worker lost"), "Ray did not retry the killed scenario"
        assert (a["success"], a["reason"], a["trolley"]) == (b["success"], b["reason"], b["trolley"]), name
        if a["dock_error"] is not None:
            ea, eb = a["dock_error"], b["dock_error"]
            assert abs(ea["lateral_m"] - eb["lateral_m"]) <= 0.002 and abs(ea["longitudinal_m"] - eb["longitudinal_m"]) <= 0.002, name
            assert abs(ea["yaw_deg"] - eb["yaw_deg"]) <= 0.2, name


def test_no_cluster_to_join_is_a_backend_error(monkeypatch):
    monkeypatch.delenv("RAY_ADDRESS", raising=False)
    with pytest.raises(BackendError, match="cannot start or reach Ray at auto"):
        RayBackend(address="auto")  # no `ray start` ran here


def _sleep_then_mark(seconds: float, mark: str) -> int:
    """A stand-in task: records its worker's pid, sleeps, then leaves a mark."""
    Path(mark + ".pid").write_text(str(os.getpid()))
    time.sleep(seconds)
    Path(mark).write_text("done")
    return os.getpid()


def test_closing_the_task_stream_cancels_what_has_not_finished(tmp_path):
    """What Ctrl-C does to a sweep on Ray: the finished result is in hand, the rest is cancelled
    (its worker stopped, its task never finishing), nothing left running."""
    import sys

    from ray import cloudpickle

    cloudpickle.register_pickle_by_value(sys.modules[__name__])  # the workers cannot import a test module
    backend = RayBackend(cpus_per_task=1, num_cpus=2)
    try:
        fast, slow = str(tmp_path / "fast"), str(tmp_path / "slow")
        stream = backend.run(_sleep_then_mark, {"fast": (0.5, fast), "slow": (60.0, slow)})
        key, output = next(stream)
        assert key == "fast" and isinstance(output, int)
        t0 = time.monotonic()
        while not Path(slow + ".pid").exists() and time.monotonic() - t0 < 30:
            time.sleep(0.1)
        pid = int(Path(slow + ".pid").read_text())
        stream.close()  # what a KeyboardInterrupt in the caller's loop does (runner.run_suite's finally)
        t0 = time.monotonic()
        while Path(f"/proc/{pid}").exists() and time.monotonic() - t0 < 20:
            time.sleep(0.2)
        assert not Path(f"/proc/{pid}").exists(), "the cancelled task's worker is still running"
        assert not Path(slow).exists()
    finally:
        backend.close()


def test_every_ray_task_runs_in_a_worker_process_of_its_own(tmp_path):
    """One CPU, two tasks one after the other: Ray would reuse its worker; max_calls=1 starts one
    per task (a scenario's outcome must not depend on the one before it)."""
    import sys

    from ray import cloudpickle

    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    backend = RayBackend(cpus_per_task=1, num_cpus=1)
    try:
        pids = dict(backend.run(_sleep_then_mark, {"a": (0.1, str(tmp_path / "a")), "b": (0.1, str(tmp_path / "b"))}))
    finally:
        backend.close()
    assert sorted(pids) == ["a", "b"] and pids["a"] != pids["b"]


def test_an_interrupted_suite_keeps_the_results_that_finished(tmp_path, monkeypatch):
    """run_suite stores each result as it arrives: a Ctrl-C after the first leaves it on disk."""
    from trolleybot.sim.suites import backends

    scenarios = _scenarios()

    def one_then_interrupt(self, fn, calls):
        name = next(iter(calls))
        yield name, {"result": {**failed_or_ok(scenarios, name)}, "files": {"mission.json": b"{}"}}
        raise KeyboardInterrupt

    monkeypatch.setattr(backends.ProcessBackend, "run", one_then_interrupt)
    with pytest.raises(KeyboardInterrupt):
        run_suite(scenarios, tmp_path, workers=1, progress=False)
    done = sorted(p.parent.name for p in (tmp_path / "runs").glob(f"*/{RESULT}"))
    assert done == [scenarios[0].name] and (tmp_path / "runs" / scenarios[0].name / "mission.json").is_file()


def failed_or_ok(scenarios, name: str) -> dict:
    from trolleybot.sim.suites.runner import failed_result

    return failed_result(next(s for s in scenarios if s.name == name), "stand-in result of the test")
