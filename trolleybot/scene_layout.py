"""A scene that can exist: every body inside the hall and none overlapping another.

``check_layout(scene)`` runs when a scene loads (``SceneConfig``); a scene that cannot exist
fails there with a ``ConfigError`` that names the two bodies, instead of loading and then
misbehaving (a trolley inside a pillar thrown out of it, a robot starting inside a pillar
colliding at once). Footprints on the floor: the robot's base and the trolleys as rectangles at
their poses, pillars and people (their shoulders, 0.22 m) as discs, benches as rectangles, the
corral as its three rails. Sizes are the shipped robot's and trolley's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from trolleybot.config import ConfigError

MAX_HALL_M = 200.0  # a hall side beyond this is a typo (a 1e6 m hall ran out of memory)
PERSON_RADIUS_M = 0.22  # shoulders, as the twin's people
RAIL_M = 0.05  # corral rail thickness
ROBOT_MARGIN_M = 0.05  # the robot starts this clear of everything
WALL_MARGIN_M = 0.0


@dataclass(frozen=True)
class Body:
    """A footprint: a rectangle (``half`` extents, at ``pose`` x, y, yaw) or a disc (``radius``)."""

    key: str  # the config key that placed it
    what: str  # in words
    xy: tuple[float, float]
    yaw: float = 0.0
    half: tuple[float, float] | None = None
    radius: float | None = None

    def corners(self) -> np.ndarray:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        hx, hy = self.half
        local = np.array([[hx, hy], [hx, -hy], [-hx, -hy], [-hx, hy]])
        return local @ np.array([[c, s], [-s, c]]) + np.array(self.xy)


@lru_cache(maxsize=1)
def _variants() -> tuple[str, ...]:
    from trolleybot.settings import load_trolley

    return tuple(v.name for v in load_trolley().variants)


@lru_cache(maxsize=1)
def _sizes() -> tuple[tuple[float, float], tuple[float, float]]:
    from trolleybot.settings import load_robot, load_trolley

    r, t = load_robot().base, load_trolley()
    return (r.length_m / 2, r.width_m / 2), (t.length_m / 2, t.width_m / 2)


def _gap(a: Body, b: Body) -> float:
    """The distance between two footprints (negative: they overlap by about that much)."""
    if a.radius is not None and b.radius is not None:
        return math.dist(a.xy, b.xy) - a.radius - b.radius
    if a.radius is not None:
        a, b = b, a
    if b.radius is not None:  # rectangle a, disc b: the disc's centre in a's frame
        c, s = math.cos(a.yaw), math.sin(a.yaw)
        dx, dy = b.xy[0] - a.xy[0], b.xy[1] - a.xy[1]
        qx, qy = c * dx + s * dy, -s * dx + c * dy
        ox, oy = abs(qx) - a.half[0], abs(qy) - a.half[1]
        outside = math.hypot(max(ox, 0.0), max(oy, 0.0))
        inside = min(max(ox, oy), 0.0)
        return outside + inside - b.radius
    # two rectangles: separating axes; the largest separation over the four axes (<= 0: overlap)
    pa, pb = a.corners(), b.corners()
    best = -math.inf
    for yaw in (a.yaw, b.yaw):
        for axis in (np.array([math.cos(yaw), math.sin(yaw)]), np.array([-math.sin(yaw), math.cos(yaw)])):
            ia, ib = pa @ axis, pb @ axis
            best = max(best, max(ib.min() - ia.max(), ia.min() - ib.max()))
    return best


def _inside(body: Body, hx: float, hy: float) -> bool:
    if body.radius is not None:
        return abs(body.xy[0]) + body.radius <= hx - WALL_MARGIN_M and abs(body.xy[1]) + body.radius <= hy - WALL_MARGIN_M
    c = body.corners()
    return bool(np.all(np.abs(c[:, 0]) <= hx - WALL_MARGIN_M) and np.all(np.abs(c[:, 1]) <= hy - WALL_MARGIN_M))


def bodies(scene) -> list[Body]:
    """The scene's footprints (``SceneConfig``)."""
    robot_half, trolley_half = _sizes()
    rs = scene.robot_start
    out = [Body("robot_start", "the robot's start", rs.xy_m, rs.yaw, half=robot_half)]
    out += [Body(f"trolleys[{i}]", f"trolley {i}", t.pose.xy_m, t.pose.yaw, half=trolley_half) for i, t in enumerate(scene.trolleys)]
    out += [Body(f"pillars[{i}]", f"pillar {i}", p.xy_m, radius=p.radius_m) for i, p in enumerate(scene.pillars)]
    out += [Body(f"benches[{i}]", f"bench {i}", b.pose.xy_m, b.pose.yaw, half=(b.size_m[0] / 2, b.size_m[1] / 2)) for i, b in enumerate(scene.benches)]
    out += [Body(f"people[{i}]", f"person {i} (at their first waypoint)", p.waypoints_m[0], radius=PERSON_RADIUS_M) for i, p in enumerate(scene.people)]
    c = scene.corral
    cy, sy = math.cos(c.pose.yaw), math.sin(c.pose.yaw)

    def at(x: float, y: float) -> tuple[float, float]:
        return (c.pose.xy_m[0] + cy * x - sy * y, c.pose.xy_m[1] + sy * x + cy * y)

    out += [
        Body("corral", "the corral's back rail", at(c.depth_m, 0.0), c.pose.yaw, half=(RAIL_M / 2, c.width_m / 2)),
        Body("corral", "the corral's left rail", at(c.depth_m / 2, c.width_m / 2), c.pose.yaw, half=(c.depth_m / 2, RAIL_M / 2)),
        Body("corral", "the corral's right rail", at(c.depth_m / 2, -c.width_m / 2), c.pose.yaw, half=(c.depth_m / 2, RAIL_M / 2)),
    ]
    return out


