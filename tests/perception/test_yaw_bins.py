"""Circular-Gaussian yaw targets and their soft-argmax decoding."""

import numpy as np
import pytest

from trolleybot.perception.yaw_bins import (
    YAW_BINS,
    angular_error_deg,
    decode,
    gaussian_targets,
    onehot_targets,
    wrap_deg,
)


@pytest.mark.parametrize("yaw", [0.0, 0.4, 45.3, 179.5, 180.0, -179.5, -90.25, 359.0, 359.6, -0.3])
def test_gaussian_target_decodes_back_to_its_yaw(yaw):
    t = gaussian_targets(np.array([yaw]), sigma_deg=3.0)
    assert t.shape == (1, YAW_BINS)
    assert t.sum() == pytest.approx(1.0, abs=1e-6)
    est, sigma = decode(t)
    assert angular_error_deg(est[0], yaw) < 0.01
    assert sigma[0] == pytest.approx(3.0, rel=0.05)


def test_target_wraps_around_zero():
    t = gaussian_targets(np.array([359.5]), sigma_deg=2.0)[0]
    # bins 359 and 0 are each half a degree away, and mirror bins either side hold equal mass
    assert t[359] == pytest.approx(t[0], rel=1e-6)
    assert t[358] == pytest.approx(t[1], rel=1e-6)
    assert t[180] < 1e-12


def test_onehot_picks_the_nearest_bin_and_wraps():
    t = onehot_targets(np.array([359.7, -0.4, 10.2]))
    assert t.argmax(1).tolist() == [0, 0, 10]
    assert (t.sum(1) == 1).all()


def test_decode_ignores_a_second_mode():
    p = 0.6 * gaussian_targets(np.array([30.0]), 3.0) + 0.4 * gaussian_targets(np.array([210.0]), 3.0)
    est, _ = decode(p)
    assert angular_error_deg(est[0], 30.0) < 0.05


def test_decode_rejects_wrong_bin_count():
    with pytest.raises(ValueError, match="360 bins"):
        decode(np.ones((1, 36)) / 36)


def test_wrap_and_error_across_the_seam():
    assert wrap_deg(np.array([180.0, -180.0, 190.0, 540.0])).tolist() == [180.0, 180.0, -170.0, 180.0]
    assert angular_error_deg(359.0, 1.0) == pytest.approx(2.0)
    assert angular_error_deg(-179.0, 179.0) == pytest.approx(2.0)


def test_sigma_must_be_positive():
    with pytest.raises(ValueError, match="sigma"):
        gaussian_targets(np.array([0.0]), 0.0)
