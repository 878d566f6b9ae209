"""Whether something stands between the camera and a detected trolley.

A person a metre in front of the robot hides the lower part of a trolley 5-6 m away while the
network still finds it (score 0.5-0.7). Its floor keypoints are then guesses, and the
ground-plane geometry put the trolley 0.9-1.0 m beyond where it stood, frame after frame for the
two seconds the person stood there (the person-in-path mission of tests/e2e, d435i): the track
followed, and the robot was sent to a staging pose on top of the trolley. Depth sees the
occluder: samples in the detection's box that are nearer than any part of the trolley could be,
and above the floor.

A keypoint pose whose box holds more than ``max_share`` of such samples still says that a
trolley is there, but not where: :func:`as_a_guess` gives it the covariance of a guess, so the
tracker takes it as a sighting (the track stays fresh and alive) while its position and yaw move
the track by millimetres. Depth fits of the rear panel are left alone; they measure the panel
itself and refuse when it is hidden.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from trolleybot.camera_model import PinholeCamera
from trolleybot.frames import Pose2
from trolleybot.perception.localise import TrolleyPose
from trolleybot.settings import TrolleyConfig

KEYPOINT_METHODS = ("umcp", "epnp")  # poses from keypoint geometry, which an occluder misleads


@dataclass(frozen=True)
class OcclusionConfig:
    """When a detection counts as hidden behind something nearer (metres, pixels, shares)."""

    stride_px: int = 4  # sample every stride-th pixel of the box in both directions
    # in front: nearer than the pose's nearest corner by margin_m + margin_per_m * its depth. The
    # keypoint pose's own range error (3-6 % of range, bench localise) and the stereo depth's
    # (2.6 mm at 1 m, 94 mm at 6 m) must not make the trolley its own occluder
    margin_m: float = 0.3
    margin_per_m: float = 0.1
    min_height_m: float = 0.08  # above the nominal floor: the floor before the wheels is no occluder
    min_samples: int = 20  # valid depth samples in the box below which nothing is decided
    max_share: float = 0.15  # of the box's valid samples; more and the keypoint pose is a guess
    guess_sigma_m: float = 10.0  # standard deviation of a guess's position
    guess_sigma_deg: float = 180.0  # and of its yaw

    def __post_init__(self) -> None:
        if self.stride_px < 1:
            raise ValueError(f"occlusion: stride_px must be >= 1, got {self.stride_px}")
        if not 0.0 < self.max_share < 1.0:
            raise ValueError(f"occlusion: max_share must lie in (0, 1), got {self.max_share}")
        for name in ("margin_m", "margin_per_m", "min_height_m", "guess_sigma_m", "guess_sigma_deg"):
            v = getattr(self, name)
            if not math.isfinite(v) or v < 0:
                raise ValueError(f"occlusion: {name} must be a finite number >= 0, got {v}")


def occluded_share(depth: np.ndarray, box: np.ndarray, pose: TrolleyPose, camera: PinholeCamera, trolley: TrolleyConfig, cfg: OcclusionConfig = OcclusionConfig()) -> float:
    """The share of the valid depth samples inside ``box`` that lie in front of the trolley.

    Parameters
    ----------
    depth : (H, W) metres along the optical axis, NaN = no return (already checked)
    box : (4,) xyxy pixel edges of the detection
    pose : the detection's trolley pose, base_link
    camera : the robot's camera model
    trolley : the trolley's dimensions (its box: length x width x height from the floor)

    Returns
    -------
    float in [0, 1]; 0.0 when the box holds fewer than ``min_samples`` valid samples or the
    trolley stands behind the camera (nothing to decide on).
    """
    # the nearest any part of the trolley can be: the least optical depth of its box's corners
    L, W = trolley.length_m / 2, trolley.width_m / 2
    xy = Pose2(pose.x_m, pose.y_m, pose.yaw_rad).transform_points(np.array([[-L, -W], [-L, W], [L, -W], [L, W]]))
    corners = np.vstack([np.column_stack((xy, np.full(4, z))) for z in (0.0, trolley.height_m)])
    T = camera.base2optical
    nearest = float((corners @ T[2, :3] + T[2, 3]).min())
    if nearest <= 0.0:
        return 0.0
    h, w = depth.shape
    u0, v0 = max(0, int(math.floor(box[0]))), max(0, int(math.floor(box[1])))
    u1, v1 = min(w, int(math.ceil(box[2]))), min(h, int(math.ceil(box[3])))
    if u1 <= u0 or v1 <= v0:
        return 0.0
    s_ = cfg.stride_px
    rows, cols = np.mgrid[v0:v1:s_, u0:u1:s_]
    z = depth[rows, cols]
    good = np.isfinite(z) & (z > 0.0)
    if int(good.sum()) < cfg.min_samples:
        return 0.0
    z, rows, cols = z[good], rows[good], cols[good]
    opt = camera.rays(np.column_stack((cols, rows))) * z[:, None]
    height = opt @ camera.optical2base[2, :3] + camera.optical2base[2, 3]
    front = (z < nearest - cfg.margin_m - cfg.margin_per_m * nearest) & (height > cfg.min_height_m)
    return float(front.sum()) / float(len(z))


def as_a_guess(pose: TrolleyPose, cfg: OcclusionConfig = OcclusionConfig()) -> TrolleyPose:
    """``pose`` with the covariance of a guess: a sighting that tells the tracker nothing of where."""
    cov = np.diag([cfg.guess_sigma_m**2, cfg.guess_sigma_m**2, math.radians(cfg.guess_sigma_deg) ** 2])
    return dataclasses.replace(pose, covariance=cov)
