"""The d435i realism profile: stereo depth error as the formula says, its holes, and a camera
mounting error that moves what is rendered but not what the robot believes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from trolleybot.config import ConfigError
from trolleybot.sim.twin.realism import MISSION_REALISM, PROFILES, correlated_field, load_realism, mount_error, occlusion_shadow, stereo_depth

FX = 615.0
D435I = load_realism("d435i")


@pytest.mark.parametrize("z", [1.0, 3.0, 6.0])
def test_stereo_depth_error_has_the_formula_spread_and_no_bias_at_1_3_and_6_m(z):
    cfg = D435I.stereo
    wall = np.full((480, 640), z, np.float32)
    errors = []
    for seed in range(6):  # the correlated part needs several frames to average
        d = stereo_depth(wall, FX, cfg, edge_threshold_m=0.1, edge_dropout_prob=0.6, rng=np.random.default_rng(seed))
        errors.append(d[np.isfinite(d)] - z)
    e = np.concatenate(errors)
    model = z**2 * cfg.subpixel_px / (FX * cfg.baseline_m)
    assert abs(e.std() - model) <= 0.10 * model, (e.std(), model)
    assert abs(e.mean()) <= 0.10 * model, (e.mean(), model)


def test_the_correlated_part_is_shared_by_neighbours_and_has_unit_variance():
    f = correlated_field((480, 640), 8.0, np.random.default_rng(0))
    assert abs(f.std() - 1.0) < 0.1 and abs(f.mean()) < 0.1
    near = np.corrcoef(f[:, :-1].ravel(), f[:, 1:].ravel())[0, 1]
    far = np.corrcoef(f[:, :-32].ravel(), f[:, 32:].ravel())[0, 1]
    assert near > 0.9 and abs(far) < 0.1


def test_a_near_object_leaves_an_occlusion_hole_of_the_stereo_width_on_its_left():
    z = np.full((4, 200), 4.0)
    z[:, 100:140] = 1.0  # a post 1 m away in front of a wall 4 m away
    hole = occlusion_shadow(z, FX, 0.05)
    width = FX * 0.05 * (1 / 1.0 - 1 / 4.0)  # 23 px
    cols = np.flatnonzero(hole[0])
    assert cols.min() == pytest.approx(100 - width, abs=1.5) and cols.max() == 99
    assert not hole[:, 100:].any()  # the post itself and the wall right of it are seen
    flat = np.full((4, 200), 2.0) + np.linspace(0, 0.5, 200)[None, :]  # a wall seen at a slant
    assert not occlusion_shadow(flat, FX, 0.05).any()


def test_edges_give_flying_pixels_between_foreground_and_background():
    z = np.full((60, 80), 5.0, np.float32)
    z[:, 40:] = 1.0
    d = stereo_depth(z, FX, D435I.stereo, edge_threshold_m=0.1, edge_dropout_prob=0.0, rng=np.random.default_rng(1))
    edge = d[5:-5, 38:42]
    between = np.isfinite(edge) & (edge > 1.3) & (edge < 4.7)
    assert between.any()


def test_the_mounting_error_is_within_its_bounds_and_fixed_by_the_seed():
    cfg = D435I.mount_error
    for seed in range(20):
        t = mount_error(cfg, seed)
        assert np.all(np.abs(t[:3, 3]) <= cfg.position_m)
        angle = math.degrees(math.acos(np.clip((np.trace(t[:3, :3]) - 1) / 2, -1, 1)))
        assert angle <= math.sqrt(3) * cfg.angle_deg + 1e-9
        np.testing.assert_array_equal(t, mount_error(cfg, seed))
    assert not np.allclose(mount_error(cfg, 1), mount_error(cfg, 2))


def test_an_unknown_profile_is_a_config_error():
    with pytest.raises(ConfigError, match="realism profile"):
        load_realism("kind")


@pytest.mark.sim
def test_missions_and_suites_default_to_the_d435i_profile_the_cli_offers_every_profile():
    import inspect

    from trolleybot import cli
    from trolleybot.sim.missions.mission import run_mission
    from trolleybot.sim.suites.runner import run_suite

    assert MISSION_REALISM == "d435i" and cli.MISSION_REALISM == MISSION_REALISM
    assert cli.REALISM_PROFILES == PROFILES
    for fn in (run_mission, run_suite):
        assert inspect.signature(fn).parameters["realism"].default == "d435i"
    args = cli.build_parser().parse_args(["mission"])
    assert args.realism == "d435i"
    # the twin bridge's parameter too (read from its source: the node needs ROS to import)
    import yaml

    from trolleybot.config import config_path

    bridge = yaml.safe_load(config_path("ros/params.yaml").read_text())["twin_bridge"]["ros__parameters"]
    assert bridge["realism"] == MISSION_REALISM
    for profile in PROFILES:
        load_realism(profile)


def test_the_mounting_error_moves_the_rendered_view_but_not_the_robots_camera_model():
    from trolleybot.sim.twin.twin import Twin

    with Twin(realism="ideal") as ideal, Twin(realism="d435i") as real:
        a, b = ideal.reset(3, "default"), real.reset(3, "default")
        np.testing.assert_array_equal(ideal.camera_model.optical2base, real.camera_model.optical2base)
        assert a.image is not None and b.image is not None
        assert np.abs(a.image.rgb.astype(int) - b.image.rgb.astype(int)).mean() > 1.0  # the view moved
        seen = np.isfinite(b.image.depth)
        assert 0.3 < seen.mean() < 1.0  # stereo holes and range limits, but mostly seen


def test_colour_effects_smear_a_turn_scale_by_the_runs_gains_and_add_noise():
    from trolleybot.sim.twin.realism import colour_effects, run_colour_gains

    cfg = D435I.colour
    img = np.zeros((40, 120, 3), np.uint8)
    img[:, 60:] = 200  # a vertical edge
    still = colour_effects(img, cfg, np.ones(3), 0.0, FX, np.random.default_rng(0))
    turning = colour_effects(img, cfg, np.ones(3), 0.6, FX, np.random.default_rng(0))
    ramp = lambda im: int(((im[20, :, 0] > 30) & (im[20, :, 0] < 170)).sum())  # noqa: E731 - pixels on the edge's slope
    assert ramp(still) <= 1 and ramp(turning) >= round(0.6 * cfg.exposure_s * FX) - 1  # 3.7 px at 0.6 rad/s
    flat = np.full((100, 100, 3), 100, np.uint8)
    noisy = colour_effects(flat, cfg, np.ones(3), 0.0, FX, np.random.default_rng(1)).astype(float)
    assert abs(noisy.std() - cfg.noise_dn) < 0.3 and abs(noisy.mean() - 100) < 0.2
    for seed in range(10):
        g = run_colour_gains(cfg, seed)
        assert np.all(g >= cfg.gain_range[0] * (1 - cfg.white_balance) - 1e-9) and np.all(g <= cfg.gain_range[1] * (1 + cfg.white_balance) + 1e-9)
    assert not load_realism("ideal").colour.active and cfg.active


@pytest.mark.sim
def test_a_slippery_floor_makes_the_wheels_slip_and_odometry_overshoot():
    import dataclasses

    from trolleybot.sim.twin.twin import Command, Twin

    def overshoot(friction: float) -> float:
        profile = dataclasses.replace(load_realism("ideal"), floor_friction=(friction, friction))
        with Twin(realism=profile) as twin:
            twin.reset(0, "one_trolley")
            start = twin.truth().robot
            for k in range(60):  # a hard start and stop: 0.8 m/s commanded at once
                obs = twin.step(Command(0.8 if k < 30 else 0.0, 0.0))
            true = start.inverse().compose(twin.truth().robot).x
            return obs.odom.x - true

    dry, wet = overshoot(1.0), overshoot(0.05)
    assert abs(dry) < 0.01 and wet > abs(dry) + 0.01, (dry, wet)
