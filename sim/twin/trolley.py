"""Luggage trolleys in the twin: bodies with swivelling casters, luggage, ground-truth pose."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np
import pybullet
from pybullet_utils.bullet_client import BulletClient

from trolleybot.frames import Pose2, transform_points, yaw_from_rotation
from trolleybot.settings import TrolleyConfig
from trolleybot.sim.twin.bullet import base_frame, joint_indices, load_urdf_text
from trolleybot.sim.twin.trolley_build import TrolleyBuild
from trolleybot.sim.twin.urdf import FINGER_WIDTH_M, GRASP_BAR_MASS_KG, Shape, trolley_urdf

LUGGAGE_COLOURS = (
    (0.10, 0.10, 0.12, 1.0),
    (0.55, 0.08, 0.10, 1.0),
    (0.12, 0.22, 0.50, 1.0),
    (0.45, 0.30, 0.15, 1.0),
    (0.60, 0.60, 0.62, 1.0),
    (0.90, 0.50, 0.10, 1.0),
    (0.15, 0.40, 0.25, 1.0),
)


def random_luggage(build: TrolleyBuild, rng: np.random.Generator) -> list[Shape]:
    """One to three suitcases standing on the deck (lower under a basket), and sometimes a bag
    in the basket."""
    shapes: list[Shape] = []
    x = build.rear_frame_x_m + 0.05
    x_end = build.length_m / 2 - 0.05
    basket = build.basket
    for _ in range(int(rng.integers(1, 4))):
        depth = float(rng.uniform(0.18, 0.30))
        if x + depth > x_end:
            break
        width = float(rng.uniform(0.30, 0.46))
        height = float(rng.uniform(0.35, 0.62))
        if basket is not None and x < basket.x_range_m[1] + 0.02 and x + depth > basket.x_range_m[0] - 0.02:
            height = min(height, basket.z_range_m[0] - build.deck_height_m - 0.02)
        colour = LUGGAGE_COLOURS[int(rng.integers(len(LUGGAGE_COLOURS)))]
        y = float(rng.uniform(-0.03, 0.03))
        shapes.append(Shape("box", (depth, width, height), (x + depth / 2, y, build.deck_height_m + height / 2), rgba=colour))
        x += depth + 0.01
    if basket is not None and rng.random() < 0.5:
        b0, b1 = basket.x_range_m
        colour = LUGGAGE_COLOURS[int(rng.integers(len(LUGGAGE_COLOURS)))]
        shapes.append(Shape("box", (0.6 * (b1 - b0), 0.3, 0.18), ((b0 + b1) / 2, 0.0, basket.z_range_m[0] + 0.1), rgba=colour))
    return shapes


@dataclass(frozen=True)
class TrolleyTruth:
    """Ground truth of one trolley (labels, metrics and tests only)."""

    index: int
    body: int
    pose: Pose2  # trolley frame in world (map)
    state: Literal["idle", "occupied"]
    variant: str
    family: str  # "config" for the build config/trolley.yaml describes
    keypoints_in_world: np.ndarray  # (6, 3) m, in KEYPOINT_NAMES order
    grasp_feature_in_world: np.ndarray  # (3,) m


class SimTrolley:
    """One trolley body. Its casters are unpowered: they swivel and roll against a small
    friction torque, so a pushed trolley behaves like a real one.

    ``build`` gives its geometry and looks; the config trolley in colour ``variant`` when None.
    """

    def __init__(
        self,
        client: BulletClient,
        cfg: TrolleyConfig,
        index: int,
        pose: Pose2,
        state: Literal["idle", "occupied"],
        variant: str,
        rng: np.random.Generator,
        workdir: Path,
        build: TrolleyBuild | None = None,
    ):
        self.client = client
        self.cfg = cfg
        self.index = index
        self.state = state
        self.build = build or TrolleyBuild.from_config(cfg, cfg.variant(variant))
        self.variant = self.build.variant
        luggage = random_luggage(self.build, rng) if state == "occupied" else []
        text = trolley_urdf(self.build, cfg.mass_kg, luggage)
        self.body = load_urdf_text(client, text, workdir, f"trolley_{index}", pose.to_transform())
        mass = cfg.mass_kg + (cfg.luggage_mass_kg if state == "occupied" else 0.0)
        client.changeDynamics(self.body, -1, mass=mass - GRASP_BAR_MASS_KG)
        spec = self.build.specular
        for j in range(-1, client.getNumJoints(self.body)):
            client.changeVisualShape(self.body, j, specularColor=[spec, spec, spec])
        joints = joint_indices(client, self.body)
        self.swivel_joints = tuple(joints[f"{c}_swivel_joint"] for c in ("rear_left", "rear_right", "front_left", "front_right"))
        for name, j in joints.items():
            if name == "grasp_bar_joint":
                continue
            # velocity control at zero with a small force is how PyBullet models joint friction
            client.setJointMotorControl2(self.body, j, pybullet.VELOCITY_CONTROL, targetVelocity=0.0, force=cfg.caster_friction_nm)
            if name.endswith("wheel_joint"):
                client.changeDynamics(self.body, j, lateralFriction=0.9, rollingFriction=0.0005)
        self._keypoints_local = self.build.keypoints()

    def frame(self) -> np.ndarray:
        """``(4, 4)`` trolley frame in world."""
        return base_frame(self.client, self.body)

    def grip_distance(self, point: np.ndarray) -> float:
        """Distance (m) from ``point`` (3,) (world) to where a gripper can close on the grasp bar.

        The bar is a tube across the trolley (along its y axis, ``2 * handle_half_width_m`` long,
        centred on ``grasp_feature_m``); fingers closing around it hold wherever along it they
        land, as long as their width stays on the tube. So this is the distance to the bar's axis
        segment shortened by half a finger at each end, not to its centre: a grip 1 cm left of the
        centre sits on the tube as well as one on it.
        """
        local = transform_points(np.linalg.inv(self.frame()), np.asarray(point, float)[None])[0]
        centre = np.asarray(self.build.grasp_feature_m, float)
        half = max(self.build.handle_half_width_m - FINGER_WIDTH_M / 2, 0.0)
        offset = local - centre
        offset[1] = max(abs(offset[1]) - half, 0.0)
        return float(np.linalg.norm(offset))

    def truth(self) -> TrolleyTruth:
        frame = self.frame()
        pose = Pose2(float(frame[0, 3]), float(frame[1, 3]), yaw_from_rotation(frame[:3, :3]))
        kps = transform_points(frame, self._keypoints_local)
        grasp = transform_points(frame, np.array([self.build.grasp_feature_m]))[0]
        return TrolleyTruth(self.index, self.body, pose, self.state, self.variant, self.build.family, kps, grasp)
