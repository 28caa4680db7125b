"""quatasc.controller.AdaptiveForceGain: a sampled force loop on a noisy spring keeps its
bandwidth whatever the stiffness; bad settings raise ValueError; NaN changes nothing."""
import math

import numpy as np
import pytest

from quatasc.controller import AdaptiveForceGain

H = 0.004  # [s]
FIXED = 5.0e-4  # [m/(N s)]: 5 rad/s on 1e4 N/m


def press(k, seed=5):
    """Contact at 3 N, F_d = 5 N for 2 s; returns the estimator and the final force."""
    rng = np.random.default_rng(seed)
    g = AdaptiveForceGain(bandwidth=5.0, k_min=2.0e3, k_max=1.0e5, min_step=1.0e-6, contact=1.0)
    y = -3.0 / k
    for _ in range(500):
        f = k * -y + rng.normal(0.0, 0.2)
        y += g.update(f, y, FIXED) * (f - 5.0) * H
    return g, k * -y


@pytest.mark.parametrize("k", [2.5e3, 1.0e4, 4.0e4])
def test_identifies_the_stiffness(k):
    g, final = press(k)
    assert g.identified
    assert g.stiffness == pytest.approx(k, rel=0.1)
    assert g.gain(FIXED) == pytest.approx(5.0 / k, rel=0.1)
    assert final == pytest.approx(5.0, abs=0.2)


def test_nan_changes_nothing():
    g, _ = press(1.0e4)
    k, gain = g.stiffness, g.gain(FIXED)
    assert g.update(math.nan, 0.0, FIXED) == gain
    assert g.stiffness == k


def test_bad_settings_raise():
    with pytest.raises(ValueError, match="k_min < k_max"):
        AdaptiveForceGain(bandwidth=5.0, k_min=1.0e4, k_max=1.0e3, min_step=1e-6, contact=1.0)
    with pytest.raises(ValueError, match="forgetting"):
        AdaptiveForceGain(bandwidth=5.0, k_min=1.0e3, k_max=1.0e4, min_step=1e-6, contact=1.0, forgetting=1.5)
