"""The motion controller the mission drives: one MPC, two kinds of reference, zero on failure.

``follow(trajectory)`` tracks a time-parameterised path (approach, transport); ``dock(pose)`` servos
onto a dock pose that the caller may update every cycle from perception. ``step`` returns the twist
to command now and never raises: on any exception it returns zero velocity and keeps the error in
``last_error``, so the control loop always has something safe to send.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from trolleybot.control.mpc import MpcConfig, UnicycleMpc, load_control
from trolleybot.planning.profile import Trajectory


@dataclass(frozen=True)
class Twist:
    """Body twist in base_link: forward speed (m/s), yaw rate (rad/s)."""

    v: float = 0.0
    omega: float = 0.0


ZERO = Twist()


class MotionController:
    """Path tracking and docking on one MPC (see ``mpc.py``)."""

    def __init__(self, cfg: MpcConfig | None = None) -> None:
        cfg = cfg or load_control().mpc
        self.mpc = UnicycleMpc(cfg)
        self.cfg = cfg
        self.mode: str = "idle"
        self._trajectory: Trajectory | None = None
        self._t0 = 0.0
        self._dock: tuple[float, float, float] | None = None
        self.last_error: str | None = None
        self.last_solve_s: float | None = None
        self.last_solver: str | None = None

    def follow(self, trajectory: Trajectory, t_now: float) -> None:
        """Track ``trajectory`` (map frame), its time origin at ``t_now`` (s)."""
        self._trajectory, self._t0, self.mode = trajectory, t_now, "track"
        self.mpc.reset()

    def dock(self, dock_pose: tuple[float, float, float]) -> None:
        """Servo onto ``dock_pose`` (x, y, yaw in the map); call again whenever the estimate improves."""
        if self.mode != "dock":
            self.mpc.reset()
        self._dock, self.mode = tuple(float(v) for v in dock_pose), "dock"

    def stop(self) -> None:
        self.mode = "idle"
        self._trajectory = self._dock = None

    def tracking_done(self, t_now: float) -> bool:
        return self.mode == "track" and self._trajectory is not None and t_now - self._t0 >= self._trajectory.duration_s

    def step(self, t_now: float, pose: tuple[float, float, float], twist: tuple[float, float]) -> Twist:
        """The twist to command now, from the robot's pose (map) and measured twist."""
        try:
            if self.mode == "idle":
                return ZERO
            state = np.array([*pose, *twist], np.float64)
            if self.mode == "track":
                ref = self._track_reference(t_now)
                weights = self.mpc.track_weights()
            else:
                ref = self.mpc.dock_reference(state, self._dock)
                weights = self.mpc.dock_weights()
            result = self.mpc.solve(state, ref, weights)
            self.last_solve_s = result.solve_time_s
            self.last_solver = result.solver
            self.last_error = None
            if not (np.isfinite(result.v) and np.isfinite(result.omega)):
                raise ValueError(f"MPC returned a non-finite twist ({result.v}, {result.omega})")
            return Twist(result.v, result.omega)
        except Exception as e:  # noqa: BLE001 - the control path: whatever failed, stand still
            self.last_error = f"{type(e).__name__}: {e}"
            self.mpc.reset()
            return ZERO

    def _track_reference(self, t_now: float) -> np.ndarray:
        tr = self._trajectory
        n = self.cfg.horizon
        ts = t_now - self._t0 + np.arange(n + 1) * self.cfg.dt_s
        ref = np.zeros((4, n + 1))
        ref[0] = np.interp(ts, tr.t, tr.poses[:, 0])
        ref[1] = np.interp(ts, tr.t, tr.poses[:, 1])
        ref[2] = np.interp(ts, tr.t, np.unwrap(tr.poses[:, 2]))
        ref[3] = np.interp(ts, tr.t, tr.v)
        return ref
