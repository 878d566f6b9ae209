"""The dock target from rear-plane fits, carried through the drive on which odometry drifts.

A trolley stands still while the robot docks, so every change of its fitted pose in the map comes
from the robot's odometry: with one wheel's radius off by 2 %, the heading drifts by about 3 deg
per metre driven. The fits stop once the camera is closer to the panel than depth can measure
(``dock_refresh_min_m``), and an average of the last fits lags behind them; both leave the robot
docked off by the drift of the last few decimetres.

The estimate here models the heading drift over odometry arc length ``s``: per metre driven, the
world seen from the robot turns by ``k`` rad about the robot. ``k`` is the least-squares slope of
the fits' yaw against ``s``; each fit is then turned from where it was taken to the end of the
dock and the carried fits are averaged. A slope below the floor counts as zero, so without drift
the estimate is the plain average of the last fits. The floor sits above what the twin's nominal
odometry (a random walk per wheel) and fit noise give over a dock: measured on paper_grid docks,
those read 0.7-1.8 deg/m, and carrying fits by a random walk's slope made docks worse, not better.

A scale error common to both wheels only shifts the dock along the trolley's axis, which the
grasp's reach takes up; it is not modelled: the fits' along-axis position also drifts with range
by about 1 % of the distance driven (depth bias), which a scale estimate would take for odometry.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from trolleybot.config import quantity
from trolleybot.frames import Pose2


@dataclass(frozen=True)
class DockDriftConfig:
    """When the drift model applies and how far it may go."""

    window: int = quantity("", ge=1)  # the last fits averaged into the target
    min_fits: int = quantity("", ge=2)  # fits needed before slopes are estimated
    min_span_m: float = quantity("m", gt=0)  # odometry driven between the first and last fit, for a slope
    turn_floor_deg_per_m: float = quantity("deg/m", ge=0)  # a smaller turn rate is fit noise: zero
    turn_max_deg_per_m: float = quantity("deg/m", gt=0)  # turn rates are clipped to this


@dataclass(frozen=True)
class DriftEstimate:
    """The dock target and the turn rate it was carried with."""

    target: Pose2  # trolley pose in the map, as it will appear at the end of the dock
    turn_rad_per_m: float  # world turn about the robot per metre of odometry (0 if not estimated)
    fits: int


class DockFits:
    """Rear-plane fits of the target with where (map position, odometry arc length) each was taken."""

    def __init__(self, cfg: DockDriftConfig) -> None:
        self.cfg = cfg
        self.clear()

    def clear(self) -> None:
        self._poses: list[tuple[float, float, float]] = []
        self._robot_xy: list[tuple[float, float]] = []
        self._s: list[float] = []

    def __len__(self) -> int:
        return len(self._poses)

    def add(self, fit: Pose2, robot: Pose2, s_m: float) -> None:
        """A fit ``fit`` (trolley, map frame) taken with the robot at ``robot`` (map), ``s_m`` metres of odometry."""
        self._poses.append((fit.x, fit.y, fit.yaw))
        self._robot_xy.append((robot.x, robot.y))
        self._s.append(float(s_m))

    def turn_rate(self) -> float:
        """Turn of the apparent trolley per metre of odometry (rad/m); 0 where unknown or below the floor."""
        c = self.cfg
        if len(self._s) < c.min_fits:
            return 0.0
        s = np.asarray(self._s)
        if s.max() - s.min() < c.min_span_m:
            return 0.0
        k = _slope(s, np.unwrap(np.asarray(self._poses)[:, 2]))
        k_floor, k_max = math.radians(c.turn_floor_deg_per_m), math.radians(c.turn_max_deg_per_m)
        return 0.0 if abs(k) < k_floor else float(np.clip(k, -k_max, k_max))

    def estimate(self, s_end_m: float, end_xy: tuple[float, float]) -> DriftEstimate:
        """The trolley as it will appear once odometry reads ``s_end_m`` with the robot at ``end_xy`` (map).

        Each fit of the window is turned by ``k (s_end - s_i)`` about the middle of its robot
        position and ``end_xy`` (the drift accrues along the way between them); the result is the
        median position and circular-mean yaw of the carried fits.
        """
        if not self._poses:
            raise ValueError("no rear-plane fit to dock on")
        k = self.turn_rate()
        w = self.cfg.window
        a = np.asarray(self._poses[-w:])
        turn = k * (s_end_m - np.asarray(self._s[-w:]))
        xy = _turned(a[:, :2], np.asarray(self._robot_xy[-w:]), turn, np.asarray(end_xy, np.float64))
        target = Pose2(float(np.median(xy[:, 0])), float(np.median(xy[:, 1])), _circular_mean(a[:, 2] + turn))
        return DriftEstimate(target, k, len(self._poses))


def _slope(x: np.ndarray, y: np.ndarray) -> float:
    """Least-squares slope of ``y`` on ``x``."""
    dx = x - x.mean()
    return float(dx @ (y - y.mean())) / float(dx @ dx)


def _turned(xy: np.ndarray, robot_xy: np.ndarray, turn: np.ndarray, end_xy: np.ndarray) -> np.ndarray:
    """Points ``(N, 2)`` each turned by ``turn[i]`` rad about the middle of ``robot_xy[i]`` and ``end_xy``."""
    centre = 0.5 * (robot_xy + end_xy[None, :])
    rel = xy - centre
    cos, sin = np.cos(turn), np.sin(turn)
    return centre + np.stack((cos * rel[:, 0] - sin * rel[:, 1], sin * rel[:, 0] + cos * rel[:, 1]), 1)


def _circular_mean(angles: np.ndarray) -> float:
    return math.atan2(float(np.sin(angles).mean()), float(np.cos(angles).mean()))
