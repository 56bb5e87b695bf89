"""Parametric stability in (C1, C2, r, k): the derived model, its Routh conditions and the boundaries."""

import dataclasses

import casadi as ca
import numpy as np
import pytest
import sympy as sp
from scipy.optimize import brentq

import lincoulomb as lc
from lincoulomb.lti.symbolic import reduce_positivity
from lincoulomb.robust import offset as O
from lincoulomb.robust import parametric as P
from lincoulomb.tether.linear import canonical_model
from lincoulomb.tether.nonlinear import nonlinear_response

C1, C2 = 12.0, 2.28 * 3**0.5
PD = (0.0, 0.0, C1 / 3, C2 / 3)
RNG = np.random.default_rng(11)


def test_model_reduces_to_the_canonical_model_in_vacuum():
    m, c = P.parametric_model(0.0, 1.0), canonical_model()
    np.testing.assert_array_equal(m.A, c.A)
    np.testing.assert_array_equal(m.B, c.B)


def test_stiffness_is_the_log_derivative_of_the_shielded_force():
    # s = 3 + 6 - 3 L f'/f, with f'/f from a central difference (independent of the closed form)
    r = np.linspace(0.05, 3, 30)
    h = 1e-6
    dlogf = (np.log(P.shielding(r + h)) - np.log(P.shielding(r - h))) / (2 * h)
    np.testing.assert_allclose(P.stiffness(r), 9 - 3 * r * dlogf, rtol=1e-8)


@pytest.mark.parametrize("masses", [(150.0, 150.0), (100.0, 200.0)])
@pytest.mark.parametrize("debye", [None, 100.0, 40.0])
def test_derived_model_matches_the_nonlinear_model_linearized(masses, debye):
    f = lc.TwoCraftFormation(*masses, 25.0, 7.2915e-5, debye_length=debye)
    k = 0.85
    r = 0.0 if debye is None else 25.0 / debye
    m = P.parametric_model(r, k)
    # the exact gravity gradient is 3 + 3 (m1 - m2)/M eps + O(eps^2), eps = L/r_c (robust.offset docstring)
    eps = f.separation / f.orbit_radius
    tol = 10 * eps * abs(masses[0] - masses[1]) / sum(masses) + 1e-10
    for method, extra in (("jacobian", 0.0), ("finite-difference", 1e-8)):
        a, b, residual = P.nonlinear_linearization(f, k, method)
        np.testing.assert_allclose(a, m.A, atol=tol + extra, rtol=0)
        np.testing.assert_allclose(b, m.B, atol=1e-12 + extra, rtol=0)
    assert np.abs(residual).max() < tol


def test_characteristic_polynomial_is_eq_p7_and_matches_eigenvalues():
    poly = ca.Function("p", list(P.parametric_symbols()), [ca.vertcat(*P.parametric_characteristic_polynomial())])
    for _ in range(20):
        c1, c2, r, k = RNG.uniform(5, 30), RNG.uniform(0.1, 8), RNG.uniform(0, 2), RNG.uniform(0.3, 2)
        a = k * P.shielding(r) * c1 - P.stiffness(r)
        b = k * P.shielding(r) * c2
        expected = [1, b, a + 7, 3 * b, 3 * a]
        np.testing.assert_allclose(np.array(poly(c1, c2, r, k)).ravel(), expected, rtol=1e-12, atol=1e-12)
        eig = np.linalg.eigvals(P.closed_loop_matrix((0, 0, c1 / 3, c2 / 3), r, k))
        np.testing.assert_allclose(np.poly(eig), expected, rtol=1e-8, atol=1e-8)


def test_conditions_reduce_to_eq45_at_r0_k1():
    _, _, r, k = P.parametric_symbols()
    conditions = [ca.substitute(ca.substitute(c, r, 0), k, 1) for c in P.parametric_routh().conditions]
    assert [str(c) for c in reduce_positivity(conditions)] == ["C1 > 9", "C2 > 0"]
    assert [str(c) for c in P.reduced_parametric_conditions(conditions)] == ["C1 > 9", "C2 > 0"]


