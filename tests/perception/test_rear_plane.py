"""Rear-plane refinement on depth rendered by the twin, and its refusals."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from fake_detectors import Blind, Given  # tests/fake_detectors.py

from trolleybot.frames import Pose2
from trolleybot.perception.detector import Detection, ImageError
from trolleybot.perception.localise import TrolleyPose
from trolleybot.perception.pipeline import Perception
from trolleybot.perception.rear_plane import NO_GRASP_BAR, RearPlaneConfig, check_depth, grasp_bar_check, refine_on_cue, refine_rear_plane
from trolleybot.settings import PillarConfig, Pose2Config, TrolleyPlacement, load_scene, load_trolley

pytestmark = pytest.mark.sim

ROBOT = (-7.5, 0.0)


def _scene(x: float, y: float, yaw_deg: float, state: str = "idle"):
    base = load_scene("default")
    return dataclasses.replace(
        base,
        name="rear_plane",
        trolleys=(TrolleyPlacement(Pose2Config((x, y), yaw_deg), state, "steel_blue"),),
        people=(),
        robot_start=Pose2Config(ROBOT, 0.0),
        demo_route_m=(),
    )


def _view(twin, panel_distance_m: float, lateral_m: float, yaw_deg: float, state: str = "idle", seed: int = 0):
    """Render a trolley whose rear panel is ``panel_distance_m`` ahead of the camera (its front,
    for ``yaw_deg`` near 180); ``state`` "occupied" loads it with luggage drawn from ``seed``."""
    face = -load_trolley().panel_rear_face_x_m()
    cam_x = twin.camera_model.optical2base[0, 3]
    twin.reset(seed, _scene(ROBOT[0] + cam_x + panel_distance_m + face, ROBOT[1] + lateral_m, yaw_deg, state))
    image = twin.render()
    truth = twin.truth()
    rel = truth.robot.inverse().compose(truth.trolleys[0].pose)
    frame = twin.frame_truth()
    rows, cols = np.nonzero(frame.render.segmentation == truth.trolleys[0].body)
    labels = frame.keypoints[0]
    det = Detection(
        box=np.array([cols.min(), rows.min(), cols.max() + 1, rows.max() + 1], float),
        score=0.9,
        keypoints=np.nan_to_num(labels.uv),
        keypoint_conf=(labels.visibility == 2).astype(float),
        yaw_probs=np.full(360, 1 / 360),
        yaw_deg=0.0,
        yaw_sigma_deg=5.0,
        yaw_target="observation",
    )
    return image, det, rel


def _pose(p: Pose2, dx=0.0, dy=0.0, dyaw_deg=0.0) -> TrolleyPose:
    return TrolleyPose(p.x + dx, p.y + dy, p.yaw + math.radians(dyaw_deg), np.diag([0.03**2, 0.03**2, 0.05**2]), "umcp", 6, 0.9)


@pytest.mark.parametrize("distance, lateral, yaw", [(0.6, 0.0, 0.0), (1.0, 0.1, 8.0), (1.5, -0.15, -12.0)])
def test_refines_a_perturbed_pose_to_2_cm_and_1_deg(twin, distance, lateral, yaw):
    image, det, truth = _view(twin, distance, lateral, yaw)
    start = _pose(truth, 0.04, -0.03, 3.0)
    result = refine_rear_plane(image.depth, det, start, twin.camera_model)
    assert result.used, result.reason
    assert result.inlier_ratio > 0.6
    p = result.pose
    assert p.method == "rear_plane"
    assert math.hypot(p.x_m - truth.x, p.y_m - truth.y) < 0.02
    assert abs(math.degrees(math.atan2(math.sin(p.yaw_rad - truth.yaw), math.cos(p.yaw_rad - truth.yaw)))) < 1.0


@pytest.mark.parametrize("dx, dy, dyaw", [(0.15, 0.22, 6.0), (-0.2, -0.25, -10.0)])
def test_a_pose_20_to_30_cm_off_converges_over_passes(twin, dx, dy, dyaw):
    # the region of the first pass catches one side of the panel; later passes centre it
    image, det, truth = _view(twin, 1.0, 0.05, 5.0)
    result = refine_rear_plane(image.depth, det, _pose(truth, dx, dy, dyaw), twin.camera_model)
    assert result.used, result.reason
    assert result.lateral_from_plane
    assert math.hypot(result.pose.x_m - truth.x, result.pose.y_m - truth.y) < 0.02


def test_keeps_the_keypoint_pose_when_the_depth_is_useless(twin):
    image, det, truth = _view(twin, 1.0, 0.0, 0.0)
    start = _pose(truth)
    result = refine_rear_plane(np.full_like(image.depth, np.nan), det, start, twin.camera_model)
    assert not result.used and "valid depth" in result.reason
    assert result.pose == start
    far = refine_rear_plane(image.depth, det, _pose(Pose2(4.0, 0.0, 0.0)), twin.camera_model)
    assert not far.used and "beyond" in far.reason


def test_depth_that_disagrees_with_the_image_is_refused_and_no_depth_is_named(twin):
    image, det, truth = _view(twin, 1.0, 0.0, 0.0)
    flipped = _pose(truth, dyaw_deg=180.0)  # the network's yaw half a turn off, as in the reported case
    wall = np.full_like(image.depth, 3.0)  # depth of a flat wall 3 m away: not what the image shows
    for start in (_pose(truth), flipped):
        r = refine_rear_plane(wall, det, start, twin.camera_model)
        assert not r.used and r.pose == start, r.reason
    r = refine_rear_plane(wall, det, flipped, twin.camera_model)
    assert "depth puts the trolley" in r.reason or "does not face" in r.reason or "yaw" in r.reason
    nothing = refine_rear_plane(np.full_like(image.depth, np.nan), det, flipped, twin.camera_model)
    assert nothing.reason == "no valid depth in the detection's box"  # not "does not face the camera"
    assert refine_rear_plane(image.depth, det, _pose(truth, dx=0.1), twin.camera_model).used  # real depth still fits


def test_a_half_turn_yaw_error_is_settled_by_the_panel(twin):
    # the network's yaw can be 180 deg off; the panel fits only one way round
    image, det, truth = _view(twin, 1.0, 0.05, 10.0)
    result = refine_rear_plane(image.depth, det, _pose(truth, 0.03, 0.02, 180.0), twin.camera_model)
    assert result.used, result.reason
    assert math.hypot(result.pose.x_m - truth.x, result.pose.y_m - truth.y) < 0.02
    assert abs(math.degrees(math.atan2(math.sin(result.pose.yaw_rad - truth.yaw), math.cos(result.pose.yaw_rad - truth.yaw)))) < 1.0


def test_a_trolley_seen_from_the_front_is_not_fitted(twin):
    image, det, truth = _view(twin, 1.0, 0.0, 180.0)
    for dyaw in (0.0, 180.0):
        result = refine_rear_plane(image.depth, det, _pose(truth, dyaw_deg=dyaw), twin.camera_model)
        assert not result.used, (dyaw, result.pose)


# luggage seeds whose front suitcase shows a face the plane fit takes for the panel, with the
# keypoint yaw half a turn off, when the grasp bar is not looked for (found by rendering)
FLAT_FRONTED = (2, 3)


@pytest.mark.parametrize("seed", FLAT_FRONTED)
@pytest.mark.parametrize("distance, lateral, yaw", [(0.9, 0.0, 0.0), (1.2, 0.1, -25.0)])
def test_a_loaded_trolley_s_front_is_not_taken_for_its_rear_panel(twin, seed, distance, lateral, yaw):
    """The suitcase's face goes on down to the deck where the rear has its grasp bar in front of
    open space: refused, so the executive tries the other end."""
    image, det, truth = _view(twin, distance, lateral, 180.0 + yaw, "occupied", seed)
    turned = _pose(truth, dyaw_deg=180.0)  # the network takes the front for the rear
    result = refine_rear_plane(image.depth, det, turned, twin.camera_model)
    assert not result.used and result.reason.startswith(NO_GRASP_BAR), result.reason
    assert result.pose == turned
    cued = refine_on_cue(image.depth, turned, twin.camera_model)
    assert not cued.used and cued.reason.startswith(NO_GRASP_BAR), cued.reason
    # the fit itself found the face: without the grasp bar test it would have been taken
    assert grasp_bar_check(image.depth, turned, twin.camera_model, load_trolley(), RearPlaneConfig()).startswith(NO_GRASP_BAR)


@pytest.mark.parametrize("seed", FLAT_FRONTED)
@pytest.mark.parametrize("distance, lateral, yaw", [(0.9, 0.0, 0.0), (1.2, 0.1, -25.0)])
def test_a_loaded_trolley_s_rear_panel_fits_with_its_grasp_bar_seen(twin, seed, distance, lateral, yaw):
    image, det, truth = _view(twin, distance, lateral, yaw, "occupied", seed)
    result = refine_rear_plane(image.depth, det, _pose(truth, 0.03, -0.02, 4.0), twin.camera_model)
    assert result.used, result.reason
    assert math.hypot(result.pose.x_m - truth.x, result.pose.y_m - truth.y) < 0.02
    assert grasp_bar_check(image.depth, result.pose, twin.camera_model, load_trolley(), RearPlaneConfig()) == ""


def test_the_grasp_bar_is_not_judged_where_the_band_below_the_panel_is_out_of_view_or_hidden(twin):
    image, det, truth = _view(twin, 0.6, 0.0, 0.0, "occupied", FLAT_FRONTED[0])  # docking: the bar below the image
    cfg, trolley, cam = RearPlaneConfig(), load_trolley(), twin.camera_model
    assert grasp_bar_check(np.full_like(image.depth, 5.0), _pose(truth), cam, trolley, cfg) == ""
    image, det, truth = _view(twin, 1.0, 0.0, 0.0, "occupied", FLAT_FRONTED[0])
    assert grasp_bar_check(image.depth, _pose(truth), cam, trolley, cfg) == ""
    wall = np.full_like(image.depth, 4.0)  # nothing at the bar's place, open space behind
    assert grasp_bar_check(wall, _pose(truth), cam, trolley, cfg).startswith(NO_GRASP_BAR)
    legs = np.full_like(image.depth, 0.4)  # something just in front of the camera hides the band
    assert grasp_bar_check(legs, _pose(truth), cam, trolley, cfg) == ""
    assert grasp_bar_check(np.full_like(image.depth, np.nan), _pose(truth), cam, trolley, cfg) == ""


def test_depth_of_the_wrong_kind_is_an_error(twin):
    cam = twin.camera_model
    with pytest.raises(ImageError, match="float"):
        check_depth(np.zeros((cam.height, cam.width), np.uint16), cam)
    with pytest.raises(ImageError, match="camera is 640x480"):
        check_depth(np.zeros((240, 320), np.float32), cam)
    with pytest.raises(ImageError, match=r"\(H, W\)"):
        check_depth(np.zeros((cam.height, cam.width, 1), np.float32), cam)


@pytest.mark.parametrize("dyaw", [35.0, -40.0])
def test_a_full_width_panel_outweighs_a_keypoint_yaw_35_to_40_deg_off(twin, dyaw):
    # the network's yaw is that far off now and then; a vertical plane across the panel's whole
    # width is the panel all the same
    image, det, truth = _view(twin, 0.9, 0.0, 5.0)
    result = refine_rear_plane(image.depth, det, _pose(truth, 0.03, -0.02, dyaw), twin.camera_model)
    assert result.used, result.reason
    assert result.lateral_from_plane
    assert math.hypot(result.pose.x_m - truth.x, result.pose.y_m - truth.y) < 0.02
    assert abs(math.degrees(math.atan2(math.sin(result.pose.yaw_rad - truth.yaw), math.cos(result.pose.yaw_rad - truth.yaw)))) < 1.0


def test_a_partial_fit_far_from_the_keypoint_yaw_is_refused(twin):
    # a corner of the view: the panel runs out of the image, so its edges do not vouch for it
    image, det, truth = _view(twin, 0.35, 0.12, 0.0)
    result = refine_rear_plane(image.depth, det, _pose(truth, dyaw_deg=35.0), twin.camera_model)
    assert not result.used and "keypoint yaw" in result.reason, result


def _yaw_error_deg(pose: TrolleyPose, truth: Pose2) -> float:
    return abs(math.degrees(math.atan2(math.sin(pose.yaw_rad - truth.yaw), math.cos(pose.yaw_rad - truth.yaw))))


@pytest.mark.parametrize("dyaw", [-45.0, 45.0])
def test_a_partial_fit_agreeing_with_the_expected_yaw_is_taken_though_the_keypoint_yaw_is_45_deg_off(twin, dyaw):
    # 1.1 m ahead and 23 cm aside the panel runs out of the image on the right and every keypoint
    # is out of view: the network's yaw goes 40-50 deg off. The executive's yaw, 8 deg off, is
    # reference enough for the fit (and, at +45 deg, where the keypoint region misses the image,
    # the place to look); one 30 deg off is not
    image, det, truth = _view(twin, 0.6, -0.23, -3.0)
    start = _pose(truth, 0.03, -0.04, dyaw)
    alone = refine_rear_plane(image.depth, det, start, twin.camera_model)
    assert not alone.used, alone
    result = refine_rear_plane(image.depth, det, start, twin.camera_model, prior_yaw=truth.yaw + math.radians(8.0))
    assert result.used and not result.lateral_from_plane, result.reason
    assert _yaw_error_deg(result.pose, truth) < 1.0
    assert abs((result.pose.xy - truth.as_array()[:2]) @ np.array([math.cos(truth.yaw), math.sin(truth.yaw)])) < 0.02  # range along the axis
    far = refine_rear_plane(image.depth, det, start, twin.camera_model, prior_yaw=truth.yaw + math.radians(30.0))
    assert not far.used, far


def test_the_pipeline_checks_a_detection_of_the_cued_trolley_against_the_cue_s_yaw(twin):
    # the same close view; the network's yaw 45 deg off, the executive's estimate 30 cm aside and
    # 10 deg off: the fit is taken with the cue, refused without, and a cue 0.8 m away is of
    # another trolley
    image, det, truth = _view(twin, 0.6, -0.23, -3.0)
    camera_yaw = math.degrees(math.atan2(*twin.camera_model.optical2base[1::-1, 2]))
    det = dataclasses.replace(det, yaw_target="camera", yaw_deg=math.degrees(truth.yaw) - 45.0 - camera_yaw, keypoint_conf=np.ones(6))
    perception = Perception(Given([det]), twin.camera_model)
    near = Pose2(truth.x + 0.05, truth.y + 0.3, truth.yaw + math.radians(10.0))
    far = Pose2(truth.x, truth.y + 0.8, truth.yaw)
    without, cued, other = (perception.process(0.0, image.rgb, image.depth, cue=c).rear_plane[0] for c in (None, near, far))
    assert not without.used and "keypoint yaw" in without.reason, without
    assert cued.used, cued.reason
    assert _yaw_error_deg(cued.pose, truth) < 1.0
    assert not other.used, other


def test_close_in_the_panel_is_fitted_where_the_cue_puts_it_with_no_detection(twin):
    # 0.5 m from the lens the handle is above the image and the network finds no trolley; the
    # executive's estimate of where it stands, a few cm and degrees off, is enough to fit the panel
    image, _, truth = _view(twin, 0.5, 0.03, 4.0)
    cue = Pose2(truth.x + 0.04, truth.y - 0.03, truth.yaw + math.radians(3.0))
    guess = TrolleyPose(cue.x, cue.y, cue.yaw, np.diag([0.05**2, 0.05**2, 0.05**2]), "rear_plane_cue", 0, 0.0)
    result = refine_on_cue(image.depth, guess, twin.camera_model)
    assert result.used and result.lateral_from_plane, result.reason
    p = result.pose
    assert math.hypot(p.x_m - truth.x, p.y_m - truth.y) < 0.02
    assert abs(math.degrees(math.atan2(math.sin(p.yaw_rad - truth.yaw), math.cos(p.yaw_rad - truth.yaw)))) < 1.0
    perception = Perception(Blind(), twin.camera_model)
    seen = perception.process(0.0, image.rgb, image.depth, cue=cue)
    assert seen.poses == () and seen.cue_fit is not None and seen.cue_fit.pose.method == "rear_plane_cue"
    assert math.hypot(seen.cue_fit.pose.x_m - truth.x, seen.cue_fit.pose.y_m - truth.y) < 0.02
    assert perception.process(0.0, image.rgb, image.depth).cue_fit is None  # no cue, no fit
    assert perception.process(0.0, image.rgb, image.depth, detect=False, cue=cue).cue_fit is None  # the network's frames only


def test_a_cue_where_no_panel_stands_gives_no_fit(twin):
    # the trolley was taken away, or the estimate is of something else: a cue beside the
    # trolley, or the same cue over empty depth, fits nothing
    image, _, truth = _view(twin, 0.8, 0.0, 0.0)
    for dy in (0.6, -0.6):
        guess = _pose(Pose2(truth.x, truth.y + dy, truth.yaw))
        result = refine_on_cue(image.depth, guess, twin.camera_model)
        assert not result.used, (dy, result.pose)
    empty = refine_on_cue(np.full_like(image.depth, np.nan), _pose(truth), twin.camera_model)
    assert not empty.used and "valid depth" in empty.reason
    behind = refine_on_cue(image.depth, _pose(Pose2(-2.0, 0.0, 0.0)), twin.camera_model)
    assert not behind.used


def _panel_1_2_m_ahead(twin) -> float:
    """x (world) of a trolley's origin that puts its rear panel 1.2 m ahead of the camera."""
    return ROBOT[0] + twin.camera_model.optical2base[0, 3] + 1.2 - load_trolley().panel_rear_face_x_m()


