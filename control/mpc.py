"""CasADi MPC on the unicycle, for path tracking and for docking.

State ``x = (x, y, yaw, v, omega)`` in the map, control ``u = (a, alpha)``; Euler steps of ``dt``.
Velocity and acceleration bounds are hard constraints. The cost is a quadratic pose error to a
reference, expressed in the reference pose's own frame (longitudinal, lateral, yaw), plus effort:

- path tracking: the reference is the time-parameterised path sampled at the horizon's steps,
  with its velocities;
- docking: every step's reference is the dock pose that perception refreshes each cycle; the
  lateral and yaw errors weigh more than the longitudinal one, because a unicycle can only fix a
  lateral error by driving, so it must be fixed while there is distance left to drive.

The problem is written stage by stage (``x[k+1] - F(x[k], u[k]) == 0``) so fatrop detects its
optimal-control structure. A failed solve is retried once with ipopt from the same warm start;
``MpcError`` means both failed and the caller must command zero velocity.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from trolleybot.config import ConfigError, config_path, load, quantity
from trolleybot.planning.profile import ProfileLimits
from trolleybot.settings import DriveLimits, load_robot


class MpcError(RuntimeError):
    """No solver produced a solution: command zero velocity."""


@dataclass(frozen=True)
class MpcConfig:
    """Horizon, bounds and weights (``config/control.yaml``, where each value's reason is;
    weights per squared unit). The bounds must lie within the robot's drive limits."""

    horizon: int = quantity("", ge=2)
    dt_s: float = quantity("s", gt=0)
    v_max_m_s: float = quantity("m/s", gt=0)
    v_min_m_s: float = quantity("m/s", le=0)  # reversing is allowed, slower
    omega_max_rad_s: float = quantity("rad/s", gt=0)
    a_max_m_s2: float = quantity("m/s^2", gt=0)
    alpha_max_rad_s2: float = quantity("rad/s^2", gt=0)
    w_long: float = quantity("", ge=0)
    w_lat: float = quantity("", ge=0)
    w_yaw: float = quantity("", ge=0)
    w_v: float = quantity("", ge=0)  # match the reference speed
    w_a: float = quantity("", ge=0)
    w_alpha: float = quantity("", ge=0)
    terminal_factor: float = quantity("", ge=0)  # terminal pose weight = factor x stage weight
    dock_w_lat: float = quantity("", ge=0)
    dock_w_yaw: float = quantity("", ge=0)
    dock_w_long: float = quantity("", ge=0)
    dock_speed_m_s: float = quantity("m/s", gt=0)  # approach speed along the docking curve
    dock_decel_m_s2: float = quantity("m/s^2", gt=0)  # how the reference slows to rest at the dock
    solver: str
    fallback: str


@dataclass(frozen=True)
class ControlConfig:
    """``config/control.yaml``: the MPC, and the profile the stand-alone path follower drives."""

    mpc: MpcConfig
    follow_limits: ProfileLimits  # the path_follower node's reference profile


def check_within(name: str, limits: ProfileLimits, mpc: MpcConfig) -> None:
    """Raise ``ConfigError`` unless the reference profile ``limits`` (named ``name``) is one the
    MPC can track: speeds and rates within its bounds."""
    pairs = (("v_max_m_s", limits.v_max_m_s, mpc.v_max_m_s), ("v_reverse_max_m_s", limits.v_reverse_max_m_s, -mpc.v_min_m_s), ("omega_max_rad_s", limits.omega_max_rad_s, mpc.omega_max_rad_s))
    for key, value, bound in pairs:
        if value > bound:
            raise ConfigError(f"above the MPC's bound of {bound} in control.yaml", key=f"{name}.{key}", value=value)


def load_control(path: str | Path | None = None, drive: DriveLimits | None = None) -> ControlConfig:
    """``config/control.yaml`` (or ``path``), its MPC bounds checked against the robot's drive
    limits (``drive``, default robot.yaml's)."""
    file = path or config_path("control.yaml")
    cfg = load(ControlConfig, file)
    drive = drive or load_robot().limits
    m = cfg.mpc
    pairs = (
        ("v_max_m_s", m.v_max_m_s, drive.v_max_m_s),
        ("v_min_m_s", -m.v_min_m_s, drive.v_max_m_s),
        ("omega_max_rad_s", m.omega_max_rad_s, drive.omega_max_rad_s),
        ("a_max_m_s2", m.a_max_m_s2, drive.accel_max_m_s2),
        ("alpha_max_rad_s2", m.alpha_max_rad_s2, drive.alpha_max_rad_s2),
    )
    for key, value, bound in pairs:
        if value > bound:
            raise ConfigError(f"beyond the robot's drive limit of {bound} (robot.yaml)", key=f"mpc.{key}", value=value, file=str(file))
    try:
        check_within("follow_limits", cfg.follow_limits, m)
    except ConfigError as e:
        raise e.in_file(file) from None
    return cfg


