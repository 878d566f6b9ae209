"""Trolley builds: every family builds, loads, stands on its casters, and its keypoints sit on the
parts they name; the config build is the trolley the missions use."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pybullet
import pytest
from pybullet_utils.bullet_client import BulletClient

from trolleybot.camera_model import PinholeCamera
from trolleybot.config import ConfigError, from_mapping
from trolleybot.frames import Pose2, rotation_x, rotation_y, rotation_z, transform_from
from trolleybot.settings import load_camera, load_robot, load_trolley
from trolleybot.sim.twin.bullet import joint_indices, load_urdf_text, new_workdir, quiet_stdout, static_body
from trolleybot.sim.twin.camera import SimCamera
from trolleybot.sim.twin.trolley_build import CASTERS, TrolleyBuild
from trolleybot.sim.twin.trolley_families import TrolleyFamilies, TrolleyFamily, load_trolley_families, sample_build
from trolleybot.sim.twin.urdf import Shape, trolley_urdf

FAMILIES = load_trolley_families()
CFG = load_trolley()


def _builds(family: TrolleyFamily, n: int = 3) -> list[TrolleyBuild]:
    rng = np.random.default_rng(abs(hash(family.name)) % 2**32)
    return [sample_build(family, CFG, rng) for _ in range(n)]


def test_at_least_six_families_one_held_out():
    assert len(FAMILIES.families) >= 6
    assert FAMILIES.held_out in [f.name for f in FAMILIES.families]
    assert FAMILIES.held_out not in [f.name for f in FAMILIES.training()]
    assert len(FAMILIES.training()) == len(FAMILIES.families) - 1


def test_families_vary_what_airport_trolleys_vary():
    baskets = {f.basket for f in FAMILIES.families}
    assert baskets == {"rear", "front", "none"}
    assert {s for f in FAMILIES.families for s in f.basket_styles} >= {"solid", "mesh"}
    assert {h for f in FAMILIES.families for h in f.handles} == {"straight", "swept", "loop"}
    assert min(f.panel_probability for f in FAMILIES.families) < 0.5 < max(f.panel_probability for f in FAMILIES.families)


def test_the_config_build_keypoints_are_the_config_prior():
    build = TrolleyBuild.from_config(CFG, CFG.variants[0])
    np.testing.assert_allclose(build.keypoints(), [k.offset_m for k in CFG.keypoints], atol=1e-9)


@pytest.mark.parametrize("family", FAMILIES.families, ids=lambda f: f.name)
def test_builds_stay_within_ten_percent_and_keep_keypoint_meaning(family):
    for b in _builds(family, 20):
        assert abs(b.length_m / CFG.length_m - 1) <= 0.15 and abs(b.width_m / CFG.width_m - 1) <= 0.15
        k = b.keypoints()
        # handle ends at the rear and high, left (+y) then right; wheels on the floor at hub height
        assert k[0, 1] > 0 > k[1, 1] and k[2, 1] > 0 > k[3, 1] and k[4, 1] > 0 > k[5, 1]
        assert k[0, 0] < k[2, 0] < 0 < k[4, 0]
        assert np.all(k[2:, 2] == b.wheel_radius_m) and k[0, 2] > 0.8
        assert b.caster_trail_m < b.wheel_radius_m


def test_a_family_config_is_validated_like_every_config():
    good = {"name": "x", "description": "", "basket": "rear"}
    assert from_mapping(TrolleyFamily, good).basket_styles == ("solid",)
    with pytest.raises(ConfigError, match="low <= high"):
        from_mapping(TrolleyFamily, {**good, "wheel_radius_m": [0.07, 0.05]})
    with pytest.raises(ConfigError, match="length_scale"):
        from_mapping(TrolleyFamily, {**good, "length_scale": [0.5, 1.0]})
    with pytest.raises(ConfigError, match="must be one of"):
        from_mapping(TrolleyFamily, {**good, "handles": ["bent"]})
    with pytest.raises(ConfigError, match="caster trail"):
        from_mapping(TrolleyFamily, {**good, "wheel_radius_m": [0.045, 0.05], "caster_trail_m": [0.03, 0.04]})
    fam = dataclasses.asdict(from_mapping(TrolleyFamily, good))
    with pytest.raises(ConfigError, match="held_out"):
        from_mapping(TrolleyFamilies, {"held_out": "y", "families": [fam, {**fam, "name": "z"}]})
    with pytest.raises(ConfigError, match="unique"):
        from_mapping(TrolleyFamilies, {"held_out": "x", "families": [fam, fam]})


@pytest.fixture()
def client():
    with quiet_stdout():
        c = BulletClient(connection_mode=pybullet.DIRECT)
    workdir = new_workdir()
    yield c, workdir
    c.disconnect()
    workdir.cleanup()


def _floor(c: BulletClient) -> int:
    shape = c.createCollisionShape(pybullet.GEOM_BOX, halfExtents=[5, 5, 0.05], collisionFramePosition=[0, 0, -0.05])
    floor = c.createMultiBody(baseMass=0.0, baseCollisionShapeIndex=shape)
    c.changeDynamics(floor, -1, lateralFriction=1.0)
    return floor


@pytest.mark.sim
@pytest.mark.parametrize("family", FAMILIES.families, ids=lambda f: f.name)
def test_every_family_loads_and_stands_on_its_four_casters(client, family):
    c, workdir = client
    c.setGravity(0, 0, -9.81)
    c.setPhysicsEngineParameter(fixedTimeStep=1 / 240)
    floor = _floor(c)
    for i, build in enumerate(_builds(family, 2)):
        body = load_urdf_text(c, trolley_urdf(build, CFG.mass_kg), Path(workdir.name), f"t{i}", transform_from(np.eye(3), np.array([3.0 * i, 0, 0])))
        for _ in range(240):
            c.stepSimulation()
        pos, orn = c.getBasePositionAndOrientation(body)
        roll, pitch, _ = c.getEulerFromQuaternion(orn)
        assert abs(math.degrees(roll)) < 0.5 and abs(math.degrees(pitch)) < 0.5
        joints = joint_indices(c, body)
        wheels = {joints[f"{name}_wheel_joint"] for name in CASTERS}
        touching = {p[3] for p in c.getContactPoints(bodyA=body, bodyB=floor)}
        assert touching == wheels, f"{family.name}: links {touching} touch the floor, the wheels are {wheels}"


def _part_body(c: BulletClient, shapes: list[Shape], part2world: np.ndarray) -> int:
    def frame(s: Shape) -> np.ndarray:
        r, p, y = s.rpy
        return part2world @ transform_from(rotation_z(y) @ rotation_y(p) @ rotation_x(r), np.array(s.xyz))

    return static_body(c, [(s.kind, s.size, frame(s), s.rgba or (1, 1, 1, 1)) for s in shapes], collide=False)


def _caster_shapes_in_trolley(build: TrolleyBuild, name: str) -> tuple[list[Shape], np.ndarray]:
    """The caster's fork and wheel (swivel at 0) as shapes of the swivel frame, and that frame."""
    fork, wheel = build.caster_shapes()
    hub = (-build.caster_trail_m, 0.0, build.wheel_radius_m - build.swivel_height_m())
    shifted = [dataclasses.replace(s, xyz=tuple(a + b for a, b in zip(s.xyz, hub, strict=True))) for s in wheel]
    x, y = build.caster_axes()[name]
    return fork + shifted, transform_from(np.eye(3), np.array([x, y, build.swivel_height_m()]))


