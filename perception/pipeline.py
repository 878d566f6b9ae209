"""One perception step per camera frame: detections, trolley poses and depth obstacles.

``Perception.process`` composes the runtime stages (``detect`` -> ``localise`` ->
``refine_rear_plane`` where in range; a keypoint pose of a trolley hidden in part behind
something nearer becomes a guess, ``occlusion``) and the depth obstacle points, and returns a
``Percept`` in base_link. The mission runner in the twin and the perception node on the robot
call it alike.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace

import numpy as np

from trolleybot.camera_model import PinholeCamera
from trolleybot.frames import Pose2
from trolleybot.perception.detector import Detection, Detector, ImageError
from trolleybot.perception.localise import TrolleyPose, default_trolley, localise
from trolleybot.perception.obstacles import ObstacleConfig, depth_obstacles
from trolleybot.perception.occlusion import KEYPOINT_METHODS, OcclusionConfig, as_a_guess, occluded_share
from trolleybot.perception.rear_plane import RearPlaneConfig, RearPlaneResult, check_depth, refine_on_cue, refine_rear_plane

# the spread given to a cue (the executive's target estimate): enough that it decides nothing
# the fit does not confirm
CUE_COVARIANCE = np.diag([0.05**2, 0.05**2, math.radians(3.0) ** 2])
CUE_MATCH_M = 0.3  # a detection's panel fit this close to the cue is the cued trolley's
# a detection whose keypoint pose is this close to the cue is of the cued trolley, and its fit may
# take the cue's yaw for reference (a row's trolleys stand 0.75 m apart)
CUE_PRIOR_M = 0.5


@dataclass(frozen=True)
class Percept:
    """What one frame showed, in base_link at the frame's time.

    Attributes
    ----------
    t : frame time, s
    poses : one per localised trolley; ``method`` says ``"rear_plane"`` where the depth fit held
    detections : the detections the poses came from, same order
    obstacles : (N, 2) depth points standing on the floor, x, y in metres
    rear_plane : per pose, its rear-plane result (``used``, ``reason``, ``lateral_from_plane``)
    network : whether the network ran on this frame (else only obstacles were computed)
    timings_ms : stage -> milliseconds
    cue_fit : the rear-plane fit where the executive expected its target (``process``'s ``cue``),
        made when no detection's fit found that panel; None when there was no cue, when a
        detection's fit had the panel, or when the panel was not found there (always ``used``)
    """

    t: float
    poses: tuple[TrolleyPose, ...]
    detections: tuple[Detection, ...]
    obstacles: np.ndarray
    rear_plane: tuple[RearPlaneResult, ...] = ()
    network: bool = True
    timings_ms: dict[str, float] = field(default_factory=dict)
    cue_fit: RearPlaneResult | None = None


class Perception:
    """The per-frame perception stages for one camera."""

    def __init__(
        self,
        detector: Detector,
        camera: PinholeCamera,
        rear_plane: RearPlaneConfig = RearPlaneConfig(),  # noqa: B008
        obstacles: ObstacleConfig = ObstacleConfig(),  # noqa: B008
        occlusion: OcclusionConfig = OcclusionConfig(),  # noqa: B008
    ) -> None:
        self.detector = detector
        self.camera = camera
        self.rear_cfg = rear_plane
        self.obstacle_cfg = obstacles
        self.occlusion_cfg = occlusion
        self.trolley = default_trolley()

    def process(self, t: float, rgb: np.ndarray, depth: np.ndarray, detect: bool = True, cue: Pose2 | None = None) -> Percept:
        """Perceive one RGB-D frame; ``detect=False`` skips the network (obstacles only).

        ``cue`` is where the executive expects the trolley it docks to (base_link at the frame's
        time): when the network runs but no detection's rear-plane fit finds that panel (docking,
        the handle and wheels leave the image well before the panel does), the panel is fitted
        where the cue puts it (``Percept.cue_fit``). A detection of the cued trolley has its fit
        checked against the cue's yaw as well as its own keypoint yaw (``refine_rear_plane``'s
        ``prior_yaw``): close in, cut by the image's edges, the network's yaw goes 40-50 deg off.

        Raises
        ------
        ImageError
            When the image or the depth map is unusable (the message names what is wrong).
        """
        check_depth(depth, self.camera)
        if rgb.shape[:2] != depth.shape:
            raise ImageError(f"depth is {depth.shape[1]}x{depth.shape[0]} but the image is {rgb.shape[1]}x{rgb.shape[0]}")
        timings: dict[str, float] = {}
        t0 = time.perf_counter()
        obstacles = depth_obstacles(depth, self.camera, self.obstacle_cfg)
        timings["obstacles"] = (time.perf_counter() - t0) * 1e3
        poses: list[TrolleyPose] = []
        dets: list[Detection] = []
        reasons: list[RearPlaneResult] = []
        if detect:
            stages: dict[str, float] = {}
            found = self.detector.detect(rgb, stages)
            timings.update({k: v * 1e3 for k, v in stages.items()})
            for d in found:
                t1 = time.perf_counter()
                p = localise([d], self.camera)
                timings["geometry"] = timings.get("geometry", 0.0) + (time.perf_counter() - t1) * 1e3
                if not p:
                    continue
                t1 = time.perf_counter()
                prior = cue.yaw if cue is not None and math.hypot(p[0].x_m - cue.x, p[0].y_m - cue.y) < CUE_PRIOR_M else None
                r = refine_rear_plane(depth, d, p[0], self.camera, cfg=self.rear_cfg, prior_yaw=prior)
                timings["rear_plane"] = timings.get("rear_plane", 0.0) + (time.perf_counter() - t1) * 1e3
                pose = r.pose
                if pose.method in KEYPOINT_METHODS:
                    t1 = time.perf_counter()
                    if occluded_share(depth, d.box, pose, self.camera, self.trolley, self.occlusion_cfg) > self.occlusion_cfg.max_share:
                        pose = as_a_guess(pose, self.occlusion_cfg)  # seen, but hidden in part: not where
                    timings["occlusion"] = timings.get("occlusion", 0.0) + (time.perf_counter() - t1) * 1e3
                poses.append(pose)
                dets.append(d)
                reasons.append(r)
        cue_fit = None
        if detect and cue is not None and not any(r.used and r.lateral_from_plane and math.hypot(r.pose.x_m - cue.x, r.pose.y_m - cue.y) < CUE_MATCH_M for r in reasons):
            t1 = time.perf_counter()
            guess = TrolleyPose(cue.x, cue.y, cue.yaw, CUE_COVARIANCE, "rear_plane_cue", 0, 0.0)
            r = refine_on_cue(depth, guess, self.camera, cfg=self.rear_cfg)
            timings["rear_plane_cue"] = (time.perf_counter() - t1) * 1e3
            cue_fit = r if r.used else None
        timings["total"] = (time.perf_counter() - t0) * 1e3
        return Percept(t, tuple(poses), tuple(dets), obstacles, tuple(reasons), detect, timings, cue_fit)


def percept_moved(percept: Percept, then2now: Pose2) -> Percept:
    """``percept`` expressed in base_link of a later instant: ``then2now`` maps base_link at the
    frame's time to base_link now (from odometry: ``odom_now.inverse().compose(odom_then)``).

    A perception process of its own delivers a frame some control periods after it was taken,
    while the robot moves on; poses (with their covariances) and obstacle points are carried
    over so the executive can treat the percept as seen from where the robot is now. Detections
    (pixels) stay as they were.
    """
    c, s = math.cos(then2now.yaw), math.sin(then2now.yaw)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])

    def moved(p: TrolleyPose) -> TrolleyPose:
        q = then2now.compose(Pose2(p.x_m, p.y_m, p.yaw_rad))
        return replace(p, x_m=q.x, y_m=q.y, yaw_rad=q.yaw, covariance=rot @ p.covariance @ rot.T)

    poses = [moved(p) for p in percept.poses]
    rear = tuple(replace(r, pose=poses[i]) if r is not None and i < len(poses) else r for i, r in enumerate(percept.rear_plane))
    obstacles = then2now.transform_points(percept.obstacles) if len(percept.obstacles) else percept.obstacles
    cue_fit = None if percept.cue_fit is None else replace(percept.cue_fit, pose=moved(percept.cue_fit.pose))
    return replace(percept, poses=tuple(poses), obstacles=obstacles, rear_plane=rear, cue_fit=cue_fit)
