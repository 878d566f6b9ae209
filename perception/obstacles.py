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
    # A stereo camera's matcher straddles depth edges and returns "flying pixels" at depths
    # between the two surfaces, in free space; a sample is kept only where both neighbours
    # ``neighbour_px`` away along a row, or both along a column, lie within
    # ``agree_rel * z + agree_abs_m`` of its depth (a surface, not a smear across an edge).
    neighbour_px: int = 2
    agree_rel: float = 0.03
    agree_abs_m: float = 0.02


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
    good = np.isfinite(z) & (z > 0.0) & (z < cfg.max_range_m) & _on_a_surface(depth, rows, cols, z, cfg)
    z, rows, cols = z[good], rows[good], cols[good]
    K = camera.K
    opt = np.column_stack(((cols - K[0, 2]) / K[0, 0] * z, (rows - K[1, 2]) / K[1, 1] * z, z))
    pts = opt @ camera.optical2base[:3, :3].T + camera.optical2base[:3, 3]
    keep = (pts[:, 2] > cfg.min_height_m) & (pts[:, 2] < cfg.max_height_m)
    return np.ascontiguousarray(pts[keep, :2])


def _on_a_surface(depth: np.ndarray, rows: np.ndarray, cols: np.ndarray, z: np.ndarray, cfg: ObstacleConfig) -> np.ndarray:
    """Mask (like ``z``) of samples whose neighbours on both sides along a row or along a column
    agree with them (see ObstacleConfig): across an edge one side is the other surface, and along
    it the smear's depths are each their own."""
    h, w = depth.shape
    n = cfg.neighbour_px
    tol = cfg.agree_rel * np.nan_to_num(z, nan=0.0) + cfg.agree_abs_m

    def agrees(dr: int, dc: int) -> np.ndarray:
        nb = depth[np.clip(rows + dr, 0, h - 1), np.clip(cols + dc, 0, w - 1)]
        with np.errstate(invalid="ignore"):
            return np.abs(nb - z) <= tol  # a NaN neighbour never agrees

    return (agrees(0, n) & agrees(0, -n)) | (agrees(n, 0) & agrees(-n, 0))
