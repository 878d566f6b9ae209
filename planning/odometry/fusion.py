"""Odometry from wheel travel and the gyro's heading.

Wheel odometry takes its heading from the difference of the two wheels' travel, so a wheel whose
radius is off by 1 % turns a straight drive into a curve: about 1.7 deg of heading per metre for
this robot's 0.34 m track, 0.9 m off to the side after a 7 m approach, with the trolley out of
view beside the path (the faults suite's ``odometry_drift_left``). A gyro measures the turn itself.
Here the heading comes from the gyro's yaw rate and the travel from the wheels' mean, as robot
bases commonly fuse them.

The gyro's zero-rate offset (up to 1 deg/s on a MEMS part) is taken while the robot stands: when
the wheels have not moved for ``still_min_s``, the offset is the mean rate of the standing time
(the last ``offset_window_s`` of it), and standing still the heading does not change. Until the
first such stand the offset is unknown and taken as 0.

Frames: the poses are base_link in odom (odom = base_link where the robot started), x forward,
y left, yaw counter-clockwise (REP-103).
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from pathlib import Path

from trolleybot.config import config_path, load, quantity
from trolleybot.frames import Pose2, wrap_angle


class OdometryError(ValueError):
    """An odometry input that cannot be used (time going backwards, a pose that is not finite)."""


@dataclass(frozen=True)
class OdometryFusionConfig:
    """When the robot counts as standing, and how the gyro's offset is taken.

    ``use_gyro`` False gives plain wheel odometry (the heading from the wheels). The values live
    in ``config/odometry.yaml`` alone (:func:`load_odometry`).
    """

    use_gyro: bool
    still_speed_m_s: float = quantity("m/s", ge=0)  # wheel speed below this: standing
    still_rate_rad_s: float = quantity("rad/s", ge=0)  # wheel turn rate below this
    still_min_s: float = quantity("s", gt=0)  # standing this long before the offset is taken
    offset_window_s: float = quantity("s", gt=0)  # the offset is the mean rate over this much standing


def load_odometry(path: str | Path | None = None) -> OdometryFusionConfig:
    """``config/odometry.yaml`` (or ``path``)."""
    return load(OdometryFusionConfig, path or config_path("odometry.yaml"))


class WheelGyroOdometry:
    """base_link in odom from wheel odometry increments and the gyro's yaw rate.

    Feed it each control period's wheel odometry pose (its own odom frame: only increments are
    used), the wheel twist and the gyro's mean yaw rate over the period. ``pose`` and ``twist``
    are the fused odometry.
    """

    def __init__(self, cfg: OdometryFusionConfig) -> None:
        self.cfg = cfg
        self.pose = Pose2(0.0, 0.0, 0.0)
        self.twist = (0.0, 0.0)
        self.offset_rad_s = 0.0  # the gyro's zero-rate offset as last estimated
        self.offset_known = False
        self.gyro_rejected = 0  # periods whose gyro rate was not finite: the wheels' heading was used
        self._wheel: Pose2 | None = None
        self._t: float | None = None
        self._still_since: float | None = None
        self._still_rates: deque[tuple[float, float]] = deque()  # (t, rate) while standing

    def update(self, t: float, wheel_odom: Pose2, wheel_twist: tuple[float, float], gyro_z: float) -> Pose2:
        """Take the period ending at ``t`` (s); returns the fused pose (odom).

        Raises
        ------
        OdometryError
            If ``t`` is before the last update, or the wheel pose or twist is not finite.
        """
        values = (wheel_odom.x, wheel_odom.y, wheel_odom.yaw, *wheel_twist)
        if not all(math.isfinite(v) for v in values):
            raise OdometryError(f"wheel odometry with a non-finite pose or twist {values}")
        if self._t is not None and t < self._t:
            raise OdometryError(f"odometry: time went backwards ({t} < {self._t})")
        if self._wheel is None or self._t is None:
            self._wheel, self._t = wheel_odom, t
            return self.pose
        dt = t - self._t
        step = self._wheel.inverse().compose(wheel_odom)  # in the previous wheel frame
        self._wheel, self._t = wheel_odom, t
        if dt <= 0.0:
            return self.pose
        ds = math.copysign(math.hypot(step.x, step.y), step.x)
        still = abs(wheel_twist[0]) < self.cfg.still_speed_m_s and abs(wheel_twist[1]) < self.cfg.still_rate_rad_s and abs(ds) < self.cfg.still_speed_m_s * dt
        gyro_ok = math.isfinite(gyro_z)
        if not gyro_ok:
            self.gyro_rejected += 1
        self._take_offset(t, still, gyro_z if gyro_ok else None)
        if still:
            dyaw = 0.0  # standing, the heading does not change: the gyro's noise is not integrated
        elif self.cfg.use_gyro and gyro_ok:
            dyaw = (gyro_z - self.offset_rad_s) * dt
        else:
            dyaw = step.yaw
        mid = self.pose.yaw + dyaw / 2
        self.pose = Pose2(self.pose.x + ds * math.cos(mid), self.pose.y + ds * math.sin(mid), float(wrap_angle(self.pose.yaw + dyaw)))
        self.twist = (ds / dt, dyaw / dt)
        return self.pose

    def _take_offset(self, t: float, still: bool, rate: float | None) -> None:
        """Keep the rates of the present stand; past ``still_min_s`` of it, their mean is the offset."""
        if not still:
            self._still_since = None
            self._still_rates.clear()
            return
        if self._still_since is None:
            self._still_since = t
        if rate is not None:
            self._still_rates.append((t, rate))
        while self._still_rates and t - self._still_rates[0][0] > self.cfg.offset_window_s:
            self._still_rates.popleft()
        # the first period of a stand may still hold the end of a turn: it counts only once
        # the stand has lasted still_min_s, and then only its rates from after the first period
        if t - self._still_since >= self.cfg.still_min_s and len(self._still_rates) >= 2:
            rates = [r for tr, r in self._still_rates if tr > self._still_since]
            if rates:
                self.offset_rad_s = sum(rates) / len(rates)
                self.offset_known = True
