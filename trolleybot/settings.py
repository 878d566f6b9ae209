"""Frozen config dataclasses for the robot, camera, trolley, scenes and mission.

Each field carries its unit (``quantity(unit=...)``) and valid range; the YAML in ``config/``
fills them through :func:`trolleybot.config.load`. Internally everything is SI (m, rad, s, kg);
scene files are written by people, so poses there carry ``yaw_deg`` and expose ``.yaw`` in rad.

It is over 400 lines because it is the whole schema of the shared config files in one place,
each dataclass with its cross-field checks; split by file, the checks between them would scatter.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from trolleybot.config import ConfigError, config_path, load, quantity

KEYPOINT_NAMES: tuple[str, ...] = (
    "handle_left",
    "handle_right",
    "rear_wheel_left",
    "rear_wheel_right",
    "front_wheel_left",
    "front_wheel_right",
)
"""The 6 trolley keypoints, in the order every label, head and prior uses."""

FLIP_PAIRS: tuple[tuple[int, int], ...] = ((0, 1), (2, 3), (4, 5))
"""Keypoint index pairs that swap under a horizontal image flip."""


@dataclass(frozen=True)
class BaseConfig:
    """Robot chassis: a box whose footprint is centred on base_link."""

    length_m: float = quantity("m", gt=0)  # along base_link x
    width_m: float = quantity("m", gt=0)  # along base_link y
    height_m: float = quantity("m", gt=0)  # floor to top
    mass_kg: float = quantity("kg", gt=0)
    clearance_m: float = quantity("m", ge=0)  # floor to the bottom of the box


@dataclass(frozen=True)
class WheelConfig:
    """The two driven wheels, on an axle through base_link."""

    radius_m: float = quantity("m", gt=0)
    width_m: float = quantity("m", gt=0)
    track_m: float = quantity("m", gt=0)  # distance between the wheel centres
    mass_kg: float = quantity("kg", gt=0)
    max_torque_nm: float = quantity("N m", gt=0)
    friction: float = quantity("1", gt=0)  # Coulomb coefficient against the floor


@dataclass(frozen=True)
class CasterConfig:
    """Passive ball casters (frictionless) front and back on the centre line."""

    radius_m: float = quantity("m", gt=0)
    offset_x_m: float = quantity("m", gt=0)  # +- this along base_link x


@dataclass(frozen=True)
class DriveLimits:
    """Limits the twin and the controllers respect on the body twist."""

    v_max_m_s: float = quantity("m/s", gt=0)
    omega_max_rad_s: float = quantity("rad/s", gt=0)
    accel_max_m_s2: float = quantity("m/s^2", gt=0)
    alpha_max_rad_s2: float = quantity("rad/s^2", gt=0)


@dataclass(frozen=True)
class OdometryConfig:
    """Wheel-encoder odometry noise: each wheel's travel error is Gaussian with standard
    deviation ``wheel_sigma_m_per_sqrt_m * sqrt(|travel|)`` per control step, a random walk."""

    wheel_sigma_m_per_sqrt_m: float = quantity("m/sqrt(m)", ge=0)


@dataclass(frozen=True)
class GyroConfig:
    """The yaw-rate gyro of the camera's IMU (a D435i carries a Bosch BMI055).

    Each run draws a zero-rate offset within ``bias_rad_s`` and a scale error within
    ``scale_error``; the offset then wanders as a random walk. The robot does not know them: it
    estimates the offset while it stands still (``control/odometry_fusion.py``).
    """

    noise_rad_s_per_sqrt_hz: float = quantity("rad/s/sqrt(Hz)", ge=0)
    bias_rad_s: float = quantity("rad/s", ge=0)
    bias_walk_rad_s_per_sqrt_s: float = quantity("rad/s/sqrt(s)", ge=0)
    scale_error: float = quantity("1", ge=0, le=0.1)


@dataclass(frozen=True)
class CameraMount:
    """Pose of camera_link in base_link (x forward, z up); pitch positive looks down."""

    x_m: float = quantity("m")
    y_m: float = quantity("m")
    z_m: float = quantity("m", gt=0)
    pitch_rad: float = quantity("rad", ge=-0.8, le=0.8)


@dataclass(frozen=True)
class ManipulatorConfig:
    """Lift + reach + gripper at the robot's front.

    The lift moves a carriage vertically on the front face; the reach slides an arm forward
    from the carriage; the gripper closes two fingers at the arm's tip. At reach 0 the fingers lie
    in a slot of the front face, tips flush with it. The grasp point is the centre between the
    fingertips: ``(front + reach, 0, lift)`` in base_link.
    """

    lift_range_m: tuple[float, float] = quantity("m", ge=0)  # carriage height, min and max
    reach_range_m: tuple[float, float] = quantity("m", ge=0)  # arm extension, min and max
    gripper_open_m: float = quantity("m", gt=0)  # finger gap when open
    finger_length_m: float = quantity("m", gt=0)
    lift_speed_m_s: float = quantity("m/s", gt=0)
    reach_speed_m_s: float = quantity("m/s", gt=0)
    gripper_speed_m_s: float = quantity("m/s", gt=0)
    accel_max_m_s2: float = quantity("m/s^2", gt=0)
    jerk_max_m_s3: float = quantity("m/s^3", gt=0)
    grasp_tolerance_m: float = quantity("m", gt=0)  # grasp point to grasp feature, to hold
    # the throat sensor's light beam crosses the jaws this far inside the fingertips: when it
    # breaks on a bar's near side, the tips are already that far past it
    jaw_beam_inset_m: float = quantity("m", ge=0)

    def __post_init__(self) -> None:
        for key in ("lift_range_m", "reach_range_m"):
            lo, hi = getattr(self, key)
            if not lo < hi:
                raise ConfigError("range must be [min, max] with min < max", key=key, value=[lo, hi])


@dataclass(frozen=True)
class RobotConfig:
    """The differential-drive collection robot (``config/robot.yaml``)."""

    base: BaseConfig
    wheels: WheelConfig
    casters: CasterConfig
    limits: DriveLimits
    odometry: OdometryConfig
    gyro: GyroConfig
    camera_mount: CameraMount
    manipulator: ManipulatorConfig


@dataclass(frozen=True)
class DepthNoiseConfig:
    """Depth sensor model, D435-like.

    Noise standard deviation is ``sigma_base_m + sigma_quadratic_per_m * z**2`` (stereo depth
    error grows with the square of range); pixels on depth edges are dropped with probability
    ``edge_dropout_prob``; invalid pixels are NaN.
    """

    min_range_m: float = quantity("m", gt=0)
    max_range_m: float = quantity("m", gt=0)
    sigma_base_m: float = quantity("m", ge=0)
    sigma_quadratic_per_m: float = quantity("1/m", ge=0)
    edge_threshold_m: float = quantity("m", gt=0)  # depth step between neighbours that is an edge
    edge_dropout_prob: float = quantity("1", ge=0, le=1)
    random_dropout_prob: float = quantity("1", ge=0, le=1)

    def __post_init__(self) -> None:
        if not self.min_range_m < self.max_range_m:
            raise ConfigError("must be greater than min_range_m", key="max_range_m", value=self.max_range_m)


@dataclass(frozen=True)
class CameraConfig:
    """RGB-D camera intrinsics and sensor model (``config/camera.yaml``)."""

    width_px: int = quantity("px", gt=0, le=4096)
    height_px: int = quantity("px", gt=0, le=4096)
    fx_px: float = quantity("px", gt=0)
    fy_px: float = quantity("px", gt=0)
    cx_px: float = quantity("px", gt=0)
    cy_px: float = quantity("px", gt=0)
    near_m: float = quantity("m", gt=0)  # render clipping planes
    far_m: float = quantity("m", gt=0)
    rate_hz: float = quantity("Hz", gt=0, le=60)
    renderer: Literal["auto", "egl", "tiny"]
    depth: DepthNoiseConfig

    def __post_init__(self) -> None:
        if not 0 < self.cx_px < self.width_px:
            raise ConfigError("principal point outside the image", key="cx_px", value=self.cx_px)
        if not 0 < self.cy_px < self.height_px:
            raise ConfigError("principal point outside the image", key="cy_px", value=self.cy_px)
        if not self.near_m < self.far_m:
            raise ConfigError("must be greater than near_m", key="far_m", value=self.far_m)


@dataclass(frozen=True)
class KeypointPrior:
    """One keypoint: its offset ``p_i = (X_i, Y_i, H_i)`` from the trolley origin."""

    name: str
    offset_m: tuple[float, float, float] = quantity("m")


@dataclass(frozen=True)
class TrolleyVariant:
    """A colour/material variant; colours are RGBA in [0, 1]."""

    name: str
    frame_rgba: tuple[float, float, float, float] = quantity("1", ge=0, le=1)
    panel_rgba: tuple[float, float, float, float] = quantity("1", ge=0, le=1)
    basket_rgba: tuple[float, float, float, float] = quantity("1", ge=0, le=1)
    specular: float = quantity("1", ge=0, le=1)  # 0 matt plastic, 1 polished steel


@dataclass(frozen=True)
class TrolleyConfig:
    """Luggage trolley geometry, keypoint prior and variants (``config/trolley.yaml``).

    Trolley frame: origin at the centre of the footprint on the floor, x toward the front
    (basket nose), y left, z up; the rear (push handle) is at x = -length_m / 2.
    """

    length_m: float = quantity("m", gt=0)
    width_m: float = quantity("m", gt=0)
    height_m: float = quantity("m", gt=0)
    mass_kg: float = quantity("kg", gt=0)
    tube_radius_m: float = quantity("m", gt=0)  # frame tubes, handle, grasp bar
    rear_frame_x_m: float = quantity("m")  # x of the uprights, handle and grasp bar
    handle_height_m: float = quantity("m", gt=0)  # handle axis
    handle_half_width_m: float = quantity("m", gt=0)  # keypoints sit at the handle's ends
    deck_height_m: float = quantity("m", gt=0)  # top of the luggage deck
    panel_x_m: float = quantity("m")  # rear panel plane
    panel_z_range_m: tuple[float, float] = quantity("m", ge=0)
    panel_half_width_m: float = quantity("m", gt=0)
    panel_thickness_m: float = quantity("m", gt=0)  # the board; its rear face is what depth sees
    basket_x_range_m: tuple[float, float] = quantity("m")
    basket_z_range_m: tuple[float, float] = quantity("m", ge=0)
    caster_x_m: float = quantity("m", gt=0)  # swivel axes at (+-x, +-y)
    caster_y_m: float = quantity("m", gt=0)
    wheel_radius_m: float = quantity("m", gt=0)
    wheel_width_m: float = quantity("m", gt=0)
    caster_trail_m: float = quantity("m", ge=0)  # wheel hub behind the swivel axis
    caster_friction_nm: float = quantity("N m", ge=0)  # rolling/swivel resistance
    grasp_feature_m: tuple[float, float, float] = quantity("m")  # centre of the grasp bar
    keypoints: tuple[KeypointPrior, ...]
    luggage_mass_kg: float = quantity("kg", ge=0)  # carried when occupied
    variants: tuple[TrolleyVariant, ...]

    def __post_init__(self) -> None:
        names = tuple(k.name for k in self.keypoints)
        if names != KEYPOINT_NAMES:
            raise ConfigError(f"keypoints must be, in order, {list(KEYPOINT_NAMES)}", key="keypoints", value=list(names))
        if not self.variants:
            raise ConfigError("at least one variant is needed", key="variants", value=[])
        if len({v.name for v in self.variants}) != len(self.variants):
            raise ConfigError("variant names must be unique", key="variants", value=[v.name for v in self.variants])
        # The keypoint prior must describe the body the twin builds from the same file.
        expected = self.model_keypoints()
        for i, (kp, want) in enumerate(zip(self.keypoints, expected, strict=True)):
            if max(abs(a - b) for a, b in zip(kp.offset_m, want, strict=True)) > 1e-3:
                raise ConfigError(
                    f"does not match the trolley model, which puts it at {list(want)}",
                    key=f"keypoints[{i}].offset_m",
                    value=list(kp.offset_m),
                )

    def panel_rear_face_x_m(self) -> float:
        """x of the rear panel's outer (rear-facing) surface in the trolley frame."""
        return self.panel_x_m - self.panel_thickness_m / 2

    def model_keypoints(self) -> tuple[tuple[float, float, float], ...]:
        """Keypoint offsets implied by the geometry: handle ends and caster axes at hub height."""
        x_r, hw, hz = self.rear_frame_x_m, self.handle_half_width_m, self.handle_height_m
        cx, cy, r = self.caster_x_m, self.caster_y_m, self.wheel_radius_m
        return (
            (x_r, hw, hz),
            (x_r, -hw, hz),
            (-cx, cy, r),
            (-cx, -cy, r),
            (cx, cy, r),
            (cx, -cy, r),
        )

    def variant(self, name: str) -> TrolleyVariant:
        for v in self.variants:
            if v.name == name:
                return v
        raise KeyError(f"unknown trolley variant {name!r}; known: {[v.name for v in self.variants]}")


