"""A trolley hidden in part behind something nearer: its keypoint pose becomes a guess."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from fake_detectors import Given  # tests/fake_detectors.py

from trolleybot.behaviour.executive_config import load_executive
from trolleybot.frames import Pose2
from trolleybot.perception.detector import Detection
from trolleybot.perception.localise import TrolleyPose
from trolleybot.perception.occlusion import OcclusionConfig, as_a_guess, occluded_share
from trolleybot.perception.pipeline import Perception
from trolleybot.perception.tracker import Tracker
from trolleybot.settings import PersonConfig, Pose2Config, TrolleyPlacement, load_scene, load_trolley

pytestmark = pytest.mark.sim

ROBOT = (-7.5, 0.0)
TROLLEY_AHEAD_M = 5.5


def _scene(person_ahead_m: float | None, trolley_yaw_deg: float = 0.0, trolley_ahead_m: float = TROLLEY_AHEAD_M, person_y_m: float = 0.05):
    """The trolley ``trolley_ahead_m`` ahead of the robot; a person standing ``person_ahead_m``
    ahead and ``person_y_m`` to the left of the line to it."""
    base = load_scene("default")
    people = () if person_ahead_m is None else (PersonConfig(((ROBOT[0] + person_ahead_m, person_y_m),), 0.0, 1.75, (0.2, 0.3, 0.6, 1.0)),)
    return dataclasses.replace(
        base,
        name="occlusion",
        trolleys=(TrolleyPlacement(Pose2Config((ROBOT[0] + trolley_ahead_m, 0.0), trolley_yaw_deg), "idle", "steel_blue"),),
        people=people,
        robot_start=Pose2Config(ROBOT, 0.0),
        demo_route_m=(),
    )


def _view(twin, scene, bias_m: float = 0.0):
    """The depth of ``scene``, a detection boxing the trolley as the twin renders it when no one
    stands in front (what the network boxes), and the trolley's true pose ``bias_m`` further away
    (base_link), as keypoint geometry gave it behind a person."""
    twin.reset(0, dataclasses.replace(scene, people=()))
    twin.render()
    truth = twin.truth()
    frame = twin.frame_truth()
    rows, cols = np.nonzero(frame.render.segmentation == truth.trolleys[0].body)
    box = np.array([cols.min(), rows.min(), cols.max() + 1, rows.max() + 1], float)
    twin.reset(0, scene)
    image = twin.render()
    rel = twin.truth().robot.inverse().compose(twin.truth().trolleys[0].pose)
    pose = TrolleyPose(rel.x + bias_m, rel.y, rel.yaw, np.diag([0.3**2, 0.3**2, math.radians(5.0) ** 2]), "umcp", 6, 0.7)
    det = Detection(box=box, score=0.7, keypoints=np.zeros((6, 2)), keypoint_conf=np.ones(6), yaw_probs=np.full(360, 1 / 360), yaw_deg=0.0, yaw_sigma_deg=5.0, yaw_target="observation")
    return image, det, pose


@pytest.mark.parametrize("yaw, ahead, bias", [(0.0, 5.5, 0.0), (90.0, 5.5, 0.0), (180.0, 5.5, 0.0), (0.0, 2.5, 0.0), (0.0, 8.5, 0.5), (45.0, 5.5, 0.3), (0.0, 3.0, -0.5)])
def test_a_trolley_in_plain_view_is_not_occluded(twin, yaw, ahead, bias):
    # keypoint poses are 3-6 % of the range off (bench localise): 0.5 m beyond at 8.5 m, 0.3 m at
    # 5.5 m, or nearer, and the trolley is still not its own occluder
    image, det, pose = _view(twin, _scene(None, yaw, ahead), bias)
    assert occluded_share(image.depth, det.box, pose, twin.camera_model, load_trolley()) < 0.02


@pytest.mark.parametrize("person_y, bias, lo, hi", [(0.05, 0.0, 0.5, 1.0), (0.05, 1.0, 0.5, 1.0), (0.19, 0.0, 0.2, 0.7), (-0.2, 0.0, 0.2, 0.7), (0.3, 0.0, 0.0, 0.02)])
def test_a_person_in_front_of_the_trolley_is_seen_in_its_box(twin, person_y, bias, lo, hi):
    # a person 1.3 m ahead hides all of the trolley 5.5 m away, a part of it (a shoulder across
    # the box), or stands clear of the line to it; the keypoint pose true, or 1 m beyond the
    # trolley as it came behind a person in the twin's missions
    image, det, pose = _view(twin, _scene(1.3, person_y_m=person_y), bias)
    assert lo <= occluded_share(image.depth, det.box, pose, twin.camera_model, load_trolley()) <= hi


def test_a_box_without_depth_decides_nothing(twin):
    image, det, pose = _view(twin, _scene(1.3))
    assert occluded_share(np.full_like(image.depth, np.nan), det.box, pose, twin.camera_model, load_trolley()) == 0.0
    behind = dataclasses.replace(pose, x_m=-3.0)
    assert occluded_share(image.depth, det.box, behind, twin.camera_model, load_trolley()) == 0.0


def test_the_pipeline_makes_the_pose_of_a_hidden_trolley_a_guess(twin):
    guess = np.diag(np.diag(as_a_guess(TrolleyPose(0, 0, 0, np.eye(3), "umcp", 6, 0.9)).covariance))
    for person, hidden in ((None, False), (1.3, True)):
        image, det, _ = _view(twin, _scene(person))
        det = dataclasses.replace(det, keypoints=_keypoints(twin), keypoint_conf=np.ones(6))
        percept = Perception(Given([det]), twin.camera_model).process(0.0, image.rgb, image.depth)
        assert len(percept.poses) == 1 and percept.poses[0].method == "umcp"
        assert np.allclose(percept.poses[0].covariance, guess) == hidden, percept.poses[0].covariance


def _keypoints(twin) -> np.ndarray:
    """The trolley's six keypoints where the twin projects them (the person does not move them)."""
    twin.reset(0, _scene(None))
    twin.render()
    return np.nan_to_num(twin.frame_truth().keypoints[0].uv)