@dataclass(frozen=True)
class MpcResult:
    """The first control and the predicted trajectory."""

    v: float  # m/s to command now
    omega: float  # rad/s
    states: np.ndarray  # (N+1, 5)
    solve_time_s: float
    solver: str


def _wrap(a):
    import casadi as ca

    return ca.atan2(ca.sin(a), ca.cos(a))


class UnicycleMpc:
    """One optimal control problem, two kinds of reference (``track`` and ``dock``)."""

    def __init__(self, cfg: MpcConfig | None = None) -> None:
        import casadi as ca

        cfg = cfg or load_control().mpc
        self.cfg = cfg
        n = cfg.horizon
        opti = ca.Opti()
        xs, us = [], []
        for _ in range(n):
            xs.append(opti.variable(5))
            us.append(opti.variable(2))
        xs.append(opti.variable(5))
        x0 = opti.parameter(5)
        ref = opti.parameter(4, n + 1)  # x, y, yaw, v per step
        w = opti.parameter(4)  # long, lat, yaw, v weights
        cost = 0
        # fatrop's structure detection wants, stage by stage: the gap-closing dynamics first, then
        # the constraints on that stage's own state and control
        for k in range(n):
            xk, uk = xs[k], us[k]
            f = ca.vertcat(xk[3] * ca.cos(xk[2]), xk[3] * ca.sin(xk[2]), xk[4], uk[0], uk[1])
            opti.subject_to(xs[k + 1] - (xk + cfg.dt_s * f) == 0)
            if k == 0:
                opti.subject_to(xk - x0 == 0)
            else:
                opti.subject_to(opti.bounded(cfg.v_min_m_s, xk[3], cfg.v_max_m_s))
                opti.subject_to(opti.bounded(-cfg.omega_max_rad_s, xk[4], cfg.omega_max_rad_s))
            opti.subject_to(opti.bounded(-cfg.a_max_m_s2, uk[0], cfg.a_max_m_s2))
            opti.subject_to(opti.bounded(-cfg.alpha_max_rad_s2, uk[1], cfg.alpha_max_rad_s2))
            if k > 0:
                cost += self._pose_cost(xk, ref[:, k], w) + w[3] * (xk[3] - ref[3, k]) ** 2
            cost += cfg.w_a * uk[0] ** 2 + cfg.w_alpha * uk[1] ** 2
        xn = xs[n]
        opti.subject_to(opti.bounded(cfg.v_min_m_s, xn[3], cfg.v_max_m_s))
        opti.subject_to(opti.bounded(-cfg.omega_max_rad_s, xn[4], cfg.omega_max_rad_s))
        cost += cfg.terminal_factor * self._pose_cost(xn, ref[:, n], w) + w[3] * (xn[3] - ref[3, n]) ** 2
        opti.minimize(cost)
        self.opti, self.xs, self.us, self.x0, self.ref, self.w = opti, xs, us, x0, ref, w
        self._solvers = {}
        self._warm: tuple[list[np.ndarray], list[np.ndarray]] | None = None

    @staticmethod
    def _pose_cost(x, r, w):
        import casadi as ca

        dx, dy = x[0] - r[0], x[1] - r[1]
        c, s = ca.cos(r[2]), ca.sin(r[2])
        e_long = c * dx + s * dy
        e_lat = -s * dx + c * dy
        e_yaw = _wrap(x[2] - r[2])
        return w[0] * e_long**2 + w[1] * e_lat**2 + w[2] * e_yaw**2

    def _solver(self, name: str):
        if name not in self._solvers:
            opti = self.opti.copy()
            if name == "fatrop":
                opti.solver("fatrop", {"structure_detection": "auto", "expand": True, "print_time": False, "fatrop": {"print_level": 0, "max_iter": 100}})
            elif name == "ipopt":
                opti.solver("ipopt", {"expand": True, "print_time": False}, {"print_level": 0, "max_iter": 200, "sb": "yes"})
            else:
                raise ValueError(f"unknown MPC solver {name!r}: use 'fatrop' or 'ipopt'")
            self._solvers[name] = opti
        return self._solvers[name]

    def reset(self) -> None:
        """Forget the warm start (a new manoeuvre)."""
        self._warm = None

    def solve(self, state: np.ndarray, reference: np.ndarray, weights: np.ndarray) -> MpcResult:
        """Optimise from ``state (5,)`` toward ``reference (4, N+1)`` with ``weights (4,)``."""
        state = np.asarray(state, np.float64)
        if state.shape != (5,) or not np.isfinite(state).all():
            raise MpcError(f"MPC state must be 5 finite numbers (x, y, yaw, v, omega), got {state}")
        reference = np.asarray(reference, np.float64)
        if reference.shape != (4, self.cfg.horizon + 1) or not np.isfinite(reference).all():
            raise MpcError(f"MPC reference must be finite with shape (4, {self.cfg.horizon + 1}), got {reference.shape}")
        # keep the reference yaw continuous with the robot's, so the wrap in the cost never jumps
        reference = reference.copy()
        reference[2] = state[2] + np.unwrap(np.concatenate(([0.0], reference[2] - state[2])))[1:]
        errors = []
        for name in (self.cfg.solver, self.cfg.fallback):
            opti = self._solver(name)
            t0 = time.perf_counter()
            try:
                opti.set_value(self.x0, state)
                opti.set_value(self.ref, reference)
                opti.set_value(self.w, weights)
                self._set_initial(opti, state, reference)
                sol = opti.solve()
            except RuntimeError as e:
                errors.append(f"{name}: {str(e).splitlines()[0] if str(e) else type(e).__name__}")
                continue
            xs = [np.atleast_1d(sol.value(x)) for x in self.xs]
            us = [np.atleast_1d(sol.value(u)) for u in self.us]
            self._warm = (xs, us)
            states = np.array(xs)
            return MpcResult(float(states[1, 3]), float(states[1, 4]), states, time.perf_counter() - t0, name)
        self._warm = None
        raise MpcError("MPC failed with every solver: " + "; ".join(errors))

    def _set_initial(self, opti, state: np.ndarray, reference: np.ndarray) -> None:
        n = self.cfg.horizon
        if self._warm is not None:
            xs, us = self._warm
            xs = xs[1:] + [xs[-1]]  # shift by one step
            us = us[1:] + [us[-1]]
            xs[0] = state
        else:
            xs = [np.concatenate((reference[:3, k], [reference[3, k], 0.0])) for k in range(n + 1)]
            xs[0] = state
            us = [np.zeros(2) for _ in range(n)]
        for k in range(n + 1):
            opti.set_initial(self.xs[k], xs[k])
        for k in range(n):
            opti.set_initial(self.us[k], us[k])

    def track_weights(self) -> np.ndarray:
        c = self.cfg
        return np.array([c.w_long, c.w_lat, c.w_yaw, c.w_v])

    def dock_weights(self) -> np.ndarray:
        c = self.cfg
        return np.array([c.dock_w_long, c.dock_w_lat, c.dock_w_yaw, c.w_v])

    def dock_reference(self, state: np.ndarray, dock_pose: tuple[float, float, float]) -> np.ndarray:
        """Horizon reference ``(4, N+1)`` that brings the robot onto the dock pose along its axis.

        In the dock frame (x along the trolley's axis, the dock at the origin) a cubic Hermite
        curve joins the robot's position and heading to the dock with zero slope at the end, so
        the lateral error is removed while there is still distance to drive (a unicycle cannot
        remove it standing). The reference slides along the curve at the approach speed, slowing
        to rest at the dock. Perception may move the dock pose every cycle; the curve follows.
        """
        c = self.cfg
        dx, dy = state[0] - dock_pose[0], state[1] - dock_pose[1]
        cd, sd = math.cos(dock_pose[2]), math.sin(dock_pose[2])
        px, py = cd * dx + sd * dy, -sd * dx + cd * dy
        pyaw = math.atan2(math.sin(state[2] - dock_pose[2]), math.cos(state[2] - dock_pose[2]))
        n = c.horizon
        xs = np.zeros(n + 1)
        vs = np.zeros(n + 1)
        x = px
        for k in range(n + 1):
            remaining = max(0.0, -x)
            v = min(c.dock_speed_m_s, math.sqrt(2 * c.dock_decel_m_s2 * remaining))
            xs[k], vs[k] = min(x, 0.0), v if x < 0 else 0.0
            x = min(0.0, x + v * c.dt_s)
        length = max(-px, 1e-6)
        if px < -0.02:
            t = np.clip((xs - px) / length, 0.0, 1.0)
            m0 = math.tan(max(-0.8, min(0.8, pyaw)))
            h00 = 2 * t**3 - 3 * t**2 + 1
            h10 = t**3 - 2 * t**2 + t
            ys = h00 * py + h10 * length * m0
            slope = ((6 * t**2 - 6 * t) * py + (3 * t**2 - 4 * t + 1) * length * m0) / length
        else:  # at (or past) the dock: hold the dock pose itself
            xs[:], vs[:] = 0.0, 0.0
            ys, slope = np.zeros(n + 1), np.zeros(n + 1)
        yaw = np.arctan(slope)
        ref = np.zeros((4, n + 1))
        ref[0] = dock_pose[0] + cd * xs - sd * ys
        ref[1] = dock_pose[1] + sd * xs + cd * ys
        ref[2] = dock_pose[2] + yaw
        ref[3] = vs
        return ref


def wheel_speeds(v: float, omega: float, track_m: float, radius_m: float) -> tuple[float, float]:
    """Left and right wheel angular speeds (rad/s) for a body twist."""
    if not (math.isfinite(v) and math.isfinite(omega)):
        raise ValueError(f"twist must be finite, got v={v}, omega={omega}")
    return (v - omega * track_m / 2) / radius_m, (v + omega * track_m / 2) / radius_m
