"""Time-parameterising a path: jerk-limited (Ruckig) profiles, curvature-limited speed on curves.

A planned path may reverse (Reeds-Shepp cusps); it is split where the direction of travel flips and
each piece gets a rest-to-rest profile along its arc length. Pure turns in place (SE(2) vertices)
get an angular profile of their own. The result is the reference the MPC tracks: poses and body
velocities at the control period.

A piece with curves must keep ``v * curvature <= omega_max`` where it bends. One speed cap for the
whole piece (the tightest curve's) made a Reeds-Shepp path of 0.25 m arcs crawl at 0.15-0.2 m/s
along its straights too, and a 6 m transport took 46 s. A curved piece therefore gets the
time-optimal speed under the pointwise cap and the acceleration limit (a forward and a backward
pass over the arc length); straight pieces and turns in place keep Ruckig's jerk-limited profile.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from trolleybot.config import quantity


@dataclass(frozen=True)
class ProfileLimits:
    """Kinematic limits for the reference (SI units)."""

    v_max_m_s: float = quantity("m/s", gt=0)
    a_max_m_s2: float = quantity("m/s^2", gt=0)
    j_max_m_s3: float = quantity("m/s^3", gt=0)
    omega_max_rad_s: float = quantity("rad/s", gt=0)
    alpha_max_rad_s2: float = quantity("rad/s^2", gt=0)
    jerk_angular_rad_s3: float = quantity("rad/s^3", gt=0)
    v_reverse_max_m_s: float = quantity("m/s", gt=0, default=0.25)  # reversing is slower (the MPC allows -0.3 m/s)


@dataclass(frozen=True)
class Trajectory:
    """A time-parameterised reference.

    Attributes
    ----------
    t : (N,) s from the start, at the control period
    poses : (N, 3) x, y (m), yaw (rad) in the map
    v : (N,) forward speed along base_link x (m/s; negative when reversing)
    omega : (N,) yaw rate (rad/s)
    """

    t: np.ndarray
    poses: np.ndarray
    v: np.ndarray
    omega: np.ndarray

    @property
    def duration_s(self) -> float:
        return float(self.t[-1]) if len(self.t) else 0.0


def _wrap(a: np.ndarray) -> np.ndarray:
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def split_segments(poses: np.ndarray, eps_m: float = 1e-4) -> list[tuple[np.ndarray, int]]:
    """Pieces of constant direction: ``(poses, +1 forward | -1 reverse | 0 turn in place)``."""
    d = np.diff(poses[:, :2], axis=0)
    step = np.hypot(d[:, 0], d[:, 1])
    heading = np.column_stack((np.cos(poses[:-1, 2]), np.sin(poses[:-1, 2])))
    along = np.einsum("ij,ij->i", d, heading)
    direction = np.where(step < eps_m, 0, np.sign(along)).astype(int)
    pieces: list[tuple[np.ndarray, int]] = []
    start = 0
    for i in range(1, len(direction) + 1):
        if i == len(direction) or direction[i] != direction[start]:
            pieces.append((poses[start : i + 1], int(direction[start])))
            start = i
    return pieces


def _rest_to_rest(length: float, v: float, a: float, j: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Samples ``(s, ds/dt)`` at ``dt`` of a jerk-limited move over ``length`` (>= 0)."""
    from ruckig import InputParameter, Result, Ruckig
    from ruckig import Trajectory as RTraj

    if length <= 1e-9:
        return np.zeros(1), np.zeros(1)
    otg = Ruckig(1)
    inp = InputParameter(1)
    inp.current_position, inp.current_velocity, inp.current_acceleration = [0.0], [0.0], [0.0]
    inp.target_position, inp.target_velocity, inp.target_acceleration = [length], [0.0], [0.0]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [v], [a], [j]
    traj = RTraj(1)
    result = otg.calculate(inp, traj)
    if result not in (Result.Working, Result.Finished):
        raise ValueError(f"ruckig could not profile a {length:.3f} move: {result}")
    ts = np.arange(0.0, traj.duration + dt, dt)
    ts[-1] = min(ts[-1], traj.duration)
    samples = [traj.at_time(float(t)) for t in ts]
    return np.array([s[0][0] for s in samples]), np.array([s[1][0] for s in samples])


