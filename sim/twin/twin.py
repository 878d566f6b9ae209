"""The digital twin: a PyBullet hall with the robot, trolleys and people, behind reset/step.

``Twin.reset(seed, scene)`` builds a scene and returns the first :class:`Observation`;
``Twin.step(command)`` advances one control period and returns the next. Observations hold only
what the robot's own sensors give (odometry, joint states, grasp switch, camera frames); ground
truth comes from :meth:`Twin.truth` and :meth:`Twin.frame_truth` and is for labels, metrics and
tests only.

It is over 400 lines because the reset/step contract (physics stepping, drive and manipulator,
sensors, collisions and truth) is one state machine over one Bullet client; the bodies, camera,
people, hall and URDFs it drives have modules of their own.
"""

from __future__ import annotations

import dataclasses
import hashlib
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import cv2
import numpy as np
import pybullet
from pybullet_utils.bullet_client import BulletClient

from trolleybot.camera_model import PinholeCamera
from trolleybot.frames import Pose2, quaternion_from_rotation, transform_from
from trolleybot.settings import (
    CameraConfig,
    MissionConfig,
    RobotConfig,
    SceneConfig,
    TrolleyConfig,
    load_camera,
    load_mission,
    load_robot,
    load_scene,
    load_trolley,
)
from trolleybot.sim.dataset.labels import KeypointLabels, keypoint_labels
from trolleybot.sim.twin.bullet import base_frame, com_frame, joint_indices, link_frame, link_name, load_urdf_text, new_workdir, quiet_stdout, set_base_frame, static_body
from trolleybot.sim.twin.camera import Lighting, RenderTruth, RgbdImage, SimCamera
from trolleybot.sim.twin.hall import HallBodies, build_hall
from trolleybot.sim.twin.people import SimPerson
from trolleybot.sim.twin.realism import RealismProfile, colour_effects, load_realism, mount_error, run_colour_gains, run_floor_friction
from trolleybot.sim.twin.robot import JointStates, JointTargets, SimRobot
from trolleybot.sim.twin.trolley import SimTrolley, TrolleyTruth
from trolleybot.sim.twin.trolley_build import TrolleyBuild
from trolleybot.sim.twin.urdf import robot_urdf

GraspState = Literal["open", "in_jaws", "closing", "holding", "refused"]


class TwinError(RuntimeError):
    """The twin was used out of contract (step before reset, a bad command, a bad scene)."""


@dataclass(frozen=True)
class Command:
    """One control-period command: body twist in base_link and manipulator targets.

    ``joints=None`` keeps the previous manipulator targets. Closing the gripper (a target gap
    below half of the open gap) attempts a grasp; opening it releases.
    """

    v: float = 0.0  # m/s, forward
    omega: float = 0.0  # rad/s, counter-clockwise
    joints: JointTargets | None = None


@dataclass(frozen=True)
class Observation:
    """What the robot senses after a step.

    Attributes
    ----------
    t
        Sim time (s).
    odom
        base_link pose in odom from wheel odometry (odom = base_link at reset).
    odom_twist
        (v m/s, omega rad/s) from wheel odometry over the last control period.
    joints
        Measured manipulator joint positions.
    grasp
        The gripper's grasp switch: open, in_jaws (open, and something breaks the beam across
        the jaws' tips), closing, holding a trolley, or refused (closed on nothing within
        tolerance).
    image
        The camera frame exposed during this step, or None (the camera runs slower than control).
    gyro_z
        The IMU's yaw rate (rad/s, base_link z) averaged over the control period: the true turn
        with the gyro's offset, scale error and noise (``GyroConfig``).
    """

    t: float
    odom: Pose2
    odom_twist: tuple[float, float]
    joints: JointStates
    grasp: GraspState
    image: RgbdImage | None
    gyro_z: float = 0.0


@dataclass(frozen=True)
class CollisionEvent:
    t: float
    kind: Literal["obstacle", "person", "trolley"]
    body: int
    point_m: tuple[float, float, float] = (0.0, 0.0, 0.0)  # first contact, world frame
    mover: Literal["robot", "manipulator", "held_trolley"] = "robot"  # which of ours touched it
    links: tuple[str, str] = ("", "")  # the first contact's link of ours and of the body touched


