"""Odometry from wheel travel and the gyro: the heading follows the gyro, its offset is taken
standing, bad inputs are named."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from trolleybot.frames import Pose2
from trolleybot.planning.odometry import OdometryError, WheelGyroOdometry, load_odometry

DT = 0.05


def _drive(odo: WheelGyroOdometry, t0: float, seconds: float, v: float, wheel_turn: float, gyro: float, wheel: Pose2, rng=None, noise=0.0):
    """Feed ``seconds`` of driving at ``v`` whose wheels say it turns at ``wheel_turn`` and whose
    gyro reads ``gyro`` (rad/s, plus white noise of ``noise``); returns the end time and wheel pose."""
    t = t0
    for _ in range(round(seconds / DT)):
        t += DT
        wheel = wheel.compose(Pose2(v * DT, 0.0, wheel_turn * DT))
        g = gyro + (rng.normal() * noise if rng is not None else 0.0)
        odo.update(t, wheel, (v, wheel_turn), g)
    return t, wheel


def test_a_wheel_that_reads_long_bends_wheel_odometry_but_not_the_gyro_s_heading():
    # one wheel 1 % long: the wheels say the robot turns 0.03 rad per metre while it drives straight
    offset = math.radians(0.8)
    fused, wheels_only = WheelGyroOdometry(load_odometry()), WheelGyroOdometry(dataclasses.replace(load_odometry(), use_gyro=False))
    for odo in (fused, wheels_only):
        t, wheel = _drive(odo, 0.0, 2.0, 0.0, 0.0, offset, Pose2(0.0, 0.0, 0.0))  # standing first: the offset is taken
        _drive(odo, t, 10.0, 0.7, 0.7 * 0.03, offset, wheel)  # 7 m straight
    assert fused.offset_known and fused.offset_rad_s == pytest.approx(offset, abs=1e-9)
    assert abs(fused.pose.y) < 1e-6 and fused.pose.x == pytest.approx(7.0, abs=1e-3) and abs(fused.pose.yaw) < 1e-9
    assert wheels_only.pose.y > 0.6  # the curve a 1 % wheel error draws in 7 m
    assert math.degrees(wheels_only.pose.yaw) == pytest.approx(12.0, abs=0.1)


def test_the_offset_is_the_mean_rate_standing_and_standing_does_not_turn():
    rng = np.random.default_rng(3)
    odo = WheelGyroOdometry(load_odometry())
    noise = 2.4e-4 / math.sqrt(DT)  # the configured gyro's noise over a control period
    t, wheel = _drive(odo, 0.0, 0.3, 0.0, 0.0, 0.02, Pose2(0.0, 0.0, 0.0), rng, noise)
    assert not odo.offset_known  # shorter than still_min_s
    t, wheel = _drive(odo, t, 3.0, 0.0, 0.0, 0.02, wheel, rng, noise)
    assert odo.offset_known and odo.offset_rad_s == pytest.approx(0.02, abs=3 * noise / math.sqrt(50))
    assert odo.pose.yaw == 0.0  # 3.3 s at 1.1 deg/s of offset: not integrated
    # a turn in place of 90 deg read by the gyro (with the offset); the wheels say 95 deg
    t, wheel = _drive(odo, t, 2.0, 0.0, math.radians(47.5), math.radians(45.0) + 0.02, wheel)
    assert math.degrees(odo.pose.yaw) == pytest.approx(90.0, abs=0.2)


def test_a_gyro_rate_that_is_not_finite_falls_back_to_the_wheels_and_bad_wheel_odometry_is_refused():
    odo = WheelGyroOdometry(load_odometry())
    odo.update(0.0, Pose2(0.0, 0.0, 0.0), (0.0, 0.0), 0.0)
    odo.update(DT, Pose2(0.02, 0.0, 0.01), (0.4, 0.2), float("nan"))
    assert odo.gyro_rejected == 1 and odo.pose.yaw == pytest.approx(0.01)
    with pytest.raises(OdometryError, match="non-finite"):
        odo.update(2 * DT, Pose2(float("nan"), 0.0, 0.0), (0.0, 0.0), 0.0)
    with pytest.raises(OdometryError, match="backwards"):
        odo.update(0.0, Pose2(0.02, 0.0, 0.01), (0.0, 0.0), 0.0)


def test_the_shipped_config_loads_and_uses_the_gyro():
    cfg = load_odometry()
    assert cfg.use_gyro and cfg.still_min_s > 0
