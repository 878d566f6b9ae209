"""Scenes that cannot exist are refused when they load, naming the bodies (issue 21's cases)."""

from __future__ import annotations

import dataclasses

import pytest

from trolleybot.config import ConfigError, config_path
from trolleybot.scene_layout import check_layout
from trolleybot.settings import BenchConfig, PersonConfig, PillarConfig, Pose2Config, TrolleyPlacement, load_scene, scene_names
from trolleybot.sim.suites.scenarios import expand, load_suite, suite_names

BASE = load_scene("default")
PERSON = PersonConfig(((0.0, 0.0),), 0.0, 1.75, (0.2, 0.3, 0.6, 1.0))


def _t(x: float, y: float, yaw: float = 0.0) -> TrolleyPlacement:
    return TrolleyPlacement(Pose2Config((x, y), yaw), "idle", "steel_blue")


def _with(**changes):
    """The default scene with ``changes``, checked as a scene file is when it loads."""
    scene = dataclasses.replace(BASE, **changes)
    check_layout(scene)
    return scene


@pytest.mark.parametrize(
    ("changes", "message", "key"),
    [
        ({"trolleys": (_t(0.0, 0.0, 0.0),), "pillars": (PillarConfig((0.1, 0.0), 0.3),)}, "trolley 0 and pillar 0 (pillars[0]) overlap", "trolleys[0]"),
        ({"robot_start": Pose2Config((0.0, 0.0), 0.0), "pillars": (PillarConfig((0.1, 0.0), 0.3),), "trolleys": ()}, "the robot's start and pillar 0", "robot_start"),
        ({"robot_start": Pose2Config((0.0, 0.0), 0.0), "trolleys": (_t(0.3, 0.0, 0.0),)}, "the robot's start and trolley 0", "robot_start"),
        ({"robot_start": Pose2Config((0.0, 0.0), 0.0), "people": (PERSON,), "trolleys": ()}, "the robot's start and person 0", "robot_start"),
        ({"trolleys": (_t(2.0, 2.0, 0.0), _t(2.1, 2.0, 90.0))}, "trolley 0 and trolley 1", "trolleys[0]"),
        ({"people": (dataclasses.replace(PERSON, waypoints_m=((0.0, 3.0), (50.0, 0.0))),)}, "person 0's waypoint 1 is outside the hall", "people[0].waypoints_m"),
        ({"trolleys": (_t(9.8, 0.0, 0.0),)}, "trolley 0 is not wholly inside the hall", "trolleys[0]"),
        ({"benches": (BenchConfig(Pose2Config((0.0, 2.0), 0.0), (2.0, 0.5)),), "trolleys": (_t(0.5, 2.2, 0.0),)}, "trolley 0 and bench 0", "trolleys[0]"),
    ],
    ids=["trolley-in-pillar", "robot-in-pillar", "robot-on-trolley", "person-where-robot-starts", "two-trolleys-at-one-spot", "person-outside", "trolley-through-wall", "trolley-on-bench"],
)
def test_a_scene_that_cannot_exist_is_refused_naming_both_bodies(changes, message, key):
    with pytest.raises(ConfigError) as info:
        _with(**changes)
    assert message in str(info.value) and info.value.key == key


def test_an_unknown_trolley_variant_is_refused_at_load():
    with pytest.raises(ConfigError, match="no such trolley variant") as info:
        _with(trolleys=(TrolleyPlacement(Pose2Config((0.0, 2.0), 0.0), "idle", "gold_plated"),))
    assert info.value.key == "trolleys[0].variant"


def test_a_huge_hall_and_a_corral_outside_the_hall_are_refused():
    with pytest.raises(ConfigError, match="a hall side over 200 m"):
        _with(hall=dataclasses.replace(BASE.hall, size_m=(1e6, 1e6)))
    with pytest.raises(ConfigError, match="corral's .* rail is not wholly inside the hall"):
        _with(corral=dataclasses.replace(BASE.corral, pose=Pose2Config((30.0, 0.0), 0.0)))


def test_every_shipped_scene_and_suite_scenario_can_exist():
    for name in scene_names():
        load_scene(name)
    assert sum(len(expand(load_suite(n))) for n in suite_names()) > 100


def test_a_scene_file_that_cannot_exist_fails_to_load_naming_the_file(tmp_path):
    import yaml

    data = yaml.safe_load(config_path("scenes/default.yaml").read_text())
    data["trolleys"][0]["pose"]["xy_m"] = list(data["pillars"][0]["xy_m"])
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError) as info:
        load_scene(path)
    assert str(path) in str(info.value) and "trolley 0 and pillar 0" in str(info.value)


def test_the_maps_fixed_bodies_are_walls_pillars_benches_and_rails_and_nothing_that_moves():
    from trolleybot.scene_layout import fixed_bodies

    scene = load_scene("default")
    fixed = fixed_bodies(scene)
    keys = [b.key.split("[")[0] for b, _ in fixed]
    assert keys.count("hall") == 4 and keys.count("pillars") == len(scene.pillars) and keys.count("benches") == len(scene.benches) and keys.count("corral") == 3
    assert not {"trolleys", "people", "robot_start"} & set(keys)
    hx, hy = scene.hall.size_m[0] / 2, scene.hall.size_m[1] / 2
    walls = [b for b, _ in fixed if b.key == "hall"]
    # the walls enclose the floor from outside: their inner faces are the hall's edges
    assert sorted(round(abs(b.xy[0]) - b.half[0], 6) for b in walls if b.half[0] < b.half[1])[0] == pytest.approx(hx)
    assert sorted(round(abs(b.xy[1]) - b.half[1], 6) for b in walls if b.half[1] < b.half[0])[0] == pytest.approx(hy)
    heights = {b.key.split("[")[0]: h for b, h in fixed}
    assert heights["hall"] == scene.hall.wall_height_m and heights["corral"] == scene.corral.rail_height_m
