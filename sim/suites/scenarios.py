"""Scenario suites of docking accuracy (``config/scenarios/*.yaml``).

A suite is a hall and a list of scenarios: where the robot starts, which trolleys, people and
pillars stand where, and what goes wrong (:class:`~trolleybot.sim.missions.mission.Faults`). Every
scenario runs the mission's own loop, perception in the loop, from the first scan until the
grasp holds (``observe -> ... -> dock -> grasp``); the run's ``mission.json`` gives the final
docking error against the twin's ground truth, the time to dock and, on failure, the reason.

``paper_grid`` is written as a grid (the paper's real-experiment layout: directions from the
camera, distances, trolley yaws), expanded here; the others list their scenarios, each of which
may repeat over yaws of its first trolley and over seeds.
"""

from __future__ import annotations

import dataclasses
import math
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np

from trolleybot.camera_model import PinholeCamera
from trolleybot.config import ConfigError, config_path, load, quantity
from trolleybot.frames import Pose2
from trolleybot.scene_layout import check_layout
from trolleybot.settings import (
    BenchConfig,
    CorralConfig,
    HallConfig,
    PersonConfig,
    PillarConfig,
    Pose2Config,
    SceneConfig,
    TrolleyPlacement,
    load_camera,
    load_robot,
    load_trolley,
)
from trolleybot.sim.missions.faults import Faults


@dataclass(frozen=True)
class SuiteHall:
    """The hall every scenario of a suite stands in (its trolleys, people and start vary)."""

    hall: HallConfig
    corral: CorralConfig
    pillars: tuple[PillarConfig, ...] = ()
    benches: tuple[BenchConfig, ...] = ()


@dataclass(frozen=True)
class GridConfig:
    """The paper's grid: a trolley at each direction and distance from the camera, at each yaw.

    Directions are measured from the robot's heading at the start, counter-clockwise; trolley
    yaws are in the map frame. ``in_view_only`` keeps the placements whose trolley shows at
    least 4 of its 6 keypoints in the first image, as the paper's test points do.
    ``yaws_per_cell`` (unset: all) runs only that many of the yaws at each direction and
    distance, evenly spaced and shifted by one from cell to cell, so that a stratified part of
    the grid still has every direction, every distance and every yaw.
    """

    robot_start: Pose2Config
    directions_deg: tuple[float, ...] = quantity("deg", ge=-180, le=180)
    distances_m: tuple[float, ...] = quantity("m", gt=0)
    trolley_yaws_deg: tuple[float, ...] = quantity("deg", ge=-360, le=360)
    in_view_only: bool = True
    state: Literal["idle", "occupied"] = "idle"
    variants: tuple[str, ...] = ("steel_blue",)  # cycled over the grid's direction, distance and yaw indices
    yaws_per_cell: int | None = quantity("1", default=None, ge=1)

    def __post_init__(self) -> None:
        n = len(self.trolley_yaws_deg)
        if self.yaws_per_cell is not None and (self.yaws_per_cell > n or n % self.yaws_per_cell):
            raise ConfigError(f"must divide the number of trolley yaws ({n})", key="grid.yaws_per_cell", value=self.yaws_per_cell)

    def yaw_indices(self, cell: int) -> range:
        """Which of ``trolley_yaws_deg`` the ``cell``-th direction-distance cell runs."""
        n = len(self.trolley_yaws_deg)
        if self.yaws_per_cell is None:
            return range(n)
        step = n // self.yaws_per_cell
        return range(cell % step, n, step)


