"""Planar and spatial poses and transforms (REP-103: x forward, y left, z up; SI units).

Naming: a transform ``a2b`` maps points expressed in frame ``a`` to frame ``b``
(``p_in_b = a2b @ p_in_a``); a point ``p_in_b`` is expressed in frame ``b``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def wrap_angle(angle: float | np.ndarray) -> float | np.ndarray:
    """Wrap an angle (rad) into [-pi, pi)."""
    return (angle + math.pi) % (2 * math.pi) - math.pi


@dataclass(frozen=True)
class Pose2:
    """A planar pose: position (m) and heading (rad) of a frame in its parent frame."""

    x: float
    y: float
    yaw: float

    def compose(self, other: Pose2) -> Pose2:
        """``self * other``: ``other`` is expressed in the frame ``self`` describes."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return Pose2(
            self.x + c * other.x - s * other.y,
            self.y + s * other.x + c * other.y,
            float(wrap_angle(self.yaw + other.yaw)),
        )

    def inverse(self) -> Pose2:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return Pose2(-c * self.x - s * self.y, s * self.x - c * self.y, float(wrap_angle(-self.yaw)))

    def transform_points(self, p: np.ndarray) -> np.ndarray:
        """Map points ``(N, 2)`` from this pose's frame to its parent frame."""
        p = np.asarray(p, dtype=float)
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        rot = np.array([[c, -s], [s, c]])
        return p @ rot.T + np.array([self.x, self.y])

    def as_array(self) -> np.ndarray:
        """``(3,)`` array ``[x, y, yaw]``."""
        return np.array([self.x, self.y, self.yaw])

    def to_transform(self) -> np.ndarray:
        """``(4, 4)`` homogeneous transform of this pose, as a spatial pose at z = 0."""
        return transform_from(rotation_z(self.yaw), np.array([self.x, self.y, 0.0]))


def rotation_z(yaw: float) -> np.ndarray:
    """``(3, 3)`` rotation about z by ``yaw`` rad."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rotation_x(roll: float) -> np.ndarray:
    """``(3, 3)`` rotation about x by ``roll`` rad (positive tips y toward +z)."""
    c, s = math.cos(roll), math.sin(roll)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rotation_y(pitch: float) -> np.ndarray:
    """``(3, 3)`` rotation about y by ``pitch`` rad (positive tips x toward -z)."""
    c, s = math.cos(pitch), math.sin(pitch)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def transform_from(rotation: np.ndarray, translation: np.ndarray) -> np.ndarray:
    """``(4, 4)`` homogeneous transform from a ``(3, 3)`` rotation and a ``(3,)`` translation."""
    rotation = np.asarray(rotation, dtype=float)
    translation = np.asarray(translation, dtype=float)
    if rotation.shape != (3, 3) or translation.shape != (3,):
        raise ValueError(
            f"Expected rotation of shape (3, 3) and translation of shape (3,), got {rotation.shape} and {translation.shape}"
        )
    t = np.eye(4)
    t[:3, :3] = rotation
    t[:3, 3] = translation
    return t


def invert_transform(a2b: np.ndarray) -> np.ndarray:
    """Inverse ``b2a`` of a rigid ``(4, 4)`` transform."""
    a2b = np.asarray(a2b, dtype=float)
    if a2b.shape != (4, 4):
        raise ValueError(f"Expected a transform of shape (4, 4), got {a2b.shape}")
    rot = a2b[:3, :3]
    return transform_from(rot.T, -rot.T @ a2b[:3, 3])


def transform_points(a2b: np.ndarray, p_in_a: np.ndarray) -> np.ndarray:
    """Apply ``(4, 4)`` transform ``a2b`` to points ``(N, 3)`` in frame a; returns ``(N, 3)`` in b."""
    p_in_a = np.asarray(p_in_a, dtype=float)
    if p_in_a.ndim != 2 or p_in_a.shape[1] != 3:
        raise ValueError(f"Expected points of shape (N, 3), got {p_in_a.shape}")
    return p_in_a @ a2b[:3, :3].T + a2b[:3, 3]


def yaw_from_rotation(rotation: np.ndarray) -> float:
    """Heading (rad) of the x axis of a ``(3, 3)`` rotation, projected on the xy plane."""
    return math.atan2(rotation[1, 0], rotation[0, 0])


def rotation_from_quaternion(q_xyzw: np.ndarray) -> np.ndarray:
    """``(3, 3)`` rotation from a unit quaternion ``(x, y, z, w)`` (PyBullet and ROS order)."""
    x, y, z, w = (float(v) for v in q_xyzw)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def quaternion_from_yaw(yaw: float) -> tuple[float, float, float, float]:
    """Unit quaternion ``(x, y, z, w)`` of a rotation about z."""
    return (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))


def quaternion_from_rotation(rot: np.ndarray) -> list[float]:
    """Unit quaternion ``[x, y, z, w]`` of a ``(3, 3)`` rotation matrix."""
    m = rot
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    if tr > 0:
        s = np.sqrt(tr + 1.0) * 2
        q = [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, 0.25 * s]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2]) * 2
        q = [0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s]
    elif m[1, 1] > m[2, 2]:
        s = np.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2]) * 2
        q = [(m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s]
    else:
        s = np.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1]) * 2
        q = [(m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s, (m[1, 0] - m[0, 1]) / s]
    return [float(v) for v in q]


def yaw_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """Heading (rad, about z) of a rotation given as a unit quaternion (x, y, z, w)."""
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
