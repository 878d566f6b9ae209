"""`localise(detections, camera)`: trolley poses on the floor in base_link, two ways.

- ``umcp``: the paper's ground-plane keypoint geometry (``geometry``), with the network's yaw.
  A model that predicts the observation angle gets its floor yaw from the ray through the centre.
- ``epnp``: the baseline; OpenCV's EPnP on the same keypoints against the 3D prior, which knows
  nothing of the floor.

Poses are ``(x, y, yaw)`` of the trolley origin (floor, centre of the wheel base, x towards the
basket) in base_link, with a covariance.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import cv2
import numpy as np

from trolleybot.camera_model import PinholeCamera
from trolleybot.frames import transform_from, yaw_from_rotation
from trolleybot.perception.detector import Detection
from trolleybot.perception.geometry import (
    FloorCamera,
    GeometryError,
    camera_yaw_from_observation,
    centre_from_keypoints,
    intersect_planes,
)
from trolleybot.settings import TrolleyConfig, load_trolley


@dataclass(frozen=True)
class LocaliseConfig:
    """Which keypoints count and how sure a pose is at best."""

    min_keypoint_conf: float = 0.5  # [0, 1]; below this a keypoint is treated as not visible
    position_floor_m: float = 0.02  # standard deviation added to every position estimate
    position_per_m: float = 0.05  # and this much per metre of range (bench localise: errors 3-6 % of range)
    yaw_floor_deg: float = 1.0  # standard deviation added to every yaw estimate


@dataclass(frozen=True)
class TrolleyPose:
    """A trolley on the floor.

    Attributes
    ----------
    x_m, y_m : position of the trolley origin in base_link, metres
    yaw_rad : heading of the trolley's x axis in base_link, radians in (-pi, pi]
    covariance : (3, 3) over (x, y, yaw), m^2 and rad^2
    method : ``"umcp"``, ``"epnp"``, ``"rear_plane"`` or ``"rear_plane_cue"`` (a panel fit with no
        detection, ``Percept.cue_fit``)
    keypoints_used : how many keypoints the estimate rests on
    score : the detection's score
    """

    x_m: float
    y_m: float
    yaw_rad: float
    covariance: np.ndarray
    method: str
    keypoints_used: int
    score: float

    @property
    def xy(self) -> np.ndarray:
        return np.array([self.x_m, self.y_m])


def floor_camera(camera: PinholeCamera) -> FloorCamera:
    """The camera in base_link (a floor frame: z up, floor at z = 0)."""
    T = camera.optical2base
    return FloorCamera(camera.K, T[:3, :3], T[:3, 3])


@functools.lru_cache(maxsize=1)
def default_trolley() -> TrolleyConfig:
    """The packaged trolley config, parsed once."""
    # parsed once: validating the YAML costs milliseconds, and this runs for every detection
    return load_trolley()


def _prior(trolley: TrolleyConfig | None) -> np.ndarray:
    cfg = trolley or default_trolley()
    return np.array([k.offset_m for k in cfg.keypoints], np.float64)


def localise(detections: list[Detection], camera: PinholeCamera, trolley: TrolleyConfig | None = None, cfg: LocaliseConfig = LocaliseConfig()) -> list[TrolleyPose]:
    """UMCP ground-plane poses, one per detection that has a usable keypoint (others are dropped)."""
    cam = floor_camera(camera)
    prior = _prior(trolley)
    poses = []
    for det in detections:
        w = np.where(det.keypoint_conf >= cfg.min_keypoint_conf, det.keypoint_conf, 0.0)
        if not np.isfinite(det.keypoints).all() or w.sum() <= 0:
            continue
        points, valid = intersect_planes(cam, det.keypoints, prior[:, 2])
        w = np.where(valid, w, 0.0)
        try:
            if det.yaw_target == "observation":
                # the iteration ends on the centre for its own yaw
                yaw_deg, centre = camera_yaw_from_observation(cam, det.yaw_deg, det.keypoints, w, prior)
                yaw = math.radians(yaw_deg)
            else:
                yaw = math.radians(det.yaw_deg + math.degrees(_camera_heading(camera)))
                centre, _ = centre_from_keypoints(cam, det.keypoints, w, prior, yaw)
        except GeometryError:
            continue
        used = int((w > 0).sum())
        cov = np.zeros((3, 3))
        sigma = cfg.position_floor_m + cfg.position_per_m * float(np.hypot(*(centre[:2] - cam.t[:2])))
        cov[:2, :2] = _spread(points, w, prior, yaw, centre) + sigma**2 * np.eye(2)
        cov[2, 2] = math.radians(det.yaw_sigma_deg) ** 2 + math.radians(cfg.yaw_floor_deg) ** 2
        poses.append(TrolleyPose(float(centre[0]), float(centre[1]), math.atan2(math.sin(yaw), math.cos(yaw)), cov, "umcp", used, det.score))
    return poses


def _camera_heading(camera: PinholeCamera) -> float:
    """Heading of the camera's horizontal viewing direction in base_link (radians)."""
    fwd = camera.optical2base[:3, 2]
    return math.atan2(fwd[1], fwd[0])


def _spread(points: np.ndarray, w: np.ndarray, prior: np.ndarray, yaw: float, centre: np.ndarray) -> np.ndarray:
    """Covariance of the centre from the scatter of the per-keypoint estimates (m^2); ``points``
    are the keypoints on their planes, ``w`` zero where a keypoint is not used."""
    keep = w > 0
    if keep.sum() < 2:
        return np.eye(2) * 0.05**2  # one keypoint: no scatter to measure, assume 5 cm
    c, s = math.cos(yaw), math.sin(yaw)
    est = points[keep, :2] - prior[keep, :2] @ np.array([[c, s], [-s, c]])
    d = est - centre
    ww = w[keep] / w[keep].sum()
    return (ww[:, None, None] * d[:, :, None] * d[:, None, :]).sum(0) / max(1, keep.sum() - 1)


def localise_epnp(detections: list[Detection], camera: PinholeCamera, trolley: TrolleyConfig | None = None, cfg: LocaliseConfig = LocaliseConfig()) -> list[TrolleyPose]:
    """The EPnP baseline on the same keypoints (at least 4 visible), projected to the floor."""
    prior = _prior(trolley)
    poses = []
    for det in detections:
        vis = (det.keypoint_conf >= cfg.min_keypoint_conf) & np.isfinite(det.keypoints).all(1)
        if vis.sum() < 4:
            continue
        ok, rvec, tvec = cv2.solvePnP(prior[vis], det.keypoints[vis].astype(np.float64), camera.K, None, flags=cv2.SOLVEPNP_EPNP)
        if not ok or not np.isfinite(tvec).all() or tvec[2, 0] <= 0:
            continue
        R, _ = cv2.Rodrigues(rvec)
        trolley2base = camera.optical2base @ transform_from(R, tvec[:, 0])
        yaw = yaw_from_rotation(trolley2base[:3, :3])
        cov = np.diag([cfg.position_floor_m**2, cfg.position_floor_m**2, math.radians(cfg.yaw_floor_deg) ** 2])
        poses.append(TrolleyPose(float(trolley2base[0, 3]), float(trolley2base[1, 3]), yaw, cov, "epnp", int(vis.sum()), det.score))
    return poses
