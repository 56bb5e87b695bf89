"""The charging lag: Routh-Hurwitz in (C1, C2, tau) against eigenvalues, the closed form tau* = C2/C1 (issue 15)."""

import casadi as ca
import numpy as np
import pytest

from lincoulomb.actuator.lag import (
    augmented_matrix, lag_characteristic_polynomial, lag_routh_array, max_lag_nd, max_real_pole, pd_max_lag_nd,
)
from lincoulomb.tether.laws import PDLaw
from lincoulomb.tether.polynomial import pd_routh_array


def _eval(exprs, c1, c2, tau):
    from lincoulomb.tether.polynomial import pd_gain_symbols
    from lincoulomb.actuator.lag import lag_symbol

    f = ca.Function("f", [*pd_gain_symbols(), lag_symbol()], [ca.vertcat(*exprs)])
    return np.asarray(f(c1, c2, tau)).ravel()


def test_polynomial_is_derived_form_and_matches_eigenvalues():
    # P = tau lam D(lam) + D_cl(lam): coefficients tau, 1, C2 - 2 tau, C1 - 2, 3 (C2 - 9 tau), 3 (C1 - 9)
    c1, c2, tau = 12.0, 3.949, 0.2
    coeffs = _eval(lag_characteristic_polynomial(), c1, c2, tau)
    assert coeffs == pytest.approx([tau, 1, c2 - 2 * tau, c1 - 2, 3 * (c2 - 9 * tau), 3 * (c1 - 9)], rel=1e-14)
    law = PDLaw(c1, c2)
    roots = np.sort_complex(np.roots(coeffs))
    eig = np.sort_complex(np.linalg.eigvals(augmented_matrix(law.gain_nd, tau)))
    assert roots == pytest.approx(eig, rel=1e-9, abs=1e-9)


@pytest.mark.parametrize("c1,c2", [(12.0, 3.949), (10.0, 0.5), (20.0, 7.0), (9.5, 1.0)])
def test_conditions_reduce_to_charge_only_as_the_lag_vanishes(c1, c2):
    # every condition but tau > 0 carries one factor tau; divided by it, at tau -> 0 they are Eq. 44's column
    lag = lag_routh_array().conditions
    plain = _eval(pd_routh_array().conditions, c1, c2, 0.0)
    for tau in (1e-6, 1e-9):
        reduced = _eval(lag[1:], c1, c2, tau) / tau
        assert reduced == pytest.approx(plain, rel=30 * tau * max(c1, 10))


def test_reduced_conditions_give_the_closed_form():
    assert set(lag_routh_array().reduced_conditions()) == {"-C1*tau + C2 > 0", "C1 > 9", "tau > 0"}


@pytest.mark.parametrize("c1,c2", [(12.0, 2.28 * 3 ** 0.5), (12.0, 4.0), (10.0, 0.5), (25.0, 6.0)])
def test_closed_form_bound_agrees_with_eigenvalues(c1, c2):
    law = PDLaw(c1, c2)
    tau = pd_max_lag_nd(c1, c2)
    assert tau == c2 / c1
    assert max_real_pole(law.gain_nd, tau * (1 - 1e-4)) < 0 < max_real_pole(law.gain_nd, tau * (1 + 1e-4))
    # the Routh bisection finds the same bound without the closed form
    found, (lo, hi) = max_lag_nd(law.gain_nd)
    assert found == pytest.approx(tau, rel=1e-9)
    # at the bound: (tau lam + 1)(lam^4 + (C1 - 2) lam^2 + 3 (C1 - 9)), two pairs on the imaginary axis
    eig = np.linalg.eigvals(augmented_matrix(law.gain_nd, tau))
    assert np.sort(np.abs(eig.real))[:4] == pytest.approx(np.zeros(4), abs=1e-7)
    assert np.min(eig.real) == pytest.approx(-1 / tau, rel=1e-9)


def test_lqr_bound_by_bisection_agrees_with_eigenvalues():
    from lincoulomb.design import load_design

    law = load_design("designs/natarajan2006-lqr.toml").law
    tau, _ = max_lag_nd(law.gain_nd)
    assert 0 < tau < 1
    assert max_real_pole(law.gain_nd, tau * (1 - 1e-6)) < 0 < max_real_pole(law.gain_nd, tau * (1 + 1e-6))
    # an eigenvalue scan finds no earlier loss of stability
    grid = np.linspace(1e-4, tau * 0.999, 200)
    assert all(max_real_pole(law.gain_nd, t) < 0 for t in grid)


def test_unstable_law_tolerates_no_lag():
    assert pd_max_lag_nd(8.0, 3.0) == 0.0
    assert max_lag_nd(PDLaw(8.0, 3.0).gain_nd) == (0.0, None)
