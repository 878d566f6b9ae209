"""The node-graph supervisor: output forwarding, respawn with backoff, clean shutdown."""

from __future__ import annotations

import io
import os
import sys
import threading
import time

import pytest

from trolleybot.launch import ProcessSpec, Supervisor, SupervisorConfig

PY = sys.executable
FAST = SupervisorConfig(backoff_initial_s=0.2, backoff_max_s=0.8, stable_after_s=30.0, stop_grace_s=0.5, max_restarts=3)


def _gone(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    return False


def _wait(cond, timeout_s: float = 10.0) -> bool:
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout_s:
        if cond():
            return True
        time.sleep(0.05)
    return False


def test_output_is_forwarded_with_the_process_name():
    out = io.StringIO()
    sup = Supervisor([ProcessSpec("talker", (PY, "-c", "print('hello'); import time; time.sleep(30)"))], FAST, out)
    sup.start()
    assert _wait(lambda: "[talker] hello" in out.getvalue())
    sup.stop()
    assert "[launch] started talker" in out.getvalue()


def test_a_crashed_process_is_restarted_with_a_growing_backoff_then_given_up():
    out = io.StringIO()
    sup = Supervisor([ProcessSpec("crasher", (PY, "-c", "import sys; sys.exit(3)"))], FAST, out)
    sup.start()
    assert _wait(lambda: (sup.poll() or True) and "not restarted" in out.getvalue(), 15.0)
    log = out.getvalue()
    assert sup.restarts("crasher") == FAST.max_restarts
    assert "restart in 0.2 s" in log and "restart in 0.4 s" in log and "restart in 0.8 s" in log
    assert "exited with 3" in log
    sup.stop()


def test_a_killed_process_is_respawned_and_the_others_stay_up():
    sup = Supervisor([ProcessSpec("a", (PY, "-c", "import time; time.sleep(60)")), ProcessSpec("b", (PY, "-c", "import time; time.sleep(60)"))], FAST, io.StringIO())
    sup.start()
    first, other = sup.pid("a"), sup.pid("b")
    os.kill(first, 9)
    assert _wait(lambda: (sup.poll() or True) and sup.pid("a") not in (None, first))
    assert sup.pid("b") == other and sup.restarts("a") == 1 and sup.restarts("b") == 0
    sup.stop()


@pytest.mark.parametrize("ignores", ["SIGINT", "SIGINT, signal.SIGTERM"])
def test_stop_escalates_until_every_process_is_gone(ignores):
    code = f"import signal, time\nfor s in (signal.{ignores},): signal.signal(s, signal.SIG_IGN)\nprint('ready', flush=True)\ntime.sleep(60)"
    out = io.StringIO()
    # the polite stub, like a node (rclpy installs its own handlers), takes SIGINT even when the
    # test runs in a background job that inherited it ignored; stop only once it has (under load the
    # SIGINT came before the handler, was ignored, and SIGTERM ended it)
    polite = "import signal, time\nsignal.signal(signal.SIGINT, signal.default_int_handler)\nprint('ready', flush=True)\ntime.sleep(60)"
    sup = Supervisor([ProcessSpec("stubborn", (PY, "-c", code)), ProcessSpec("polite", (PY, "-c", polite))], FAST, out)
    sup.start()
    assert _wait(lambda: "[stubborn] ready" in out.getvalue() and "[polite] ready" in out.getvalue())
    pids = [sup.pid("stubborn"), sup.pid("polite")]
    t0 = time.monotonic()
    codes = sup.stop()
    assert all(_gone(p) for p in pids)
    assert codes["polite"] not in (-15, -9)  # SIGINT was enough (Python may exit -2 or 1 on it)
    assert codes["stubborn"] == (-15 if ignores == "SIGINT" else -9)
    assert time.monotonic() - t0 < 4 * FAST.stop_grace_s


def test_run_returns_when_told_and_leaves_nothing_running():
    sup = Supervisor([ProcessSpec("sleeper", (PY, "-c", "import time; time.sleep(60)"))], FAST, io.StringIO())
    done = threading.Event()
    th = threading.Thread(target=sup.run, kwargs={"until": done})
    th.start()
    assert _wait(lambda: sup.pid("sleeper") is not None)
    pid = sup.pid("sleeper")
    done.set()
    th.join(10)
    assert not th.is_alive() and _gone(pid)


def test_names_must_be_unique():
    with pytest.raises(ValueError, match="unique"):
        Supervisor([ProcessSpec("x", (PY,)), ProcessSpec("x", (PY,))])
