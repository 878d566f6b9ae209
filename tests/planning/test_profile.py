"""Ruckig time parameterisation of planned paths."""

import math

import numpy as np
import pytest

from trolleybot.planning.profile import ProfileLimits, split_segments, time_parameterise

LIM = ProfileLimits(0.6, 0.5, 2.0, 1.2, 2.0, 8.0)
DT = 0.05


def _line(x0, x1, yaw, n=30):
    xs = np.linspace(x0, x1, n)
    return np.column_stack((xs, np.zeros(n), np.full(n, yaw)))


def test_a_straight_line_starts_and_ends_at_rest_within_the_limits():
    tr = time_parameterise(_line(0.0, 3.0, 0.0), LIM, DT)
    assert tr.v[0] == 0 and abs(tr.v[-1]) < 1e-9
    assert np.allclose(tr.poses[-1], [3.0, 0.0, 0.0], atol=1e-9)
    assert tr.v.max() <= LIM.v_max_m_s + 1e-9
    assert np.abs(np.diff(tr.v) / DT).max() <= LIM.a_max_m_s2 + 1e-6
    assert 3.0 / LIM.v_max_m_s < tr.duration_s < 3.0 / LIM.v_max_m_s + 3.0
    assert np.all(np.diff(tr.t) > 0)


def test_a_reversing_piece_has_negative_speed_and_the_cusp_is_a_stop():
    fwd = _line(0.0, 1.0, 0.0, 20)
    back = _line(1.0, 0.2, 0.0, 20)[1:]  # same heading, moving backwards
    pieces = split_segments(np.vstack((fwd, back)))
    assert [d for _, d in pieces] == [1, -1]
    tr = time_parameterise(np.vstack((fwd, back)), LIM, DT)
    assert tr.v.min() < -0.1 and tr.v.max() > 0.1
    assert tr.v.min() >= -LIM.v_reverse_max_m_s - 1e-9  # reversing keeps to its own, lower limit
    cusp = np.argmin(np.abs(tr.poses[:, 0] - 1.0))
    assert abs(tr.v[cusp]) < 1e-6
    assert tr.poses[-1, 0] == pytest.approx(0.2)


def test_a_turn_in_place_is_an_angular_profile():
    path = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, math.pi / 2]])
    tr = time_parameterise(path, LIM, DT)
    assert np.allclose(tr.v, 0) and tr.omega.max() <= LIM.omega_max_rad_s + 1e-9
    assert tr.poses[-1, 2] == pytest.approx(math.pi / 2)


def test_bad_paths_are_rejected():
    with pytest.raises(ValueError, match=r"\(N >= 2, 3\)"):
        time_parameterise(np.zeros((1, 3)), LIM, DT)


def test_a_curve_slows_the_reference_only_where_it_bends():
    # 2 m straight, a quarter circle of 0.25 m radius, 2 m straight
    straight = _line(0.0, 2.0, 0.0, 41)
    phi = np.linspace(0.0, math.pi / 2, 25)[1:]
    arc = np.column_stack((2.0 + 0.25 * np.sin(phi), 0.25 - 0.25 * np.cos(phi), phi))
    out = np.column_stack((np.full(40, 2.25), 0.25 + np.linspace(0.05, 2.0, 40), np.full(40, math.pi / 2)))
    tr = time_parameterise(np.vstack((straight, arc, out)), LIM, DT)
    assert tr.v.max() == pytest.approx(LIM.v_max_m_s, abs=0.01)  # the straights run at full speed
    on_arc = (tr.poses[:, 0] > 2.02) & (tr.poses[:, 1] < 0.23)
    assert tr.v[on_arc].max() <= LIM.omega_max_rad_s * 0.25 + 0.02  # v * curvature <= omega_max there
    assert np.abs(np.diff(tr.v) / DT).max() <= LIM.a_max_m_s2 + 0.05
    assert tr.v[0] == 0 and abs(tr.v[-1]) < 1e-9
    assert np.allclose(tr.poses[-1, :2], [2.25, 2.25], atol=1e-6)
    # one cap for the whole piece (the old way) would take at least this long
    assert tr.duration_s < (4.0 + math.pi / 8) / (LIM.omega_max_rad_s * 0.25)


def test_a_tight_curve_shorter_than_the_speed_grid_takes_finite_time():
    # a Reeds-Shepp manoeuvre for a few cm of lateral shift has curved pieces of millimetres;
    # with only its two ends on the speed grid, both at rest, its duration was unbounded
    poses = np.array([[0.0, 0.0, 0.0], [0.004, 0.0005, 0.25]])
    traj = time_parameterise(poses, LIM, 0.05)
    assert traj.t[-1] < 1.0
    assert np.allclose(traj.poses[-1], poses[-1], atol=1e-9)
