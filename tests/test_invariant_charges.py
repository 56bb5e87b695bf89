"""Charge design of the collinear invariant shape (Hogan & Schaub 2010): Tables 1-4 and the derivation."""

import math

import numpy as np
import pytest

from lincoulomb.core.coulomb import debye_factor

from lincoulomb.core.errors import ParameterError
from lincoulomb.invariant import InvariantShape, design_charges
from lincoulomb.invariant.linf import eq29_gammas, equal_magnitude_gammas
from lincoulomb.invariant.shape import (charge_magnitudes, coulomb_accelerations, effective_mu, mu1_row,
                                        null_vector, shape_condition_row, system_matrix)

MASSES = (100.0, 75.0, 50.0)
PERIOD = 4 * 3600.0
CIRCULAR = InvariantShape(MASSES, (50.0, 25.0), PERIOD)
ELLIPTIC = InvariantShape(MASSES, (50.0, 25.0), PERIOD, (40.0, 20.0))


def test_table1_orbit_parameters():
    assert CIRCULAR.semi_major_axes == pytest.approx([100 / 3, 50 / 3, 125 / 3], rel=1e-14)
    assert CIRCULAR.mean_motion == pytest.approx(math.pi / 7200, rel=1e-15)
    assert CIRCULAR.chi == 0.5 and CIRCULAR.eccentricity == 0.0


def test_table3_orbit_parameters():
    assert ELLIPTIC.semi_major_axes == pytest.approx([30.0, 15.0, 37.5], rel=1e-14)
    assert ELLIPTIC.eccentricity == pytest.approx(1 / 9, rel=1e-14)


def test_table2_nominal_products_gamma_and_charges():
    d = design_charges(CIRCULAR)
    assert d.nominal == pytest.approx([-1.4654e-10, -6.7361e-11, -2.0090e-11], rel=5e-5)
    assert d.gamma == pytest.approx(-1.093e-11, rel=5e-4)
    assert d.charges * 1e6 == pytest.approx([13.794, -13.794, 2.249], abs=5e-4)


def test_table4_charges_and_gamma():
    d = design_charges(ELLIPTIC)
    assert d.gamma == pytest.approx(-7.969e-12, rel=1e-4)
    assert d.charges * 1e6 == pytest.approx([11.777, -11.777, 1.920], abs=5e-4)


def test_table4_nominal_products_are_table2_copied():
    """Table 4 prints the nominal products of Table 2; the elliptic ones are (a1 ratio)^3 = 0.729 of them.

    mu1 = n^2 a1^3 is the only input that changes (a1 = 30 m instead of 33.3 m) and Q^ is
    linear in it; Table 4's own charges and gamma (checked above) scale by 0.729 too.
    """
    circ, ell = design_charges(CIRCULAR), design_charges(ELLIPTIC)
    assert ell.nominal == pytest.approx(0.729 * circ.nominal, rel=1e-12)
    assert ell.nominal[0] == pytest.approx(-1.0683e-10, rel=5e-5)
    assert not ell.nominal[0] == pytest.approx(-1.4654e-10, rel=1e-2)
    assert ell.gamma / circ.gamma == pytest.approx(0.729, rel=1e-9)


def test_eq21_printed_mass_power_does_not_reproduce_table2():
    """Eq. (21) prints (m1+m2+m3)^3 in the Q13 term; only the derived ^2 gives Table 2."""
    chi, m1, m2, m3 = 0.5, *MASSES
    total = sum(MASSES)
    k = 8.99e9 * (m2 + (1 + chi) * m3) ** 2 / m1
    printed = np.array([-k / total**2, -k / (total**3 * (1 + chi) ** 2), 0.0])
    x = np.vstack([shape_condition_row(MASSES, chi), printed])
    q = np.linalg.lstsq(x, [0.0, CIRCULAR.mu[0]], rcond=None)[0]
    assert not q[1] == pytest.approx(-6.7361e-11, rel=0.05)
    assert mu1_row(MASSES, chi)[1] == pytest.approx(-k / (total**2 * (1 + chi) ** 2), rel=1e-15)


def test_designed_charges_balance_the_orbits():
    """Eq. (4) forces equal -n^2 r_i for every craft (circular) and every mu_i = n^2 a_i^3."""
    for shape in (CIRCULAR, ELLIPTIC):
        d = design_charges(shape)
        for x in (shape.periapsis_positions, shape.apoapsis_positions):
            assert effective_mu(MASSES, x, d.products) == pytest.approx(shape.mu, rel=1e-13)
    acc = coulomb_accelerations(MASSES, CIRCULAR.apoapsis_positions, design_charges(CIRCULAR).products)[:, 0]
    assert acc == pytest.approx(-CIRCULAR.mean_motion**2 * CIRCULAR.apoapsis_positions, rel=1e-13)


