"""A small process supervisor for the ROS 2 node graph (``trolleybot ros launch``).

There is no ``ros2 launch`` wheel, and the graph is simple: each node is its own process, started
from a command line. The supervisor prefixes and forwards each process's output, restarts a
process that exits while the graph runs (after a backoff that doubles up to a ceiling and resets
once the process has stayed up a while), and on Ctrl-C / SIGTERM (or :meth:`Supervisor.stop`)
sends SIGINT to every process, then SIGTERM, then SIGKILL, each after a grace period, so nothing
is left running.

Plain Python (no rclpy): it can supervise anything, and its tests run without ROS.
"""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TextIO


@dataclass(frozen=True)
class ProcessSpec:
    """One supervised process: a name for its log prefix and its command line."""

    name: str
    argv: tuple[str, ...]
    respawn: bool = True
    env: dict[str, str] = field(default_factory=dict)  # added to the supervisor's environment


@dataclass(frozen=True)
class SupervisorConfig:
    """Restart and shutdown timing (seconds)."""

    backoff_initial_s: float = 0.5
    backoff_max_s: float = 8.0
    stable_after_s: float = 10.0  # up this long: the next crash starts the backoff afresh
    stop_grace_s: float = 5.0  # after SIGINT, then after SIGTERM, before the next signal
    max_restarts: int = 20  # per process; beyond it the process stays down and is reported


@dataclass
class _Running:
    spec: ProcessSpec
    proc: subprocess.Popen | None = None
    started: float = 0.0
    restarts: int = 0
    backoff: float = 0.0
    next_start: float = 0.0
    gave_up: bool = False
    exits: list[int] = field(default_factory=list)


class Supervisor:
    """Starts, watches, restarts and stops a set of processes.

    Parameters
    ----------
    specs : the processes
    out : where the prefixed output goes (default: stdout)
    """

    def __init__(self, specs: list[ProcessSpec], cfg: SupervisorConfig = SupervisorConfig(), out: TextIO | None = None) -> None:  # noqa: B008
        names = [s.name for s in specs]
        if len(set(names)) != len(names):
            raise ValueError(f"process names must be unique, got {names}")
        self.cfg = cfg
        self.out = out or sys.stdout
        self._procs = {s.name: _Running(s, backoff=cfg.backoff_initial_s) for s in specs}
        self._stopping = threading.Event()
        self._lock = threading.Lock()

    # -- control ----------------------------------------------------------------------------

    def start(self) -> None:
        """Start every process now."""
        for r in self._procs.values():
            self._spawn(r)

    def poll(self) -> None:
        """Restart what has exited, when its backoff has passed (call this periodically)."""
        now = time.monotonic()
        for r in self._procs.values():
            if self._stopping.is_set() or r.gave_up:
                continue
            if r.proc is not None and r.proc.poll() is not None:
                code = r.proc.returncode
                r.exits.append(code)
                up = now - r.started
                if up >= self.cfg.stable_after_s:
                    r.backoff = self.cfg.backoff_initial_s
                if not r.spec.respawn or r.restarts >= self.cfg.max_restarts:
                    r.gave_up = True
                    self._say("launch", f"{r.spec.name} exited with {code} after {up:.1f} s; not restarted")
                else:
                    r.next_start = now + r.backoff
                    self._say("launch", f"{r.spec.name} exited with {code} after {up:.1f} s; restart in {r.backoff:.1f} s")
                    r.backoff = min(self.cfg.backoff_max_s, 2 * r.backoff)
                r.proc = None
            if r.proc is None and not r.gave_up and now >= r.next_start:
                r.restarts += 1
                self._spawn(r)

    def run(self, until: threading.Event | None = None, period_s: float = 0.1) -> None:
        """Start, then supervise until ``until`` is set, SIGINT or SIGTERM; always stops everything."""
        previous = {}
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                previous[sig] = signal.signal(sig, lambda *_: self._stopping.set())
        try:
            self.start()
            while not self._stopping.is_set() and not (until is not None and until.is_set()):
                self.poll()
                time.sleep(period_s)
        finally:
            self.stop()
            for sig, handler in previous.items():
                signal.signal(sig, handler)

    def stop(self) -> dict[str, int | None]:
        """SIGINT, then SIGTERM, then SIGKILL (each after the grace period); returns exit codes."""
        self._stopping.set()
        live = [r for r in self._procs.values() if r.proc is not None and r.proc.poll() is None]
        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
            for r in live:
                if r.proc.poll() is None:
                    _signal_group(r.proc, sig)
            deadline = time.monotonic() + self.cfg.stop_grace_s
            while time.monotonic() < deadline and any(r.proc.poll() is None for r in live):
                time.sleep(0.05)
            live = [r for r in live if r.proc.poll() is None]
            if not live:
                break
        codes = {}
        for name, r in self._procs.items():
            codes[name] = r.proc.wait() if r.proc is not None else None
        return codes

    # -- state ------------------------------------------------------------------------------

    def pid(self, name: str) -> int | None:
        r = self._procs[name]
        return r.proc.pid if r.proc is not None and r.proc.poll() is None else None

    def restarts(self, name: str) -> int:
        return self._procs[name].restarts

    def alive(self) -> dict[str, bool]:
        return {n: r.proc is not None and r.proc.poll() is None for n, r in self._procs.items()}

    # -- internals --------------------------------------------------------------------------

    def _spawn(self, r: _Running) -> None:
        env = {**os.environ, **r.spec.env, "PYTHONUNBUFFERED": "1"}
        r.proc = subprocess.Popen(list(r.spec.argv), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, bufsize=1, env=env, start_new_session=True)
        r.started = time.monotonic()
        self._say("launch", f"started {r.spec.name} (pid {r.proc.pid})")
        threading.Thread(target=self._forward, args=(r.spec.name, r.proc), daemon=True).start()

    def _forward(self, name: str, proc: subprocess.Popen) -> None:
        for line in proc.stdout:
            self._say(name, line.rstrip("\n"))

    def _say(self, name: str, line: str) -> None:
        with self._lock:
            print(f"[{name}] {line}", file=self.out, flush=True)


