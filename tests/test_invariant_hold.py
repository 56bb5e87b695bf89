"""Holding a spinning three-craft shape: allocation, the 20-period nonlinear proof, angular momentum, bending."""

import math

import numpy as np
import pytest

from conftest import DESIGNS

from lincoulomb.design import load_design
from lincoulomb.core.errors import ParameterError
from lincoulomb.invariant import InvariantShape
from lincoulomb.invariant.allocate import ProductAllocator, closed_form_charges, products_of
from lincoulomb.invariant.control import reduced_model, sampled_model, sampled_momentum_offset
from lincoulomb.invariant.hold import (design_hold_law, hold_metrics, hold_capture, perturbed_state,
                                       simulate_hold)
from lincoulomb.invariant.linearize import circular_model
from lincoulomb.invariant.plant import ShapePlant

LIMIT = 1e-6          # of r12, over the last two of 20 periods (50 um for the paper's shapes)


@pytest.fixture(scope="module")
def circular():
    return ShapePlant(load_design(DESIGNS / "hogan2010-circular.toml", "invariant").shape)


@pytest.fixture(scope="module")
def elliptic():
    return ShapePlant(load_design(DESIGNS / "hogan2010-elliptic.toml", "invariant").shape)


@pytest.fixture(scope="module")
def circular_law(circular):
    return design_hold_law(circular, momentum_feedforward=False)


def _metrics(law, periods, *cases):
    runs = simulate_hold(law, np.column_stack([perturbed_state(law.plant, **c) for c in cases]), periods)
    return [hold_metrics(law, r, last_periods=2.0) for r in runs]


# --- allocation ----------------------------------------------------------------------------------------
def test_closed_form_realizes_the_design(circular):
    q = closed_form_charges(circular.products)
    assert np.allclose(q, circular.charges, rtol=1e-12)
    assert np.allclose(products_of(q), circular.products, rtol=1e-12)
    assert closed_form_charges([1.0, 1.0, -1.0]) is None              # Q12 Q13 Q23 < 0: no real charges


def test_null_space_shift_never_raises_the_largest_charge_and_changes_no_force(circular):
    rng = np.random.default_rng(1)
    alloc = ProductAllocator(circular.null, 1.0)
    for _ in range(50):
        cmd = np.asarray(circular.products) * (1 + 0.05 * rng.standard_normal(3))
        a = alloc.solve(cmd)
        assert a.method == "closed form" and not a.saturated
        assert np.max(np.abs(a.charges)) <= np.max(np.abs(closed_form_charges(cmd))) * (1 + 1e-12)
        assert np.allclose(a.products, cmd + a.gamma * alloc.null, rtol=1e-10, atol=1e-24)


def test_saturation_goes_to_osqp_and_is_reported(circular):
    q0 = np.max(np.abs(circular.charges))
    alloc = ProductAllocator(circular.null, 1.02 * q0, use_null_space=False)
    a = alloc.solve(1.2 * np.asarray(circular.products))             # needs 1.095 q0
    assert a.saturated and a.method == "osqp"
    assert np.max(np.abs(a.charges)) <= 1.02 * q0 * (1 + 1e-9)
    b = alloc.solve(np.asarray(circular.products))                   # back inside: exact again
    assert not b.saturated and np.allclose(b.charges, circular.charges, rtol=1e-9)


def test_a_bound_below_the_equilibrium_charges_fails_with_the_reason(circular):
    q0 = np.max(np.abs(circular.charges))
    with pytest.raises(ParameterError) as err:
        design_hold_law(circular, q_max=0.9 * q0)
    assert err.value.field == "q_max"
    assert "cannot be held" in err.value.message and "raise the bound by 1.37937 μC" in err.value.message
    design_hold_law(circular, q_max=1.01 * q0)                       # just above: accepted


# --- the nonlinear proof -----------------------------------------------------------------------------
@pytest.mark.parametrize("which", ["circular", "elliptic"])
def test_perturbed_shape_held_for_20_periods(which, circular, elliptic):
    """In-plane (5 cm, -3 cm, 1 mrad) and angular-momentum (1e-3, with the feed-forward) perturbations are
    removed to 1e-6 r12 over the last 2 of 20 periods, within the charge bound and without saturating."""
    plant = circular if which == "circular" else elliptic
    law = design_hold_law(plant)
    inplane, momentum = _metrics(law, 20.0, {"dr12": 0.05, "dr23": -0.03, "bend_in": 1e-3}, {"dh": 1e-3})
    r12 = plant.length
    for m in (inplane, momentum):
        assert m["completed"] and m["periods"] == pytest.approx(20.0)
        assert m["max_ratio_error"] < LIMIT and m["max_separation_error_m"] < LIMIT * r12
        assert m["max_collinearity_error_m"] < LIMIT * r12
        assert m["max_abs_charge_uC"] * 1e-6 <= law.q_max and m["saturated_fraction"] == 0.0
    assert momentum["hz_ratio"] == pytest.approx(1.001, rel=1e-8)     # internal forces: H conserved


def test_open_loop_leaves_the_shape_within_a_period(circular_law):
    """The same 5 cm / -3 cm start with the design charges held: the Floquet growth (3.2e6 per period) takes
    the separation error past metres within one period."""
    plant = circular_law.plant
    run = simulate_hold(circular_law, perturbed_state(plant, dr12=0.05, dr23=-0.03), 1.0, open_loop=True)[0]
    s = np.linalg.norm(run.x[:, 0:3], axis=1) * plant.length
    assert np.max(np.abs(s - plant.length)) > 1.0


