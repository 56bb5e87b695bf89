import math

import numpy as np
import pytest

from lincoulomb import ParameterError, TwoCraftFormation
from lincoulomb.core.constants import MU_EARTH
from lincoulomb.tether.formation import equal_magnitude_charges, reference_charge_product

TABLE1 = dict(m1=150.0, m2=150.0, separation=25.0, orbit_rate=7.2915e-5)


def test_table1_reference_charge():
    f = TwoCraftFormation(**TABLE1)
    assert f.reference_charge_product * 1e12 == pytest.approx(-2.07911, abs=5e-6)


def test_table1_equal_magnitude_charges():
    q1, q2 = TwoCraftFormation(**TABLE1).reference_charges
    assert q1 * 1e6 == pytest.approx(1.4419, abs=5e-5)
    assert q2 == -q1


def test_reference_charge_balances_both_craft_for_unequal_masses():
    # Eqs. (6a) and (6b): the Coulomb force cancels 3 Omega^2 x_i on each craft.
    m1, m2, length, w = 120.0, 340.0, 18.0, 1.1e-4
    f = TwoCraftFormation(m1, m2, length, w)
    q = f.reference_charge_product
    x1, x2 = f.nadir_positions
    assert x1 - x2 == pytest.approx(length)
    assert m1 * x1 + m2 * x2 == pytest.approx(0.0, abs=1e-12)
    # Coulomb acceleration on craft i along +x: (k_c/m_i) q (x_i - x_j)/L^3
    k = f.coulomb_constant
    assert k / m1 * q * (x1 - x2) / length**3 + 3 * w**2 * x1 == pytest.approx(0.0, abs=1e-15)
    assert k / m2 * q * (x2 - x1) / length**3 + 3 * w**2 * x2 == pytest.approx(0.0, abs=1e-15)


def test_orbit_radius_and_rate_agree():
    f = TwoCraftFormation(**TABLE1)
    g = TwoCraftFormation.from_orbit_radius(150, 150, 25, f.orbit_radius)
    assert g.orbit_rate == pytest.approx(f.orbit_rate, rel=1e-12)
    assert f.orbit_radius == pytest.approx((MU_EARTH / 7.2915e-5**2) ** (1 / 3))
    assert 4.21e7 < f.orbit_radius < 4.22e7  # GEO


@pytest.mark.parametrize("field", ["m1", "m2", "separation", "orbit_rate", "coulomb_constant"])
@pytest.mark.parametrize("bad", [0.0, -1.0, math.inf, math.nan, "x"])
def test_invalid_parameters_name_the_field(field, bad):
    kwargs = dict(TABLE1, **{field: bad})
    with pytest.raises(ParameterError) as info:
        TwoCraftFormation(**kwargs)
    assert info.value.field == field


def test_formation_is_immutable():
    f = TwoCraftFormation(**TABLE1)
    with pytest.raises(AttributeError):
        f.m1 = 10.0


def test_charges_vectorized_and_signs():
    q1, q2 = equal_magnitude_charges(np.array([-4e-12, 9e-12]))
    np.testing.assert_allclose(q1, [2e-6, 3e-6])
    np.testing.assert_allclose(q2, [-2e-6, 3e-6])
    assert reference_charge_product(1, 1, 1, 1, 1) == pytest.approx(-1.5)