def test_reduced_conditions_are_eq_p8():
    c1, c2, r, k = sp.symbols("C1 C2 r k")
    got = [rel.lhs - rel.rhs for rel in P.reduced_parametric_conditions()]
    expected = [c2 * k, c1 * k * (r + 1) ** 2 * sp.exp(-r) - 3 * r**2 - 9 * r - 9]
    assert len(got) == 2
    for e in expected:
        assert any(sp.simplify(e - g) == 0 for g in got)


def test_routh_verdict_agrees_with_eigenvalues_on_random_points():
    stable = P.parametric_routh().stable_function()
    for _ in range(300):
        c1, c2, r, k = RNG.uniform(-5, 30), RNG.uniform(-2, 8), RNG.uniform(0, 2.5), RNG.uniform(-1, 2.5)
        eig = np.linalg.eigvals(P.closed_loop_matrix((0, 0, c1 / 3, c2 / 3), r, k)).real.max()
        if abs(eig) > 1e-6:
            assert bool(float(stable(c1, c2, r, k))) == (eig < 0)


@pytest.mark.parametrize("k", [0.76, 1.0, 1.5])
def test_min_debye_ratio_is_the_root_of_p9_and_an_eigenvalue_crossing(k):
    r_star = P.min_debye_ratio(C1, k)
    assert r_star == pytest.approx(brentq(lambda r: k * C1 * P.shielding(r) - P.stiffness(r), 0, 50, xtol=1e-15),
                                   rel=1e-12)
    assert P.min_stable_debye_ratio(PD, k) == pytest.approx(r_star, rel=1e-9)     # the numeric path, any law
    below = np.linalg.eigvals(P.closed_loop_matrix(PD, r_star * (1 - 1e-6), k)).real.max()
    above = np.linalg.eigvals(P.closed_loop_matrix(PD, r_star * (1 + 1e-6), k)).real.max()
    assert below < 0 < above
    assert np.abs(np.linalg.eigvals(P.closed_loop_matrix(PD, r_star, k))).min() < 1e-9   # a root at 0


def test_table1_min_debye_length_and_its_finite_difference_check(paper_design):
    result = P.parametric_analysis(paper_design)
    assert result.min_debye_length == pytest.approx(33.6528, abs=1e-4)
    assert result.gain_interval == (0.75, np.inf)                                      # 9/C1, no upper limit
    # the boundary in the finite-difference linearization of the nonlinear model: a pole crosses 0 there
    above, below = result.boundary_check["max_real_pole_nd"]
    assert above < 0 < below
    assert result.linearization_error["finite-difference"]["max_abs_dA"] < 1e-8


@pytest.mark.parametrize("r", [0.0, 0.25, 25 / 40])
def test_gain_interval_edges_are_eigenvalue_crossings(r):
    lo, hi = P.gain_interval(C1, C2, r)
    assert hi == np.inf and lo == pytest.approx(P.stiffness(r) / (P.shielding(r) * C1), rel=1e-15)
    e = [np.linalg.eigvals(P.closed_loop_matrix(PD, r, lo * s)).real.max() for s in (1 - 1e-6, 1 + 1e-6, 1e3)]
    assert e[0] > 0 > e[1] and e[2] < 0
    assert P.gain_interval(C1, -C2, r) is None


def test_nonlinear_loop_below_min_debye_length_settles_on_the_other_branch(paper_design):
    """Law matched to the plasma (nonlinear_response runs about Q_ref/f): stable above lambda_min; below it
    the nadir loses stability to the other branch of Eq. (O1) (transcritical), where the pair settles."""
    lam = P.parametric_analysis(paper_design).min_debye_length
    base = dataclasses.replace(paper_design, initial=lc.InitialState(dL=0.5, psi=0.1),
                               simulation=dataclasses.replace(paper_design.simulation, orbits=8.0))
    above = nonlinear_response(dataclasses.replace(base, formation=dataclasses.replace(base.formation,
                                                                                       debye_length=1.1 * lam)))
    assert abs(above.dL[-1]) < 1e-3
    below = nonlinear_response(dataclasses.replace(base, formation=dataclasses.replace(base.formation,
                                                                                       debye_length=0.9 * lam)))
    r = 25.0 / (0.9 * lam)
    branch = O.equilibrium_offset(r, -1.0 / P.shielding(r), C1 / 3, guess=-0.05)
    assert branch < -0.01
    assert below.dL[-1] == pytest.approx(branch * 25.0, abs=1e-3)


