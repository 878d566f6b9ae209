"""`trolleybot scenarios generate`: random scenes in the suite format, for checks on fresh ground.

A generated suite is the same for the same seed and count. Each scene draws, from its own seed
(``(seed, index)``), a hall of another size with the corral against one of its walls, pillars,
the robot anywhere facing anywhere, one to three trolleys at any yaw 2.5-9 m from the robot
(in view or not: the robot turns to find them), and people standing or walking. Nothing overlaps:
every body keeps a clearance from the walls, the corral, the pillars and the others, and the
robot's start is clear too. Every trolley can be collected: the robot's footprint at its staging
pose (behind its rear, where the robot refines and docks from) lies inside the hall and clear of
the pillars, the other trolleys and the people standing; a walker may cross it. (A trolley 1.6 m
from a wall with its rear to it passed the walls' clearance and could not be docked: seed 3141's
gen006.) The suite is validated like any suite file before it is written.
"""

from __future__ import annotations

import functools
import math
from pathlib import Path

import numpy as np
import yaml

from trolleybot.config import from_mapping
from trolleybot.frames import Pose2
from trolleybot.planning.poses import staging_pose
from trolleybot.report import write_text
from trolleybot.settings import load_planning, load_robot, load_trolley
from trolleybot.sim.suites.scenarios import SuiteConfig, expand

HALL_M = ((14.0, 26.0), (10.0, 18.0))  # width (x) and depth (y) ranges
CORRAL_M = ((2.0, 3.0), (2.0, 3.0))  # depth and width ranges
TROLLEY_RANGE_M = (2.5, 9.0)  # from the robot's start
WALL_CLEAR_M = 1.2  # bodies keep this far from the walls (the robot must get round them)
STAGING_WALL_CLEAR_M = 0.3  # the robot's footprint disc at a staging pose keeps this far from the walls
CLEAR_M = {"trolley": 0.75, "robot": 0.45, "person": 0.35, "pillar": 0.3}  # footprint radius, about
PERSON_HEIGHTS_M = (1.5, 1.95)
MAX_TRIES = 400


class GenerateError(ValueError):
    """No valid scene came out of the draws (a hall too small for its bodies)."""


def _free(xy: np.ndarray, r: float, bodies: list[tuple[np.ndarray, float]], hall: tuple[float, float], corral: tuple[np.ndarray, float], wall_m: float = WALL_CLEAR_M) -> bool:
    """Whether a body of radius ``r`` at ``xy`` keeps ``wall_m`` clear of the walls, clear of the
    corral (and the room in front of it to drive in) and of every body placed so far."""
    w, d = hall
    if abs(xy[0]) > w / 2 - wall_m or abs(xy[1]) > d / 2 - wall_m:
        return False
    if np.linalg.norm(xy - corral[0]) < corral[1] + r + 1.5:
        return False
    return all(np.linalg.norm(xy - c) >= r + rc + 0.3 for c, rc in bodies)


def _way_clear(a: np.ndarray, b: np.ndarray, bodies: list[tuple[np.ndarray, float]]) -> bool:
    """Whether a person walking from ``a`` to ``b`` passes every body by its clearance."""
    n = max(2, int(np.linalg.norm(b - a) / 0.2) + 1)
    return all(np.linalg.norm(p - c) >= rc + CLEAR_M["person"] + 0.3 for p in np.linspace(a, b, n) for c, rc in bodies)


@functools.cache
def _configs():
    """The shipped robot, trolley and planning configs (the staging pose's geometry)."""
    return load_robot(), load_trolley(), load_planning()


def _staging_xy(xy: np.ndarray, yaw_deg: float) -> np.ndarray:
    """Where the robot's centre stands at the nominal staging pose of a trolley at ``xy``, ``yaw_deg``."""
    p = staging_pose(Pose2(float(xy[0]), float(xy[1]), math.radians(yaw_deg)), *_configs())
    return np.array([p.x, p.y])


def _robot_radius() -> float:
    """Half the robot base's diagonal, m: its footprint turned any way."""
    b = _configs()[0].base
    return math.hypot(b.length_m, b.width_m) / 2


