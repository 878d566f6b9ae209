"""Manipulator moves (lift, reach, gripper) as synchronised jerk-limited Ruckig profiles.

A move goes from the measured joint positions at rest to target positions at rest; all three joints
arrive together (Ruckig's time synchronisation), within the speed, acceleration and jerk limits of
``config/robot.yaml``. ``at(t)`` gives the position targets to send at time ``t`` into the move.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from trolleybot.settings import ManipulatorConfig


class ManipulatorError(ValueError):
    """A target outside the joint ranges, or a non-finite one."""


@dataclass(frozen=True)
class JointMove:
    """One synchronised move; positions are (lift, reach, gripper) in metres."""

    start: tuple[float, float, float]
    target: tuple[float, float, float]
    duration_s: float
    _trajectory: object

    def at(self, t: float) -> tuple[float, float, float]:
        """Position targets ``t`` s into the move (held at the target after the end)."""
        if t >= self.duration_s:
            return self.target
        pos, _, _ = self._trajectory.at_time(max(0.0, float(t)))
        return (float(pos[0]), float(pos[1]), float(pos[2]))


def plan_move(start: tuple[float, float, float], target: tuple[float, float, float], cfg: ManipulatorConfig, reach_speed_m_s: float | None = None) -> JointMove:
    """A rest-to-rest move from ``start`` to ``target`` (lift, reach, gripper in m); the reach
    no faster than ``reach_speed_m_s`` when given (m/s; never above the configured speed)."""
    from ruckig import InputParameter, Result, Ruckig, Trajectory

    if not all(math.isfinite(v) for v in (*start, *target)):
        raise ManipulatorError(f"joint positions must be finite, got start {start}, target {target}")
    lo = (cfg.lift_range_m[0], cfg.reach_range_m[0], 0.0)
    hi = (cfg.lift_range_m[1], cfg.reach_range_m[1], cfg.gripper_open_m)
    for name, v, a, b in zip(("lift", "reach", "gripper"), target, lo, hi, strict=True):
        if not a - 1e-9 <= v <= b + 1e-9:
            raise ManipulatorError(f"{name} target {v:.3f} m outside [{a:.3f}, {b:.3f}] m")
    otg = Ruckig(3)
    inp = InputParameter(3)
    inp.current_position = list(start)
    inp.current_velocity = [0.0, 0.0, 0.0]
    inp.current_acceleration = [0.0, 0.0, 0.0]
    inp.target_position = list(target)
    inp.target_velocity = [0.0, 0.0, 0.0]
    inp.target_acceleration = [0.0, 0.0, 0.0]
    reach_speed = cfg.reach_speed_m_s if reach_speed_m_s is None else min(cfg.reach_speed_m_s, reach_speed_m_s)
    if not (math.isfinite(reach_speed) and reach_speed > 0):
        raise ManipulatorError(f"reach speed must be finite and > 0, got {reach_speed_m_s!r} m/s")
    inp.max_velocity = [cfg.lift_speed_m_s, reach_speed, cfg.gripper_speed_m_s]
    inp.max_acceleration = [cfg.accel_max_m_s2] * 3
    inp.max_jerk = [cfg.jerk_max_m_s3] * 3
    traj = Trajectory(3)
    result = otg.calculate(inp, traj)
    if result not in (Result.Working, Result.Finished):
        raise ManipulatorError(f"ruckig could not plan the move {start} -> {target}: {result}")
    return JointMove(tuple(float(v) for v in start), tuple(float(v) for v in target), float(traj.duration), traj)


def sample(move: JointMove, dt: float) -> np.ndarray:
    """The move's positions every ``dt`` s, ``(N, 3)``, ending at the target."""
    ts = np.append(np.arange(0.0, move.duration_s, dt), move.duration_s)
    return np.array([move.at(t) for t in ts])
