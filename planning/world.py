"""The 2D world the planner sees: a distance field over the hall floor.

Static obstacles (walls, pillars, benches, the corral's rails) come from the scene YAML; trolleys
and people are handed in at run time (``with_dynamic``), as perception sees them. Everything is
rasterised into an occupancy grid and turned into a distance field (metres to the nearest occupied
cell), so a footprint check is a handful of lookups: the footprint is covered by discs and a pose is
free when every disc centre is farther from the nearest obstacle than the disc's radius plus a margin.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from trolleybot.frames import Pose2
from trolleybot.settings import SceneConfig, TrolleyConfig


@dataclass(frozen=True)
class WorldConfig:
    """Rasterisation settings."""

    resolution_m: float = 0.025  # grid cell size
    person_radius_m: float = 0.3  # a standing person as a disc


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
        free = np.full(self.shape, 255, np.uint8)
        free[0, :] = free[-1, :] = free[:, 0] = free[:, -1] = 0  # walls
        for ob in self.obstacles:
            if isinstance(ob, Disc):
                c = self._cell(np.array(ob.xy))
                cv2.circle(free, (int(c[0]), int(c[1])), max(1, round(ob.radius_m / r)), 0, -1)
            else:
                cv2.fillConvexPoly(free, np.round(self._cell(ob.corners())).astype(np.int32), 0)
        self.distance = cv2.distanceTransform(free, cv2.DIST_L2, 5).astype(np.float64) * r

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
        """Distance (m) from points ``(N, 2)`` in the map to the nearest obstacle; 0 outside the hall."""
        c = np.floor(self._cell(np.atleast_2d(xy))).astype(int)
        inside = (c[:, 0] >= 0) & (c[:, 0] < self.shape[1]) & (c[:, 1] >= 0) & (c[:, 1] < self.shape[0])
        out = np.zeros(len(c))
        out[inside] = self.distance[c[inside, 1], c[inside, 0]]
        # the field is measured between cell centres: take half a cell off to stay conservative
        return np.maximum(out - 0.5 * self.cfg.resolution_m, 0.0)