def test_momentum_mismatch_holds_the_shape_at_another_spin(circular_law):
    """dH = 1e-3 H0 without the feed-forward: the shape settles at the linear offset (I - F + GK)^-1 e_H dH_z
    (Hussein & Schaub's neighbourhood), spinning at H/I; with the feed-forward the offset is gone."""
    law = circular_law
    plain, = _metrics(law, 10.0, {"dh": 1e-3})
    z = sampled_momentum_offset(sampled_model(law.plant, law.steps), law.gains[0]) * 1e-3 * law.plant.h0
    predicted = np.max(np.abs(z[:2])) * law.plant.length
    assert predicted == pytest.approx(8.21e-4, rel=2e-3)
    assert plain["max_separation_error_m"] == pytest.approx(predicted, rel=0.02)
    assert plain["spin_rate_ratio"] == pytest.approx(1 + 1e-3, rel=5e-5)
    ff, = _metrics(law.with_options(momentum_feedforward=True), 10.0, {"dh": 1e-3})
    assert ff["max_separation_error_m"] < 1e-4 * predicted
    assert ff["spin_rate_ratio"] == pytest.approx(1 + 1e-3, rel=1e-6)


def test_out_of_plane_bending_undamped_without_and_damped_with_the_null_space_damper(circular):
    """Uncontrollable at first order: a 1 mrad out-of-plane bend keeps its amplitude; the parametric damper
    takes it down by the predicted exp(-2 pi |kappa| g / (4 w_b)) per period."""
    plain = design_hold_law(circular)
    damped = design_hold_law(circular, bending_damper=0.5)
    c0 = 1e-3 * 50 * 25 / 75
    runs = simulate_hold(plain, np.column_stack([perturbed_state(circular, bend_out=1e-3)] * 1), 6.0)
    m = hold_metrics(plain, runs[0], 2.0)
    assert m["max_collinearity_out_of_plane_m"] == pytest.approx(c0, rel=1e-3)
    assert m["max_separation_error_m"] < 1e-3 * c0                    # second-order coupling only
    run = simulate_hold(damped, perturbed_state(circular, bend_out=1e-3), 6.0)[0]
    y = np.array(circular.coordinates(run.x.T))
    b = np.abs(y[9] - y[8])
    amp = [b[k * damped.steps:(k + 1) * damped.steps].max() for k in range(6)]
    per_period = (amp[-1] / amp[0]) ** (1 / 5)
    w_b, kappa = damped.bending
    assert per_period == pytest.approx(math.exp(-2 * math.pi * abs(kappa) * damped.damper / (4 * w_b)), abs=2e-3)
    assert per_period < 0.975
    met = hold_metrics(damped, run, 2.0)
    assert met["saturated_fraction"] == 0.0 and met["max_collinearity_in_plane_m"] < 1e-5


def test_equal_masses_reproduce_hussein_schaub():
    """Equal masses and separations: equal-magnitude charges (q, -q, q); the reduced characteristic polynomial
    is (l^4 - 2 l^2 - 27)(l^2 + 1): one real unstable pair, uncontrolled unstable. With feedback: asymptotic
    when the angular momentum matches, a neighbourhood when it does not."""
    plant = ShapePlant(InvariantShape((100.0, 100.0, 100.0), (25.0, 25.0), 14400.0))
    q = np.abs(plant.charges)
    assert q[0] == pytest.approx(q[1], rel=1e-9) and q[1] == pytest.approx(q[2], rel=1e-9)
    assert plant.charges[1] < 0 < plant.charges[0]
    red = reduced_model(circular_model(plant))
    expected = np.polymul([1, 0, -2, 0, -27], [1, 0, 1])
    assert np.real(np.poly(red.a)) == pytest.approx(expected, abs=1e-8)
    law = design_hold_law(plant, momentum_feedforward=False)
    matched, mismatched = _metrics(law, 10.0, {"dr12": 0.05, "dr23": 0.02, "bend_in": 1e-3}, {"dr12": 0.05, "dh": 1e-3})
    assert matched["max_separation_error_m"] < 1e-9
    assert 1e-4 < mismatched["max_separation_error_m"] < 1e-3        # 0.6 mm: converges, but not to the design


def test_capture_bisection_agrees_with_the_linear_momentum_offset(circular_law):
    """Without the feed-forward a mismatch dH holds the shape 0.8215 mm off per 1e-3 (linear prediction):
    the bisection over nonlinear runs for the largest dH held within 1 mm finds 1.217e-3."""
    law = circular_law
    out = hold_capture(law, lambda a: perturbed_state(law.plant, dh=1e-3 * a), 0.2, 5.0, periods=2.0, tol=0.01,
                       limits={"max_separation_error_m": 1e-3})
    z = sampled_momentum_offset(sampled_model(law.plant, law.steps), law.gains[0]) * 1e-3 * law.plant.h0
    predicted = 1e-3 / (np.max(np.abs(z[:2])) * law.plant.length)
    assert out["captured"] <= predicted * 1.01 and out["failed"] >= predicted * 0.99
    assert out["failed"] - out["captured"] <= 0.01 * out["captured"] * 1.01


@pytest.mark.slow
def test_large_separation_errors_are_captured(circular_law):
    """r12 made 20 m (40 %) too long is still captured within 5 periods (the loop holds beyond +100 m with the
    10 % charge margin); 5 m too short is held although the charges saturate for a fifth of the steps, 12 m too
    short is lost."""
    plant = circular_law.plant
    longer = hold_capture(circular_law, lambda a: perturbed_state(plant, dr12=a), 0.1, 20.0, periods=5.0)
    assert longer["captured"] == 20.0 and longer["failed"] is None
    held, lost = _metrics(circular_law, 5.0, {"dr12": -5.0}, {"dr12": -12.0})
    assert held["completed"] and held["max_separation_error_m"] < 0.05 and held["saturated_fraction"] > 0.1
    assert not lost["completed"] or lost["max_separation_error_m"] > 0.05