@dataclass(frozen=True)
class Pose2Config:
    """A planar pose in the scene (map frame) as people write it."""

    xy_m: tuple[float, float] = quantity("m")
    yaw_deg: float = quantity("deg", ge=-360, le=360)

    @property
    def yaw(self) -> float:
        """Yaw in rad."""
        return math.radians(self.yaw_deg)


@dataclass(frozen=True)
class HallConfig:
    """The hall: a floor of ``size_m`` centred on the map origin, walls around it."""

    size_m: tuple[float, float] = quantity("m", gt=1)
    wall_height_m: float = quantity("m", gt=0)
    wall_thickness_m: float = quantity("m", gt=0)
    floor_rgba: tuple[float, float, float, float] = quantity("1", ge=0, le=1)
    wall_rgba: tuple[float, float, float, float] = quantity("1", ge=0, le=1)
    floor_tile_m: float = quantity("m", gt=0)  # tile size of the floor texture


@dataclass(frozen=True)
class PillarConfig:
    xy_m: tuple[float, float] = quantity("m")
    radius_m: float = quantity("m", gt=0)


@dataclass(frozen=True)
class BenchConfig:
    pose: Pose2Config
    size_m: tuple[float, float] = quantity("m", gt=0)  # length along its x, depth along its y


@dataclass(frozen=True)
class CorralConfig:
    """Where trolleys are returned: rails on three sides, open toward corral -x.

    Corral frame: origin at the centre of the opening, x into the corral.
    """

    pose: Pose2Config
    depth_m: float = quantity("m", gt=0)  # along corral x
    width_m: float = quantity("m", gt=0)  # along corral y
    rail_height_m: float = quantity("m", gt=0)


