"""The planner's distance field against the exact distances of the obstacles it holds."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from trolleybot.frames import Pose2
from trolleybot.planning.world import Disc, Rect, WorldConfig, WorldMap
from trolleybot.settings import PillarConfig, load_scene

SCENE = load_scene("default")  # a 20 x 14 m hall


def _exact(world: WorldMap, xy: np.ndarray) -> np.ndarray:
    sx, sy = world.scene.hall.size_m
    walls = np.minimum(sx / 2 - np.abs(xy[:, 0]), sy / 2 - np.abs(xy[:, 1]))
    return np.minimum(walls, np.min([ob.distance(xy) for ob in world.obstacles], axis=0))


def _random_world(rng: np.random.Generator) -> WorldMap:
    pillar = PillarConfig(tuple(rng.uniform(-8.0, 8.0, 2)), float(rng.uniform(0.15, 0.5)))
    rects = [Rect(Pose2(*rng.uniform(-8.0, 8.0, 2), rng.uniform(-math.pi, math.pi)), rng.uniform(0.3, 1.5), rng.uniform(0.08, 1.0)) for _ in range(3)]
    discs = [Disc(tuple(rng.uniform(-9.5, 9.5, 2)), float(rng.choice([0.075, 0.3]))) for _ in range(40)]
    return WorldMap(dataclasses.replace(SCENE, pillars=(pillar,)), rects + discs)


@pytest.mark.parametrize("seed", range(6))
def test_clearance_is_a_lower_bound_of_the_true_distance_within_a_centimetre_and_a_half(seed):
    rng = np.random.default_rng(seed)
    world = _random_world(rng)
    xy = rng.uniform((-10.0, -7.0), (10.0, 7.0), (40000, 2))
    exact, read = _exact(world, xy), world.clearance(xy)
    cfg = world.cfg
    near = (exact >= cfg.bound_from_m) & (exact <= cfg.max_range_m)
    # the old raster field read up to 3.8 cm over the true distance in such scenes
    assert np.all(read[near] <= exact[near])
    # under by at most the reach of the interpolation (each corner is within r / sqrt 2 and the
    # distance is 1-Lipschitz) and the bound taken off
    under = cfg.resolution_m / math.sqrt(2) + cfg.resolution_m**2 / (4 * cfg.bound_from_m)
    assert np.all(read[near] >= exact[near] - under)
    far = exact > cfg.max_range_m + cfg.resolution_m
    assert np.all(read[far] <= cfg.max_range_m) and np.all(read[far] >= cfg.max_range_m - under)
    assert np.all(read[exact <= 0.0] <= 0.02)  # inside an obstacle: at most the interpolation's reach


def test_outside_the_hall_reads_zero_and_the_cells_hold_the_exact_distance_at_their_centres():
    world = WorldMap(SCENE, [Rect(Pose2(1.0, 2.0, 0.3), 1.4, 0.7), Disc((-4.0, -1.0), 0.3)])
    assert np.all(world.clearance(np.array([[10.01, 0.0], [0.0, -7.3], [50.0, 50.0], [-10.0, 7.0]])) == 0.0)
    r = world.cfg.resolution_m
    rows, cols = world.shape
    assert rows == round(14.0 / r) and cols == round(20.0 / r)
    ij = np.random.default_rng(0).integers((0, 0), (rows, cols), (5000, 2))
    centres = world.origin + (ij[:, ::-1] + 0.5) * r
    assert np.allclose(world.distance[ij[:, 0], ij[:, 1]], np.minimum(_exact(world, centres), world.cfg.max_range_m))


def test_a_finer_field_reads_closer_and_every_obstacle_kind_lowers_it():
    obstacles = [Rect(Pose2(0.0, 0.0, 0.5), 1.0, 0.5), Disc((3.0, 0.0), 0.2)]
    xy = np.array([[0.0, 0.9], [3.0, 0.6], [5.0, 5.0]])
    coarse = WorldMap(SCENE, obstacles).clearance(xy)
    fine = WorldMap(SCENE, obstacles, WorldConfig(resolution_m=0.01)).clearance(xy)
    exact = np.minimum(_exact(WorldMap(SCENE, obstacles), xy), 1.0)
    assert np.all(fine <= exact) and np.all(coarse <= exact)
    assert np.all(exact - fine <= exact - coarse + 1e-9)
    assert fine[1] == pytest.approx(0.4, abs=0.002)  # 0.6 m from the disc's centre, 0.2 m radius
