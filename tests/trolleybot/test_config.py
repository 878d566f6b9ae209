"""The shipped YAML loads, and every kind of bad config is rejected with a precise message.

A bad config is a modified copy of a shipped file written to ``tmp_path``; each rejection must be
a ``ValueError`` whose message names the file, the dotted key and the offending value.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
import yaml

from trolleybot.behaviour.executive import ExecutiveConfig, load_executive
from trolleybot.config import ConfigError, config_path, from_mapping, load
from trolleybot.control.mpc import ControlConfig, load_control
from trolleybot.planning.odometry import OdometryFusionConfig
from trolleybot.settings import (
    KEYPOINT_NAMES,
    CameraConfig,
    CasterConfig,
    MissionConfig,
    RobotConfig,
    SceneConfig,
    TrolleyConfig,
    load_camera,
    load_mission,
    load_robot,
    load_scene,
    load_trolley,
    scene_names,
)
from trolleybot.sim.twin.realism import RealismConfig

CLASSES = {
    "robot.yaml": RobotConfig,
    "camera.yaml": CameraConfig,
    "trolley.yaml": TrolleyConfig,
    "mission.yaml": MissionConfig,
    "scenes/default.yaml": SceneConfig,
    "executive.yaml": ExecutiveConfig,
    "control.yaml": ControlConfig,
    "realism.yaml": RealismConfig,
    "odometry.yaml": OdometryFusionConfig,
}

Mutation = Callable[[dict], Any]


def write_modified(tmp_path: Path, name: str, mutate: Mutation) -> Path:
    """Write a copy of shipped file ``name`` to ``tmp_path`` after ``mutate`` edits its dict."""
    data = yaml.safe_load(config_path(name).read_text())
    mutate(data)
    path = tmp_path / Path(name).name
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def load_bad(path: Path, cls: type) -> ConfigError:
    """Load ``path`` into ``cls``, which must fail; return the error."""
    with pytest.raises(ValueError) as info:
        load(cls, path)
    assert isinstance(info.value, ConfigError)
    return info.value


def assert_names(err: ConfigError, path: Path, key: str, value: Any) -> None:
    """The message names the file, the dotted key and the value as the loader received it."""
    msg = str(err)
    assert str(path) in msg
    assert f"key '{key}'" in msg
    assert f"(got {value!r})" in msg
    assert (err.file, err.key) == (str(path), key)


def setitem(keys: tuple, value: Any) -> Mutation:
    """A mutation setting ``data[k0][k1]...[kn] = value`` (list indices allowed)."""

    def mutate(data: dict) -> None:
        for k in keys[:-1]:
            data = data[k]
        data[keys[-1]] = value

    return mutate


def delitem(keys: tuple) -> Mutation:
    def mutate(data: dict) -> None:
        for k in keys[:-1]:
            data = data[k]
        del data[keys[-1]]

    return mutate


def test_config_error_is_a_value_error():
    assert issubclass(ConfigError, ValueError)
    err = ConfigError("out of range", key="wheels.radius_m", value=-1.0, file="robot.yaml")
    assert str(err) == "robot.yaml: key 'wheels.radius_m': out of range (got -1.0)"


@pytest.mark.parametrize(
    "loader, cls",
    [(load_robot, RobotConfig), (load_camera, CameraConfig), (load_trolley, TrolleyConfig), (load_mission, MissionConfig), (load_executive, ExecutiveConfig)],
    ids=["robot", "camera", "trolley", "mission", "executive"],
)
def test_shipped_config_loads(loader, cls):
    cfg = loader()
    assert type(cfg) is cls
    assert loader() == cfg


def test_scene_names_lists_shipped_scenes():
    names = scene_names()
    assert "default" in names
    assert names == sorted(p.stem for p in config_path("scenes").glob("*.yaml"))


@pytest.mark.parametrize("name", scene_names())
def test_every_shipped_scene_loads(name):
    scene = load_scene(name)
    assert isinstance(scene, SceneConfig)
    assert scene.name == name
    assert load_scene(config_path(f"scenes/{name}.yaml")) == scene


def test_camera_values():
    cam = load_camera()
    assert (cam.width_px, cam.height_px) == (640, 480)
    assert isinstance(cam.width_px, int)
    assert cam.fx_px == cam.fy_px == 615.0
    assert (cam.cx_px, cam.cy_px) == (320.0, 240.0)
    assert cam.renderer == "auto"
    assert cam.depth.edge_dropout_prob == 0.6
    assert cam.depth.max_range_m == 10.0


def test_robot_values():
    robot = load_robot()
    assert robot.camera_mount.z_m == 0.57
    assert robot.camera_mount.pitch_rad == 0.0
    assert robot.wheels.radius_m == 0.08
    assert robot.wheels.track_m == 0.34
    assert robot.manipulator.lift_range_m == (0.15, 0.60)


def test_trolley_values():
    trolley = load_trolley()
    assert trolley.length_m == 0.79
    assert (trolley.width_m, trolley.height_m) == (0.52, 1.01)
    assert len(trolley.keypoints) == 6
    assert tuple(k.name for k in trolley.keypoints) == KEYPOINT_NAMES
    assert trolley.keypoints[0].offset_m == (-0.375, 0.245, 0.995)
    for kp, want in zip(trolley.keypoints, trolley.model_keypoints(), strict=True):
        assert kp.offset_m == pytest.approx(want, abs=1e-9)
    assert trolley.variant("steel_blue").specular == 0.8
    with pytest.raises(KeyError, match="no_such_variant"):
        trolley.variant("no_such_variant")


def test_mission_values():
    mission = load_mission()
    assert mission.timing.physics_rate_hz == 240.0
    assert mission.timing.control_rate_hz == 20.0
    assert mission.default_scene in scene_names()


def test_executive_values():
    ex = load_executive()
    assert ex.approach_limits.v_max_m_s == 0.5 and ex.transport_limits.omega_max_rad_s == 0.35
    assert ex.staging_fallbacks_m == (0.65, 0.5, 1.0, 1.2)
    assert ex.world.memory.memory_s == 45.0 and ex.world.tracker.yaw_ambiguous_methods == ("umcp", "epnp")
    assert ex.machine.timeouts_s["refine"] == 35.0 and ex.machine.timeouts_s["search"] == 45.0


def test_default_scene_values():
    scene = load_scene("default")
    assert scene.hall.size_m == (20.0, 14.0)
    assert len(scene.pillars) == 4
    assert [t.variant for t in scene.trolleys] == ["steel_blue", "steel_yellow", "black_red"]
    assert scene.trolleys[1].state == "occupied"
    assert scene.trolleys[0].pose.yaw == pytest.approx(math.radians(160.0))
    assert scene.robot_start.xy_m == (-7.5, 0.0)
    assert scene.people[2].waypoints_m == ((6.0, 5.0), (6.0, 0.5), (8.5, 0.5))
    assert scene.demo_route_m[-1] == (0.0, 0.0)


def test_configs_are_frozen():
    robot = load_robot()
    with pytest.raises(dataclasses.FrozenInstanceError):
        robot.wheels.radius_m = 1.0  # type: ignore[misc]


@pytest.mark.parametrize(
    "name, mutate, key, value",
    [
        ("robot.yaml", setitem(("colour",), "red"), "colour", "red"),
        ("robot.yaml", setitem(("wheels", "radius_mm"), 80), "wheels.radius_mm", 80),
        ("scenes/default.yaml", setitem(("trolleys", 1, "colour"), "blue"), "trolleys[1].colour", "blue"),
        ("executive.yaml", setitem(("world", "memory", "memory_seconds"), 4), "world.memory.memory_seconds", 4),
    ],
    ids=["top-level", "nested", "in-list", "executive-nested"],
)
def test_unknown_key(tmp_path, name, mutate, key, value):
    path = write_modified(tmp_path, name, mutate)
    err = load_bad(path, CLASSES[name])
    assert_names(err, path, key, value)
    assert "unknown key" in str(err)


@pytest.mark.parametrize(
    "name, mutate, key, value, reason",
    [
        ("camera.yaml", setitem(("fx_px",), "615"), "fx_px", "615", "expected a number"),
        ("robot.yaml", setitem(("manipulator", "lift_range_m"), 0.5), "manipulator.lift_range_m", 0.5, "expected a list"),
        ("robot.yaml", setitem(("wheels", "radius_m"), True), "wheels.radius_m", True, "expected a number"),
        ("camera.yaml", setitem(("width_px",), 640.5), "width_px", 640.5, "expected an integer"),
        ("camera.yaml", setitem(("depth",), 3), "depth", 3, "expected a mapping"),
        ("scenes/default.yaml", setitem(("name",), 7), "name", 7, "expected a string"),
        ("trolley.yaml", setitem(("keypoints", 0, "offset_m"), [1.0, 2.0]), "keypoints[0].offset_m", [1.0, 2.0], "3 items"),
        ("camera.yaml", setitem(("renderer",), "vulkan"), "renderer", "vulkan", "must be one of"),
        ("executive.yaml", setitem(("machine", "timeouts_s"), 30), "machine.timeouts_s", 30, "expected a mapping"),
        ("executive.yaml", setitem(("machine", "timeouts_s", "dock"), "long"), "machine.timeouts_s.dock", "long", "expected a number"),
    ],
    ids=["str-for-number", "number-for-list", "bool-for-number", "float-for-int", "number-for-mapping",
         "number-for-str", "short-list", "not-a-choice", "number-for-dict", "str-in-dict"],
)
def test_wrong_type(tmp_path, name, mutate, key, value, reason):
    path = write_modified(tmp_path, name, mutate)
    err = load_bad(path, CLASSES[name])
    assert_names(err, path, key, value)
    assert reason in str(err)


@pytest.mark.parametrize(
    "name, mutate, key, value",
    [
        ("robot.yaml", setitem(("wheels", "radius_m"), -0.08), "wheels.radius_m", -0.08),
        ("camera.yaml", setitem(("depth", "edge_dropout_prob"), 1.5), "depth.edge_dropout_prob", 1.5),
        ("camera.yaml", setitem(("width_px",), 0), "width_px", 0),
        ("scenes/default.yaml", setitem(("hall", "floor_rgba", 0), 1.2), "hall.floor_rgba[0]", 1.2),
        ("executive.yaml", setitem(("approach_limits", "v_max_m_s"), -0.5), "approach_limits.v_max_m_s", -0.5),
    ],
    ids=["negative-radius", "probability-above-1", "zero-width", "list-element", "negative-speed-limit"],
)
def test_out_of_range(tmp_path, name, mutate, key, value):
    path = write_modified(tmp_path, name, mutate)
    err = load_bad(path, CLASSES[name])
    assert_names(err, path, key, value)
    assert "out of range" in str(err)


@pytest.mark.parametrize("text", [".nan", ".inf", "-.inf"])
def test_non_finite_number(tmp_path, text):
    path = tmp_path / "camera.yaml"
    original = config_path("camera.yaml").read_text()
    path.write_text(original.replace("fx_px: 615.0", f"fx_px: {text}"))
    assert f"fx_px: {text}" in path.read_text()
    err = load_bad(path, CameraConfig)
    assert_names(err, path, "fx_px", float(text.replace(".", "")))
    assert "not a finite number" in str(err)


@pytest.mark.parametrize(
    "name, keys, key",
    [
        ("mission.yaml", ("default_scene",), "default_scene"),
        ("robot.yaml", ("wheels", "track_m"), "wheels.track_m"),
        ("camera.yaml", ("depth",), "depth"),
        ("trolley.yaml", ("keypoints", 2, "offset_m"), "keypoints[2].offset_m"),
        ("executive.yaml", ("dock_tolerance_m",), "dock_tolerance_m"),
    ],
    ids=["top-level", "nested", "whole-section", "in-list", "executive"],
)
def test_missing_key(tmp_path, name, keys, key):
    path = write_modified(tmp_path, name, delitem(keys))
    err = load_bad(path, CLASSES[name])
    assert_names(err, path, key, None)
    assert "missing key" in str(err)


def test_optional_key_may_be_missing(tmp_path):
    path = write_modified(tmp_path, "scenes/default.yaml", delitem(("demo_route_m",)))
    assert load_scene(path).demo_route_m == ()


def test_missing_file(tmp_path):
    path = tmp_path / "no_such_robot.yaml"
    with pytest.raises(ValueError) as info:
        load_robot(path)
    assert str(path) in str(info.value)
    assert "file not found" in str(info.value)


def test_missing_scene_name():
    with pytest.raises(ValueError) as info:
        load_scene("no_such_scene")
    assert str(config_path("scenes/no_such_scene.yaml")) in str(info.value)
    assert "file not found" in str(info.value)


@pytest.mark.parametrize("text", ["a: [1, 2", "base: {length_m: 0.45\n", "wheels:\n  radius_m: 0.08\n bad: 1\n"])
def test_malformed_yaml(tmp_path, text):
    path = tmp_path / "robot.yaml"
    path.write_text(text)
    with pytest.raises(ValueError) as info:
        load_robot(path)
    msg = str(info.value)
    assert msg.startswith(f"{path}: ")
    assert "not valid YAML" in msg
    assert "\n" not in msg


@pytest.mark.parametrize("text, value", [("", None), ("- 1\n- 2\n", [1, 2]), ("just words\n", "just words")])
def test_document_not_a_mapping(tmp_path, text, value):
    path = tmp_path / "robot.yaml"
    path.write_text(text)
    with pytest.raises(ValueError) as info:
        load_robot(path)
    msg = str(info.value)
    assert str(path) in msg
    assert "expected a mapping" in msg
    assert f"(got {value!r})" in msg


def _swap_first_keypoints(data: dict) -> None:
    kps = data["keypoints"]
    kps[0], kps[1] = kps[1], kps[0]


def _duplicate_variant(data: dict) -> None:
    data["variants"][1]["name"] = data["variants"][0]["name"]


@pytest.mark.parametrize(
    "name, mutate, key, value, reason",
    [
        (
            "trolley.yaml",
            setitem(("keypoints", 0, "offset_m"), [-0.375, 0.30, 0.995]),
            "keypoints[0].offset_m",
            [-0.375, 0.30, 0.995],
            "does not match the trolley model",
        ),
        (
            "trolley.yaml",
            _swap_first_keypoints,
            "keypoints",
            ["handle_right", "handle_left", *KEYPOINT_NAMES[2:]],
            "keypoints must be, in order",
        ),
        (
            "trolley.yaml",
            _duplicate_variant,
            "variants",
            ["steel_blue", "steel_blue", "black_red", "grey_white", "green_plastic"],
            "variant names must be unique",
        ),
        ("camera.yaml", setitem(("cx_px",), 700.0), "cx_px", 700.0, "principal point outside the image"),
        ("camera.yaml", setitem(("cy_px",), 480.0), "cy_px", 480.0, "principal point outside the image"),
        ("camera.yaml", setitem(("far_m",), 0.05), "far_m", 0.05, "greater than near_m"),
        ("camera.yaml", setitem(("depth", "max_range_m"), 0.3), "depth.max_range_m", 0.3, "greater than min_range_m"),
        (
            "scenes/default.yaml",
            setitem(("trolleys", 0, "pose", "xy_m"), [12.0, 0.0]),
            "trolleys[0].pose.xy_m",
            [12.0, 0.0],
            "outside the hall",
        ),
        ("scenes/default.yaml", setitem(("demo_route_m", 1), [0.0, -7.0]), "demo_route_m[1]", [0.0, -7.0], "outside the hall"),
        ("scenes/default.yaml", setitem(("people", 0, "waypoints_m"), []), "people[0].waypoints_m", [], "at least one waypoint"),
        (
            "robot.yaml",
            setitem(("manipulator", "lift_range_m"), [0.6, 0.15]),
            "manipulator.lift_range_m",
            [0.6, 0.15],
            "min < max",
        ),
        (
            "robot.yaml",
            setitem(("manipulator", "reach_range_m"), [0.3, 0.3]),
            "manipulator.reach_range_m",
            [0.3, 0.3],
            "min < max",
        ),
        ("mission.yaml", setitem(("timing", "physics_rate_hz"), 250.0), "timing.physics_rate_hz", 250.0, "whole multiple"),
        ("executive.yaml", setitem(("machine", "timeouts_s", "docking"), 40.0), "machine.timeouts_s.docking", "docking", "not a state with a timeout"),
        ("executive.yaml", setitem(("machine", "timeouts_s", "dock"), 0.0), "machine.timeouts_s.dock", 0.0, "must be > 0 s"),
        ("executive.yaml", setitem(("world", "trolley_inflate_m"), [0.5, 0.2]), "world.trolley_inflate_m", [0.5, 0.2], "must not exceed"),
    ],
    ids=[
        "keypoint-off-model",
        "keypoint-order",
        "duplicate-variant",
        "cx-outside-image",
        "cy-on-image-edge",
        "far-before-near",
        "depth-range-inverted",
        "trolley-outside-hall",
        "route-outside-hall",
        "person-without-waypoints",
        "lift-range-inverted",
        "reach-range-empty",
        "physics-not-multiple-of-control",
        "timeout-for-no-state",
        "zero-timeout",
        "inflation-bounds-inverted",
    ],
)
def test_cross_field_check(tmp_path, name, mutate, key, value, reason):
    path = write_modified(tmp_path, name, mutate)
    err = load_bad(path, CLASSES[name])
    assert_names(err, path, key, value)
    assert reason in str(err)


def test_a_leg_faster_than_the_mpc_allows_is_refused_at_load(tmp_path):
    path = write_modified(tmp_path, "executive.yaml", setitem(("transport_limits", "v_max_m_s"), 0.7))
    with pytest.raises(ConfigError) as info:
        load_executive(path)
    assert_names(info.value, path, "transport_limits.v_max_m_s", 0.7)
    assert "MPC's bound of 0.6" in str(info.value)


def test_mpc_bounds_beyond_the_drive_limits_are_refused_at_load(tmp_path):
    path = write_modified(tmp_path, "control.yaml", setitem(("mpc", "omega_max_rad_s"), 2.0))
    with pytest.raises(ConfigError) as info:
        load_control(path)
    assert_names(info.value, path, "mpc.omega_max_rad_s", 2.0)
    assert "drive limit of 1.5" in str(info.value)
    assert load_control().mpc.v_max_m_s <= load_robot().limits.v_max_m_s


def test_every_shipped_config_file_has_its_dataclass_here():
    shipped = sorted(p.name for p in Path(config_path("robot.yaml")).parent.glob("*.yaml"))
    others = {"planning.yaml", "trolley_families.yaml"}  # loaded and checked by tests of their own areas
    assert sorted(set(shipped) - others) == sorted(k for k in CLASSES if "/" not in k)


@pytest.mark.parametrize("name", ["realism.yaml", "control.yaml"])
def test_the_new_files_load_and_refuse_a_bad_value(tmp_path, name):
    load(CLASSES[name], config_path(name))
    key = ("d435i", "stereo", "baseline_m") if name == "realism.yaml" else ("mpc", "dt_s")
    path = write_modified(tmp_path, name, setitem(key, -1.0))
    err = load_bad(path, CLASSES[name])
    assert_names(err, path, ".".join(key), -1.0)


def test_a_key_written_twice_is_refused(tmp_path):
    path = tmp_path / "robot.yaml"
    path.write_text(config_path("robot.yaml").read_text() + "\nlimits: {v_max_m_s: 9.0}\n")
    with pytest.raises(ConfigError, match="key 'limits' appears twice"):
        load_robot(path)


def test_from_mapping_names_the_mapping():
    with pytest.raises(ValueError) as info:
        from_mapping(CasterConfig, {"radius_m": 0.03})
    assert str(info.value) == "<mapping>: key 'offset_x_m': missing key (got None)"


def test_robot_start_outside_hall(tmp_path):
    path = write_modified(tmp_path, "scenes/default.yaml", setitem(("robot_start", "xy_m"), [50.0, 0.0]))
    err = load_bad(path, SceneConfig)
    assert_names(err, path, "robot_start.xy_m", [50.0, 0.0])


def test_scene_name_not_shadowed_by_working_directory(tmp_path, monkeypatch):
    (tmp_path / "default").mkdir()
    monkeypatch.chdir(tmp_path)
    assert load_scene("default").name == "default"


def test_integer_too_large_for_a_float(tmp_path):
    path = write_modified(tmp_path, "camera.yaml", setitem(("fx_px",), 10**400))
    err = load_bad(path, CameraConfig)
    assert_names(err, path, "fx_px", 10**400)


def test_file_not_utf8(tmp_path):
    path = tmp_path / "robot.yaml"
    path.write_bytes(b"base: \xff\xfe\n")
    with pytest.raises(ValueError) as info:
        load_robot(path)
    assert str(path) in str(info.value)
