import dataclasses

import numpy as np
import pytest

import lincoulomb as lc
from lincoulomb.tether.nonlinear import nonlinear_response
from lincoulomb.tether.saturation import capture_separation, converges, saturation_study

from conftest import DESIGNS


@pytest.fixture
def saturated():
    return lc.load_tether_design(DESIGNS / "natarajan2006-saturated.toml")


def test_bound_is_applied_in_both_models(saturated):
    bound = saturated.max_abs_charge * 1e6          # [μC]
    for response in (lc.linear_response(saturated), nonlinear_response(saturated)):
        assert np.max(np.abs(response.q1)) <= bound * (1 + 1e-12)
        assert np.max(np.abs(response.Q)) <= bound**2 * (1 + 1e-12)
        commanded = response.Q_cmd
        assert np.max(np.abs(commanded)) > bound**2           # the law asked for more
        clipped = np.clip(commanded, -bound**2, bound**2)
        np.testing.assert_allclose(response.Q, clipped, rtol=1e-12)


def test_sampled_control_allocation_equals_the_osqp_allocator(saturated):
    """The closed form the simulation applies at each control step is what the OSQP allocator finds."""
    from lincoulomb.core.allocation import ChargeAllocator

    held = dataclasses.replace(saturated, simulation=dataclasses.replace(saturated.simulation, control_period=60.0))
    response = nonlinear_response(held, orbits=1.0)
    bound = saturated.max_abs_charge**2
    achieved, commanded = response.Q * 1e-12, response.Q_cmd * 1e-12          # [C²]
    assert np.any(np.isclose(achieved, -bound, rtol=1e-12))
    allocator = ChargeAllocator(2, saturated.max_abs_charge)
    qp = np.array([allocator.solve([c]).products[0] for c in commanded])
    np.testing.assert_allclose(qp, achieved, rtol=1e-8, atol=1e-9 * bound)


def test_unsaturated_bound_changes_nothing(paper_design):
    loose = dataclasses.replace(paper_design, max_abs_charge=10e-6)
    a, b = nonlinear_response(paper_design), nonlinear_response(loose)
    np.testing.assert_allclose(a.dL, b.dL, atol=1e-9)


def test_capture_separation_is_eq7_solved_for_length():
    f = lc.TwoCraftFormation(150, 150, 25, 7.2915e-5)
    q = 1.49e-6
    length = capture_separation(f, q)
    assert lc.reference_charge_product(150, 150, length, 7.2915e-5) == pytest.approx(-q**2, rel=1e-12)


def test_saturation_limits_by_bisection(saturated):
    study = saturation_study(saturated)
    assert study.converged
    assert 0 < study.saturated_fraction_nonlinear < 0.05
    # the bracket is tight and its ends really converge / fail
    good, bad = study.largest_dL_bracket
    assert bad - good < 1e-5
    assert 0.5 < good < 2.0 and study.smallest_dL_m < 0 and 0 < study.largest_psi_rad < 1.2

    def from_dl(value):
        trial = dataclasses.replace(saturated, initial=dataclasses.replace(saturated.initial, dL=value))
        try:
            return converges(trial, nonlinear_response(trial, orbits=4.0))
        except lc.SimulationError:
            return False
    assert from_dl(good) and not from_dl(bad)
    assert from_dl(0.5 * good)
    assert not from_dl(good + 0.2)
    # the static capture limit: beyond it no bounded charge can hold the craft at rest
    assert study.capture_dL_m == pytest.approx(25.0 * ((1.49e-6**2 / 2.07911e-12) ** (1 / 3) - 1), rel=1e-4)


def test_tighter_bound_fails_nonlinearly_while_linear_converges(paper_design):
    # at 1.47 uC the nonlinear overshoot crosses the capture separation and the craft drift apart,
    # which the linear model does not predict
    tight = dataclasses.replace(paper_design, max_abs_charge=1.47e-6)
    lin = lc.linear_response(tight)
    assert abs(lin.dL[-1]) < 1e-3
    nl = nonlinear_response(tight)
    assert not converges(tight, nl) and nl.dL[-1] > 100.0


def test_bisections_in_lockstep_make_the_decisions_of_single_bisections(saturated):
    from lincoulomb.tether.saturation import capture_limits

    searches = [("dL", 25.0), ("psi", 1.2)]
    together = capture_limits(saturated, searches, rounds=6)
    alone = [capture_limits(saturated, [search], rounds=6)[0] for search in searches]
    assert together == alone
