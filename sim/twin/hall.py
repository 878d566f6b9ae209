"""The airport hall: floor with a tile texture, walls, pillars, benches and the corral."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
import pybullet
from pybullet_utils.bullet_client import BulletClient

from trolleybot.frames import Pose2, rotation_z, transform_from
from trolleybot.settings import SceneConfig
from trolleybot.sim.twin.bullet import static_body


def _pose(x: float, y: float, z: float, yaw: float = 0.0) -> np.ndarray:
    return transform_from(rotation_z(yaw), np.array([x, y, z]))


def tile_texture(rgba: tuple[float, float, float, float], tiles: tuple[int, int], px_per_tile: int = 32) -> np.ndarray:
    """``(H, W, 3)`` uint8 RGB image of a tiled floor with grout lines and slight tile shading."""
    nx, ny = tiles
    base = np.array(rgba[:3]) * 255
    img = np.empty((ny * px_per_tile, nx * px_per_tile, 3), np.float64)
    rng = np.random.default_rng(12345)  # the pattern is part of the scene, not of the episode
    shade = rng.uniform(-10, 10, (ny, nx))
    img[:] = base
    img += np.kron(shade, np.ones((px_per_tile, px_per_tile)))[..., None]
    img[::px_per_tile, :] = base * 0.6
    img[:, ::px_per_tile] = base * 0.6
    return np.clip(img, 0, 255).astype(np.uint8)


@dataclass(frozen=True)
class HallBodies:
    """Body ids of the static scene; ``obstacles`` are what the robot must not touch."""

    floor: int
    walls: int
    obstacles: tuple[int, ...]
    corral: int


def build_hall(client: BulletClient, scene: SceneConfig, workdir: Path) -> HallBodies:
    """Create the floor, walls, pillars, benches and corral of ``scene`` as static bodies."""
    hall = scene.hall
    sx, sy = hall.size_m
    tiles = (max(1, round(sx / hall.floor_tile_m)), max(1, round(sy / hall.floor_tile_m)))
    tex_path = workdir / "floor.png"
    cv2.imwrite(str(tex_path), cv2.cvtColor(tile_texture(hall.floor_rgba, tiles), cv2.COLOR_RGB2BGR))
    # a textured quad for the eye (box faces do not map a texture once per face), a box to stand on
    obj = workdir / "floor.obj"
    obj.write_text(
        f"v {-sx / 2} {-sy / 2} 0\nv {sx / 2} {-sy / 2} 0\nv {sx / 2} {sy / 2} 0\nv {-sx / 2} {sy / 2} 0\n"
        "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\nf 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n"
    )
    floor_visual = client.createVisualShape(pybullet.GEOM_MESH, fileName=str(obj))
    floor_collision = client.createCollisionShape(pybullet.GEOM_BOX, halfExtents=[sx / 2, sy / 2, 0.05], collisionFramePosition=[0, 0, -0.05])
    floor = client.createMultiBody(baseMass=0.0, baseCollisionShapeIndex=floor_collision, baseVisualShapeIndex=floor_visual)
    client.changeVisualShape(floor, -1, textureUniqueId=client.loadTexture(str(tex_path)), specularColor=[0.3, 0.3, 0.3])
    client.changeDynamics(floor, -1, lateralFriction=1.0)

    t, h, c = hall.wall_thickness_m, hall.wall_height_m, hall.wall_rgba
    walls = static_body(
        client,
        [
            ("box", (sx + 2 * t, t, h), _pose(0, sy / 2 + t / 2, h / 2), c),
            ("box", (sx + 2 * t, t, h), _pose(0, -sy / 2 - t / 2, h / 2), c),
            ("box", (t, sy, h), _pose(sx / 2 + t / 2, 0, h / 2), c),
            ("box", (t, sy, h), _pose(-sx / 2 - t / 2, 0, h / 2), c),
            # a darker skirting band gives the floor-wall edge some contrast
            ("box", (sx, 0.02, 0.15), _pose(0, sy / 2 - 0.01, 0.075), (0.3, 0.3, 0.32, 1)),
            ("box", (sx, 0.02, 0.15), _pose(0, -sy / 2 + 0.01, 0.075), (0.3, 0.3, 0.32, 1)),
            ("box", (0.02, sy, 0.15), _pose(sx / 2 - 0.01, 0, 0.075), (0.3, 0.3, 0.32, 1)),
            ("box", (0.02, sy, 0.15), _pose(-sx / 2 + 0.01, 0, 0.075), (0.3, 0.3, 0.32, 1)),
        ],
    )
    # the ceiling only closes the view; nothing reaches it
    ceiling = (0.70, 0.71, 0.74, 1)
    static_body(client, [("box", (sx + 2 * t, sy + 2 * t, 0.1), _pose(0, 0, h + 0.05), ceiling)], collide=False)
    obstacles = [walls]
    for p in scene.pillars:
        obstacles.append(
            static_body(
                client,
                [
                    ("cylinder", (p.radius_m, h), _pose(p.xy_m[0], p.xy_m[1], h / 2), (0.82, 0.80, 0.76, 1)),
                    ("cylinder", (p.radius_m + 0.02, 0.12), _pose(p.xy_m[0], p.xy_m[1], 0.06), (0.35, 0.35, 0.38, 1)),
                ],
            )
        )
    for b in scene.benches:
        length, depth = b.size_m
        yaw = b.pose.yaw
        pose = Pose2(b.pose.xy_m[0], b.pose.xy_m[1], yaw)
        seat = (0.25, 0.27, 0.30, 1)
        leg = (0.15, 0.15, 0.16, 1)
        parts = [("box", (length, depth, 0.06), pose.to_transform() @ _pose(0, 0, 0.45), seat)]
        parts.append(("box", (length, 0.05, 0.45), pose.to_transform() @ _pose(0, -depth / 2 + 0.025, 0.70), seat))
        for lx in (-length / 2 + 0.1, length / 2 - 0.1):
            parts.append(("box", (0.06, depth * 0.9, 0.42), pose.to_transform() @ _pose(lx, 0, 0.21), leg))
        obstacles.append(static_body(client, parts))

    corral = scene.corral
    cpose = Pose2(corral.pose.xy_m[0], corral.pose.xy_m[1], corral.pose.yaw).to_transform()
    d, w, rh = corral.depth_m, corral.width_m, corral.rail_height_m
    rail = (0.85, 0.65, 0.05, 1)
    parts = [
        ("box", (0.05, w, 0.05), cpose @ _pose(d, 0, rh), rail),
        ("box", (d, 0.05, 0.05), cpose @ _pose(d / 2, w / 2, rh), rail),
        ("box", (d, 0.05, 0.05), cpose @ _pose(d / 2, -w / 2, rh), rail),
    ]
    for px, py in ((0, w / 2), (d, w / 2), (0, -w / 2), (d, -w / 2), (d / 2, w / 2), (d / 2, -w / 2), (d, 0)):
        parts.append(("cylinder", (0.035, rh), cpose @ _pose(px, py, rh / 2), rail))
    corral_body = static_body(client, parts)
    # floor marking: visual only, so trolleys roll over it
    marks = [
        ("box", (d, 0.06, 0.004), cpose @ _pose(d / 2, w / 2 - 0.1, 0.002), (0.95, 0.85, 0.1, 1)),
        ("box", (d, 0.06, 0.004), cpose @ _pose(d / 2, -w / 2 + 0.1, 0.002), (0.95, 0.85, 0.1, 1)),
        ("box", (0.06, w, 0.004), cpose @ _pose(0.05, 0, 0.002), (0.95, 0.85, 0.1, 1)),
    ]
    static_body(client, marks, collide=False)
    obstacles.append(corral_body)
    return HallBodies(floor, walls, tuple(obstacles), corral_body)


def corral_frame(scene: SceneConfig) -> Pose2:
    """Corral frame in the map: origin at the centre of the opening, x into the corral."""
    c = scene.corral.pose
    return Pose2(c.xy_m[0], c.xy_m[1], math.radians(c.yaw_deg))
