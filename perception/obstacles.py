"""Obstacles from the depth image: what stands on the floor in front of the robot.

UMCP finds trolleys; everything else the robot must not drive into (people, a bag, a pillar the
map lacks) it sees only in depth. Pixels on a coarse grid are back-projected to base_link and
kept when they stand above the floor and below the robot's height; the mission checks its path
against these points and stops when one lies on it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from trolleybot.camera_model import PinholeCamera
from trolleybot.perception.rear_plane import check_depth


@dataclass(frozen=True)
class ObstacleConfig:
    """Which depth returns count as obstacles (metres, pixels)."""

    stride_px: int = 6  # sample every stride-th pixel in both directions
    min_height_m: float = 0.08  # above floor noise at the far end of the range
    max_height_m: float = 1.90  # taller than the robot, people's heads included
    max_range_m: float = 4.0  # the stop check looks this far ahead at most


def depth_obstacles(depth: np.ndarray, camera: PinholeCamera, cfg: ObstacleConfig = ObstacleConfig()) -> np.ndarray:
    """Obstacle points ``(N, 2)`` (x, y in base_link, metres) from ``depth (H, W)`` metres, NaN = none.

    Raises
    ------
    ImageError
        When ``depth`` is not a float ``(H, W)`` map of the camera's size.
    """
    check_depth(depth, camera)
    s = cfg.stride_px
    z = depth[s // 2 :: s, s // 2 :: s]
    rows, cols = np.mgrid[s // 2 : depth.shape[0] : s, s // 2 : depth.shape[1] : s]
    good = np.isfinite(z) & (z > 0.0) & (z < cfg.max_range_m)
    z, rows, cols = z[good], rows[good], cols[good]
    K = camera.K
    opt = np.column_stack(((cols - K[0, 2]) / K[0, 0] * z, (rows - K[1, 2]) / K[1, 1] * z, z))
    pts = opt @ camera.optical2base[:3, :3].T + camera.optical2base[:3, 3]
    keep = (pts[:, 2] > cfg.min_height_m) & (pts[:, 2] < cfg.max_height_m)
    return np.ascontiguousarray(pts[keep, :2])
