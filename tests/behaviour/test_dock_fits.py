"""The dock target carried through odometry drift: a trolley that stands still, fits taken on the way."""

import math

import numpy as np
import pytest

from trolleybot.behaviour.dock_fits import DockDriftConfig, DockFits
from trolleybot.frames import Pose2

CFG = DockDriftConfig(window=20, min_fits=5, min_span_m=0.15, turn_floor_deg_per_m=2.0, turn_max_deg_per_m=10.0)
TROLLEY = Pose2(2.0, 0.3, math.radians(5.0))


def _drive(turn_per_m: float, scale: float, s_end: float = 1.0, ds: float = 0.01):
    """Odometry poses (map) and the trolley as fitted from each, for a robot driving straight in truth.

    Odometry turns by ``turn_per_m`` rad and overstates distance by ``scale`` per metre driven.
    """
    true_pose, odo = Pose2(0.0, 0.0, 0.0), Pose2(0.0, 0.0, 0.0)
    out = []
    for i in range(int(round(s_end / ds)) + 1):
        seen = true_pose.inverse().compose(TROLLEY)  # what the camera measures: exact, relative
        out.append((i * ds, odo, odo.compose(seen)))
        true_pose = true_pose.compose(Pose2(ds, 0.0, 0.0))
        odo = odo.compose(Pose2(ds * (1 + scale), 0.0, turn_per_m * ds))
    return out


def _plain_average(drive) -> Pose2:
    """What docking used before the drift model: median position, mean yaw of the fits."""
    return Pose2(float(np.median([f.x for _, _, f in drive])), float(np.median([f.y for _, _, f in drive])), float(np.mean([f.yaw for _, _, f in drive])))


def _error(a: Pose2, b: Pose2) -> tuple[float, float]:
    return math.hypot(a.x - b.x, a.y - b.y), abs(math.degrees(math.atan2(math.sin(a.yaw - b.yaw), math.cos(a.yaw - b.yaw))))


@pytest.mark.parametrize("turn_deg_per_m", [3.2, -2.5, 8.0])
def test_fits_carried_to_the_end_of_the_dock_match_the_trolley_seen_from_there(turn_deg_per_m):
    drive = _drive(math.radians(turn_deg_per_m), 0.0)
    s_end, odo_end, seen_end = drive[-1]
    fits = DockFits(CFG)
    for s, odo, fit in drive[::10][:7]:  # fits every 10 cm up to 0.6 m: the last 0.4 m is blind
        fits.add(fit, odo, s)
    est = fits.estimate(s_end, (odo_end.x, odo_end.y))
    pos, yaw = _error(est.target, seen_end)
    assert pos < 0.002 and yaw < 0.05, (pos, yaw)
    assert est.turn_rad_per_m == pytest.approx(math.radians(turn_deg_per_m), abs=1e-3)
    assert est.fits == 7
    # the plain average of the same fits is what docking used before: centimetres off
    plain = _plain_average(drive[::10][:7])
    assert _error(plain, seen_end)[0] > 0.008 or _error(plain, seen_end)[1] > 0.8


def test_a_turn_below_the_floor_or_a_common_scale_error_is_not_carried():
    # 1 deg/m is what nominal odometry's random walk reads over a dock: averaging is the better bet
    for turn, scale in ((math.radians(1.0), 0.0), (0.0, 0.02)):
        drive = _drive(turn, scale)
        fits = DockFits(CFG)
        for s, odo, fit in drive[::10][:7]:
            fits.add(fit, odo, s)
        assert fits.turn_rate() == 0.0
        est = fits.estimate(1.0, (drive[-1][1].x, drive[-1][1].y))
        plain = _plain_average(drive[::10][:7])
        assert _error(est.target, plain)[0] < 1e-9 and _error(est.target, plain)[1] < 1e-6


def test_without_drift_noise_stays_below_the_floor_and_the_estimate_is_the_average():
    rng = np.random.default_rng(0)
    drive = _drive(0.0, 0.0)
    fits = DockFits(CFG)
    for s, odo, fit in drive[::5][:13]:
        fits.add(Pose2(fit.x + rng.normal(0, 0.002), fit.y + rng.normal(0, 0.002), fit.yaw + math.radians(rng.normal(0, 0.05))), odo, s)
    est = fits.estimate(1.0, (1.0, 0.0))
    assert est.turn_rad_per_m == 0.0
    pos, yaw = _error(est.target, TROLLEY)
    assert pos < 0.002 and yaw < 0.05


def test_fits_from_one_place_give_no_slope_and_none_at_all_is_an_error():
    fits = DockFits(CFG)
    for k in range(6):
        fits.add(Pose2(2.0, 0.3 + 0.001 * k, 0.1 * k), Pose2(0.0, 0.0, 0.0), 0.0)  # the staging pose: no travel
    assert fits.turn_rate() == 0.0
    assert len(fits) == 6
    fits.clear()
    with pytest.raises(ValueError, match="no rear-plane fit"):
        fits.estimate(1.0, (1.0, 0.0))