@dataclass(frozen=True)
class TrolleyPlacement:
    pose: Pose2Config
    state: Literal["idle", "occupied"]
    variant: str


@dataclass(frozen=True)
class PersonConfig:
    """A person standing (one waypoint or speed 0) or walking a closed loop of waypoints."""

    waypoints_m: tuple[tuple[float, float], ...] = quantity("m")
    speed_m_s: float = quantity("m/s", ge=0, le=3)
    height_m: float = quantity("m", ge=1.0, le=2.2)
    shirt_rgba: tuple[float, float, float, float] = quantity("1", ge=0, le=1)

    def __post_init__(self) -> None:
        if not self.waypoints_m:
            raise ConfigError("at least one waypoint is needed", key="waypoints_m", value=[])


@dataclass(frozen=True)
class SceneConfig:
    """A hall with its furniture, trolleys, people and the robot's start (``config/scenes/``)."""

    name: str
    hall: HallConfig
    pillars: tuple[PillarConfig, ...]
    benches: tuple[BenchConfig, ...]
    corral: CorralConfig
    trolleys: tuple[TrolleyPlacement, ...]
    people: tuple[PersonConfig, ...]
    robot_start: Pose2Config
    demo_route_m: tuple[tuple[float, float], ...] = quantity("m", default=())  # for `trolleybot demo`

    def __post_init__(self) -> None:
        hx, hy = self.hall.size_m[0] / 2, self.hall.size_m[1] / 2
        points = [("robot_start.xy_m", self.robot_start.xy_m)]
        points += [(f"trolleys[{i}].pose.xy_m", t.pose.xy_m) for i, t in enumerate(self.trolleys)]
        points += [(f"demo_route_m[{i}]", p) for i, p in enumerate(self.demo_route_m)]
        for key, (x, y) in points:
            if not (-hx < x < hx and -hy < y < hy):
                raise ConfigError(f"outside the hall of size {list(self.hall.size_m)}", key=key, value=[x, y])