@dataclass(frozen=True)
class WorldTruth:
    """Ground truth of the whole twin at one instant (labels, metrics and tests only)."""

    t: float
    robot: Pose2  # base_link in world (map)
    odom_origin: Pose2  # odom frame in world
    trolleys: tuple[TrolleyTruth, ...]
    people: tuple[Pose2, ...]
    held_trolley: int | None  # index of the trolley in the gripper
    collisions: tuple[CollisionEvent, ...]


@dataclass(frozen=True)
class FrameTruth:
    """Ground truth of the last rendered frame."""

    render: RenderTruth
    camera: PinholeCamera
    keypoints: tuple[KeypointLabels, ...]  # one per trolley, in trolley index order
    trolley_bodies: tuple[int, ...]


@dataclass
class _Episode:
    scene: SceneConfig
    hall: HallBodies
    robot: SimRobot
    trolleys: list[SimTrolley]
    people: list[SimPerson]
    rng: np.random.Generator
    odom_origin: Pose2
    t: float = 0.0
    steps: int = 0
    grasp: GraspState = "open"
    held: int | None = None
    constraint: int | None = None
    contacts: set[int] = field(default_factory=set)
    collisions: list[CollisionEvent] = field(default_factory=list)
    last_render: RenderTruth | None = None
    last_render_trolleys: tuple[TrolleyTruth, ...] = ()
    last_camera: PinholeCamera | None = None
    body_kinds: dict[int, Literal["obstacle", "person", "trolley"]] = field(default_factory=dict)
    props: list[int] = field(default_factory=list)  # dataset distractors (add_props)


