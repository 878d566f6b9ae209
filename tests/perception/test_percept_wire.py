"""A Percept through the flat records the ROS nodes exchange, and back."""

from __future__ import annotations

import numpy as np

from trolleybot.perception.localise import TrolleyPose
from trolleybot.perception.percept_wire import REAR_REASONS, obstacles_to_records, percept_from_records, trolleys_to_records
from trolleybot.perception.pipeline import Percept
from trolleybot.perception.rear_plane import FACING_AWAY, RearPlaneResult


def _pose(x, method="umcp"):
    cov = np.array([[0.04, 0.01, 0.002], [0.01, 0.09, -0.003], [0.002, -0.003, 0.01]])
    return TrolleyPose(x, -0.5, 0.3, cov, method, 5, 0.87)


def test_poses_covariances_and_rear_plane_outcomes_survive_the_round_trip():
    a, b = _pose(1.2, "rear_plane"), _pose(4.0)
    rear = (RearPlaneResult(a, True, "", 0.93, 1800, True), RearPlaneResult(b, False, "trolley at 4.00 m, beyond 2.0 m", 0.0, 0))
    obstacles = np.array([[1.0, 2.0], [3.0, -1.5]])
    p = Percept(12.5, (a, b), (), obstacles, rear, True)
    back = percept_from_records(12.5, trolleys_to_records(p), obstacles_to_records(p))
    assert back.network and back.t == 12.5 and len(back.poses) == 2
    for got, want in zip(back.poses, p.poses, strict=True):
        assert np.isclose(got.x_m, want.x_m) and np.isclose(got.yaw_rad, want.yaw_rad)
        assert np.allclose(got.covariance, want.covariance, atol=1e-7) and got.method == want.method
        assert got.keypoints_used == 5 and np.isclose(got.score, 0.87)
    assert back.rear_plane[0].used and back.rear_plane[0].lateral_from_plane and np.isclose(back.rear_plane[0].inlier_ratio, 0.93)
    assert not back.rear_plane[1].used and back.rear_plane[1].reason == "the trolley is beyond the rear-plane range"
    assert np.allclose(back.obstacles, obstacles)


def test_reasons_map_to_their_table_entry_or_other():
    pose = _pose(1.0)
    for reason, want in ((FACING_AWAY, FACING_AWAY), ("plane yaw differs from the keypoint yaw by 31.0 deg", "plane yaw differs from the keypoint yaw"), ("something new", "other")):
        p = Percept(0.0, (pose,), (), np.zeros((0, 2)), (RearPlaneResult(pose, False, reason, 0.0, 0),), True)
        assert percept_from_records(0.0, trolleys_to_records(p), None).rear_plane[0].reason == want
    assert REAR_REASONS[0] == "" and REAR_REASONS[-1] == "other"


def test_a_frame_without_the_network_has_obstacles_only():
    p = Percept(3.0, (), (), np.array([[0.5, 0.1]]), (), False)
    back = percept_from_records(3.0, None, obstacles_to_records(p))
    assert not back.network and back.poses == () and back.obstacles.shape == (1, 2)
    empty = percept_from_records(3.0, trolleys_to_records(Percept(3.0, (), (), np.zeros((0, 2)))), None)
    assert empty.network and empty.poses == () and empty.obstacles.shape == (0, 2)


def test_a_late_percept_is_carried_to_where_the_robot_is_now():
    import math

    from trolleybot.frames import Pose2
    from trolleybot.perception.pipeline import percept_moved

    cov = np.diag([0.04, 0.01, 0.001])
    pose = TrolleyPose(2.0, 0.0, 0.0, cov, "rear_plane", 6, 0.9)
    p = Percept(1.0, (pose,), (), np.array([[1.0, 1.0]]), (RearPlaneResult(pose, True, "", 0.9, 100, True),), True)
    # since the frame the robot drove 0.5 m ahead and turned 90 deg left: base_link then -> now
    odom_then, odom_now = Pose2(0.0, 0.0, 0.0), Pose2(0.5, 0.0, math.pi / 2)
    moved = percept_moved(p, odom_now.inverse().compose(odom_then))
    q = moved.poses[0]
    assert np.allclose([q.x_m, q.y_m, q.yaw_rad], [0.0, -1.5, -math.pi / 2])
    assert np.allclose(q.covariance[:2, :2], np.diag([0.01, 0.04]))  # the axes swapped
    assert np.allclose(moved.obstacles, [[1.0, -0.5]])
    assert moved.rear_plane[0].pose == q and moved.rear_plane[0].used
    same = percept_moved(p, Pose2(0.0, 0.0, 0.0))
    assert np.allclose([same.poses[0].x_m, same.poses[0].y_m], [2.0, 0.0])


def test_a_cued_panel_fit_travels_as_the_last_trolley_and_is_carried_with_the_robot():
    import math

    import pytest

    from trolleybot.frames import Pose2
    from trolleybot.perception.percept_wire import WireError
    from trolleybot.perception.pipeline import percept_moved

    seen = _pose(1.2)
    cued = _pose(0.9, "rear_plane_cue")
    p = Percept(2.0, (seen,), (), np.zeros((0, 2)), (RearPlaneResult(seen, False, FACING_AWAY, 0.0, 0),), True, cue_fit=RearPlaneResult(cued, True, "", 0.88, 900, True))
    records = trolleys_to_records(p)
    assert len(records) == 2 and records[-1]["method"] == 3
    back = percept_from_records(2.0, records, None)
    assert len(back.poses) == 1 and back.poses[0].method == "umcp" and len(back.rear_plane) == 1
    got = back.cue_fit
    assert got is not None and got.used and got.lateral_from_plane and got.pose.method == "rear_plane_cue"
    assert np.isclose(got.pose.x_m, 0.9) and np.allclose(got.pose.covariance, cued.covariance, atol=1e-7)
    assert percept_from_records(2.0, trolleys_to_records(Percept(2.0, (seen,), (), np.zeros((0, 2)))), None).cue_fit is None
    bad = records.copy()
    bad[-1]["rear_used"] = 0  # a cued fit is sent only when used: anything else is not a percept
    with pytest.raises(WireError, match="rear_plane_cue"):
        percept_from_records(2.0, bad, None)
    moved = percept_moved(back, Pose2(0.5, 0.0, math.pi / 2).inverse())
    assert np.allclose([moved.cue_fit.pose.x_m, moved.cue_fit.pose.y_m], [-0.5, -0.4]) and moved.cue_fit.used
