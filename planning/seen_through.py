"""Free space from depth: whether the camera sees through where a track puts a trolley.

A track is the tracker's belief that a trolley stands somewhere; depth says what the camera sees
there now. Each depth obstacle point is the end of a ray from the camera. A ray that ends inside
a box is evidence that something stands in it; a ray that crosses the box and ends well beyond
it is evidence that nothing does, at least along that ray. A real trolley stops most of the rays
aimed at it (its panels, frame, wheels, luggage); a track left by a bad detection stops none.

Rays are taken on the floor plane (x, y): the points are above the floor and below the robot's
height (``perception.obstacles``), so a ray crosses the box's height band nearly everywhere it
crosses its footprint.
"""

from __future__ import annotations

import numpy as np


def rays_through_box(points: np.ndarray, camera_xy: np.ndarray, centre_xy: np.ndarray, yaw_rad: float, half_extents_m: tuple[float, float], beyond_m: float) -> tuple[int, int]:
    """How many rays end inside a box, and how many pass through it.

    Parameters
    ----------
    points : (N, 2) ray ends (depth obstacle points), metres, in the frame of ``camera_xy``
    camera_xy : (2,) where the rays start, same frame
    centre_xy, yaw_rad : the box's centre and heading, same frame
    half_extents_m : the box's half length (along its heading) and half width, metres
    beyond_m : a ray passes through only if it ends farther than this outside the box (a ray
        ending just past it may end on the very thing the box stands for, placed a little off)

    Returns
    -------
    inside, through : rays ending in the box; rays crossing it that end ``beyond_m`` outside it
    """
    if not len(points):
        return 0, 0
    c, s = np.cos(yaw_rad), np.sin(yaw_rad)
    rot = np.array([[c, s], [-s, c]])  # frame -> box frame
    p = (np.asarray(points, float) - centre_xy) @ rot.T
    o = (np.asarray(camera_xy, float) - centre_xy) @ rot.T
    hx, hy = half_extents_m
    inside = (np.abs(p[:, 0]) <= hx) & (np.abs(p[:, 1]) <= hy)
    near = (np.abs(p[:, 0]) <= hx + beyond_m) & (np.abs(p[:, 1]) <= hy + beyond_m)
    # slab clipping of each segment o -> p against the box: the entry and exit parameters
    d = p - o
    with np.errstate(divide="ignore", invalid="ignore"):
        t_lo = np.full(len(p), 0.0)
        t_hi = np.full(len(p), 1.0)
        for axis, h in ((0, hx), (1, hy)):
            a = (-h - o[axis]) / d[:, axis]
            b = (h - o[axis]) / d[:, axis]
            flat = np.abs(d[:, axis]) < 1e-12
            lo, hi = np.minimum(a, b), np.maximum(a, b)
            outside_slab = flat & (np.abs(o[axis]) > h)
            lo = np.where(flat, -np.inf, lo)
            hi = np.where(flat, np.inf, hi)
            t_lo = np.maximum(t_lo, lo)
            t_hi = np.minimum(t_hi, hi)
            t_hi = np.where(outside_slab, -np.inf, t_hi)
    crosses = t_lo <= t_hi
    through = crosses & ~near
    return int(inside.sum()), int(through.sum())
