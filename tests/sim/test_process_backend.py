"""The process pool runs every task in a process started for it, so a scenario's outcome does not
depend on what ran before it (OMPL seeds its generator once per process)."""

from __future__ import annotations

import os

from trolleybot.sim.suites.backends import ProcessBackend


def test_every_task_runs_in_a_process_of_its_own_even_with_one_worker():
    backend = ProcessBackend(workers=1)
    pids = dict(backend.run(os.getpid, {f"task{k}": () for k in range(3)}))
    assert sorted(pids) == ["task0", "task1", "task2"]
    assert len(set(pids.values())) == 3 and os.getpid() not in pids.values()
