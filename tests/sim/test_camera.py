"""The depth sensor model and the camera model's projection."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from trolleybot.camera_model import PinholeCamera
from trolleybot.settings import load_camera, load_robot
from trolleybot.sim.twin.camera import add_depth_noise, projection_matrix


@pytest.fixture
def depth_cfg():
    return load_camera().depth


def test_noise_grows_with_distance(depth_cfg):
    rng = np.random.default_rng(0)
    quiet = dataclasses.replace(depth_cfg, edge_dropout_prob=0.0, random_dropout_prob=0.0)
    near = add_depth_noise(np.full((200, 200), 1.0, np.float32), quiet, rng)
    far = add_depth_noise(np.full((200, 200), 6.0, np.float32), quiet, rng)
    for z, img in ((1.0, near), (6.0, far)):
        expected = quiet.sigma_base_m + quiet.sigma_quadratic_per_m * z**2
        assert np.nanstd(img) == pytest.approx(expected, rel=0.05)
        assert np.nanmean(img) == pytest.approx(z, abs=3 * expected / 200)
    assert np.nanstd(far) > 10 * np.nanstd(near)


def test_pixels_on_depth_edges_drop_out(depth_cfg):
    rng = np.random.default_rng(0)
    cfg = dataclasses.replace(depth_cfg, edge_dropout_prob=1.0, random_dropout_prob=0.0)
    z = np.full((50, 50), 2.0, np.float32)
    z[:, 25:] = 4.0  # a step of 2 m between columns 24 and 25
    out = add_depth_noise(z, cfg, rng)
    assert np.isnan(out[:, 24:26]).all()
    assert not np.isnan(out[:, :23]).any() and not np.isnan(out[:, 27:]).any()


def test_out_of_range_is_nan(depth_cfg):
    rng = np.random.default_rng(0)
    z = np.array([[0.1, 1.0, 12.0, np.inf]], np.float32)
    out = add_depth_noise(z, dataclasses.replace(depth_cfg, random_dropout_prob=0.0, edge_dropout_prob=0.0), rng)
    assert np.isnan(out[0, [0, 2, 3]]).all() and np.isfinite(out[0, 1])


def test_camera_model_from_config():
    camera = PinholeCamera.from_config(load_camera(), load_robot().camera_mount)
    assert camera.K[0, 0] == 615.0 and camera.K[0, 2] == 320.0
    assert camera.height_above_floor == pytest.approx(0.57)
    # a point 3 m ahead of base_link at camera height projects to the principal point
    p_in_base = np.array([[3.0, 0.0, 0.57]])
    p_in_optical = p_in_base @ camera.base2optical[:3, :3].T + camera.base2optical[:3, 3]
    uv, in_front = camera.project(p_in_optical)
    assert in_front[0]
    np.testing.assert_allclose(uv[0], [320.0, 240.0], atol=1e-9)
    # a point to the left (base +y) appears left in the image (smaller u), one above appears higher
    uv, _ = camera.project(np.array([[-0.5, -0.5, 2.8]]))
    assert uv[0, 0] < 320 and uv[0, 1] < 240
    rays = camera.rays(uv)
    np.testing.assert_allclose(rays[0] * 2.8, [-0.5, -0.5, 2.8], atol=1e-9)


def test_projection_matrix_reproduces_the_intrinsics():
    camera = PinholeCamera.from_config(load_camera(), load_robot().camera_mount)
    proj = projection_matrix(camera, 0.05, 40.0)
    p_in_optical = np.array([0.4, -0.3, 2.5])
    gl = np.array([p_in_optical[0], -p_in_optical[1], -p_in_optical[2], 1.0])
    clip = proj @ gl
    ndc = clip[:3] / clip[3]
    # OpenGL pixel centres are at half-integers, OpenCV's at integers
    u = (ndc[0] + 1) / 2 * camera.width - 0.5
    v = (1 - ndc[1]) / 2 * camera.height - 0.5
    expected, _ = camera.project(p_in_optical[None])
    np.testing.assert_allclose([u, v], expected[0], atol=1e-9)
