"""The linear model of a spinning three-craft shape is the CasADi Jacobian of the verification's equations."""

import math

import numpy as np
import pytest

from conftest import DESIGNS

from lincoulomb.design import load_design
from lincoulomb.invariant import (design_charges, floquet_multipliers,
                                  relative_equilibrium_eigenvalues)
from lincoulomb.invariant.linearize import (circular_model, finite_difference_model, linear_monodromy, numpy_rhs,
                                            periodic_model)
from lincoulomb.invariant.plant import ShapePlant, pair_jacobian
from lincoulomb.invariant.simulate import _dynamics


@pytest.fixture(scope="module")
def circular():
    return ShapePlant(load_design(DESIGNS / "hogan2010-circular.toml", "invariant").shape)


@pytest.fixture(scope="module")
def elliptic():
    return ShapePlant(load_design(DESIGNS / "hogan2010-elliptic.toml", "invariant").shape)


def test_plant_evaluates_the_verification_equations(circular, elliptic):
    """The symbolic-product plant and the numeric-product verification right-hand side agree at random states."""
    import casadi as ca

    rng = np.random.default_rng(0)
    for plant in (circular, elliptic):
        x, rhs = _dynamics(plant.shape, plant.products, plant.spin)
        f = ca.Function("f", [x], [rhs])
        for _ in range(5):
            state = plant.x0 + 0.1 * rng.standard_normal(12)
            a, b = np.array(f(state)).ravel(), np.array(plant.f(state, plant.p0)).ravel()
            assert np.max(np.abs(a - b)) < 1e-14 * np.max(np.abs(a))


def test_circular_model_matches_finite_differences(circular):
    m = circular_model(circular)
    a, b = finite_difference_model(circular)
    assert np.max(np.abs(a - m.a)) < 1e-8 * np.max(np.abs(m.a))
    assert np.max(np.abs(b - m.b_products)) < 1e-8 * np.max(np.abs(m.b_products))
    x = circular.x0 + 0.05 * np.random.default_rng(3).standard_normal(12)     # off the design too
    a_ad, b_ad = circular.linearize(x)
    a_fd, b_fd = finite_difference_model(circular, x)
    assert np.max(np.abs(a_fd - a_ad)) < 1e-8 * np.max(np.abs(a_ad))
    assert np.max(np.abs(b_fd - b_ad)) < 1e-8 * np.max(np.abs(b_ad))


def test_circular_eigenvalues_match_the_verification(circular):
    from scipy.optimize import linear_sum_assignment

    lam = np.linalg.eigvals(circular_model(circular).a)
    ref = relative_equilibrium_eigenvalues(circular.shape, circular.products)
    rows, cols = linear_sum_assignment(np.abs(lam[:, None] - ref[None, :]))      # pair them, whatever the order
    lam, ref = lam[rows], ref[cols]
    # the zero pair (spin phase, angular-momentum level) is a Jordan block: round-off splits it by ~sqrt(eps)
    zero = np.abs(ref) < 1e-6
    assert zero.sum() == 2 and np.all(np.abs(lam[zero]) < 1e-6)
    assert np.max(np.abs(lam[~zero] - ref[~zero])) < 1e-9
    assert lam.real.max() == pytest.approx(2.38399, abs=1e-5)          # 3.2e6 per period


def test_input_null_space_is_the_hogan_null_vector(circular):
    """B has rank 2 and its null space is Eq. (24)'s N: along it the charges change no force at the design.
    The out-of-plane rows are exactly zero: at a collinear shape every Coulomb force lies along the line."""
    b = circular_model(circular).b_products
    null = design_charges(circular.shape).null
    assert np.linalg.matrix_rank(b) == 2
    assert np.max(np.abs(b @ null)) < 1e-12 * np.max(np.abs(b)) * np.max(np.abs(null))
    assert np.max(np.abs(b[[2, 5, 8, 11]])) == 0.0


def test_charge_input_matrix_by_finite_differences(circular):
    pl = circular
    m = circular_model(pl)
    q0 = pl.charges / math.sqrt(pl.product_scale)
    h = 1e-6

    def rhs(q):
        return numpy_rhs(pl, pl.x0, np.array([q[0] * q[1], q[0] * q[2], q[1] * q[2]]))

    b_fd = np.column_stack([(rhs(q0 + h * e) - rhs(q0 - h * e)) / (2 * h) for e in np.eye(3)])
    assert np.max(np.abs(b_fd - m.b_charges)) < 1e-7 * np.max(np.abs(m.b_charges))
    assert np.linalg.det(pair_jacobian(q0)) == pytest.approx(-2 * np.prod(q0))


def test_design_orbit_solves_the_equations(elliptic):
    tau = np.array([0.3, 2.0, 4.5])
    h = 1e-6
    xdot = (elliptic.design_state(tau + h) - elliptic.design_state(tau - h)) / (2 * h)
    f = np.column_stack([np.array(elliptic.f(elliptic.design_state(tau)[:, k], elliptic.p0)).ravel()
                         for k in range(tau.size)])
    assert np.max(np.abs(xdot - f)) < 1e-8
    assert np.allclose(elliptic.design_state([0.0])[:, 0], elliptic.x0, atol=1e-14)


def test_elliptic_model_is_periodic_and_its_monodromy_is_the_flows(elliptic):
    """A(tau) at the Kepler state against finite differences; the monodromy of the periodic linear model
    against the CVODES sensitivities of the nonlinear flow (`floquet_multipliers`)."""
    taus = [0.0, 1.7, math.pi]
    for tau, m in zip(taus, periodic_model(elliptic, taus)):
        a_fd, b_fd = finite_difference_model(elliptic, elliptic.design_state([tau])[:, 0])
        assert np.max(np.abs(a_fd - m.a)) < 1e-8 * np.max(np.abs(m.a))
        assert np.max(np.abs(b_fd - m.b_products)) < 1e-8 * np.max(np.abs(m.b_products))
    models = periodic_model(elliptic, [0.0, math.pi])
    assert not np.allclose(models[0].a, models[1].a)
    mu_lin = np.abs(np.linalg.eigvals(linear_monodromy(elliptic))).max()
    mu_flow = np.abs(floquet_multipliers(elliptic.shape, elliptic.products)).max()
    assert mu_lin == pytest.approx(mu_flow, rel=1e-6)
    assert mu_lin == pytest.approx(3.3496e6, rel=1e-4)