def check_layout(scene) -> None:
    """Raise ``ConfigError`` naming the body (and the other one) when ``scene`` cannot exist
    (furniture may touch furniture: two pillars make one obstacle):
    a trolley variant that trolley.yaml lacks, a hall side over ``MAX_HALL_M``, a body not wholly inside the hall, two bodies overlapping (the
    robot's start also closer than ``ROBOT_MARGIN_M`` to anything), a person's waypoint outside."""
    sx, sy = scene.hall.size_m
    if max(sx, sy) > MAX_HALL_M:
        raise ConfigError(f"a hall side over {MAX_HALL_M:.0f} m", key="hall.size_m", value=[sx, sy])
    hx, hy = sx / 2, sy / 2
    for i, t in enumerate(scene.trolleys):
        if t.variant not in _variants():
            raise ConfigError(f"no such trolley variant; trolley.yaml has {list(_variants())}", key=f"trolleys[{i}].variant", value=t.variant)
    all_bodies = bodies(scene)
    for b in all_bodies:
        if not _inside(b, hx, hy):
            raise ConfigError(f"{b.what} is not wholly inside the hall of size {[sx, sy]}", key=b.key, value=list(b.xy))
    for i, p in enumerate(scene.people):
        for k, w in enumerate(p.waypoints_m):
            if not (abs(w[0]) + PERSON_RADIUS_M <= hx and abs(w[1]) + PERSON_RADIUS_M <= hy):
                raise ConfigError(f"person {i}'s waypoint {k} is outside the hall of size {[sx, sy]}", key=f"people[{i}].waypoints_m", value=list(w))
    static = ("pillars", "benches", "corral")  # furniture may touch furniture: two pillars make one obstacle
    for i, a in enumerate(all_bodies):
        for b in all_bodies[i + 1 :]:
            if a.key == b.key or (a.key.startswith(static) and b.key.startswith(static)):
                continue
            margin = ROBOT_MARGIN_M if "robot_start" in (a.key, b.key) else 0.0
            gap = _gap(a, b)
            if gap < margin - 1e-9:
                how = f"overlap by {-gap:.2f} m" if gap < 0 else f"are {gap:.2f} m apart, closer than {margin:.2f} m"
                raise ConfigError(f"{a.what} and {b.what} ({b.key}) {how}", key=a.key, value=list(a.xy))


BENCH_HEIGHT_M = 0.45  # the twin's benches


def fixed_bodies(scene) -> list[tuple[Body, float]]:
    """The hall as a map shows it, each footprint with its height (m): the four walls (outside
    the floor, ``key`` "hall"), pillars, benches and the corral's rails; none of the scene's
    trolleys or people, which a map does not hold."""
    hx, hy = scene.hall.size_m[0] / 2, scene.hall.size_m[1] / 2
    th, hh = scene.hall.wall_thickness_m, scene.hall.wall_height_m
    walls = [
        Body("hall", "the north wall", (0.0, hy + th / 2), half=(hx + th, th / 2)),
        Body("hall", "the south wall", (0.0, -hy - th / 2), half=(hx + th, th / 2)),
        Body("hall", "the east wall", (hx + th / 2, 0.0), half=(th / 2, hy)),
        Body("hall", "the west wall", (-hx - th / 2, 0.0), half=(th / 2, hy)),
    ]
    height = {"pillars": hh, "benches": BENCH_HEIGHT_M, "corral": scene.corral.rail_height_m}
    return [(w, hh) for w in walls] + [(b, height[k]) for b in bodies(scene) for k in height if b.key.startswith(k)]
