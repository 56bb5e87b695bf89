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


def _theta_amplitudes(design, orbits):
    """max |theta| over each orbit of the nonlinear run."""
    import numpy as np

    h = nonlinear_response(design, orbits=orbits)
    t, theta = np.asarray(h.t_orbits), np.abs(np.asarray(h.theta))
    return np.array([theta[(t >= k) & (t < k + 1)].max() for k in range(int(orbits))])


def test_the_nonlinear_pd_loop_drains_theta_slowly_as_theta_squared(paper_design):
    """Uncontrollable (undamped) in the linear model, the libration loses about 1.2 theta^2 of its amplitude per
    orbit on the nonlinear one: 0.100 -> 0.084 rad over 20 orbits for Table 1 (the README's numbers)."""
    import numpy as np

    def drain(amplitudes):         # -d ln A / d orbit over A^2, from the third orbit on (the transient gone)
        a = amplitudes[2:]
        return float(np.mean(-np.diff(np.log(a)) / (0.5 * (a[1:] + a[:-1])) ** 2))

    full = _theta_amplitudes(paper_design, 20.0)
    assert full[2] == pytest.approx(0.100, abs=5e-4) and full[-1] == pytest.approx(0.084, abs=5e-4)
    assert drain(full) == pytest.approx(1.2, abs=0.05)
    half = _theta_amplitudes(variant(paper_design, theta=0.05), 20.0)
    assert drain(half) == pytest.approx(drain(full), rel=0.03)          # the same law at half the amplitude


def test_the_residual_study_of_the_shipped_3_orbit_run(paper_design):
    """The README's residual per theta(0) over the report's 3 orbits: 2.03 cm, 7.80 cm, and 0.10 mm without
    theta, which is the in-plane transient still decaying (the linear run leaves 0.08 mm)."""
    from lincoulomb.tether.validation import residual_study

    runs = {(r.theta, r.reference_charge): r for r in residual_study(paper_design).runs}
    assert runs[0.1, "linearized"].measured_ptp_dL == pytest.approx(0.0780, abs=5e-5)
    assert runs[0.1, "linearized"].predicted_ptp_dL == pytest.approx(0.0780, abs=5e-5)
    assert runs[0.05, "linearized"].measured_ptp_dL == pytest.approx(0.0203, abs=5e-5)
    assert runs[0.0, "linearized"].measured_ptp_dL == pytest.approx(1.01e-4, abs=1e-6)
    linear = validate(paper_design).metrics["linear"]["final_orbit_ptp_dL_m"]
    assert linear == pytest.approx(7.9e-5, abs=1e-6)