def _curvature_limited(arc: np.ndarray, curvature: np.ndarray, v_max: float, limits: ProfileLimits, dt: float, step_m: float = 0.01) -> tuple[np.ndarray, np.ndarray]:
    """Samples ``(s, ds/dt)`` at ``dt`` of the fastest rest-to-rest speed along ``arc (N,)`` with
    ``|v| <= min(v_max, omega_max / curvature)`` (``curvature (N-1,)`` per segment, 1/m) and
    ``|dv/dt| <= a_max``."""
    length = float(arc[-1])
    if length <= 1e-9:
        return np.zeros(1), np.zeros(1)
    # at least one interior point: with only the two ends, both at rest, the time between them
    # (2 h / (v0 + v1)) would be infinite
    grid = np.linspace(0.0, length, max(3, math.ceil(length / step_m) + 1))
    h = grid[1] - grid[0]
    seg_of = np.clip(np.searchsorted(arc, grid, side="right") - 1, 0, len(curvature) - 1)
    kappa = curvature[seg_of]
    cap = np.minimum(v_max, limits.omega_max_rad_s / np.maximum(kappa, 1e-9))
    v = cap.copy()
    v[0] = v[-1] = 0.0
    a = limits.a_max_m_s2
    for i in range(1, len(v)):  # accelerate no faster than a_max
        v[i] = min(v[i], math.sqrt(v[i - 1] ** 2 + 2 * a * h))
    for i in range(len(v) - 2, -1, -1):  # and brake in time for every slower stretch ahead
        v[i] = min(v[i], math.sqrt(v[i + 1] ** 2 + 2 * a * h))
    # time at each grid point: trapezoidal in 1/v, exact for constant acceleration
    dts = 2 * h / np.maximum(v[1:] + v[:-1], 1e-9)
    t = np.concatenate(([0.0], np.cumsum(dts)))
    ts = np.append(np.arange(0.0, t[-1], dt), t[-1])
    return np.interp(ts, t, grid), np.interp(ts, t, v)


def time_parameterise(poses: np.ndarray, limits: ProfileLimits, dt: float) -> Trajectory:
    """Reference poses and velocities every ``dt`` s along ``poses (N, 3)``."""
    poses = np.asarray(poses, np.float64)
    if poses.ndim != 2 or poses.shape[1] != 3 or len(poses) < 2:
        raise ValueError(f"a path needs shape (N >= 2, 3), got {poses.shape}")
    out_t, out_p, out_v, out_w = [], [], [], []
    t0 = 0.0
    for piece, direction in split_segments(poses):
        if direction == 0:
            # the turn its poses make, step by step: a half turn goes the way round they go
            dyaw = float(np.sum(_wrap(np.diff(piece[:, 2]))))
            s, ds = _rest_to_rest(abs(dyaw), limits.omega_max_rad_s, limits.alpha_max_rad_s2, limits.jerk_angular_rad_s3, dt)
            yaw = piece[0, 2] + math.copysign(1.0, dyaw) * s
            p = np.column_stack((np.full_like(s, piece[0, 0]), np.full_like(s, piece[0, 1]), yaw))
            v, w = np.zeros_like(s), math.copysign(1.0, dyaw) * ds
        else:
            seg = np.hypot(*np.diff(piece[:, :2], axis=0).T)
            arc = np.concatenate(([0.0], np.cumsum(seg)))
            # turning rate limits the speed on tight curves: cap v so that v * curvature <= omega_max
            dyaw = np.abs(_wrap(np.diff(piece[:, 2])))
            curvature = dyaw / np.maximum(seg, 1e-6) if len(seg) else np.zeros(0)
            v_max = limits.v_max_m_s if direction > 0 else min(limits.v_max_m_s, limits.v_reverse_max_m_s)
            if len(seg) and curvature.max() * v_max > limits.omega_max_rad_s:
                s, ds = _curvature_limited(arc, curvature, v_max, limits, dt)
            else:
                s, ds = _rest_to_rest(float(arc[-1]), v_max, limits.a_max_m_s2, limits.j_max_m_s3, dt)
            x = np.interp(s, arc, piece[:, 0])
            y = np.interp(s, arc, piece[:, 1])
            yaw = np.interp(s, arc, np.unwrap(piece[:, 2]))
            p = np.column_stack((x, y, yaw))
            v = direction * ds
            dyaw_ds = np.gradient(np.unwrap(piece[:, 2]), arc) if len(arc) > 1 else np.zeros(1)
            w = np.interp(s, arc, dyaw_ds) * ds
        skip = 1 if out_t else 0  # pieces share their end / start sample
        out_t.append(t0 + np.arange(len(s))[skip:] * dt)
        out_p.append(p[skip:])
        out_v.append(v[skip:])
        out_w.append(w[skip:])
        t0 = out_t[-1][-1] if len(out_t[-1]) else t0
    poses_out = np.vstack(out_p)
    poses_out[:, 2] = _wrap(poses_out[:, 2])
    return Trajectory(np.concatenate(out_t), poses_out, np.concatenate(out_v), np.concatenate(out_w))