def test_shape_condition_matches_eq9_and_equal_mass_eq12():
    chi = 0.7
    m = np.array([3.0, 5.0, 11.0])
    row = shape_condition_row(m, chi)
    # Eq. (9): c1 c2 [m1 + chi (m1 + m2)] chi^2 (1+chi)^2 + c1 c3 (chi m3 - m1) chi^2 - c2 c3 (...)(1+chi)^2
    eq9 = np.array([(m[0] + chi * (m[0] + m[1])) * chi**2 * (1 + chi) ** 2 / (m[0] * m[1]),
                    (chi * m[2] - m[0]) * chi**2 / (m[0] * m[2]),
                    -(m[1] + m[2] + chi * m[2]) * (1 + chi) ** 2 / (m[1] * m[2])])
    assert row == pytest.approx(eq9, rel=1e-14)
    eq12 = np.array([2 * chi**5 + 5 * chi**4 + 4 * chi**3 + chi**2, chi**3 - chi**2,
                     -chi**3 - 4 * chi**2 - 5 * chi - 2])
    assert shape_condition_row((2.0, 2.0, 2.0), chi) * 2.0 == pytest.approx(eq12, rel=1e-14)
    # Eq. (14): both rows of the equal-mass null space annihilate Eq. (12)
    n14 = np.array([[(2 + chi) / (chi**2 * (1 + 2 * chi)), 0, 1],
                    [(1 - chi) / ((1 + 2 * chi) * (1 + chi) ** 2), 1, 0]])
    assert n14 @ eq12 == pytest.approx([0, 0], abs=1e-14)


def test_eq24_null_vector_independent_of_masses():
    rng = np.random.default_rng(4)
    for _ in range(20):
        m = 10 ** rng.uniform(0, 3, 3)
        chi = 10 ** rng.uniform(-1, 1)
        x = system_matrix(m, chi)
        n = null_vector(chi)
        assert abs(x[0] @ n) <= 1e-13 * np.abs(x[0]).max() * np.abs(n).max()
        assert abs(x[1] @ n) <= 1e-13 * np.abs(x[1]).max() * np.abs(n).max()


def test_nominal_is_minimum_norm_solution():
    d = design_charges(CIRCULAR)
    assert d.nominal @ d.null == pytest.approx(0.0, abs=1e-15 * np.linalg.norm(d.nominal) * np.linalg.norm(d.null))
    row = d.matrix[0]
    assert abs(row @ d.products) < 1e-14 * np.abs(row).max() * np.abs(d.products).max()


def test_eq29_closed_forms_match_general_solution():
    d = design_charges(CIRCULAR)
    general = sorted(c.gamma for c in equal_magnitude_gammas(d.nominal, d.null))
    assert sorted(eq29_gammas(d.nominal, 0.5)) == pytest.approx(general, rel=1e-12)
    # the paper's choice: |q1| = |q2|, gamma = chi^2 (Q^13 + Q^23) / (1 + 2 chi)
    assert d.gamma == pytest.approx(0.25 * (d.nominal[1] + d.nominal[2]) / 2.0, rel=1e-12)
    mags = charge_magnitudes(d.products)
    assert mags[0] == pytest.approx(mags[1], rel=1e-12) and mags[0] > mags[2]


def test_reality_condition_holds_and_fails_at_nominal():
    d = design_charges(CIRCULAR)
    assert np.prod(d.nominal) < 0  # Table 2: the nominal solution has imaginary charges
    assert np.prod(d.products) > 0
    assert d.charges[0] * d.charges[1] == pytest.approx(d.products[0], rel=1e-14)
    assert d.charges[1] * d.charges[2] == pytest.approx(d.products[2], rel=1e-14)


def test_vis_viva_speeds_share_one_spin_rate():
    rates = ELLIPTIC.periapsis_speeds / np.abs(ELLIPTIC.periapsis_positions)
    e = ELLIPTIC.eccentricity
    assert rates == pytest.approx(ELLIPTIC.mean_motion * math.sqrt((1 + e) / (1 - e) ** 3) * np.ones(3), rel=1e-14)


def test_debye_compensation_balances_shielded_forces():
    shape = InvariantShape(MASSES, (50.0, 25.0), PERIOD, debye_length=100.0)
    assert shape.shielding_compensated
    d = design_charges(shape)
    x = shape.apoapsis_positions
    acc = coulomb_accelerations(MASSES, x, d.products, debye_length=100.0)[:, 0]
    assert acc == pytest.approx(-shape.mean_motion**2 * x, rel=1e-13)
    assert debye_factor(25.0, 100.0) == pytest.approx(1.25 * math.exp(-0.25), rel=1e-15)
    assert d.max_abs_charge > design_charges(CIRCULAR).max_abs_charge


def test_craft_two_at_centre_of_mass_is_handled():
    """chi = m1/m3: craft 2 sits at the centre of mass; Q12 and Q23 vanish together on the line."""
    shape = InvariantShape(MASSES, (25.0, 50.0), PERIOD)
    assert shape.periapsis_positions[1] == pytest.approx(0.0, abs=1e-13)
    d = design_charges(shape)
    acc = coulomb_accelerations(MASSES, shape.apoapsis_positions, d.products)[:, 0]
    assert acc == pytest.approx(-shape.mean_motion**2 * shape.apoapsis_positions, abs=1e-13 * abs(acc).max())


@pytest.mark.parametrize("kwargs, field", [
    ({"masses": (1.0, 2.0)}, "masses"),
    ({"masses": (1.0, -2.0, 3.0)}, "masses"),
    ({"separations": (50.0, 0.0)}, "separations"),
    ({"period": -1.0}, "period"),
    ({"periapsis_separations": (60.0, 30.0)}, "periapsis_separations"),
    ({"periapsis_separations": (40.0, 21.0)}, "periapsis_separations"),
    ({"debye_length": 0.0}, "debye_length"),
])
def test_shape_validation_names_field(kwargs, field):
    args = {"masses": MASSES, "separations": (50.0, 25.0), "period": PERIOD} | kwargs
    with pytest.raises(ParameterError) as err:
        InvariantShape(**args)
    assert err.value.field == field
