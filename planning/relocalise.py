"""Correcting odometry drift against the map: depth points of a scan matched to the hall.

Wheel odometry drifts (the twin's model: a random walk of 2 mm per square-root metre per wheel,
some 4-5 deg of heading over a three-trolley mission), and a held trolley blinds the camera, so
the robot must know where it is before it drives into a corral lane. When the robot turns a full
circle to look for trolleys, the depth points of walls, pillars, benches and corral rails are
collected in odom; ``match_scan`` finds the map <- odom correction that puts them back on the
map's obstacles: a coarse grid search over heading and position, then a finer one, on the
map's distance field with a truncated cost (people and unknown objects are outliers).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from trolleybot.frames import Pose2
from trolleybot.planning.world import WorldMap


@dataclass(frozen=True)
class RelocaliseConfig:
    """Search window and acceptance (metres, degrees)."""

    max_shift_m: float = 0.6
    max_turn_deg: float = 8.0
    truncate_m: float = 0.25  # a point farther than this from any obstacle costs this much
    min_points: int = 300
    max_points: int = 3000  # a scan is thinned to this many points
    min_inliers: float = 0.5  # accept only a correction that leaves this fraction on the map
    min_cost_drop: float = 0.15  # and lowers the mean truncated distance by this fraction
    min_correction_m: float = 0.05  # smaller corrections are within the map's grid: not applied
    min_correction_deg: float = 0.5
    prior_per_m: float = 0.02  # cost per metre of shift: a wall alone does not fix the position along it
    prior_per_rad: float = 0.05


@dataclass(frozen=True)
class Relocalisation:
    """The result: the corrected map <- odom pose and how well the scan fits before and after."""

    map_from_odom: Pose2
    accepted: bool
    inliers_before: float
    inliers_after: float
    points: int
    correction: Pose2  # applied on the left: map <- map

    def describe(self) -> str:
        c = self.correction
        state = "applied" if self.accepted else "not applied"
        return f"map match {state}: {c.x * 100:+.1f} cm, {c.y * 100:+.1f} cm, {math.degrees(c.yaw):+.2f} deg; inliers {self.inliers_before:.2f} -> {self.inliers_after:.2f} of {self.points} points"


class _SurfaceField:
    """Unsigned distance (m) from a point to the nearest obstacle surface of ``world``.

    Depth returns come from surfaces seen from free space, and with noise some land just inside
    a wall. The map's own clearance is 0 inside obstacles and outside the hall, which would let a
    search push points into walls for free; here both sides of a surface count, on a grid that
    extends ``pad_m`` beyond the hall's walls.
    """

    def __init__(self, world: WorldMap, truncate: float, pad_m: float = 0.5) -> None:
        import cv2

        r = world.cfg.resolution_m
        pad = int(math.ceil(pad_m / r))
        occupied = np.pad((world.distance <= 0).astype(np.uint8), pad, constant_values=1)
        inside = cv2.distanceTransform(occupied, cv2.DIST_L2, 5).astype(np.float64) * r
        outside = cv2.distanceTransform(1 - occupied, cv2.DIST_L2, 5).astype(np.float64) * r
        self.field = np.where(occupied > 0, inside, outside)
        self.origin = world.origin - pad * r
        self.r, self.truncate = r, truncate

    def __call__(self, pts: np.ndarray) -> np.ndarray:
        c = np.floor((pts - self.origin) / self.r).astype(int)
        h, w = self.field.shape
        inside = (c[:, 0] >= 0) & (c[:, 0] < w) & (c[:, 1] >= 0) & (c[:, 1] < h)
        d = np.full(len(pts), self.truncate)
        d[inside] = np.minimum(self.field[c[inside, 1], c[inside, 0]], self.truncate)
        return d


def _cost(field: _SurfaceField, pts: np.ndarray) -> tuple[float, float]:
    d = field(pts)
    return float(d.mean()), float((d < 0.1).mean())


def match_scan(world: WorldMap, points_odom: np.ndarray, map_from_odom: Pose2, cfg: RelocaliseConfig = RelocaliseConfig()) -> Relocalisation:
    """Best map <- odom for ``points_odom (N, 2)`` (depth points of static structure, odom frame).

    The correction ``C`` is searched around the scan's centroid, so a heading change does not
    swing far points across the hall: ``map_from_odom' = C * map_from_odom``.
    """
    n = len(points_odom)
    if n < cfg.min_points:
        return Relocalisation(map_from_odom, False, 0.0, 0.0, n, Pose2(0.0, 0.0, 0.0))
    if n > cfg.max_points:
        points_odom = points_odom[np.random.default_rng(0).choice(n, cfg.max_points, replace=False)]
    field = _SurfaceField(world, cfg.truncate_m)
    pts_map = map_from_odom.transform_points(points_odom)
    centre = pts_map.mean(axis=0)
    rel = pts_map - centre
    base_cost, base_in = _cost(field, pts_map)
    best = (base_cost, 0.0, 0.0, 0.0)
    # coarse then fine: (yaw step deg, shift step m, half-window in steps)
    windows = [(1.0, 0.1, (round(cfg.max_turn_deg), round(cfg.max_shift_m / 0.1))), (0.25, 0.025, (4, 4))]
    for yaw_step, xy_step, (ny, nxy) in windows:
        _, by, bx, bth = best
        shifts = np.arange(-nxy, nxy + 1) * xy_step
        for k in range(-ny, ny + 1):
            th = bth + math.radians(k * yaw_step)
            c, s = math.cos(th), math.sin(th)
            turned = rel @ np.array([[c, s], [-s, c]]) + centre
            for dx in shifts:
                for dy in shifts:
                    cost, _ = _cost(field, turned + (bx + dx, by + dy))
                    cost += cfg.prior_per_m * math.hypot(bx + dx, by + dy) + cfg.prior_per_rad * abs(th)
                    if cost < best[0]:
                        best = (cost, by + dy, bx + dx, th)
    _, by, bx, th = best
    # C: rotate by th about the centroid, then shift
    c, s = math.cos(th), math.sin(th)
    tx = centre[0] - (c * centre[0] - s * centre[1]) + bx
    ty = centre[1] - (s * centre[0] + c * centre[1]) + by
    corr = Pose2(float(tx), float(ty), float(th))
    corrected = corr.compose(map_from_odom)
    after_cost, after_in = _cost(field, corrected.transform_points(points_odom))
    matters = math.hypot(bx, by) >= cfg.min_correction_m or abs(math.degrees(th)) >= cfg.min_correction_deg
    accepted = matters and after_in >= cfg.min_inliers and after_cost <= (1.0 - cfg.min_cost_drop) * base_cost
    return Relocalisation(corrected if accepted else map_from_odom, bool(accepted), base_in, after_in, n, corr)
