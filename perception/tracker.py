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

from trolleybot.frames import Pose2
from trolleybot.perception.localise import TrolleyPose


@dataclass(frozen=True)
class TrackerConfig:
    """Filter and bookkeeping settings."""

    position_noise_m_per_sqrt_s: float = 0.05  # process noise of a standing trolley
    yaw_noise_deg_per_sqrt_s: float = 2.0
    gate_chi2: float = 11.34  # 99 % for 3 degrees of freedom
    confirm_hits: int = 2
    max_age_s: float = 5.0
    merge_m: float = 0.35  # two tracks this close are one trolley (see ``_merge``)
    yaw_ambiguous_methods: tuple[str, ...] = ("umcp", "epnp")  # their yaw may be half a turn off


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
    score : mean detection score of the measurements taken in
    absorbed : ids of the tracks merged into this one (the same trolley)
    """

    id: int
    mean: np.ndarray
    covariance: np.ndarray
    hits: int
    last_t: float
    method: str
    confirmed: bool = False
    score: float = 0.0
    absorbed: set[int] = field(default_factory=set)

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
        poses = [p for p in poses if np.isfinite([p.x_m, p.y_m, p.yaw_rad]).all()]
        meas = [pose_to_odom(p, base_in_odom) for p in poses]
        pairs = []
        for j, (z, r) in enumerate(meas):
            for i, tr in enumerate(self.tracks):
                innov = self._innovation(z, tr, poses[j].method)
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
            self._correct(self.tracks[i], *meas[j], t, poses[j].method, poses[j].score)
        for j, (z, r) in enumerate(meas):
            if j not in used_m:
                self.tracks.append(Track(self._next_id, z.copy(), r.copy(), 1, t, poses[j].method, self.cfg.confirm_hits <= 1, poses[j].score))
                self._next_id += 1
        self.tracks = [tr for tr in self.tracks if t - tr.last_t <= self.cfg.max_age_s]
        self._merge()
        return self.confirmed()

    def _merge(self) -> None:
        """Merge tracks that sit on one trolley into one.

        Far views of a trolley are biased the same way frame after frame, so a track built from
        them is surer of itself than it should be, and closer views, which disagree, start a
        second track. The merged track keeps the state of the one with the more precise
        position (the closer views) and the identity (id, hits, confirmation) of the older one,
        so the mission's target keeps its id while its estimate improves.
        """
        out: list[Track] = []
        for tr in sorted(self.tracks, key=lambda k: k.id):
            twin = next((k for k in out if math.hypot(*(tr.mean[:2] - k.mean[:2])) <= self.cfg.merge_m), None)
            if twin is None:
                out.append(tr)
                continue
            if np.trace(tr.covariance[:2, :2]) < np.trace(twin.covariance[:2, :2]):
                twin.mean, twin.covariance, twin.method = tr.mean, tr.covariance, tr.method
            twin.score = (twin.score * twin.hits + tr.score * tr.hits) / (twin.hits + tr.hits)
            twin.hits += tr.hits
            twin.last_t = max(twin.last_t, tr.last_t)
            twin.confirmed = twin.confirmed or tr.confirmed or twin.hits >= self.cfg.confirm_hits
            twin.absorbed |= {tr.id} | tr.absorbed
        self.tracks = out

    def forget_near(self, xy_odom: np.ndarray, radius_m: float) -> list[int]:
        """Drop the tracks within ``radius_m`` of ``xy_odom (2,)``: a trolley the robot picked up
        is no longer where it was seen. Returns the dropped ids."""
        return self.forget([tr.id for tr in self.tracks if math.hypot(*(tr.mean[:2] - np.asarray(xy_odom))) <= radius_m])

    def forget(self, ids: list[int]) -> list[int]:
        """Drop the tracks ``ids`` (a trolley that should have been seen and was not)."""
        self.tracks = [tr for tr in self.tracks if tr.id not in ids]
        return list(ids)

    def confirmed(self) -> list[Track]:
        return [tr for tr in self.tracks if tr.confirmed]

    def _innovation(self, z: np.ndarray, tr: Track, method: str) -> np.ndarray:
        """``z - mean`` with the yaw wrapped; a keypoint yaw half a turn from the track's is
        taken as the front/rear ambiguity of the network and flipped (depth fits are not)."""
        innov = z - tr.mean
        innov[2] = _wrap(innov[2])
        if method in self.cfg.yaw_ambiguous_methods and abs(innov[2]) > math.pi / 2:
            innov[2] = _wrap(innov[2] + math.pi)
        return innov

    def _correct(self, tr: Track, z: np.ndarray, r: np.ndarray, t: float, method: str, score: float) -> None:
        innov = self._innovation(z, tr, method)
        S = tr.covariance + r
        K = tr.covariance @ np.linalg.inv(S)
        tr.mean = tr.mean + K @ innov
        tr.mean[2] = _wrap(tr.mean[2])
        tr.covariance = (np.eye(3) - K) @ tr.covariance
        tr.score += (score - tr.score) / (tr.hits + 1)
        tr.hits += 1
        tr.last_t = t
        tr.method = method
        tr.confirmed = tr.confirmed or tr.hits >= self.cfg.confirm_hits
