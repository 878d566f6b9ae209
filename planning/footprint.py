"""Footprints in base_link: the robot alone, and the robot with a grasped trolley.

A footprint is a set of points on the outlines and centre lines of its rectangles, about 5 cm
apart. A pose is free when every point is farther than the clearance margin from the nearest
obstacle in the world's distance field; with the points that close and every obstacle wider than
the point spacing, nothing can slip between them. (Disc covers were tried first: a single row of
discs that covers a rectangle's width overshoots its ends by 0.6 half-widths, which kept a held
trolley from the back row of the corral.)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from trolleybot.frames import Pose2
from trolleybot.settings import RobotConfig, TrolleyConfig

SPACING_M = 0.05


@dataclass(frozen=True)
class Footprint:
    """Points ``(N, 2)`` in base_link (m) and the narrowest half width of the shape (m)."""

    name: str
    points: np.ndarray
    half_width_m: float

    def in_map(self, pose: Pose2) -> np.ndarray:
        """The points ``(N, 2)`` in the map for the robot at ``pose``."""
        return pose.transform_points(self.points)

    @property
    def front_back_symmetric(self) -> bool:
        """Whether turned half a circle about base_link it covers the same ground (the robot
        alone; not with a trolley held in front)."""
        pts = self.points
        flipped = -pts
        d = np.hypot(pts[:, None, 0] - flipped[None, :, 0], pts[:, None, 1] - flipped[None, :, 1]).min(axis=1)
        return bool(d.max() < 1e-6)

    def __add__(self, other: Footprint) -> Footprint:
        return Footprint(f"{self.name}+{other.name}", np.vstack((self.points, other.points)), min(self.half_width_m, other.half_width_m))


def rectangle(name: str, x_range: tuple[float, float], half_width: float, spacing: float = SPACING_M) -> Footprint:
    """Outline and centre line of ``x in x_range, |y| <= half_width`` (base_link, metres)."""
    x0, x1 = x_range
    if not x1 > x0 or not half_width > 0:
        raise ValueError(f"footprint {name}: need x1 > x0 and half_width > 0, got {x_range}, {half_width}")
    nx = max(2, math.ceil((x1 - x0) / spacing) + 1)
    ny = max(2, math.ceil(2 * half_width / spacing) + 1)
    xs = np.linspace(x0, x1, nx)
    ys = np.linspace(-half_width, half_width, ny)
    pts = [np.column_stack((xs, np.full(nx, y))) for y in (-half_width, 0.0, half_width)]
    pts += [np.column_stack((np.full(ny, x), ys)) for x in (x0, x1)]
    return Footprint(name, np.unique(np.vstack(pts).round(6), axis=0), half_width)


def robot_footprint(robot: RobotConfig) -> Footprint:
    """The robot's body (base_link at the axle centre, the body centred on it)."""
    hl = robot.base.length_m / 2
    return rectangle("robot", (-hl, hl), robot.base.width_m / 2)


def trolley_offset_when_held(robot: RobotConfig, trolley: TrolleyConfig, gap_m: float) -> float:
    """x (base_link) of the trolley's origin when held: its rear frame ``gap_m`` ahead of the robot's front."""
    return robot.base.length_m / 2 + gap_m - trolley.rear_frame_x_m


def transport_footprint(robot: RobotConfig, trolley: TrolleyConfig, gap_m: float) -> Footprint:
    """Robot plus the trolley it holds in front of it."""
    x = trolley_offset_when_held(robot, trolley, gap_m)
    return robot_footprint(robot) + rectangle("trolley", (x - trolley.length_m / 2, x + trolley.length_m / 2), trolley.width_m / 2)


def points_in_box(local: np.ndarray, x_lo: float, x_hi: float, half_width_m: float) -> np.ndarray:
    """Mask ``(N,)`` of points ``(N, 2)``, in the box's own frame, strictly inside
    ``x_lo < x < x_hi``, ``|y| < half_width_m`` (m)."""
    return (local[:, 0] > x_lo) & (local[:, 0] < x_hi) & (np.abs(local[:, 1]) < half_width_m)


def held_trolley_points(pts: np.ndarray, robot_pose: Pose2, held_x_m: float, trolley: TrolleyConfig, margin_m: float) -> np.ndarray:
    """Mask ``(N,)`` of map points ``(N, 2)`` on the trolley held by the robot at ``robot_pose``
    (its origin ``held_x_m`` ahead of base_link, see :func:`trolley_offset_when_held`), its box
    grown by ``margin_m``."""
    q = robot_pose.inverse().transform_points(pts) - (held_x_m, 0.0)
    hx, hy = trolley.length_m / 2 + margin_m, trolley.width_m / 2 + margin_m
    return points_in_box(q, -hx, hx, hy)
