"""Obstacles from the depth image: what stands on the floor in front of the robot.

UMCP finds trolleys; everything else the robot must not drive into (people, a bag, a pillar the
map lacks) it sees only in depth. Pixels on a coarse grid are back-projected to base_link and
kept when they stand above the floor and below the robot's height; the mission checks its path
against these points and stops when one lies on it.

"Above the floor" is measured from the floor the frame shows, not from z = 0 of base_link: a
camera tilted half a degree from its nominal mounting (the d435i profile draws up to that per
run, unknown to the robot) or a chassis rocking on its casters lifts the floor 3-4 cm at 4 m,
and with the depth noise there the far floor read as a band of obstacles across the hall
(paper_grid/dir015_d09.0_yaw090: a plan around it to the staging pose twice as long). So each
frame fits a plane to the samples near the nominal floor (:func:`floor_plane`) and heights are
taken above it; a frame that shows too little floor keeps the nominal one.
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
    # the floor fit: samples within floor_band_m of the nominal floor, the plane refitted to those
    # within floor_inlier_m of it; taken if it rests on floor_min_samples spread over
    # floor_min_spread_m of range and tilts and lifts no more than a mounting error could
    floor_band_m: float = 0.10
    floor_inlier_m: float = 0.025
    floor_min_samples: int = 200
    floor_min_spread_m: float = 1.0
    floor_max_tilt_deg: float = 2.0
    floor_max_offset_m: float = 0.05


def depth_obstacles(depth: np.ndarray, camera: PinholeCamera, cfg: ObstacleConfig = ObstacleConfig()) -> np.ndarray:
    """Obstacle points ``(N, 2)`` (x, y in base_link, metres) from ``depth (H, W)`` metres, NaN = none.

    Raises
    ------
    ImageError
        When ``depth`` is not a float ``(H, W)`` map of the camera's size.
    """
    check_depth(depth, camera)
    pts = sample_points(depth, camera, cfg)
    a, b, c = floor_plane(pts, cfg)
    height = pts[:, 2] - (a + b * pts[:, 0] + c * pts[:, 1])
    keep = (height > cfg.min_height_m) & (height < cfg.max_height_m)
    return np.ascontiguousarray(pts[keep, :2])


def sample_points(depth: np.ndarray, camera: PinholeCamera, cfg: ObstacleConfig = ObstacleConfig()) -> np.ndarray:
    """The depth samples the obstacle check looks at, back-projected: ``(N, 3)`` base_link metres.

    Every ``stride_px``-th pixel of ``depth (H, W)`` (metres, NaN = none, already checked) that is
    finite, positive, nearer than ``max_range_m`` and on a surface (not a flying pixel).
    """
    s = cfg.stride_px
    z = depth[s // 2 :: s, s // 2 :: s]
    rows, cols = np.mgrid[s // 2 : depth.shape[0] : s, s // 2 : depth.shape[1] : s]
    good = np.isfinite(z) & (z > 0.0) & (z < cfg.max_range_m) & _on_a_surface(depth, rows, cols, z, cfg)
    z, rows, cols = z[good], rows[good], cols[good]
    K = camera.K
    opt = np.column_stack(((cols - K[0, 2]) / K[0, 0] * z, (rows - K[1, 2]) / K[1, 1] * z, z))
    return opt @ camera.optical2base[:3, :3].T + camera.optical2base[:3, 3]


def floor_plane(pts: np.ndarray, cfg: ObstacleConfig = ObstacleConfig()) -> tuple[float, float, float]:
    """The floor ``z = a + b x + c y`` (base_link, metres) that depth samples ``pts (N, 3)``
    (base_link) show, or ``(0, 0, 0)`` (the nominal floor) when too few of them lie on a floor
    near the nominal one, or the plane fitted tilts or lifts more than a mounting error could."""
    nominal = (0.0, 0.0, 0.0)
    on = np.abs(pts[:, 2]) < cfg.floor_band_m
    coef = np.zeros(3)
    for _ in range(2):  # fit, then refit to the samples on the first plane (a low box's top drops out)
        if on.sum() < cfg.floor_min_samples or np.ptp(pts[on, 0]) < cfg.floor_min_spread_m:
            return nominal
        A = np.column_stack((np.ones(int(on.sum())), pts[on, 0], pts[on, 1]))
        coef = np.linalg.lstsq(A, pts[on, 2], rcond=None)[0]
        on &= np.abs(pts[:, 2] - (coef[0] + coef[1] * pts[:, 0] + coef[2] * pts[:, 1])) < cfg.floor_inlier_m
    tilt = np.degrees(np.arctan(np.hypot(coef[1], coef[2])))
    if tilt > cfg.floor_max_tilt_deg or abs(coef[0]) > cfg.floor_max_offset_m:
        return nominal
    return float(coef[0]), float(coef[1]), float(coef[2])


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
