"""Ground-plane keypoint geometry: exact on noise-free keypoints, and its failure modes."""

import math

import numpy as np
import pytest

from trolleybot.perception.geometry import (
    FloorCamera,
    GeometryError,
    camera_yaw_from_observation,
    centre_from_keypoints,
    intersect_planes,
)
from trolleybot.perception.letterbox import Letterbox, letterbox_image
from trolleybot.settings import load_trolley

PRIOR = np.array([k.offset_m for k in load_trolley().keypoints])
K = np.array([[615.0, 0, 320], [0, 615.0, 240], [0, 0, 1]])
R_FLOOR_OPTICAL = np.array([[0.0, 0, 1], [-1, 0, 0], [0, -1, 0]])


def _camera(pitch_deg: float = 0.0, height: float = 0.57) -> FloorCamera:
    p = math.radians(pitch_deg)  # positive pitch looks down
    ry = np.array([[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]])
    return FloorCamera(K, ry @ R_FLOOR_OPTICAL, np.array([0.0, 0.0, height]))


def _project(cam: FloorCamera, xy: tuple[float, float], yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    pts = np.column_stack((xy[0] + c * PRIOR[:, 0] - s * PRIOR[:, 1], xy[1] + s * PRIOR[:, 0] + c * PRIOR[:, 1], PRIOR[:, 2]))
    opt = (cam.R.T @ (pts - cam.t).T).T
    uv = (K @ opt.T).T
    return uv[:, :2] / uv[:, 2:]


@pytest.mark.parametrize("pitch", [0.0, 3.0, -2.0])
@pytest.mark.parametrize("pose", [((3.0, 0.5), 40.0), ((1.8, -0.7), -120.0), ((6.0, 1.5), 179.0)])
def test_centre_and_yaw_are_exact_on_clean_keypoints(pitch, pose):
    cam = _camera(pitch)
    (x, y), yaw_deg = pose
    uv = _project(cam, (x, y), math.radians(yaw_deg))
    centre, used = centre_from_keypoints(cam, uv, np.ones(6), PRIOR, math.radians(yaw_deg))
    assert used == 6
    assert np.allclose(centre, (x, y), atol=1e-9)
    observation = yaw_deg - math.degrees(math.atan2(y, x))
    yaw, centre2 = camera_yaw_from_observation(cam, observation, uv, np.ones(6), PRIOR)
    assert abs((yaw - yaw_deg + 180) % 360 - 180) < 1e-3
    assert np.allclose(centre2, (x, y), atol=1e-4)


def test_weights_leave_keypoints_out():
    cam = _camera()
    uv = _project(cam, (3.0, 0.2), 0.3)
    uv_bad = uv.copy()
    uv_bad[0] += 80.0  # a wrong handle keypoint with zero confidence changes nothing
    w = np.array([0.0, 1, 1, 1, 1, 1])
    centre, used = centre_from_keypoints(cam, uv_bad, w, PRIOR, 0.3)
    assert used == 5
    assert np.allclose(centre, (3.0, 0.2), atol=1e-9)


def test_no_usable_keypoint_is_an_error_not_a_pose():
    cam = _camera()
    uv = _project(cam, (3.0, 0.0), 0.0)
    with pytest.raises(GeometryError, match="no visible keypoint"):
        centre_from_keypoints(cam, uv, np.zeros(6), PRIOR, 0.0)
    # a wheel keypoint above the horizon cannot lie on its plane in front of the camera
    _, valid = intersect_planes(cam, np.array([[320.0, 100.0]]), np.array([0.0625]))
    assert not valid[0]
    with pytest.raises(GeometryError):
        centre_from_keypoints(cam, np.full((6, 2), np.nan), np.ones(6), PRIOR, 0.0)


def test_letterbox_round_trips_points_and_edges():
    lb = Letterbox.fit((480, 640), (288, 384))
    assert (lb.scale, lb.pad_x, lb.pad_y) == (0.6, 0, 0)
    uv = np.array([[0.0, 0.0], [639.0, 479.0], [123.4, 56.7]])
    assert np.allclose(lb.points_to_image(lb.points_to_input(uv)), uv)
    assert np.allclose(lb.edges_to_input(np.array([[640.0, 480.0]])), [[384.0, 288.0]])
    img, lb2 = letterbox_image(np.zeros((300, 640, 3), np.uint8), (288, 384))
    assert img.shape == (288, 384, 3) and lb2.pad_y > 0 and img[0, 0, 0] == 114
