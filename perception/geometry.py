"""Ground-plane keypoint geometry of the UMCP paper (section III-B), numpy only.

A keypoint ``i`` of the trolley sits at a known height ``H_i`` above the floor and at a known
offset ``p_i = (X_i, Y_i, H_i)`` from the trolley's origin (``config/trolley.yaml``). Its pixel's
ray meets the plane ``z = H_i`` at ``x_i``; then ``x_i - R(yaw) p_i`` is an estimate of the
trolley's origin on the floor, and the confidence-weighted mean of those estimates is the centre.

Frames: a *floor frame* is any frame with z up and the floor at z = 0 (base_link, or the camera
ground frame of the dataset: below the optical centre, x along the camera's horizontal view).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from trolleybot.perception.yaw_bins import wrap_deg


class GeometryError(ValueError):
    """The keypoints or the camera cannot give a pose (no usable keypoint, bad camera)."""


@dataclass(frozen=True)
class FloorCamera:
    """A pinhole camera placed in a floor frame.

    Attributes
    ----------
    K : (3, 3) intrinsics, pixels
    R : (3, 3) rotation, optical frame -> floor frame
    t : (3,) optical centre in the floor frame, metres (``t[2]`` is the camera height)
    """

    K: np.ndarray
    R: np.ndarray
    t: np.ndarray

    @staticmethod
    def ground_frame(K: np.ndarray, optical2world: np.ndarray) -> FloorCamera:
        """The camera in its own ground frame (below the optical centre, x along its view)."""
        T = np.asarray(optical2world, np.float64)
        fwd = T[:3, 2]
        yaw = math.atan2(fwd[1], fwd[0])
        c, s = math.cos(yaw), math.sin(yaw)
        Rz_inv = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
        return FloorCamera(np.asarray(K, np.float64), Rz_inv @ T[:3, :3], np.array([0.0, 0.0, T[2, 3]]))

    def rays(self, uv: np.ndarray) -> np.ndarray:
        """Ray directions in the floor frame through pixels ``uv (N, 2)`` -> ``(N, 3)``."""
        uv = np.asarray(uv, np.float64).reshape(-1, 2)
        homo = np.concatenate((uv, np.ones((len(uv), 1))), 1)
        return (self.R @ np.linalg.solve(self.K, homo.T)).T


def intersect_planes(cam: FloorCamera, uv: np.ndarray, heights_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Where each pixel's ray meets the horizontal plane at its height.

    Returns ``points (N, 3)`` in the floor frame and ``valid (N,)``: in front of the camera
    (positive scale along the ray) and not at grazing angles.
    """
    d = cam.rays(uv)
    dz = d[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        lam = (np.asarray(heights_m, np.float64) - cam.t[2]) / dz
    valid = np.isfinite(lam) & (lam > 0) & (np.abs(dz) > 1e-3)
    points = cam.t[None, :] + np.where(valid, lam, 0.0)[:, None] * d
    return points, valid


def centre_from_keypoints(
    cam: FloorCamera, uv: np.ndarray, weights: np.ndarray, prior: np.ndarray, yaw_rad: float
) -> tuple[np.ndarray, int]:
    """The trolley's origin on the floor from its keypoints and yaw (paper eq. 4).

    Parameters
    ----------
    uv : (6, 2) keypoint pixels
    weights : (6,) confidences; zero leaves a keypoint out
    prior : (6, 3) offsets ``p_i`` in the trolley frame, metres
    yaw_rad : trolley yaw in the floor frame

    Returns
    -------
    centre : (2,) x, y in the floor frame, metres
    used : number of keypoints that contributed

    Raises
    ------
    GeometryError
        When no keypoint with positive weight meets its plane in front of the camera.
    """
    points, valid = intersect_planes(cam, uv, prior[:, 2])
    w = np.where(valid & np.isfinite(weights), np.asarray(weights, np.float64), 0.0)
    w = np.clip(w, 0.0, None)
    if w.sum() <= 0:
        raise GeometryError("no visible keypoint meets its plane in front of the camera")
    return _centre(points, w, prior, yaw_rad), int((w > 0).sum())


def _centre(points: np.ndarray, w: np.ndarray, prior: np.ndarray, yaw_rad: float) -> np.ndarray:
    """Weighted mean of ``x_i - R(yaw) p_i`` over keypoints already on their planes."""
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    offsets = prior[:, :2] @ np.array([[c, s], [-s, c]])  # rows: R(yaw) p_i
    return (w[:, None] * (points[:, :2] - offsets)).sum(0) / w.sum()


def camera_yaw_from_observation(
    cam: FloorCamera, observation_deg: float, uv: np.ndarray, weights: np.ndarray, prior: np.ndarray, iterations: int = 5
) -> tuple[float, np.ndarray]:
    """Floor-frame yaw from the observation angle and the ray through the trolley's centre.

    ``yaw = observation + bearing(centre)``, and the centre depends on the yaw, so the two are
    iterated from the bearing of the keypoints' mean; five rounds settle it.

    Returns
    -------
    yaw_deg : float, (-180, 180]
    centre : (2,) metres in the floor frame
    """
    points, valid = intersect_planes(cam, uv, prior[:, 2])
    w = np.where(valid, np.clip(np.nan_to_num(np.asarray(weights, np.float64)), 0, None), 0.0)
    if w.sum() <= 0:
        raise GeometryError("no visible keypoint meets its plane in front of the camera")
    centre = (w[:, None] * points[:, :2]).sum(0) / w.sum()
    yaw = 0.0
    for _ in range(iterations):
        # the viewing ray runs from the point below the optical centre to the trolley's origin
        bearing = math.degrees(math.atan2(centre[1] - cam.t[1], centre[0] - cam.t[0]))
        yaw = float(wrap_deg(observation_deg + bearing))
        # the rays do not depend on the yaw: intersect once, re-weigh the offsets only
        centre = _centre(points, w, prior, math.radians(yaw))
    return yaw, centre