@dataclass(frozen=True)
class TimingConfig:
    physics_rate_hz: float = quantity("Hz", ge=60, le=2000)
    control_rate_hz: float = quantity("Hz", gt=0, le=200)

    def __post_init__(self) -> None:
        ratio = self.physics_rate_hz / self.control_rate_hz
        if abs(ratio - round(ratio)) > 1e-9:
            raise ConfigError(
                "physics rate must be a whole multiple of control_rate_hz", key="physics_rate_hz", value=self.physics_rate_hz
            )


STATE_SPACES = ("se2", "reeds_shepp", "dubins")


@dataclass(frozen=True)
class PlanningConfig:
    """Planning (``config/planning.yaml``)."""

    staging_distance_m: float = quantity("m", gt=0)  # robot front to trolley rear at the staging pose
    dock_gap_m: float = quantity("m", ge=0)  # robot front to trolley rear when docked
    clearance_margin_m: float = quantity("m", ge=0)
    state_spaces: tuple[str, ...]  # each of se2 | reeds_shepp | dubins, planned in turn; the cheapest path is kept
    turning_radius_m: float = quantity("m", gt=0)
    planner: str  # rrt_connect | bit_star | prm_star
    time_limit_s: float = quantity("s", gt=0)
    simplify_time_s: float = quantity("s", ge=0)
    solutions_per_space: int = quantity("1", ge=1)  # paths planned in each state space (sampling planners find another each time)
    turn_cost_m_per_rad: float = quantity("m/rad", ge=0)  # a path's cost: its length plus this per radian turned
    waypoint_spacing_m: float = quantity("m", gt=0)
    corral_slot_gap_m: float = quantity("m", ge=0)
    start_escape_m: float = quantity("m", ge=0)  # a start inside the margin is left along a straight line this long at most
    max_reverse_m: float | None = quantity("m", default=None, ge=0)  # longer reverse stretches are driven forward, turned in place at their ends (None: as planned)

    def __post_init__(self) -> None:
        if not self.state_spaces or any(sp not in STATE_SPACES for sp in self.state_spaces):
            raise ConfigError(f"must list one or more of {', '.join(STATE_SPACES)}", key="state_spaces", value=list(self.state_spaces))
        if self.planner not in ("rrt_connect", "bit_star", "prm_star"):
            raise ConfigError("must be 'rrt_connect', 'bit_star' or 'prm_star'", key="planner", value=self.planner)