def _place_trolley(rng: np.random.Generator, bodies, stagings, hall, corral, near: np.ndarray) -> tuple[np.ndarray, float]:
    """A trolley's place and yaw (deg) 2.5-9 m from ``near``: clear like any body, its staging
    footprint inside the hall and clear of ``bodies``, and itself clear of the ``stagings`` of the
    trolleys placed before it."""
    r, robot = CLEAR_M["trolley"], _robot_radius()
    for _ in range(MAX_TRIES):
        xy = _place(rng, r, bodies + stagings, hall, corral, near=near)
        yaw = round(float(rng.uniform(-180, 180)), 1)
        if _free(_staging_xy(xy, yaw), robot, bodies, hall, corral, wall_m=robot + STAGING_WALL_CLEAR_M):
            return xy, yaw
    raise GenerateError(f"no trolley place with a free staging pose in a {hall[0]:.1f} x {hall[1]:.1f} m hall after {MAX_TRIES} draws")


def _place(rng: np.random.Generator, r: float, bodies, hall, corral, near: np.ndarray | None = None) -> np.ndarray:
    w, d = hall
    for _ in range(MAX_TRIES):
        if near is None:
            xy = rng.uniform((-w / 2, -d / 2), (w / 2, d / 2))
        else:
            a, dist = rng.uniform(-math.pi, math.pi), rng.uniform(*TROLLEY_RANGE_M)
            xy = near + dist * np.array([math.cos(a), math.sin(a)])
        if _free(xy, r, bodies, hall, corral):
            return xy
    raise GenerateError(f"no free place for a body of radius {r} m in a {w:.1f} x {d:.1f} m hall after {MAX_TRIES} draws")


def _hall(rng: np.random.Generator) -> tuple[dict, dict, tuple[float, float], tuple[np.ndarray, float]]:
    """The suite's hall and corral (their config mappings), the hall's size and the corral's
    keep-out disc (centre, radius)."""
    hall = (float(rng.uniform(*HALL_M[0])), float(rng.uniform(*HALL_M[1])))
    depth, width = float(rng.uniform(*CORRAL_M[0])), float(rng.uniform(*CORRAL_M[1]))
    wall = int(rng.integers(4))  # the corral's back against the +x, +y, -x or -y wall
    half, side = (hall[0] / 2, hall[1] / 2) if wall in (0, 2) else (hall[1] / 2, hall[0] / 2)
    along = float(rng.uniform(-1.0, 1.0)) * (side - width / 2 - 1.0)
    into = half - 0.2 - depth  # the opening's distance from the hall's centre
    yaw = (0.0, 90.0, 180.0, -90.0)[wall]
    c, s = math.cos(math.radians(yaw)), math.sin(math.radians(yaw))
    opening = np.array([into * c - along * s, into * s + along * c])
    keep_out = (opening + depth / 2 * np.array([c, s]), math.hypot(depth, width) / 2)
    hall_cfg = {
        "size_m": [round(hall[0], 2), round(hall[1], 2)],
        "wall_height_m": 4.0,
        "wall_thickness_m": 0.3,
        "floor_rgba": [0.78, 0.76, 0.72, 1],
        "wall_rgba": [0.88, 0.89, 0.91, 1],
        "floor_tile_m": 0.6,
    }
    corral_cfg = {"pose": {"xy_m": [round(float(opening[0]), 3), round(float(opening[1]), 3)], "yaw_deg": yaw}, "depth_m": round(depth, 2), "width_m": round(width, 2), "rail_height_m": 0.9}
    return hall_cfg, corral_cfg, (round(hall[0], 2), round(hall[1], 2)), keep_out


def _xy(p: np.ndarray) -> list[float]:
    return [round(float(p[0]), 3), round(float(p[1]), 3)]


