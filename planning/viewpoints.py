"""Where to look from next when a full turn found no trolley but something stood in the way.

A person between the robot and a trolley can hide the whole trolley: a scan from one spot then
sees nothing, and concluding "no trolley left" from it would be wrong. Depth says where the
view was blocked: points the map does not explain (people, bags, unknown furniture) within a few
metres. The map's pillars hide what stands behind them the same way, unless an earlier scan's
spot had that floor in its line of sight (:func:`pillar_occluders`). For each occluder, nearest
first, a viewpoint a step to the side of the robot's line of sight to it sees the floor behind it. Viewpoints are poses in the map, clear of the map and
of the remembered obstacles, facing the hidden region; the executive drives there and scans
again before it decides.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from trolleybot.frames import Pose2
from trolleybot.planning.world import WorldMap


@dataclass(frozen=True)
class ViewpointConfig:
    """Which obstacles count as occluders and how far aside to look (metres)."""

    cluster_link_m: float = 0.35  # points closer than this belong to one occluder
    min_points: int = 3  # smaller clusters are noise
    max_width_m: float = 2.5  # wider clusters are walls or furniture the map lacks, not a person
    occluder_range_m: tuple[float, float] = (0.8, 5.0)  # from the robot; beyond, the trolley would be out of range anyway
    hidden_depth_m: float = 2.5  # the region behind an occluder worth seeing, m past it
    trolley_room_m: float = 0.3  # a trolley fits where the map is this far away (half its width, about)
    side_steps_m: tuple[float, ...] = (1.5, 2.0, 1.0)  # tried in this order, both sides
    sight_clearance_m: float = 0.35  # the new line of sight passes the occluder's edge by this
    pose_clearance_m: float = 0.6  # a viewpoint keeps this far from the map and from depth points
    visited_m: float = 1.0  # a viewpoint this close to one already used is not offered again
    seen_range_m: float = 8.0  # floor this close to an earlier scan's spot, in its line of sight, counts as seen


@dataclass(frozen=True)
class Occluder:
    """A cluster of unexplained depth points (map): centre, half width across the line of sight, range."""

    centre: tuple[float, float]
    half_width_m: float
    range_m: float
    what: str = "something"  # in words, for the event's detail


def occluders(points_map: np.ndarray, robot: Pose2, cfg: ViewpointConfig = ViewpointConfig()) -> list[Occluder]:
    """Clusters of ``points_map (N, 2)`` (map, m; already stripped of map structure and trolleys)
    within ``occluder_range_m`` of ``robot``, nearest first."""
    pts = np.asarray(points_map, np.float64).reshape(-1, 2)
    d = np.hypot(pts[:, 0] - robot.x, pts[:, 1] - robot.y)
    lo, hi = cfg.occluder_range_m
    pts = pts[(d >= lo) & (d <= hi)]
    out = []
    unassigned = np.ones(len(pts), bool)
    for seed in range(len(pts)):
        if not unassigned[seed]:
            continue
        members = np.zeros(len(pts), bool)
        members[seed] = True
        unassigned[seed] = False
        frontier = [seed]
        while frontier:  # flood fill over the link distance
            i = frontier.pop()
            near = unassigned & (np.hypot(pts[:, 0] - pts[i, 0], pts[:, 1] - pts[i, 1]) < cfg.cluster_link_m)
            idx = np.flatnonzero(near)
            unassigned[idx] = False
            members[idx] = True
            frontier.extend(idx.tolist())
        c = pts[members]
        if len(c) < cfg.min_points:
            continue
        centre = c.mean(axis=0)
        rng = float(np.hypot(*(centre - (robot.x, robot.y))))
        u = (centre - (robot.x, robot.y)) / max(rng, 1e-9)
        half = float(np.max(np.abs((c - centre) @ np.array([-u[1], u[0]]))))
        if 2 * half > cfg.max_width_m:
            continue
        out.append(Occluder((float(centre[0]), float(centre[1])), half, rng))
    return sorted(out, key=lambda o: o.range_m)


def pillar_occluders(world: WorldMap, robot: Pose2, scanned_from: list[Pose2], cfg: ViewpointConfig = ViewpointConfig()) -> list[Occluder]:
    """The map's pillars within ``occluder_range_m`` of ``robot`` whose hidden floor (where a
    trolley could stand behind them) no spot in ``scanned_from`` (earlier full turns, map) saw:
    within ``seen_range_m`` of it with no pillar on the line of sight. Nearest first."""
    pillars = [(np.array(p.xy_m, float), p.radius_m) for p in world.scene.pillars]
    here = np.array([robot.x, robot.y])
    lo, hi = cfg.occluder_range_m
    out = []
    for c, radius in pillars:
        rng = float(np.hypot(*(c - here)))
        if not lo <= rng <= hi:
            continue
        occ = Occluder((float(c[0]), float(c[1])), radius, rng, f"the pillar at ({c[0]:.1f}, {c[1]:.1f})")
        hidden = _hidden_floor(occ, here, world, cfg)
        if hidden is None:
            continue
        seen = any(
            math.hypot(hidden[0] - s.x, hidden[1] - s.y) <= cfg.seen_range_m and all(_segment_distance(np.array([s.x, s.y]), hidden, q) > r for q, r in pillars) for s in scanned_from
        )
        if not seen:
            out.append(occ)
    return sorted(out, key=lambda o: o.range_m)


def _hidden_floor(occ: Occluder, here: np.ndarray, world: WorldMap, cfg: ViewpointConfig) -> np.ndarray | None:
    """The middle of the floor behind ``occ`` (seen from ``here``) where a trolley fits, or None."""
    c = np.array(occ.centre)
    u = (c - here) / max(occ.range_m, 1e-9)
    behind = c + u * (occ.half_width_m + np.arange(0.5, cfg.hidden_depth_m + 1e-9, 0.25))[:, None]
    room = behind[world.clearance(behind) >= cfg.trolley_room_m]
    return room.mean(axis=0) if len(room) else None  # none: a wall, or outside the hall


def _segment_distance(a: np.ndarray, b: np.ndarray, p: np.ndarray) -> float:
    ab = b - a
    s = float(np.clip(np.dot(p - a, ab) / max(float(np.dot(ab, ab)), 1e-12), 0.0, 1.0))
    return float(np.hypot(*(a + s * ab - p)))


def viewpoints(robot: Pose2, occluding: list[Occluder], world: WorldMap, points_map: np.ndarray, visited: list[Pose2], cfg: ViewpointConfig = ViewpointConfig()) -> list[tuple[Pose2, Occluder]]:
    """Poses (map) to look behind each occluder from, nearest occluder first, one per occluder.

    Parameters
    ----------
    robot : where the scan was made (map)
    occluding : from :func:`occluders`
    world : the static map (walls, furniture, corral)
    points_map : ``(N, 2)`` the unexplained depth points (map), kept clear of
    visited : viewpoints already used, not offered again
    """
    pts = np.asarray(points_map, np.float64).reshape(-1, 2)
    here = np.array([robot.x, robot.y])
    out = []
    for occ in occluding:
        c = np.array(occ.centre)
        u = (c - here) / max(occ.range_m, 1e-9)
        n = np.array([-u[1], u[0]])
        hidden = _hidden_floor(occ, here, world, cfg)
        if hidden is None:
            continue  # behind it is a wall or outside the hall: no trolley can stand there
        found = None
        for step in cfg.side_steps_m:
            for side in (1.0, -1.0):
                p = here + side * step * n
                if world.clearance(p[None])[0] < cfg.pose_clearance_m:
                    continue
                if len(pts) and float(np.min(np.hypot(pts[:, 0] - p[0], pts[:, 1] - p[1]))) < cfg.pose_clearance_m:
                    continue
                if any(math.hypot(p[0] - v.x, p[1] - v.y) < cfg.visited_m for v in visited):
                    continue
                if _segment_distance(p, hidden, c) < occ.half_width_m + cfg.sight_clearance_m:
                    continue  # the occluder would still stand in the way
                d = hidden - p
                found = Pose2(float(p[0]), float(p[1]), math.atan2(d[1], d[0]))
                break
            if found is not None:
                break
        if found is not None:
            out.append((found, occ))
    return out
