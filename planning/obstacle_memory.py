"""A short memory of what depth showed on the floor: obstacles the camera no longer sees.

The camera looks ahead over 55 deg; a person passed on the approach, or standing beside the
staging pose while the robot faces the trolley, is out of view when the next path is planned.
Planning on the last frame alone then routes the robot's side through them. The memory keeps
depth obstacle points on a coarse grid in the odom frame (odometry carries them consistently;
the map correction of a relocalisation does not move them), and forgets a cell when

- the camera looks at it again and sees past it (depth along that bearing reaches farther):
  whoever stood there has gone (the clearing of a costmap's obstacle layer, without ray casting:
  one nearest range per bearing bin), or
- it has not been seen for ``memory_s`` (something that stood there: seen over at least
  ``standing_s``), or for ``passing_s`` (seen only briefly: someone walking past, whose trail
  would otherwise wall off the floor they crossed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from trolleybot.frames import Pose2


@dataclass(frozen=True)
class ObstacleMemoryConfig:
    """Grid and forgetting rules (metres, seconds, degrees)."""

    cell_m: float = 0.10
    # a cell not seen again this long is forgotten: longer than a refine at the staging pose
    # (10-15 s facing the trolley) plus the approach that saw the people beside it
    memory_s: float = 45.0
    # a cell seen over this long is something standing; one seen for less is someone walking
    # through it (a 0.45 m wide person at 0.8 m/s covers a 15 cm cell for about 0.75 s) ...
    standing_s: float = 1.0
    passing_s: float = 2.0  # ... and is forgotten this soon
    view_half_angle_deg: float = 24.0  # within the image's 27.5 deg half width, less its edges
    view_range_m: tuple[float, float] = (0.7, 3.6)  # where depth sees the floor (obstacles to 4 m)
    clear_before_m: float = 0.3  # a cell this much nearer than depth's nearest return on its bearing is free
    bearing_bin_deg: float = 1.5


class ObstacleMemory:
    """Depth obstacle cells (odom) with the time each was last seen."""

    def __init__(self, cfg: ObstacleMemoryConfig = ObstacleMemoryConfig()) -> None:  # noqa: B008
        self.cfg = cfg
        self._cells = np.zeros((0, 2), np.int64)
        self._seen_t = np.zeros(0)  # last seen
        self._first_t = np.zeros(0)  # first seen, in the current spell of sightings

    def __len__(self) -> int:
        return len(self._cells)

    def add(self, t: float, points_odom: np.ndarray, camera_odom: Pose2) -> None:
        """Take in one frame's obstacle points ``(N, 2)`` (odom, m) seen from ``camera_odom``.

        Cells in view that the frame sees past are cleared first, then the frame's cells are
        marked seen at ``t``, then cells older than ``memory_s`` are dropped.
        """
        pts = np.asarray(points_odom, np.float64).reshape(-1, 2)
        if not np.all(np.isfinite(pts)):
            raise ValueError("obstacle points must be finite (odom, m)")
        cfg = self.cfg
        new = np.unique(np.round(pts / cfg.cell_m).astype(np.int64), axis=0) if len(pts) else np.zeros((0, 2), np.int64)
        if len(self._cells):
            self._clear_seen_through(pts, camera_odom, hit=np.isin(_key(self._cells), _key(new)))
        if len(pts):
            # a cell seen again after a gap starts a new spell: a second passer-by is not someone standing
            lapsed = t - self._seen_t > cfg.passing_s
            first_old = np.where(lapsed, t, self._first_t)
            cells = np.vstack((self._cells, new))
            last = np.concatenate((self._seen_t, np.full(len(new), t)))
            first = np.concatenate((first_old, np.full(len(new), t)))
            cells, inverse = np.unique(cells, axis=0, return_inverse=True)
            latest, earliest = np.full(len(cells), -math.inf), np.full(len(cells), math.inf)
            np.maximum.at(latest, inverse.ravel(), last)
            np.minimum.at(earliest, inverse.ravel(), first)
            self._cells, self._seen_t, self._first_t = cells, latest, earliest
        standing = self._seen_t - self._first_t >= cfg.standing_s
        age = t - self._seen_t
        self._keep((age <= cfg.passing_s) | (standing & (age <= cfg.memory_s)))

    def _keep(self, mask: np.ndarray) -> None:
        self._cells, self._seen_t, self._first_t = self._cells[mask], self._seen_t[mask], self._first_t[mask]

    def _clear_seen_through(self, pts: np.ndarray, camera: Pose2, hit: np.ndarray) -> None:
        """Drop the cells in view that depth sees past, except those the frame ``hit``."""
        cfg = self.cfg
        lo, hi = cfg.view_range_m
        half = math.radians(cfg.view_half_angle_deg)
        width = math.radians(cfg.bearing_bin_deg)
        n_bins = int(math.ceil(2 * half / width))
        nearest = np.full(n_bins, hi + cfg.clear_before_m)  # nothing on a bearing: free to the view's end
        if len(pts):
            q = camera.inverse().transform_points(pts)
            b = np.arctan2(q[:, 1], q[:, 0])
            inside = np.abs(b) < half
            k = np.clip(((b[inside] + half) / width).astype(int), 0, n_bins - 1)
            np.minimum.at(nearest, k, np.hypot(q[inside, 0], q[inside, 1]))
        c = camera.inverse().transform_points(self._cells * cfg.cell_m)
        r = np.hypot(c[:, 0], c[:, 1])
        b = np.arctan2(c[:, 1], c[:, 0])
        in_view = (np.abs(b) < half) & (r > lo) & (r < hi)
        k = np.clip(((b + half) / width).astype(int), 0, n_bins - 1)
        # a cell the frame hit stays even when its centre's bearing sees past the body's edge
        through = in_view & (r < nearest[k] - cfg.clear_before_m) & ~hit
        self._keep(~through)

    def points(self) -> np.ndarray:
        """The remembered cell centres ``(M, 2)`` (odom, m)."""
        return self._cells * self.cfg.cell_m

    def forget_near(self, xy_odom: np.ndarray, radius_m: float) -> None:
        """Drop cells within ``radius_m`` of any of the points ``(K, 2)`` (odom): a trolley we took."""
        if not len(self._cells):
            return
        c = self.points()
        near = np.zeros(len(c), bool)
        for p in np.atleast_2d(xy_odom):
            near |= np.hypot(c[:, 0] - p[0], c[:, 1] - p[1]) < radius_m
        self._keep(~near)


def _key(cells: np.ndarray) -> np.ndarray:
    """One int64 per cell ``(N, 2)`` for set lookups (cells within +-2^20 of the origin)."""
    return (cells[:, 0] + (1 << 20)) * (1 << 21) + (cells[:, 1] + (1 << 20))
