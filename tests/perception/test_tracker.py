"""The trolley tracker: stable identities, fusion, gating, ageing."""

import math

import numpy as np
import pytest

from trolleybot.frames import Pose2
from trolleybot.perception.localise import TrolleyPose
from trolleybot.perception.tracker import Tracker, TrackerConfig, pose_to_odom


def _m(x, y, yaw=0.0, sigma=0.05):
    return TrolleyPose(x, y, yaw, np.diag([sigma**2, sigma**2, math.radians(3) ** 2]), "umcp", 6, 0.9)


def test_two_trolleys_keep_their_ids_while_the_robot_moves():
    rng = np.random.default_rng(0)
    world = [(5.0, 1.0, 0.3), (6.0, -1.5, -2.0)]
    tracker = Tracker()
    ids = None
    for k in range(20):
        robot = Pose2(0.1 * k, 0.02 * k, 0.01 * k)  # base_link in odom
        inv = robot.inverse()
        meas = []
        for x, y, yaw in world[:: (1 if k % 2 else -1)]:  # measurement order changes every frame
            p = inv.transform_points(np.array([[x, y]]))[0] + rng.normal(0, 0.03, 2)
            meas.append(_m(p[0], p[1], yaw - robot.yaw + rng.normal(0, 0.02)))
        tracks = tracker.update(0.1 * k, meas, robot)
        by_pos = sorted(tracks, key=lambda t: t.mean[0])
        if ids is None and len(tracks) == 2:
            ids = [t.id for t in by_pos]
        if ids is not None:
            assert [t.id for t in by_pos] == ids
    assert len(tracker.confirmed()) == 2
    for tr, (x, y, yaw) in zip(sorted(tracker.confirmed(), key=lambda t: t.mean[0]), world, strict=True):
        assert np.hypot(tr.mean[0] - x, tr.mean[1] - y) < 0.03
        assert abs(math.atan2(math.sin(tr.mean[2] - yaw), math.cos(tr.mean[2] - yaw))) < 0.03
        assert tr.covariance[0, 0] < 0.05**2


def test_a_far_measurement_starts_a_new_track_and_old_tracks_age_out():
    tracker = Tracker()
    tracker.update(0.0, [_m(3.0, 0.0)], Pose2(0, 0, 0))
    tracker.update(0.1, [_m(3.0, 0.0)], Pose2(0, 0, 0))
    tracker.update(0.2, [_m(6.0, 2.0)], Pose2(0, 0, 0))
    assert len(tracker.tracks) == 2 and len(tracker.confirmed()) == 1
    tracker.update(10.0, [], Pose2(0, 0, 0))
    assert tracker.tracks == []


def test_yaw_wraps_and_time_must_not_go_back():
    tracker = Tracker()
    tracker.update(0.0, [_m(3.0, 0.0, math.pi - 0.01)], Pose2(0, 0, 0))
    tracks = tracker.update(0.1, [_m(3.0, 0.0, -math.pi + 0.01)], Pose2(0, 0, 0))
    assert len(tracks) == 1 and abs(abs(tracks[0].mean[2]) - math.pi) < 0.02
    with pytest.raises(ValueError, match="backwards"):
        tracker.update(0.05, [], Pose2(0, 0, 0))


def test_pose_to_odom_rotates_position_yaw_and_covariance():
    z, r = pose_to_odom(TrolleyPose(1.0, 0.0, 0.0, np.diag([0.04, 0.01, 0.001]), "umcp", 6, 1.0), Pose2(1.0, 2.0, math.pi / 2))
    assert np.allclose(z, [1.0, 3.0, math.pi / 2])
    assert np.allclose(np.diag(r), [0.01, 0.04, 0.001])


def test_forget_near_drops_the_tracks_of_a_trolley_picked_up():
    tr = Tracker(TrackerConfig(confirm_hits=1))
    base = Pose2(0.0, 0.0, 0.0)
    tr.update(0.0, [_m(2.0, 0.0), _m(5.0, 1.0)], base)
    assert len(tr.confirmed()) == 2
    gone = tr.forget_near(np.array([2.1, 0.0]), 0.5)
    assert len(gone) == 1 and [t.pose.x for t in tr.confirmed()] == [pytest.approx(5.0)]


def test_two_tracks_of_one_trolley_merge_keeping_the_old_id_and_the_precise_state():
    tr = Tracker(TrackerConfig(confirm_hits=1, gate_chi2=1.0))
    base = Pose2(0.0, 0.0, 0.0)
    for k in range(3):  # far, biased views
        tr.update(0.1 * k, [_m(3.0, 0.0, sigma=0.05)], base)
    # a close, precise view of the same trolley: outside the gate, so it starts a track, which merges
    tr.update(0.4, [_m(3.25, 0.1, sigma=0.005)], base)
    assert len(tr.tracks) == 1
    merged = tr.tracks[0]
    assert merged.id == 1 and merged.confirmed and merged.hits == 4
    assert merged.mean[0] == pytest.approx(3.25)
    assert merged.absorbed == {2}  # the close view's track: whoever followed it finds this one


def test_a_keypoint_yaw_half_a_turn_off_is_read_as_the_same_trolley_but_a_depth_fit_is_not():
    tr = Tracker(TrackerConfig(confirm_hits=1))
    base = Pose2(0.0, 0.0, 0.0)
    for k in range(3):
        tr.update(0.1 * k, [_m(3.0, 0.0, 0.5)], base)
    tr.update(0.4, [_m(3.0, 0.0, 0.5 + math.pi - 0.1)], base)  # front/rear confusion of the network
    assert len(tr.tracks) == 1 and abs(tr.tracks[0].mean[2] - 0.5) < 0.06
    fit = TrolleyPose(3.0, 0.0, 0.5 + math.pi, np.diag([1e-4, 1e-4, 1e-4]), "rear_plane", 6, 0.9)
    tr.update(0.5, [fit], base)  # the panel says the other way round: that wins the merge
    assert len(tr.tracks) == 1 and tr.tracks[0].id == 1
    assert abs(math.atan2(math.sin(tr.tracks[0].mean[2] - (0.5 + math.pi)), math.cos(tr.tracks[0].mean[2] - (0.5 + math.pi)))) < 0.05