def _bodies(rng: np.random.Generator, index: int, hall: tuple[float, float], corral: tuple[np.ndarray, float], variants: list[str]) -> dict:
    """Scene ``index``: pillars, the robot's start, 1-3 trolleys near it, 0-3 people."""
    bodies: list[tuple[np.ndarray, float]] = []
    pillars = []
    for _ in range(int(rng.integers(0, 4))):
        radius = float(rng.uniform(0.2, 0.4))
        xy = _place(rng, radius, bodies, hall, corral)
        bodies.append((xy, radius + CLEAR_M["pillar"]))
        pillars.append({"xy_m": _xy(xy), "radius_m": round(radius, 3)})
    start = _place(rng, CLEAR_M["robot"], bodies, hall, corral)
    bodies.append((start, CLEAR_M["robot"]))
    trolleys = []
    stagings: list[tuple[np.ndarray, float]] = []  # the robot's footprint at each trolley's staging pose
    for _ in range(int(rng.integers(1, 4))):
        xy, yaw = _place_trolley(rng, bodies, stagings, hall, corral, near=start)
        bodies.append((xy, CLEAR_M["trolley"]))
        stagings.append((_staging_xy(xy, yaw), _robot_radius()))
        trolleys.append({"pose": {"xy_m": _xy(xy), "yaw_deg": yaw}, "state": str(rng.choice(["idle", "occupied"])), "variant": str(rng.choice(variants))})
    people = []
    for _ in range(int(rng.integers(0, 4))):
        # where a person stands (or turns back) is off the staging poses; a walk may cross them
        points = [_place(rng, CLEAR_M["person"], bodies + stagings, hall, corral)]
        walks = bool(rng.random() < 0.5)
        if walks:  # to and fro between two places, the whole way clear of everything placed so far
            for _ in range(MAX_TRIES):
                end = _place(rng, CLEAR_M["person"], bodies + stagings + [(points[0], CLEAR_M["person"])], hall, corral)
                if _way_clear(points[0], end, bodies):
                    points.append(end)
                    break
            else:
                raise GenerateError("no clear walk for a person")
        bodies += [(p, CLEAR_M["person"]) for p in points]
        people.append(
            {
                "waypoints_m": [_xy(p) for p in points],
                "speed_m_s": round(float(rng.uniform(0.6, 1.2)), 2) if walks else 0.0,
                "height_m": round(float(rng.uniform(*PERSON_HEIGHTS_M)), 2),
                "shirt_rgba": [round(float(v), 2) for v in rng.uniform(0.1, 0.9, 3)] + [1.0],
            }
        )
    return {"name": f"gen{index:03d}", "robot_start": {"xy_m": _xy(start), "yaw_deg": round(float(rng.uniform(-180, 180)), 1)}, "trolleys": trolleys, "people": people, "pillars": pillars}


def generate_suite(seed: int, count: int) -> dict:
    """A suite mapping (the suite file format) of ``count`` random scenes drawn from ``seed``.

    A suite has one hall: its size and the corral's wall and place come from ``seed``; scene
    ``k``'s bodies from ``(seed, k)`` (drawn again from ``(seed, k, attempt)`` in the rare case
    they do not fit)."""
    if count < 1:
        raise ValueError(f"--count must be 1 or more, got {count}")
    variants = [v.name for v in load_trolley().variants]
    hall_cfg, corral_cfg, hall, keep_out = _hall(np.random.default_rng([seed]))
    scenarios = []
    for k in range(count):
        for attempt in range(20):
            try:
                scenarios.append(_bodies(np.random.default_rng([seed, k, attempt]), k, hall, keep_out, variants))
                break
            except GenerateError:
                continue
        else:
            raise GenerateError(f"scene {k} of seed {seed}: its bodies did not fit in the {hall[0]} x {hall[1]} m hall in 20 draws")
    suite = {
        "name": f"generated_s{seed}",
        "description": f"{count} random scenes from seed {seed} (trolleybot scenarios generate): the robot anywhere facing anywhere, "
        "1-3 trolleys 2.5-9 m away at any yaw, pillars, standing and walking people.",
        "scene": {"hall": hall_cfg, "corral": corral_cfg},
        "max_sim_s": 240.0,
        "scenarios": scenarios,
        "bars": {"success_rate": 0.95},
    }
    expand(from_mapping(SuiteConfig, suite))  # validated like any suite file
    return suite


def write_generated(seed: int, count: int, out: Path) -> Path:
    """Write the generated suite to ``out`` (YAML); refuses to overwrite a file that is not one."""
    out = Path(out)
    suite = generate_suite(seed, count)
    out.parent.mkdir(parents=True, exist_ok=True)
    write_text(out, f"# generated: trolleybot scenarios generate --seed {seed} --count {count}\n" + yaml.safe_dump(suite, sort_keys=False))
    return out