def load_planning(path: str | Path | None = None) -> PlanningConfig:
    """``config/planning.yaml`` (or ``path``)."""
    return load(PlanningConfig, path or config_path("planning.yaml"))


@dataclass(frozen=True)
class MissionConfig:
    """Mission-wide settings (``config/mission.yaml``)."""

    timing: TimingConfig
    default_scene: str


def load_robot(path: str | Path | None = None) -> RobotConfig:
    return load(RobotConfig, path or config_path("robot.yaml"))


def load_camera(path: str | Path | None = None) -> CameraConfig:
    return load(CameraConfig, path or config_path("camera.yaml"))


def load_trolley(path: str | Path | None = None) -> TrolleyConfig:
    return load(TrolleyConfig, path or config_path("trolley.yaml"))


def load_mission(path: str | Path | None = None) -> MissionConfig:
    return load(MissionConfig, path or config_path("mission.yaml"))


def load_scene(name_or_path: str | Path) -> SceneConfig:
    """Load a scene by name (``"default"`` -> the packaged ``scenes/default.yaml``) or path,
    checked to be one that can exist (``scene_layout.check_layout``)."""
    from trolleybot.scene_layout import check_layout  # noqa: PLC0415 - it reads the robot and trolley sizes from here

    p = Path(name_or_path)
    path = p if isinstance(name_or_path, Path) or p.suffix in (".yaml", ".yml") or len(p.parts) > 1 else config_path(f"scenes/{name_or_path}.yaml")
    scene = load(SceneConfig, path)
    try:
        check_layout(scene)  # a scene that cannot exist (scenes built in code, e.g. dataset staging, are the builder's)
    except ConfigError as e:
        raise e.in_file(path) from None
    return scene


def scene_names() -> list[str]:
    """Names of the scenes shipped in ``config/scenes``."""
    folder = config_path("scenes")
    return sorted(f.stem for f in folder.glob("*.yaml"))