def test_the_paper_shielding_has_its_own_stiffness_and_a_lambert_w_boundary():
    """debye_model = "paper": f = e^(-r) (Natarajan & Schaub Eq. 2), s = 9 + 3r (P8'), r* = W(C1 e^3/3) - 3 (P9')."""
    r = np.linspace(0.05, 3, 30)
    h = 1e-6
    dlogf = (np.log(P.shielding(r + h, "paper")) - np.log(P.shielding(r - h, "paper"))) / (2 * h)
    np.testing.assert_allclose(P.stiffness(r, "paper"), 9 - 3 * r * dlogf, rtol=1e-8)
    np.testing.assert_allclose(P.shielding(r, "paper"), np.exp(-r), rtol=1e-15)
    for k in (0.76, 1.0, 1.5):
        lambert = P.paper_min_debye_ratio(C1, k)                         # closed form (SciPy's Lambert W)
        assert P.min_debye_ratio(C1, k, model="paper") == pytest.approx(lambert, rel=1e-12)     # CasADi Newton
        assert P.min_stable_debye_ratio(PD, k, model="paper") == pytest.approx(lambert, rel=1e-9)   # eigenvalues
    assert 25.0 / P.paper_min_debye_ratio(C1) == pytest.approx(114.866, abs=1e-3)
    assert P.reduced_parametric_conditions(P.parametric_routh("paper").conditions) == [
        sp.StrictGreaterThan(sp.Symbol("C2") * sp.Symbol("k"), 0),
        sp.StrictGreaterThan(sp.Symbol("C1") * sp.Symbol("k") * sp.exp(-sp.Symbol("r")) - 3 * sp.Symbol("r") - 9, 0)]


@pytest.mark.parametrize("debye", [None, 100.0, 40.0])
def test_the_nonlinear_model_with_the_paper_shielding_linearizes_to_its_p6(debye):
    f = lc.TwoCraftFormation(150.0, 150.0, 25.0, 7.2915e-5, debye_length=debye, debye_model="paper")
    r = 0.0 if debye is None else 25.0 / debye
    m = P.parametric_model(r, 0.85, "paper")
    a, b, residual = P.nonlinear_linearization(f, 0.85, "jacobian")
    np.testing.assert_allclose(a, m.A, atol=1e-10, rtol=0)
    np.testing.assert_allclose(b, m.B, atol=1e-12, rtol=0)
    assert np.abs(residual).max() < 1e-10            # q0 = -1/e^(-r) is the shielded equilibrium


def test_the_two_shielding_models_give_table1_different_debye_bounds(paper_design):
    from lincoulomb.robust.analysis import RobustAnalysis

    paper = dataclasses.replace(paper_design, formation=dataclasses.replace(paper_design.formation,
                                                                            debye_model="paper"))
    derived, printed = RobustAnalysis(paper_design), RobustAnalysis(paper)
    assert derived.parametric.min_debye_length == pytest.approx(33.6528, abs=1e-4)       # root of (P9)
    assert printed.parametric.min_debye_length == pytest.approx(25.0 / P.paper_min_debye_ratio(C1), rel=1e-12)
    above, below = printed.parametric.boundary_check["max_real_pole_nd"]   # the nonlinear model's own crossing
    assert above < 0 < below
    assert derived.offset.holding_debye_length == pytest.approx(77.8576, abs=1e-3)
    assert printed.offset.holding_debye_length == pytest.approx(537.4, abs=0.1)
    for check in printed.offset.checks:      # Eq. (O1) with e^(-r) against the Monte Carlo's nonlinear runs
        assert abs(check["difference_m"]) < 5e-5 and check["predicted_m"] > 0.5
    assert printed.to_dict()["parametric"]["debye_model"] == "paper"
    assert printed.to_dict()["parametric"]["reduced_conditions"][1] == "C1*k*exp(-r) - 3*r - 9 > 0"