def test_a_guess_keeps_the_track_fresh_and_in_place():
    cfg = load_executive().world.tracker
    tracker = Tracker(cfg)
    seen = TrolleyPose(5.0, 0.0, 0.0, np.diag([0.3**2, 0.3**2, math.radians(5.0) ** 2]), "umcp", 6, 0.9)
    for k in range(10):
        tracker.update(0.1 * k, [seen], Pose2(0.0, 0.0, 0.0))
    (track,) = tracker.confirmed()
    before = track.mean.copy()
    hidden = as_a_guess(dataclasses.replace(seen, x_m=6.0, yaw_rad=math.radians(20.0)), OcclusionConfig())
    for k in range(10, 30):  # two seconds of a guess 1 m beyond, 20 deg off
        tracker.update(0.1 * k, [hidden], Pose2(0.0, 0.0, 0.0))
    (after,) = tracker.confirmed()
    assert after.id == track.id and after.last_t == pytest.approx(2.9)
    assert abs(after.mean[0] - before[0]) < 0.03 and abs(math.degrees(after.mean[2] - before[2])) < 0.5


def test_a_bad_occlusion_config_is_refused():
    with pytest.raises(ValueError, match="max_share"):
        OcclusionConfig(max_share=1.5)
    with pytest.raises(ValueError, match="margin_m"):
        OcclusionConfig(margin_m=float("nan"))


def test_a_track_started_by_guesses_takes_the_first_clear_view():
    # a trolley first seen only while hidden: its track starts at the guesses, 1 m off, and the
    # first clear sighting puts it where that sighting says
    tracker = Tracker(load_executive().world.tracker)
    clear = TrolleyPose(5.0, 0.0, 0.0, np.diag([0.3**2, 0.3**2, math.radians(5.0) ** 2]), "umcp", 6, 0.9)
    hidden = as_a_guess(dataclasses.replace(clear, x_m=6.0), OcclusionConfig())
    for k in range(5):
        tracker.update(0.1 * k, [hidden], Pose2(0.0, 0.0, 0.0))
    tracker.update(0.5, [clear], Pose2(0.0, 0.0, 0.0))
    (track,) = tracker.confirmed()
    assert abs(track.mean[0] - 5.0) < 0.02 and track.last_t == pytest.approx(0.5)
