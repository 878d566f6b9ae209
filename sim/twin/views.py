"""Rendered views for perception's benches: the twin as a source of frames with their truth.

Perception does not import the twin; its benches take frames and views from here, which the
CLI hands them (``trolleybot bench perceive``, ``trolleybot bench localise``).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from trolleybot.camera_model import PinholeCamera
from trolleybot.frames import Pose2
from trolleybot.settings import Pose2Config, TrolleyPlacement, load_scene
from trolleybot.sim.twin.twin import Command, Twin


def drive_frames(frames: int, seed: int) -> tuple[list[np.ndarray], list[np.ndarray], PinholeCamera]:
    """``frames`` RGB frames ``(H, W, 3)`` uint8 and their depth maps ``(H, W)`` float32 metres
    of the default scene while the robot drives a slow curve, and the camera that took them."""
    with Twin() as twin:
        twin.reset(seed, "default")
        images, depths = [], []
        while len(images) < frames:
            obs = twin.step(Command(0.3, 0.15))
            if obs.image is not None:
                images.append(obs.image.rgb)
                depths.append(obs.image.depth)
        return images, depths, twin.camera_model


@dataclass(frozen=True)
class View:
    """One rendered view of the trolley.

    Attributes
    ----------
    rgb, depth : ``(H, W, 3)`` uint8 and ``(H, W)`` float32 metres
    truth : the trolley's pose in base_link
    keypoints_in_image : how many of its keypoints project inside the image
    """

    rgb: np.ndarray
    depth: np.ndarray
    truth: Pose2
    keypoints_in_image: int


class TrolleyViews:
    """One trolley in an empty hall, placed anywhere and rendered from a robot standing still.

    Use as a context manager; ``robot`` is the robot's map pose, ``camera`` its camera.
    """

    def __init__(self, robot: Pose2, seed: int = 0) -> None:
        self.robot, self.seed = robot, seed
        self._twin: Twin | None = None

    def __enter__(self) -> TrolleyViews:
        base = load_scene("default")
        scene = dataclasses.replace(
            base,
            name="trolley_views",
            pillars=(),
            benches=(),
            people=(),
            trolleys=(TrolleyPlacement(Pose2Config((0.0, 0.0), 0.0), "idle", "steel_blue"),),
            robot_start=Pose2Config((self.robot.x, self.robot.y), math.degrees(self.robot.yaw)),
            demo_route_m=(),
        )
        self._twin = Twin().__enter__()
        self._twin.reset(self.seed, scene)
        return self

    def __exit__(self, *exc) -> None:
        self._twin.__exit__(*exc)

    @property
    def camera(self) -> PinholeCamera:
        return self._twin.camera_model

    def keypoints_in_image(self, trolley_map: Pose2) -> int:
        """How many keypoints of the trolley at ``trolley_map`` the camera would see (no render)."""
        twin = self._twin
        twin.place_trolley(0, trolley_map)
        twin.place_robot(self.robot)
        cam = twin.camera_model
        kp = twin.truth().trolleys[0].keypoints_in_world
        pts = (cam.base2optical @ self.robot.inverse().to_transform() @ np.c_[kp, np.ones(len(kp))].T).T[:, :3]
        uv, front = cam.project(pts)
        return int((front & cam.in_image(uv)).sum())

    def render(self, trolley_map: Pose2) -> View:
        """The trolley placed at ``trolley_map`` (map), rendered."""
        n = self.keypoints_in_image(trolley_map)
        image = self._twin.render()
        truth = self.robot.inverse().compose(self._twin.truth().trolleys[0].pose)
        return View(image.rgb, image.depth, truth, n)
