"""The 2D world the planner sees: a distance field over the hall floor.

Static obstacles (walls, pillars, benches, the corral's rails) come from the scene YAML; trolleys
and people are handed in at run time (``with_dynamic``), as perception sees them. The field holds,
at every cell centre, the exact distance to the nearest obstacle (capped at ``max_range_m``), and a
query interpolates it, so a footprint check is a handful of lookups: a footprint is a set of points
(:mod:`trolleybot.planning.footprint`), and a pose is free when every point is farther than a margin
from the nearest obstacle.

Why exact: the field used to be an occupancy raster through OpenCV's distance transform. Drawing at
whole cells and measuring between cell centres put its readings up to 3.8 cm over the true distance
(20 random scenes, 2.5 cm cells), a third of the planner's 12 cm margin, and a transport path passed
a pillar 2.5 mm inside it (the planner tests caught it, once in many runs).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from trolleybot.frames import Pose2
from trolleybot.settings import SceneConfig, TrolleyConfig


@dataclass(frozen=True)
class WorldConfig:
    """Rasterisation settings."""

    resolution_m: float = 0.025  # grid cell size
    person_radius_m: float = 0.3  # a standing person as a disc
    max_range_m: float = 1.0  # the field is exact to this distance and reads it beyond (every clearance asked of it is nearer)
    # A query interpolates four cell centres. The distance to a convex obstacle is a convex function
    # whose curvature at distance rho is at most 1/rho, so the interpolation reads at most
    # r^2 / (4 rho) over it (r the cell size); this is that bound at rho = 5 cm (3.1 mm at 2.5 cm
    # cells), taken off every reading: readings of 5 cm and more are lower bounds.
    bound_from_m: float = 0.05


@dataclass(frozen=True)
class Rect:
    """A rectangle obstacle: centre pose in the map and full size (m)."""

    pose: Pose2
    length_m: float
    width_m: float
    label: str = "a rectangle"  # what it is, for messages

    def corners(self) -> np.ndarray:
        hl, hw = self.length_m / 2, self.width_m / 2
        return self.pose.transform_points(np.array([[hl, hw], [-hl, hw], [-hl, -hw], [hl, -hw]]))

    def distance(self, xy: np.ndarray) -> np.ndarray:
        """Distance (m) from points ``(N, 2)`` to the rectangle (0 inside)."""
        q = self.pose.inverse().transform_points(np.atleast_2d(xy))
        return np.hypot(np.maximum(np.abs(q[:, 0]) - self.length_m / 2, 0.0), np.maximum(np.abs(q[:, 1]) - self.width_m / 2, 0.0))


@dataclass(frozen=True)
class Disc:
    """A disc obstacle (m)."""

    xy: tuple[float, float]
    radius_m: float
    label: str = "a disc"

    def distance(self, xy: np.ndarray) -> np.ndarray:
        """Distance (m) from points ``(N, 2)`` to the disc (0 inside)."""
        return np.maximum(np.hypot(*(np.atleast_2d(xy) - np.array(self.xy)).T) - self.radius_m, 0.0)


def static_obstacles(scene: SceneConfig) -> list[Rect | Disc]:
    """Pillars, benches and the corral's rails of ``scene`` (walls are the grid's border)."""
    obs: list[Rect | Disc] = [Disc(tuple(p.xy_m), p.radius_m, f"the pillar at ({p.xy_m[0]:.1f}, {p.xy_m[1]:.1f})") for p in scene.pillars]
    obs += [Rect(Pose2(b.pose.xy_m[0], b.pose.xy_m[1], b.pose.yaw), b.size_m[0], b.size_m[1], f"the bench at ({b.pose.xy_m[0]:.1f}, {b.pose.xy_m[1]:.1f})") for b in scene.benches]
    c = scene.corral
    cp = Pose2(c.pose.xy_m[0], c.pose.xy_m[1], c.pose.yaw)
    rail = 0.08  # rails 5 cm, posts 7 cm across
    obs.append(Rect(cp.compose(Pose2(c.depth_m, 0.0, 0.0)), rail, c.width_m + rail, "the corral's back rail"))
    for side in (1, -1):
        obs.append(Rect(cp.compose(Pose2(c.depth_m / 2, side * c.width_m / 2, 0.0)), c.depth_m + rail, rail, f"the corral's {'left' if side > 0 else 'right'} rail"))
    return obs


def trolley_obstacle(pose: Pose2, trolley: TrolleyConfig, label: str = "a trolley") -> Rect:
    """A trolley as its footprint rectangle (the trolley frame is centred on its wheel base)."""
    return Rect(pose, trolley.length_m, trolley.width_m, label)


class WorldMap:
    """Distance field of a hall with its obstacles.

    Parameters
    ----------
    scene : the hall and static obstacles
    obstacles : extra obstacles (trolleys, people) in the map frame
    """

    def __init__(self, scene: SceneConfig, obstacles: list[Rect | Disc] = (), cfg: WorldConfig = WorldConfig()) -> None:
        self.scene = scene
        self.cfg = cfg
        self.obstacles = list(static_obstacles(scene)) + list(obstacles)
        sx, sy = scene.hall.size_m
        self.origin = np.array([-sx / 2, -sy / 2])
        r = cfg.resolution_m
        self.shape = (math.ceil(sy / r), math.ceil(sx / r))
        # centres of the cells and of a ring of cells outside the hall, where the walls' distance
        # is negative: a query outside the hall then reads 0 without a test of its own
        self._centre0 = self.origin - 0.5 * r  # the first (outside) centre
        self._xs = self._centre0[0] + np.arange(self.shape[1] + 2) * r
        self._ys = self._centre0[1] + np.arange(self.shape[0] + 2) * r
        field = np.minimum(self._wall_distance(self._xs[None, :], self._ys[:, None]), cfg.max_range_m)
        for ob in self.obstacles:
            if isinstance(ob, Rect):
                self._lower(field, ob)
        discs = [ob for ob in self.obstacles if isinstance(ob, Disc)]
        for k in range(0, len(discs), 64):  # together: a planning map has a disc per memory cell
            self._lower_discs(field, discs[k : k + 64])
        self.distance = np.maximum(field[1:-1, 1:-1], 0.0)  # (rows, cols): metres at the cell centres
        self._flat = field.ravel()
        self._per_m = 1.0 / r
        self._last = np.array([field.shape[1] - 2, field.shape[0] - 2])
        self._corners = np.array([0, 1, field.shape[1], field.shape[1] + 1])
        self._row = field.shape[1]
        self._slack = r * r / (4 * cfg.bound_from_m)

    def _wall_distance(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Distance (m) from points to the hall's walls (negative outside the hall)."""
        sx, sy = self.scene.hall.size_m
        return np.minimum(sx / 2 - np.abs(x), sy / 2 - np.abs(y))

    def _window(self, lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """First and past-last (col, row) of the cell centres within ``max_range_m`` of the box
        ``lo``-``hi`` (m), clipped to the grid."""
        reach, r = self.cfg.max_range_m, self.cfg.resolution_m
        c0 = np.maximum(np.floor((lo - reach - self._centre0) / r).astype(int), 0)
        c1 = np.minimum(np.ceil((hi + reach - self._centre0) / r).astype(int) + 1, (len(self._xs), len(self._ys)))
        return c0, c1

    def _lower(self, field: np.ndarray, ob: Rect) -> None:
        """Lower ``field`` to the exact distance to ``ob`` at every cell centre within
        ``max_range_m`` of it (in place)."""
        corners = ob.corners()
        c0, c1 = self._window(corners.min(axis=0), corners.max(axis=0))
        if np.any(c1 <= c0):
            return  # wholly outside the hall
        gx, gy = np.meshgrid(self._xs[c0[0] : c1[0]], self._ys[c0[1] : c1[1]])
        d = ob.distance(np.column_stack((gx.ravel(), gy.ravel()))).reshape(gx.shape)
        window = field[c0[1] : c1[1], c0[0] : c1[0]]
        np.minimum(window, d, out=window)

    def _lower_discs(self, field: np.ndarray, discs: list[Disc]) -> None:
        """:meth:`_lower` for discs, all at once over windows of one size."""
        if not discs:
            return
        xy = np.array([d.xy for d in discs])  # (D, 2)
        radius = np.array([d.radius_m for d in discs])
        c0, _ = self._window(xy - radius.max(), xy)
        n = math.ceil(2 * (radius.max() + self.cfg.max_range_m) / self.cfg.resolution_m) + 2
        cols = c0[:, 0, None] + np.arange(n)  # (D, n)
        rows = c0[:, 1, None] + np.arange(n)
        dx = self._xs[np.minimum(cols, len(self._xs) - 1)] - xy[:, 0, None]
        dy = self._ys[np.minimum(rows, len(self._ys) - 1)] - xy[:, 1, None]
        d = np.maximum(np.hypot(dx[:, None, :], dy[:, :, None]) - radius[:, None, None], 0.0)  # (D, n, n)
        for (col, row), di in zip(c0, d, strict=True):
            window = field[row : row + n, col : col + n]  # cut short at the grid's far edges
            np.minimum(window, di[: window.shape[0], : window.shape[1]], out=window)

    def with_dynamic(self, trolleys: list[Rect] = (), people: list[tuple[float, float]] = ()) -> WorldMap:
        """This map plus run-time obstacles (trolleys as rectangles, people as discs)."""
        extra = list(trolleys) + [Disc(tuple(p), self.cfg.person_radius_m) for p in people]
        static = len(static_obstacles(self.scene))
        return WorldMap(self.scene, self.obstacles[static:] + extra, self.cfg)

    def nearest(self, xy: np.ndarray) -> tuple[str, float]:
        """What is nearest to any of the points ``(N, 2)`` (map), and how far (m): for messages."""
        xy = np.atleast_2d(xy)
        sx, sy = self.scene.hall.size_m
        wall = float(np.min(np.minimum(sx / 2 - np.abs(xy[:, 0]), sy / 2 - np.abs(xy[:, 1]))))
        best = ("a wall", wall)
        for ob in self.obstacles:
            d = float(np.min(ob.distance(xy)))
            if d < best[1]:
                best = (ob.label, d)
        return best

    def _cell(self, xy: np.ndarray) -> np.ndarray:
        """Map (m) to fractional grid (col, row)."""
        return (np.asarray(xy, np.float64) - self.origin) / self.cfg.resolution_m

    def clearance(self, xy: np.ndarray) -> np.ndarray:
        """Distance (m) from points ``(N, 2)`` in the map to the nearest obstacle: a lower bound
        from 5 cm (``bound_from_m``) up to ``max_range_m``, which it reads beyond; 0 outside the
        hall. (This is the planner's inner loop, hence the flat indexing.)"""
        xy = np.atleast_2d(xy)
        u = (xy - self._centre0) * self._per_m  # fractional index among the cell centres (col, row)
        i0 = np.minimum(np.maximum(u.astype(np.intp), 0), self._last)
        f = np.minimum(np.maximum(u - i0, 0.0), 1.0)
        q = self._flat[(i0[:, 1] * self._row + i0[:, 0])[:, None] + self._corners]  # (N, 4)
        x0 = q[:, 0] + (q[:, 1] - q[:, 0]) * f[:, 0]
        x1 = q[:, 2] + (q[:, 3] - q[:, 2]) * f[:, 0]
        return np.maximum(x0 + (x1 - x0) * f[:, 1] - self._slack, 0.0)