class Twin:
    """PyBullet digital twin in DIRECT mode; owns its client and its temporary files.

    Parameters
    ----------
    robot, camera, trolley, mission
        Configs; the packaged defaults when None.
    camera_model
        Camera used for rendering; the robot's camera from ``camera`` and ``robot.camera_mount``
        when None (dataset rendering passes a jittered one).
    realism
        ``"ideal"`` (default) or ``"d435i"``, or a profile (``realism.py``): the depth model and a
        per-run camera mounting error drawn from the reset's seed.
    """

    def __init__(
        self,
        robot: RobotConfig | None = None,
        camera: CameraConfig | None = None,
        trolley: TrolleyConfig | None = None,
        mission: MissionConfig | None = None,
        camera_model: PinholeCamera | None = None,
        realism: str | RealismProfile = "ideal",
    ):
        self.realism = load_realism(realism) if isinstance(realism, str) else realism
        self.robot_cfg = robot or load_robot()
        self.camera_cfg = camera or load_camera()
        self.trolley_cfg = trolley or load_trolley()
        self.timing = (mission or load_mission()).timing
        self.camera_model = camera_model or PinholeCamera.from_config(self.camera_cfg, self.robot_cfg.camera_mount)
        self.physics_dt = 1.0 / self.timing.physics_rate_hz
        self.control_dt = 1.0 / self.timing.control_rate_hz
        self.substeps = round(self.timing.physics_rate_hz / self.timing.control_rate_hz)
        ratio = self.timing.control_rate_hz / self.camera_cfg.rate_hz
        if abs(ratio - round(ratio)) > 1e-9 or ratio < 1:
            raise ValueError(
                f"camera rate_hz {self.camera_cfg.rate_hz} must divide the control rate {self.timing.control_rate_hz} Hz"
            )
        self.camera_every = round(ratio)
        # oracle runs (planning and control alone) switch the camera off: no rendering cost
        self.camera_enabled = True
        # the segmentation pass serves ground truth alone (``frame_truth``): a mission, which
        # never reads it, switches it off
        self.segmentation = True
        with quiet_stdout():
            self.client = BulletClient(connection_mode=pybullet.DIRECT)
        self._workdir = new_workdir()
        self.camera = SimCamera(self.client, self.camera_cfg, self.realism.stereo if self.realism.depth == "stereo" else None)
        self._mount: np.ndarray | None = None  # the run's camera mounting error (true optical in nominal), or None
        self._colour_gains: np.ndarray | None = None  # the run's exposure and white-balance gains, or None
        self.lighting = Lighting()
        self._ep: _Episode | None = None

    def close(self) -> None:
        """Release the PyBullet client and the temporary files. The twin is unusable after."""
        if self.client is not None:
            self.camera.close()
            with quiet_stdout():
                self.client.disconnect()
            self.client = None  # type: ignore[assignment]
            self._workdir.cleanup()

    def __enter__(self) -> Twin:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    @property
    def renderer(self) -> str:
        """``"egl"`` or ``"tiny"``: the renderer in use."""
        return self.camera.renderer

    def reset(self, seed: int, scene: SceneConfig | str = "default", builds: Sequence[TrolleyBuild | None] | None = None) -> Observation:
        """Build ``scene`` from scratch with randomness from ``seed``; returns the first observation.

        ``builds`` gives trolley ``i`` of the scene its own geometry (procedural builds, dataset
        rendering); the config trolley in the placement's colour variant where it is None.
        """
        if isinstance(scene, str):
            scene = load_scene(scene)
        builds = list(builds) if builds is not None else [None] * len(scene.trolleys)
        if len(builds) != len(scene.trolleys):
            raise TwinError(f"scene {scene.name!r} has {len(scene.trolleys)} trolleys but {len(builds)} builds were given")
        for i, t in enumerate(scene.trolleys):
            try:
                self.trolley_cfg.variant(t.variant)
            except KeyError as e:
                raise TwinError(f"scene {scene.name!r}: trolleys[{i}].variant: {e.args[0]}") from None
        m = self.realism.mount_error
        self._mount = mount_error(m, seed) if (m.position_m > 0 or m.angle_deg > 0) else None
        self._colour_gains = run_colour_gains(self.realism.colour, seed) if self.realism.colour.active else None
        c = self.client
        c.resetSimulation()
        c.setGravity(0, 0, -9.81)
        c.setPhysicsEngineParameter(fixedTimeStep=self.physics_dt, numSolverIterations=50, deterministicOverlappingPairs=1)
        rng = np.random.default_rng(seed)
        workdir = Path(self._workdir.name)
        hall = build_hall(c, scene, workdir)
        friction = run_floor_friction(self.realism, seed)
        if friction is not None:
            c.changeDynamics(hall.floor, -1, lateralFriction=friction)
        start = Pose2(scene.robot_start.xy_m[0], scene.robot_start.xy_m[1], scene.robot_start.yaw)
        robot_body = load_urdf_text(c, robot_urdf(self.robot_cfg), workdir, "robot", start.to_transform())
        robot = SimRobot(c, robot_body, self.robot_cfg, np.random.default_rng(rng.integers(2**63)))
        trolleys = [
            SimTrolley(c, self.trolley_cfg, i, Pose2(t.pose.xy_m[0], t.pose.xy_m[1], t.pose.yaw), t.state, t.variant, rng, workdir, build)
            for i, (t, build) in enumerate(zip(scene.trolleys, builds, strict=True))
        ]
        people = [SimPerson(c, p, rng) for p in scene.people]
        for t in trolleys:
            robot.pass_through(t.body, joint_indices(c, t.body)["grasp_bar_joint"])
        self._ep = _Episode(scene, hall, robot, trolleys, people, np.random.default_rng(rng.integers(2**63)), start)
        # what a contact with the robot (or the trolley it holds, which is skipped as a mover) counts as
        self._ep.body_kinds = {b: "obstacle" for b in hall.obstacles}
        self._ep.body_kinds.update({p.body: "person" for p in people})
        self._ep.body_kinds.update({t.body: "trolley" for t in trolleys})
        for _ in range(self.substeps):  # let contacts settle before odometry starts
            robot.apply_twist(0.0, 0.0, self.physics_dt)
            c.stepSimulation()
        self._ep.odom_origin = robot.pose()
        robot.reset_odometry()
        return self._observe(render=True)

    def _episode(self) -> _Episode:
        if self._ep is None:
            raise TwinError("call reset(seed, scene) before step()")
        return self._ep

    def step(self, command: Command) -> Observation:
        """Advance one control period (``1 / control_rate_hz`` s) under ``command``.

        Raises
        ------
        TwinError
            On a non-finite command; the robot is stopped first, so nothing is left moving.
        """
        ep = self._episode()
        if not (math.isfinite(command.v) and math.isfinite(command.omega)):
            ep.robot.stop()
            raise TwinError(f"command twist must be finite, got v={command.v!r}, omega={command.omega!r}")
        if command.joints is not None:
            j = command.joints
            if not all(math.isfinite(x) for x in (j.lift_m, j.reach_m, j.gripper_m)):
                ep.robot.stop()
                raise TwinError(f"manipulator targets must be finite, got {j!r}")
            ep.robot.apply_joint_targets(j)
        for _ in range(self.substeps):
            ep.robot.apply_twist(command.v, command.omega, self.physics_dt)
            self.client.stepSimulation()
        ep.steps += 1
        ep.t = ep.steps * self.control_dt
        for person in ep.people:
            person.advance(self.control_dt, self._blockers(ep))
            person.place()
        ep.robot.update_odometry(self.control_dt)
        self._update_grasp(ep)
        self._update_collisions(ep)
        return self._observe(render=self.camera_enabled and ep.steps % self.camera_every == 0)

    def _blockers(self, ep: _Episode) -> list[tuple[float, float, float]]:
        """What people stop for: the robot and the trolley it holds, as discs (x, y, radius) in m."""
        b = self.robot_cfg.base
        p = ep.robot.pose()
        out = [(p.x, p.y, 0.5 * math.hypot(b.length_m, b.width_m))]
        if ep.held is not None:
            t = ep.trolleys[ep.held].truth().pose
            out.append((t.x, t.y, 0.5 * math.hypot(self.trolley_cfg.length_m, self.trolley_cfg.width_m)))
        return out

    def _observe(self, render: bool) -> Observation:
        ep = self._episode()
        image = self.render() if render else None
        r = ep.robot
        return Observation(ep.t, r.odom, r.odom_twist, r.joint_states(), ep.grasp, image, r.gyro_z)

    def render(self, camera: PinholeCamera | None = None) -> RgbdImage:
        """Render the robot's camera now; ``camera`` overrides the camera model for this frame."""
        ep = self._episode()
        camera = camera or self.camera_model
        image, truth = self.camera.render(camera, self._optical2world(camera), ep.t, ep.rng, self.lighting, segmentation=self.segmentation)
        if self._colour_gains is not None:
            omega = float(self.client.getBaseVelocity(ep.robot.body)[1][2])
            image = dataclasses.replace(image, rgb=colour_effects(image.rgb, self.realism.colour, self._colour_gains, omega, float(camera.K[0, 0]), ep.rng))
        ep.last_render, ep.last_camera = truth, camera
        ep.last_render_trolleys = tuple(t.truth() for t in ep.trolleys)
        return image

    def _optical2world(self, camera: PinholeCamera) -> np.ndarray:
        """``(4, 4)`` pose of ``camera``'s optical frame on the robot's true pose, with the run's
        mounting error (the robot's camera model does not know it)."""
        nominal = base_frame(self.client, self._episode().robot.body) @ camera.optical2base
        return nominal if self._mount is None else nominal @ self._mount

    def _update_grasp(self, ep: _Episode) -> None:
        m = self.robot_cfg.manipulator
        closing = ep.robot.targets.gripper_m < m.gripper_open_m / 2
        if not closing:
            if ep.constraint is not None:
                self.client.removeConstraint(ep.constraint)
            ep.constraint, ep.held = None, None
            ep.grasp = "in_jaws" if ep.robot.jaw_beam_broken() else "open"
            return
        if ep.grasp in ("open", "in_jaws"):
            ep.grasp = "closing"
        if ep.grasp != "closing" or ep.robot.joint_states().gripper_m > ep.robot.targets.gripper_m + 0.002:
            return
        # Fingers closed: the grasp holds only on a trolley's grasp bar, the tip within tolerance
        # of the bar's axis and on its length.
        tip = ep.robot.grasp_point()
        best, best_d = None, math.inf
        for t in ep.trolleys:
            d = t.grip_distance(tip)
            if d < best_d:
                best, best_d = t, d
        if best is None or best_d > m.grasp_tolerance_m:
            ep.grasp = "refused"
            return
        tip2world = link_frame(self.client, ep.robot.body, ep.robot.grasp_link)
        tip_in_com = np.linalg.inv(com_frame(self.client, best.body)) @ tip2world

        ep.constraint = self.client.createConstraint(
            ep.robot.body,
            ep.robot.grasp_link,
            best.body,
            -1,
            pybullet.JOINT_FIXED,
            [0, 0, 0],
            [0, 0, 0],
            tip_in_com[:3, 3].tolist(),
            childFrameOrientation=quaternion_from_rotation(tip_in_com[:3, :3]),
        )
        self.client.changeConstraint(ep.constraint, maxForce=3000.0)
        ep.held, ep.grasp = best.index, "holding"

    def _update_collisions(self, ep: _Episode) -> None:
        kinds = ep.body_kinds
        movers = {ep.robot.body: "robot"} | ({ep.trolleys[ep.held].body: "held_trolley"} if ep.held is not None else {})
        touching: dict[int, tuple[tuple[float, float, float], str, tuple[int, int, int]]] = {}
        for body, mover in movers.items():
            for contact in self.client.getContactPoints(bodyA=body):
                other = contact[2]
                if other in kinds and other not in movers and other not in touching:
                    part = "manipulator" if body == ep.robot.body and contact[3] in ep.robot.manipulator_links else mover
                    touching[other] = (tuple(round(float(v), 3) for v in contact[5]), part, (body, contact[3], contact[4]))
        for other in sorted(set(touching) - ep.contacts):
            point, mover, (ours, our_link, their_link) = touching[other]
            links = (link_name(self.client, ours, our_link), link_name(self.client, other, their_link))
            ep.collisions.append(CollisionEvent(ep.t, kinds[other], other, point, mover, links))
        ep.contacts = set(touching)

    def truth(self) -> WorldTruth:
        """Ground truth now (labels, metrics and tests only: the mission never calls this)."""
        ep = self._episode()
        return WorldTruth(
            ep.t,
            ep.robot.pose(),
            ep.odom_origin,
            tuple(t.truth() for t in ep.trolleys),
            tuple(p.pose() for p in ep.people),
            ep.held,
            tuple(ep.collisions),
        )

    def frame_truth(self) -> FrameTruth:
        """Ground truth of the last rendered frame, with keypoint labels per trolley."""
        ep = self._episode()
        if ep.last_render is None:
            raise TwinError("no frame rendered yet")
        if ep.last_render.segmentation is None:
            raise TwinError("the last frame was rendered without segmentation (Twin.segmentation is False)")
        tol = [t.build.keypoint_tolerances() for t in ep.trolleys]
        labels = tuple(keypoint_labels(ep.last_camera, ep.last_render, t, tol[t.index]) for t in ep.last_render_trolleys)
        return FrameTruth(ep.last_render, ep.last_camera, labels, tuple(t.body for t in ep.trolleys))

    def place_robot(self, pose: Pose2) -> None:
        """Teleport the robot (at rest) to ``pose`` in the map; odometry does not see it."""
        ep = self._episode()
        ep.robot.stop()
        set_base_frame(self.client, ep.robot.body, pose.to_transform())
        self.client.resetBaseVelocity(ep.robot.body, [0, 0, 0], [0, 0, 0])

    def set_odometry_scale(self, left: float, right: float) -> None:
        """Scale what each wheel's encoder reports (1.01: the wheel seems 1 % larger), so odometry
        drifts the way a worn or mis-measured wheel makes it drift (fault injection)."""
        if not (0.5 < left < 1.5 and 0.5 < right < 1.5):
            raise ValueError(f"odometry scale must be within (0.5, 1.5), got ({left}, {right})")
        self._episode().robot.wheel_scale = np.array([left, right], float)

    def place_trolley(self, index: int, pose: Pose2, swivel_rad: tuple[float, ...] | None = None) -> None:
        """Teleport trolley ``index`` (at rest) to ``pose``; ``swivel_rad`` sets its 4 caster angles.

        For dataset staging and fault injection (a trolley nudged by a passer-by).
        """
        ep = self._episode()
        body = ep.trolleys[index].body
        set_base_frame(self.client, body, pose.to_transform())
        self.client.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0])
        if swivel_rad is not None:
            for j, angle in zip(ep.trolleys[index].swivel_joints, swivel_rad, strict=True):
                self.client.resetJointState(body, j, angle)

    def place_person(self, index: int, pose: Pose2 | None) -> None:
        """Hold person ``index`` at ``pose`` (``None``: back to walking its waypoints)."""
        ep = self._episode()
        ep.people[index].hold = pose
        ep.people[index].place()

    def hide_bodies(self, bodies: list[int]) -> dict[int, np.ndarray]:
        """Move ``bodies`` far below the floor; returns their poses for :meth:`restore_bodies`."""
        saved = {b: base_frame(self.client, b) for b in bodies}
        for b, frame in saved.items():
            hidden = frame.copy()
            hidden[2, 3] = -100.0
            set_base_frame(self.client, b, hidden)
        return saved

    def restore_bodies(self, saved: dict[int, np.ndarray]) -> None:
        for b, frame in saved.items():
            set_base_frame(self.client, b, frame)

    def render_truth(self, camera: PinholeCamera | None = None) -> RenderTruth:
        """Render ground truth only (segmentation, noise-free depth); the last frame is kept."""
        ep = self._episode()
        camera = camera or self.camera_model
        _, truth = self.camera.render(camera, self._optical2world(camera), ep.t, ep.rng, self.lighting, depth_noise=False)
        return truth

    def set_hall_colours(
        self,
        floor_rgba: tuple[float, float, float, float],
        wall_rgba: tuple[float, float, float, float],
        floor_texture: int | None = None,
        wall_texture: int | None = None,
    ) -> None:
        """Tint the floor texture and recolour the walls (dataset randomisation); a texture id
        from :meth:`load_texture` replaces the floor's or the walls' texture."""
        ep = self._episode()
        self.client.changeVisualShape(ep.hall.floor, -1, rgbaColor=list(floor_rgba))
        if floor_texture is not None:
            self.client.changeVisualShape(ep.hall.floor, -1, textureUniqueId=floor_texture)
        # the walls body is several boxes; each is its own visual shape
        for k in range(len(self.client.getVisualShapeData(ep.hall.walls))):
            kw = {"textureUniqueId": wall_texture} if wall_texture is not None else {}
            self.client.changeVisualShape(ep.hall.walls, -1, shapeIndex=k, rgbaColor=list(wall_rgba), **kw)

    def load_texture(self, rgb: np.ndarray, name: str) -> int:
        """Load an ``(H, W, 3)`` uint8 RGB image as a texture for this episode; returns its id."""
        if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
            raise ValueError(f"texture must be (H, W, 3) uint8, got {rgb.shape} {rgb.dtype}")
        path = Path(self._workdir.name) / f"{name}-{hashlib.sha1(rgb.tobytes()).hexdigest()[:12]}.png"
        cv2.imwrite(str(path), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))
        return self.client.loadTexture(str(path))

    def add_props(self, props: Sequence[list]) -> tuple[int, ...]:
        """Add static props (each a list of ``(kind, size, link2body, rgba)`` primitives, see
        :mod:`trolleybot.sim.twin.props`) out of sight; returns their body ids.

        They count as obstacles and stay until the next :meth:`reset`. Stand one on the floor
        with :meth:`place_prop`.
        """
        ep = self._episode()
        bodies = tuple(static_body(self.client, parts) for parts in props)
        for b in bodies:
            self.place_prop(b, None)
        ep.props.extend(bodies)
        ep.body_kinds.update({b: "obstacle" for b in bodies})
        return bodies

    def place_prop(self, body: int, pose: Pose2 | None) -> None:
        """Stand prop ``body`` at ``pose`` on the floor (``None``: far below it, out of sight)."""
        frame = pose.to_transform() if pose is not None else transform_from(np.eye(3), np.array([0.0, 0.0, -100.0]))
        set_base_frame(self.client, body, frame)

    def prop_bodies(self) -> tuple[int, ...]:
        return tuple(self._episode().props)

    def static_bodies(self) -> tuple[int, ...]:
        """Obstacle bodies of the hall (walls, pillars, benches, corral)."""
        return self._episode().hall.obstacles

    def trolley_bodies(self) -> tuple[int, ...]:
        return tuple(t.body for t in self._episode().trolleys)

    @property
    def scene(self) -> SceneConfig:
        return self._episode().scene

    def people_bodies(self) -> tuple[int, ...]:
        return tuple(p.body for p in self._episode().people)