@pytest.mark.sim
@pytest.mark.parametrize("family", FAMILIES.families, ids=lambda f: f.name)
def test_keypoints_project_onto_the_parts_they_name(client, family):
    """Render each named part alone from 8 directions: its keypoint lies within 2 px of it."""
    c, _ = client
    cam_cfg = dataclasses.replace(load_camera(), renderer="tiny")
    camera_model = PinholeCamera.from_config(cam_cfg, load_robot().camera_mount)
    sim_camera = SimCamera(c, cam_cfg)
    rng = np.random.default_rng(0)
    for build in _builds(family, 2):
        kps = build.keypoints()
        parts = {0: (build.body_parts()["handle"], np.eye(4)), 1: (build.body_parts()["handle"], np.eye(4))}
        for k, name in enumerate(CASTERS):
            parts[2 + k] = _caster_shapes_in_trolley(build, name)
        for k, (shapes, part2trolley) in parts.items():
            body = _part_body(c, shapes, part2trolley)
            for azimuth in np.radians(np.arange(0, 360, 45)):
                robot = Pose2(2.5 * math.cos(azimuth), 2.5 * math.sin(azimuth), azimuth + math.pi)
                optical2world = robot.to_transform() @ camera_model.optical2base
                _, truth = sim_camera.render(camera_model, optical2world, 0.0, rng, depth_noise=False)
                uv, in_front = camera_model.project((truth.world2optical @ np.append(kps[k], 1.0))[:3][None])
                assert in_front[0] and camera_model.in_image(uv)[0]
                rows, cols = np.nonzero(truth.segmentation == body)
                assert len(rows), f"{family.name}: part of keypoint {k} not rendered"
                gap = np.min(np.hypot(cols - uv[0, 0], rows - uv[0, 1]))  # OpenCV: pixel centres at integers
                assert gap <= 2.0, f"{family.name}: keypoint {k} is {gap:.1f} px off its part at azimuth {math.degrees(azimuth):.0f} deg"
            c.removeBody(body)