@dataclass(frozen=True)
class ScenarioConfig:
    """One scenario as written; the first trolley is the one the robot should dock to.

    ``target_yaws_deg`` repeats the scenario with the first trolley at each of these yaws (map
    frame); ``seeds`` repeats it ``seeds`` times (``<name>_s<k>``), each run with a seed of its own
    (:func:`scenario_seed`: sensor noise, camera mounting error, floor, people's timing).
    """

    name: str
    robot_start: Pose2Config
    trolleys: tuple[TrolleyPlacement, ...]
    people: tuple[PersonConfig, ...] = ()
    pillars: tuple[PillarConfig, ...] = ()
    faults: Faults = Faults()  # noqa: RUF009 - frozen, shared safely
    target_yaws_deg: tuple[float, ...] = quantity("deg", default=(), ge=-360, le=360)
    seeds: int = quantity("1", default=1, ge=1, le=100)


@dataclass(frozen=True)
class SuiteBars:
    """What the suite must show (unset: not a bar). Errors are p95 of the absolute final error."""

    success_rate: float | None = quantity("1", default=None, ge=0, le=1)
    lateral_m_p95: float | None = quantity("m", default=None, gt=0)
    longitudinal_m_p95: float | None = quantity("m", default=None, gt=0)
    yaw_deg_p95: float | None = quantity("deg", default=None, gt=0)

    def as_dict(self) -> dict[str, float]:
        return {k: v for k, v in dataclasses.asdict(self).items() if v is not None}


@dataclass(frozen=True)
class SuiteConfig:
    """A scenario suite file."""

    name: str
    description: str
    scene: SuiteHall
    max_sim_s: float = quantity("s", gt=0, le=3600)  # per scenario, then it fails on time
    grid: GridConfig | None = None
    scenarios: tuple[ScenarioConfig, ...] = ()
    bars: SuiteBars = SuiteBars()  # noqa: RUF009 - frozen
    ci: tuple[str, ...] = ()  # scenario names CI runs (12 at most over all suites)

    def __post_init__(self) -> None:
        if self.grid is None and not self.scenarios:
            raise ConfigError("a suite needs a grid or scenarios", key="scenarios", value=[])


@dataclass(frozen=True)
class Scenario:
    """One run: the scene the twin loads, the faults, the seed, and where it sits in the grid.

    ``grid`` is (direction deg, distance m, trolley yaw deg) for grid scenarios, else None.
    """

    suite: str
    name: str
    scene: SceneConfig
    faults: Faults
    seed: int
    max_sim_s: float
    grid: tuple[float, float, float] | None = None
    repeat_of: str | None = None  # a repeat with another seed (``--repeats``): the scenario it repeats


def scenario_seed(suite: str, name: str) -> int:
    """The seed of the run named ``name`` in ``suite``: a hash of the two, the same on every machine.

    Each run draws its own camera mounting error, wheel and floor friction, sensor noise and people's
    timing from it. With one seed for every run (as suites had before), every run of a suite shared
    one mounting error, and the suite's figures measured that error, not the spread of them.
    """
    return zlib.crc32(f"{suite}/{name}".encode()) & 0x7FFFFFFF


def suite_names() -> list[str]:
    """The suites shipped in ``config/scenarios``."""
    return sorted(p.stem for p in Path(config_path("scenarios")).glob("*.yaml"))


def load_suite(name_or_path: str | Path) -> SuiteConfig:
    """A shipped suite by name (``"paper_grid"``) or a suite file by path."""
    p = Path(name_or_path)
    if isinstance(name_or_path, Path) or p.suffix in (".yaml", ".yml") or len(p.parts) > 1:
        return load(SuiteConfig, p)
    path = Path(config_path(f"scenarios/{name_or_path}.yaml"))
    if not path.is_file():
        raise ConfigError(f"no such suite; shipped suites: {suite_names()}", value=str(name_or_path), file=str(path))
    return load(SuiteConfig, path)


def _scene(suite: SuiteConfig, name: str, start: Pose2Config, trolleys, people=(), pillars=()) -> SceneConfig:
    h = suite.scene
    try:
        scene = SceneConfig(
            name=f"{suite.name}/{name}",
            hall=h.hall,
            pillars=h.pillars + tuple(pillars),
            benches=h.benches,
            corral=h.corral,
            trolleys=tuple(trolleys),
            people=tuple(people),
            robot_start=start,
        )
        check_layout(scene)
        return scene
    except ConfigError as e:
        raise ConfigError(f"scenario '{name}': {e.reason}", key=e.key, value=e.value) from None


