"""Pinhole camera model: intrinsics and the camera's extrinsics on the robot.

Frames: ``base_link`` (x forward, y left, z up) -> ``camera_link`` (same axes, at the mount) ->
``camera_color_optical_frame`` (z forward, x right, y down). Pixel coordinates follow OpenCV:
the centre of pixel ``(col, row)`` is at ``(u, v) = (col, row)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from trolleybot.frames import invert_transform, rotation_y, transform_from
from trolleybot.settings import CameraConfig, CameraMount

# Columns are the optical axes (x right, y down, z forward) written in camera_link axes.
optical2link_rotation = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


@dataclass(frozen=True)
class PinholeCamera:
    """Intrinsics and extrinsics of the RGB-D camera (depth is aligned to colour).

    Attributes
    ----------
    width, height
        Image size (px).
    K
        ``(3, 3)`` intrinsic matrix (px).
    optical2base
        ``(4, 4)`` transform from the optical frame to base_link (m).
    """

    width: int
    height: int
    K: np.ndarray
    optical2base: np.ndarray

    @classmethod
    def from_config(cls, camera: CameraConfig, mount: CameraMount) -> PinholeCamera:
        K = np.array([[camera.fx_px, 0.0, camera.cx_px], [0.0, camera.fy_px, camera.cy_px], [0.0, 0.0, 1.0]])
        link2base = transform_from(rotation_y(mount.pitch_rad), np.array([mount.x_m, mount.y_m, mount.z_m]))
        optical2link = transform_from(optical2link_rotation, np.zeros(3))
        return cls(camera.width_px, camera.height_px, K, link2base @ optical2link)

    @property
    def base2optical(self) -> np.ndarray:
        return invert_transform(self.optical2base)

    @property
    def height_above_floor(self) -> float:
        """Height (m) of the optical centre above the base_link floor plane."""
        return float(self.optical2base[2, 3])

    def project(self, p_in_optical: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Project points to pixels.

        Parameters
        ----------
        p_in_optical
            ``(N, 3)`` points in the optical frame (m).

        Returns
        -------
        uv
            ``(N, 2)`` pixel coordinates (px); NaN for points at or behind the camera.
        in_front
            ``(N,)`` bool, True where the point is in front of the camera (z > 0).
        """
        p = np.asarray(p_in_optical, dtype=float)
        if p.ndim != 2 or p.shape[1] != 3:
            raise ValueError(f"Expected points of shape (N, 3), got {p.shape}")
        in_front = p[:, 2] > 1e-6
        uv = np.full((len(p), 2), np.nan)
        z = p[in_front, 2:3]
        uv[in_front] = (p[in_front, :2] / z) @ self.K[:2, :2].T + self.K[:2, 2]
        return uv, in_front

    def in_image(self, uv: np.ndarray) -> np.ndarray:
        """``(N,)`` bool: pixel coordinates ``(N, 2)`` that fall on the image (NaN -> False)."""
        uv = np.asarray(uv, dtype=float)
        with np.errstate(invalid="ignore"):
            return (uv[:, 0] >= -0.5) & (uv[:, 0] < self.width - 0.5) & (uv[:, 1] >= -0.5) & (uv[:, 1] < self.height - 0.5)

    def rays(self, uv: np.ndarray) -> np.ndarray:
        """Back-project pixels ``(N, 2)`` to rays ``(N, 3)`` in the optical frame with z = 1."""
        uv = np.asarray(uv, dtype=float)
        if uv.ndim != 2 or uv.shape[1] != 2:
            raise ValueError(f"Expected pixels of shape (N, 2), got {uv.shape}")
        homog = np.column_stack([uv, np.ones(len(uv))])
        return homog @ np.linalg.inv(self.K).T
