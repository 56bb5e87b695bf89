"""Linear against nonlinear (Natarajan & Schaub, Sec. V, Fig. 5) and the cause of the residual."""

import dataclasses

import pytest

from lincoulomb.tether.nonlinear import nonlinear_response
from lincoulomb.tether.nonlinear.residual import libration_residual
from lincoulomb.tether.validation import model_metrics, validate

W = 7.2915e-5


def variant(design, orbits=6.0, reference="linearized", **initial):
    return dataclasses.replace(
        design, initial=dataclasses.replace(design.initial, **initial),
        simulation=dataclasses.replace(design.simulation, orbits=orbits, reference_charge=reference))


def residual(design):
    return model_metrics(nonlinear_response(design))["final_orbit_ptp_dL_m"]


def test_fig5_observations(paper_design):
    m = validate(variant(paper_design)).metrics
    lin, nl = m["linear"], m["nonlinear"]
    # "the dL and psi states have converged after about 0.9 orbits"
    assert 0.7 < lin["settling_orbits_psi"] < 1.2 and 0.7 < lin["settling_orbits_dL"] < 1.2
    assert 0.7 < nl["settling_orbits_psi"] < 1.2
    # "the pitch motion theta was a stable sinusoidal motion" at 2 Omega (Eq. 41a)
    assert lin["theta_frequency_rad_s"] == pytest.approx(2 * W, rel=1e-6)
    assert nl["theta_frequency_rad_s"] == pytest.approx(2 * W, rel=2e-3)
    # "the dL states converge to zero in the linearized simulation, while they achieve a
    # steady-state oscillation in the nonlinear simulation"
    assert lin["final_orbit_ptp_dL_m"] < 1e-6
    assert nl["final_orbit_ptp_dL_m"] > 0.03
    assert nl["settling_orbits_dL"] is None
    # the charges stay near q = 1.4419 uC ("the deviation ... is small")
    assert nl["max_abs_q_C"] == pytest.approx(1.4985e-6, rel=1e-3)
    assert m["max_abs_diff_dL_m"] < 0.2


def test_residual_is_not_caused_by_the_reference_charge(paper_design):
    # the paper blames Q_ref; the exact equilibrium charge differs by parts in 1e13 and
    # leaves the residual unchanged
    m = validate(variant(paper_design), models=("nonlinear",)).metrics
    assert abs(m["exact_equilibrium"]["relative_difference_from_Q_ref"]) < 1e-12
    linearized = residual(variant(paper_design))
    exact = residual(variant(paper_design, reference="exact"))
    assert exact == pytest.approx(linearized, rel=1e-6)


def test_residual_scales_with_theta_squared_and_matches_second_order_prediction(paper_design):
    full = residual(variant(paper_design, theta=0.1))
    half = residual(variant(paper_design, theta=0.05))
    none = residual(variant(paper_design, theta=0.0))
    assert full / half == pytest.approx(4.0, rel=0.1)
    assert none < 1e-4 * full
    predicted = libration_residual(paper_design.law, 0.1).dL_peak_to_peak(25.0)
    assert full == pytest.approx(predicted, rel=0.15)


def test_residual_hardly_depends_on_psi(paper_design):
    with_psi = residual(variant(paper_design, psi=0.1))
    without = residual(variant(paper_design, psi=0.0))
    assert with_psi == pytest.approx(without, rel=0.05)
    # and without theta, a psi offset leaves no residual
    assert residual(variant(paper_design, psi=0.2, theta=0.0)) < 1e-5