def keypoints_in_view(robot: Pose2, trolley: Pose2, camera: PinholeCamera | None = None) -> int:
    """How many of the trolley's 6 keypoints project inside the image from ``robot`` (map poses)."""
    if camera is None:
        camera = PinholeCamera.from_config(load_camera(), load_robot().camera_mount)
    offsets = np.array(load_trolley().model_keypoints())
    xy = trolley.transform_points(offsets[:, :2])
    p_in_base = np.c_[robot.inverse().transform_points(xy), offsets[:, 2], np.ones(len(xy))]
    uv, front = camera.project((camera.base2optical @ p_in_base.T).T[:, :3])
    return int((front & camera.in_image(uv)).sum())


def _grid(suite: SuiteConfig) -> list[Scenario]:
    g = suite.grid
    camera = PinholeCamera.from_config(load_camera(), load_robot().camera_mount)
    robot = Pose2(g.robot_start.xy_m[0], g.robot_start.xy_m[1], g.robot_start.yaw)
    cam_xy = robot.transform_points(camera.optical2base[None, :2, 3])[0]
    out = []
    for i, direction in enumerate(g.directions_deg):
        for j, dist in enumerate(g.distances_m):
            a = robot.yaw + math.radians(direction)
            xy = cam_xy + dist * np.array([math.cos(a), math.sin(a)])
            for k in g.yaw_indices(i * len(g.distances_m) + j):
                yaw = g.trolley_yaws_deg[k]
                trolley = Pose2(float(xy[0]), float(xy[1]), math.radians(yaw))
                if g.in_view_only and keypoints_in_view(robot, trolley, camera) < 4:
                    continue
                name = f"dir{direction:03.0f}_d{dist:04.1f}_yaw{yaw:03.0f}"
                # keyed by the placement's place in the grid, not by how many the filter kept,
                # so a placement is the same scene whatever else the grid holds
                variant = g.variants[(i + j + k) % len(g.variants)]
                placement = TrolleyPlacement(Pose2Config((float(xy[0]), float(xy[1])), float(yaw)), g.state, variant)
                scene = _scene(suite, name, g.robot_start, [placement])
                out.append(Scenario(suite.name, name, scene, Faults(), scenario_seed(suite.name, name), suite.max_sim_s, (float(direction), float(dist), float(yaw))))
    return out


def _listed(suite: SuiteConfig) -> list[Scenario]:
    out = []
    for sc in suite.scenarios:
        yaws = sc.target_yaws_deg or (None,)
        for yaw in yaws:
            trolleys = list(sc.trolleys)
            if yaw is not None:
                first = trolleys[0]
                trolleys[0] = dataclasses.replace(first, pose=Pose2Config(first.pose.xy_m, float(yaw)))
            for k in range(sc.seeds):
                name = sc.name + (f"_yaw{yaw:03.0f}" if yaw is not None else "") + (f"_s{k}" if sc.seeds > 1 else "")
                scene = _scene(suite, name, sc.robot_start, trolleys, sc.people, sc.pillars)
                out.append(Scenario(suite.name, name, scene, sc.faults, scenario_seed(suite.name, name), suite.max_sim_s))
    return out


def expand(suite: SuiteConfig) -> list[Scenario]:
    """Every scenario of ``suite``, in a fixed order; names are unique within the suite."""
    out = (_grid(suite) if suite.grid is not None else []) + _listed(suite)
    names = [s.name for s in out]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ConfigError(f"scenario names repeat: {dup}", key="scenarios", value=dup)
    unknown = sorted(set(suite.ci) - set(names))
    if unknown:
        raise ConfigError(f"ci names scenarios that do not exist: {unknown}", key="ci", value=list(suite.ci))
    return out
