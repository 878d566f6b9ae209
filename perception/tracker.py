"""Trolley tracks in odom: one Kalman filter per trolley, so the mission sees stable poses and
knows which trolley is which from frame to frame.

Trolleys mostly stand still, so the motion model is constant position with process noise that
lets a trolley nudged by a passer-by be followed. Measurements are ``TrolleyPose`` in base_link,
moved to odom with the robot's odometry pose at the frame's time. Association is greedy on the
Mahalanobis distance inside a chi-square gate; an unmatched measurement starts a tentative track
that is confirmed after ``confirm_hits`` updates; a track not seen for ``max_age_s`` is dropped.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from trolleybot.perception.localise import TrolleyPose

from trolleybot.frames import Pose2


@dataclass(frozen=True)
class TrackerConfig:
    """Filter and bookkeeping settings."""

    position_noise_m_per_sqrt_s: float = 0.05  # process noise of a standing trolley
    yaw_noise_deg_per_sqrt_s: float = 2.0
    gate_chi2: float = 11.34  # 99 % for 3 degrees of freedom
    confirm_hits: int = 2
    max_age_s: float = 5.0
    merge_m: float = 0.35  # two tracks this close are one trolley: the one with fewer hits goes


@dataclass
class Track:
    """One trolley.

    Attributes
    ----------
    id : stable identifier
    mean : (3,) x, y (m), yaw (rad) in odom
    covariance : (3, 3)
    hits : measurements taken in
    last_t : time of the last measurement, s
    method : the last measurement's method
    """

    id: int
    mean: np.ndarray
    covariance: np.ndarray
    hits: int
    last_t: float
    method: str
    confirmed: bool = False

    @property
    def pose(self) -> Pose2:
        return Pose2(float(self.mean[0]), float(self.mean[1]), float(self.mean[2]))


def pose_to_odom(p: TrolleyPose, base_in_odom: Pose2) -> tuple[np.ndarray, np.ndarray]:
    """A base_link measurement as ``(mean (3,), covariance (3, 3))`` in odom."""
    c, s = math.cos(base_in_odom.yaw), math.sin(base_in_odom.yaw)
    R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    xy = base_in_odom.transform_points(np.array([[p.x_m, p.y_m]]))[0]
    yaw = math.atan2(math.sin(p.yaw_rad + base_in_odom.yaw), math.cos(p.yaw_rad + base_in_odom.yaw))
    return np.array([xy[0], xy[1], yaw]), R @ p.covariance @ R.T


def _wrap(a: float) -> float:
    return math.atan2(math.sin(a), math.cos(a))


@dataclass
class Tracker:
    """Tracks of the trolleys seen so far."""

    cfg: TrackerConfig = field(default_factory=TrackerConfig)
    tracks: list[Track] = field(default_factory=list)
    _next_id: int = 1
    _t: float | None = None

    def update(self, t: float, poses: list[TrolleyPose], base_in_odom: Pose2) -> list[Track]:
        """Predict to ``t``, take in this frame's measurements; returns the confirmed tracks."""
        if self._t is not None and t < self._t:
            raise ValueError(f"tracker: time went backwards ({t} < {self._t})")
        dt = 0.0 if self._t is None else t - self._t
        self._t = t
        q = np.diag([self.cfg.position_noise_m_per_sqrt_s**2, self.cfg.position_noise_m_per_sqrt_s**2, math.radians(self.cfg.yaw_noise_deg_per_sqrt_s) ** 2]) * dt
        for tr in self.tracks:
            tr.covariance = tr.covariance + q
        meas = [pose_to_odom(p, base_in_odom) for p in poses if np.isfinite([p.x_m, p.y_m, p.yaw_rad]).all()]
        pairs = []
        for j, (z, r) in enumerate(meas):
            for i, tr in enumerate(self.tracks):
                innov = z - tr.mean
                innov[2] = _wrap(innov[2])
                S = tr.covariance + r
                d2 = float(innov @ np.linalg.solve(S, innov))
                if d2 <= self.cfg.gate_chi2:
                    pairs.append((d2, i, j))
        used_t, used_m = set(), set()
        for _, i, j in sorted(pairs):
            if i in used_t or j in used_m:
                continue
            used_t.add(i)
            used_m.add(j)
            self._correct(self.tracks[i], *meas[j], t, poses[j].method)
        for j, (z, r) in enumerate(meas):
            if j not in used_m:
                self.tracks.append(Track(self._next_id, z.copy(), r.copy(), 1, t, poses[j].method, self.cfg.confirm_hits <= 1))
                self._next_id += 1
        self.tracks = [tr for tr in self.tracks if t - tr.last_t <= self.cfg.max_age_s]
        self._merge()
        return self.confirmed()

    def _merge(self) -> None:
        """Drop a track that sits on a better one (a trolley seen at first with a biased pose
        can start a second track before the two estimates meet)."""
        keep: list[Track] = []
        for tr in sorted(self.tracks, key=lambda k: (-k.hits, k.id)):
            if all(math.hypot(*(tr.mean[:2] - k.mean[:2])) > self.cfg.merge_m for k in keep):
                keep.append(tr)
        self.tracks = sorted(keep, key=lambda k: k.id)

    def confirmed(self) -> list[Track]:
        return [tr for tr in self.tracks if tr.confirmed]

    def _correct(self, tr: Track, z: np.ndarray, r: np.ndarray, t: float, method: str) -> None:
        innov = z - tr.mean
        innov[2] = _wrap(innov[2])
        S = tr.covariance + r
        K = tr.covariance @ np.linalg.inv(S)
        tr.mean = tr.mean + K @ innov
        tr.mean[2] = _wrap(tr.mean[2])
        tr.covariance = (np.eye(3) - K) @ tr.covariance
        tr.hits += 1
        tr.last_t = t
        tr.method = method
        tr.confirmed = tr.confirmed or tr.hits >= self.cfg.confirm_hits
