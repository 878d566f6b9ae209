"""Two ways to schedule a suite's scenarios: a local process pool (the default) or Ray.

Both run the same function, ``runner.run_scenario``, whose output (the result and the files of
the run) comes back to the caller, which writes it into the out folder as each task finishes:
neither backend needs a disk shared with its workers. A backend yields ``(key, output)`` as
tasks finish, ``output`` an exception when the task failed for a reason outside the scenario
(a worker process died); :meth:`cancel` drops what has not finished.

Each task runs in a process of its own, started for it: a scenario's outcome must not depend on
what its worker ran before (OMPL's random generator takes a seed once per process, so a reused
worker plans the next scenario from where the last one left the generator: a suite's run and a
rerun of one of its scenarios with ``--only`` went different ways). Starting a worker costs a few
seconds against a minute or two of scenario.

Ray (``pip install 'trolleybot[cluster]'``): ``address=None`` starts a local Ray with the given
CPUs; ``"auto"`` or ``"ray://HOST:PORT"`` joins a running cluster, whose nodes have trolleybot
installed (the package carries the configs and the shipped model; a ``--model`` of one's own
travels in Ray's object store). A task whose worker dies is retried once by Ray, then reported.
"""

from __future__ import annotations

import multiprocessing
import os
import threading
import time
from collections.abc import Callable, Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool


class BackendError(RuntimeError):
    """A backend cannot run: Ray missing, a cluster that cannot be reached, a pool that broke."""


def _exit_with_parent(parent_pid: int, poll_s: float = 1.0) -> None:
    """Worker initializer: end this worker once the suite's process is gone (killed by SIGTERM
    or SIGKILL, it cannot stop its pool, and an orphaned worker would run its scenario on)."""

    def watch() -> None:
        while os.getppid() == parent_pid:
            time.sleep(poll_s)
        os._exit(1)

    threading.Thread(target=watch, name="exit-with-parent", daemon=True).start()


class ProcessBackend:
    """Up to ``workers`` spawned processes at a time (PyBullet and onnxruntime do not survive a
    fork), each for one task."""

    name = "process"

    def __init__(self, workers: int) -> None:
        self.workers = max(1, workers)
        self._pool: ProcessPoolExecutor | None = None
        self._pending: dict = {}

    def run(self, fn: Callable, calls: dict[str, tuple]) -> Iterator[tuple[str, object]]:
        ctx = multiprocessing.get_context("spawn")
        self._pool = ProcessPoolExecutor(max_workers=max(1, min(self.workers, len(calls))), mp_context=ctx, initializer=_exit_with_parent, initargs=(os.getpid(),), max_tasks_per_child=1)
        try:
            self._pending = {self._pool.submit(fn, *args): key for key, args in calls.items()}
            while self._pending:
                finished, _ = wait(self._pending, return_when=FIRST_COMPLETED)
                for f in finished:
                    key = self._pending.pop(f)
                    try:
                        yield key, f.result()
                    except BrokenProcessPool as e:
                        running = sorted([key, *self._pending.values()])
                        raise BackendError(f"a worker process died (killed for memory?) while one of these ran: {running}") from e
        finally:
            self.cancel()

    def cancel(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None
        self._pending = {}


class RayBackend:
    """Each call a Ray task of ``cpus_per_task`` CPUs."""

    name = "ray"

    def __init__(self, address: str | None = None, cpus_per_task: float = 1.0, num_cpus: int | None = None) -> None:
        try:
            import ray
        except ImportError as e:
            raise BackendError(f"the Ray backend needs ray: pip install 'trolleybot[cluster]' ({e})") from e
        self.ray = ray
        self.cpus_per_task = cpus_per_task
        self._started = False
        if not ray.is_initialized():
            try:
                if address is None:
                    ray.init(num_cpus=num_cpus or os.cpu_count(), include_dashboard=False, logging_level="WARNING", log_to_driver=False)
                else:
                    ray.init(address=address, logging_level="WARNING", log_to_driver=False)
            except Exception as e:  # noqa: BLE001 - ray raises ConnectionError, RuntimeError, ValueError ...
                raise BackendError(f"cannot start or reach Ray at {address or 'a local instance'}: {type(e).__name__}: {e}") from e
            self._started = True
        self._pending: dict = {}

    def put(self, value):
        """``value`` in the object store (a model of one's own, sent once to every worker)."""
        return self.ray.put(value)

    def run(self, fn: Callable, calls: dict[str, tuple]) -> Iterator[tuple[str, object]]:
        ray = self.ray
        # max_retries: a task whose worker process died runs once more; the scenario's own
        # exceptions are results already (run_scenario catches them), so none is retried;
        # max_calls=1: a worker process per task (module docstring)
        task = ray.remote(num_cpus=self.cpus_per_task, max_retries=1, retry_exceptions=False, max_calls=1)(fn)
        self._pending = {task.remote(*args): key for key, args in calls.items()}
        try:
            while self._pending:
                done, _ = ray.wait(list(self._pending), num_returns=1)
                for ref in done:
                    key = self._pending.pop(ref)
                    try:
                        yield key, ray.get(ref)
                    except (ray.exceptions.WorkerCrashedError, ray.exceptions.RayTaskError, ray.exceptions.NodeDiedError, ray.exceptions.TaskCancelledError) as e:
                        yield key, e
        finally:
            self.cancel()

    def cancel(self) -> None:
        for ref in self._pending:
            self.ray.cancel(ref, force=True)
        self._pending = {}

    def close(self) -> None:
        if self._started:
            self.ray.shutdown()
            self._started = False
