"""One perception step per camera frame: detections, trolley poses and depth obstacles.

``Perception.process`` composes the runtime stages (``detect`` -> ``localise`` ->
``refine_rear_plane`` where in range) and the depth obstacle points, and returns a ``Percept``
in base_link. The mission runner in the twin and the perception node on the robot call it alike.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from trolleybot.camera_model import PinholeCamera
from trolleybot.perception.detector import Detection, Detector, ImageError
from trolleybot.perception.localise import TrolleyPose, localise
from trolleybot.perception.obstacles import ObstacleConfig, depth_obstacles
from trolleybot.perception.rear_plane import RearPlaneConfig, RearPlaneResult, check_depth, refine_rear_plane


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
    """

    t: float
    poses: tuple[TrolleyPose, ...]
    detections: tuple[Detection, ...]
    obstacles: np.ndarray
    rear_plane: tuple[RearPlaneResult, ...] = ()
    network: bool = True
    timings_ms: dict[str, float] = field(default_factory=dict)


class Perception:
    """The per-frame perception stages for one camera."""

    def __init__(self, detector: Detector, camera: PinholeCamera, rear_plane: RearPlaneConfig = RearPlaneConfig(), obstacles: ObstacleConfig = ObstacleConfig()) -> None:  # noqa: B008
        self.detector = detector
        self.camera = camera
        self.rear_cfg = rear_plane
        self.obstacle_cfg = obstacles

    def process(self, t: float, rgb: np.ndarray, depth: np.ndarray, detect: bool = True) -> Percept:
        """Perceive one RGB-D frame; ``detect=False`` skips the network (obstacles only).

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
                r = refine_rear_plane(depth, d, p[0], self.camera, cfg=self.rear_cfg)
                timings["rear_plane"] = timings.get("rear_plane", 0.0) + (time.perf_counter() - t1) * 1e3
                poses.append(r.pose)
                dets.append(d)
                reasons.append(r)
        timings["total"] = (time.perf_counter() - t0) * 1e3
        return Percept(t, tuple(poses), tuple(dets), obstacles, tuple(reasons), detect, timings)
