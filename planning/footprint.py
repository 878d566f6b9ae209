"""Footprints as disc covers in base_link: the robot alone, and the robot with a grasped trolley.

A rectangle is covered by a row of equal discs along its long axis, so a footprint check against
the world's distance field is one lookup per disc. The cover is conservative by construction (every
point of the rectangle lies in some disc) and overshoots the sides by a couple of centimetres.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from trolleybot.frames import Pose2
from trolleybot.settings import RobotConfig, TrolleyConfig


@dataclass(frozen=True)
class Footprint:
    """Discs in base_link: ``centres (N, 2)`` m and ``radii (N,)`` m."""

    name: str
    centres: np.ndarray
    radii: np.ndarray

    def in_map(self, pose: Pose2) -> np.ndarray:
        """Disc centres ``(N, 2)`` in the map for the robot at ``pose``."""
        return pose.transform_points(self.centres)

    def __add__(self, other: Footprint) -> Footprint:
        return Footprint(f"{self.name}+{other.name}", np.vstack((self.centres, other.centres)), np.concatenate((self.radii, other.radii)))


def cover_rectangle(name: str, x_range: tuple[float, float], half_width: float, spacing_factor: float = 1.0) -> Footprint:
    """Discs covering ``x in x_range, |y| <= half_width`` (base_link, metres).

    The disc radius is 1.12 x the half width, so consecutive discs may be ``2 sqrt(r^2 - w^2)``
    apart and still cover the full width between them.
    """
    x0, x1 = x_range
    if not x1 > x0 or not half_width > 0:
        raise ValueError(f"footprint {name}: need x1 > x0 and half_width > 0, got {x_range}, {half_width}")
    r = 1.12 * half_width
    half_chord = math.sqrt(r**2 - half_width**2)
    first, last = x0 + half_chord, x1 - half_chord
    n = max(1, math.ceil((last - first) / (2 * half_chord * spacing_factor)) + 1)
    xs = np.linspace(first, last, n) if n > 1 else np.array([(x0 + x1) / 2])
    if n == 1:
        r = math.hypot(max(x1 - xs[0], xs[0] - x0), half_width)
    return Footprint(name, np.column_stack((xs, np.zeros(n))), np.full(n, r))


def robot_footprint(robot: RobotConfig) -> Footprint:
    """The robot's body (base_link at the axle centre, the body centred on it)."""
    hl = robot.base.length_m / 2
    return cover_rectangle("robot", (-hl, hl), robot.base.width_m / 2)


def trolley_offset_when_held(robot: RobotConfig, trolley: TrolleyConfig, gap_m: float) -> float:
    """x (base_link) of the trolley's origin when held: its rear frame ``gap_m`` ahead of the robot's front."""
    return robot.base.length_m / 2 + gap_m - trolley.rear_frame_x_m


def transport_footprint(robot: RobotConfig, trolley: TrolleyConfig, gap_m: float) -> Footprint:
    """Robot plus the trolley it holds in front of it."""
    x = trolley_offset_when_held(robot, trolley, gap_m)
    t = cover_rectangle("trolley", (x - trolley.length_m / 2, x + trolley.length_m / 2), trolley.width_m / 2)
    return robot_footprint(robot) + t
