"""ROS domain ids for the DDS tests: each test's graph on a domain of its own.

pytest runs on two workers (pytest-xdist), and a CI run may share the machine with another test
run, so a fixed id per test would let two graphs hear each other. Each worker of a run takes its
own block of the Linux-safe ids 1-100 (ids are ``1 + (offset + block + k) % 100``, ``k`` counting
up within the block), so the workers of one run never share an id; ``offset`` comes from the run
(pytest-xdist's run id, or the process id without it), so that two runs at once rarely do.
"""

from __future__ import annotations

import itertools
import os
import zlib

_IDS = 100  # domain ids 1..100: Fast DDS's ports stay below 65535 for these on Linux


def _block() -> tuple[int, int]:
    """(first slot, slots) of this worker's block."""
    workers = max(1, int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1")))
    worker = int(os.environ.get("PYTEST_XDIST_WORKER", "gw0").removeprefix("gw") or 0)
    size = _IDS // workers
    return worker * size, size


_OFFSET = zlib.crc32(os.environ.get("PYTEST_XDIST_TESTRUNUID", str(os.getpid())).encode()) % _IDS
_COUNTER = itertools.count()


def next_domain() -> int:
    """A domain id no other test of this run is using now (the block wraps after ``size`` tests,
    long after the test that had the id has ended)."""
    first, size = _block()
    return 1 + (_OFFSET + first + next(_COUNTER) % size) % _IDS
