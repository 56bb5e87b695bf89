import numpy as np
import pytest
from scipy.optimize import brentq

from lincoulomb.core.kepler import kepler_eccentric_anomaly

RNG = np.random.default_rng(9)


@pytest.mark.parametrize("e", [0.0, 1e-9, 0.3, 0.9, 0.984, 0.999999, 1 - 1e-13])
def test_kepler_against_bracketing(e):
    # Kepler's equation against an independent bracketed root on [M - e, M + e]
    mean = RNG.uniform(-np.pi, np.pi, 60)
    got = kepler_eccentric_anomaly(mean, e)
    expected = [brentq(lambda x: x - e * np.sin(x) - m, m - e - 1e-12, m + e + 1e-12, xtol=1e-15) for m in mean]
    np.testing.assert_allclose(got, expected, atol=2e-8 if e > 0.999 else 1e-12)
    assert np.max(np.abs(got - e * np.sin(got) - mean)) < 1e-13