def _render_trolleys(twin, scene):
    """The depth of ``scene`` from the robot's start, the trolleys' poses (base_link) and a
    detection that says nothing (the fit goes on the pose it is given)."""
    twin.reset(0, scene)
    image = twin.render()
    truth = twin.truth()
    rels = [truth.robot.inverse().compose(t.pose) for t in truth.trolleys]
    det = Detection(
        box=np.array([0.0, 0.0, 640.0, 480.0]),
        score=0.9,
        keypoints=np.zeros((6, 2)),
        keypoint_conf=np.zeros(6),
        yaw_probs=np.full(360, 1 / 360),
        yaw_deg=0.0,
        yaw_sigma_deg=5.0,
        yaw_target="observation",
    )
    return image.depth, rels, det


@pytest.mark.parametrize("between", [0.47, 0.28])
def test_two_coplanar_panels_side_by_side_are_not_fitted_as_one_between_them(twin, between):
    """A row of trolleys 0.75 m apart: their rear panels are one plane with a 0.23 m gap. An
    estimate between two of them once put the fit's region over a piece of each, the inliers
    spanned the region, and the "full width" panel stood where the estimate was (clutter/
    row_of_three_s0 under d435i docked 22 cm off). The fit takes one face, and the centre it
    gives is a trolley's."""
    x = _panel_1_2_m_ahead(twin)
    row = (TrolleyPlacement(Pose2Config((x, 0.0), 0.0), "idle", "steel_blue"), TrolleyPlacement(Pose2Config((x, 0.75), 0.0), "idle", "steel_blue"))
    depth, rels, det = _render_trolleys(twin, dataclasses.replace(_scene(x, 0.0, 0.0), trolleys=row))
    guess = _pose(Pose2(rels[0].x, rels[0].y + between, 0.0))
    result = refine_rear_plane(depth, det, guess, twin.camera_model)
    nearest = min(abs(result.pose.y_m - r.y) for r in rels)
    if result.used and result.lateral_from_plane:
        assert nearest < 0.03, (result.pose.y_m, [r.y for r in rels])
    else:
        assert abs(result.pose.y_m - guess.y_m) < 1e-9 or nearest < 0.03  # the estimate kept, or moved onto a panel


def test_a_post_in_front_of_the_panel_s_middle_does_not_split_it(twin):
    """What hides a strip of the panel stands in front of its plane: the panel is still one face,
    and its two side edges still place it."""
    x = _panel_1_2_m_ahead(twin)
    panel_x = x + load_trolley().panel_rear_face_x_m()
    depth, (rel,), det = _render_trolleys(twin, dataclasses.replace(_scene(x, 0.0, 0.0), pillars=(PillarConfig((panel_x - 0.35, 0.0), 0.05),)))
    result = refine_rear_plane(depth, det, _pose(rel, 0.0, 0.05), twin.camera_model)
    assert result.used and result.lateral_from_plane, result.reason
    assert abs(result.pose.y_m - rel.y) < 0.02