def _signal_group(proc: subprocess.Popen, sig: int) -> None:
    """Signal the process's whole session (its children too); it may be gone already."""
    with contextlib.suppress(ProcessLookupError):
        os.killpg(proc.pid, sig)


def node_graph(twin: bool, scene: str = "default", autostart: bool = False, model: str = "", params_file: str | None = None, live_port: int | None = None) -> list[ProcessSpec]:
    """The trolleybot node graph: odometry (wheels and gyro), perception and mission, the twin
    bridge with ``twin``, and with ``live_port`` the Foxglove live view serving the graph on that
    port.

    Every node reads ``params_file`` (``--ros-args --params-file``; default the shipped
    ``config/ros/params.yaml``), then ``scene``, ``autostart`` and ``model`` on top of it. Every
    process gets the shipped Fast DDS shared-memory profile (images cross processes in a few ms
    without loss) unless ``FASTRTPS_DEFAULT_PROFILES_FILE`` is set already.
    """
    from trolleybot.config import config_path

    params = str(params_file or config_path("ros/params.yaml"))
    if not Path(params).is_file():
        raise FileNotFoundError(f"ROS parameters file {params} does not exist")
    env = {}
    if "FASTRTPS_DEFAULT_PROFILES_FILE" not in os.environ:
        env["FASTRTPS_DEFAULT_PROFILES_FILE"] = str(config_path("ros/fastdds_shm.xml"))
    py = sys.executable

    def node(name: str, module: str, *overrides: str) -> ProcessSpec:
        args = [py, "-m", module, "--ros-args", "--params-file", params]
        for o in overrides:
            args += ["-p", o]
        return ProcessSpec(name, tuple(args), env=env)

    specs = []
    if twin:
        specs.append(node("twin_bridge", "trolleybot.sim.twin.node", f"scene:={scene}"))
    specs.append(node("odometry", "trolleybot.planning.odometry.node"))  # wheel/odom and imu -> odom
    specs.append(node("perception", "trolleybot.perception.node", *((f"model:={model}",) if model else ())))
    specs.append(node("mission", "trolleybot.behaviour.node", f"scene:={scene}", f"autostart:={'true' if autostart else 'false'}"))
    if live_port is not None:
        specs.append(node("live_view", "trolleybot.viewer.node", f"port:={int(live_port)}"))
    return specs
