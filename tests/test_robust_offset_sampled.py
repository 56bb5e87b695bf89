"""The vacuum-designed law in a plasma, and sampled / delayed control: closed forms, discretizations, nonlinear runs."""

import dataclasses

import control as ct
import numpy as np
import pytest

from lincoulomb.core.errors import ParameterError
from lincoulomb.robust import offset as O
from lincoulomb.robust import sampled as S
from lincoulomb.robust.parametric import closed_loop_matrix
from lincoulomb.tether.nonlinear import nonlinear_response

C1, C2 = 12.0, 2.28 * 3**0.5
PD = (0.0, 0.0, C1 / 3, C2 / 3)


def test_vacuum_offset_roots_in_closed_form():
    assert O.equilibrium_offset(0.0, -1.0, C1 / 3) == pytest.approx(0.0, abs=1e-15)
    for k in (0.7, 1.3):
        # a gain error k on dQ only: (1 + x)^3 = 1 + k C1 x/3, whose other roots solve x^2 + 3x + 3 - kC1/3 = 0
        other = (-3 + np.sqrt(4 * k * C1 / 3 - 3)) / 2
        assert O.equilibrium_offset(0.0, -1.0, k * C1 / 3, guess=other + 0.01) == pytest.approx(other, rel=1e-12)
    for k in (0.96, 1.3):
        # on the whole product (k Q, the Monte Carlo's actuator): (1 + x)^3 = k (1 + C1 x/3); no root near
        # nadir once k < 3 (9/8)^2 / C1 = 0.949 (the fold of this cubic)
        x = O.equilibrium_offset(0.0, -1.0, C1 / 3, k)
        assert (1 + x) ** 3 == pytest.approx(k * (1 + C1 * x / 3), rel=1e-13) and abs(x) < 0.5
    assert O.equilibrium_offset(0.0, -1.0, C1 / 3, 0.94) is None


def test_a_gain_error_on_the_whole_command_loses_the_equilibrium_at_eq_o3_not_at_0_75():
    k_star, x_star = O.command_gain_fold(C1 / 3)
    assert (k_star, x_star) == (pytest.approx(729 / 768, abs=1e-15), pytest.approx(1 / 8, abs=1e-15))
    k_num, x_num = O.min_command_gain(0.0, -1.0, PD)                 # continuation, Newton roots, CasADi poles
    assert k_num == pytest.approx(k_star, abs=1e-9) and x_num == pytest.approx(x_star, abs=1e-5)
    above = O.equilibrium_offset(0.0, -1.0, C1 / 3, 1.001 * k_star)
    assert above is not None and np.max(O.offset_poles(above, 0.0, -1.0, PD, k=1.001 * k_star).real) < 0
    assert O.equilibrium_offset(0.0, -1.0, C1 / 3, 0.999 * k_star) is None
    # an error on the feedback part only keeps the equilibrium and the loop stable down to 9/C1 = 0.75
    for k, stable in ((0.751, True), (0.9, True), (0.749, False)):
        assert bool(np.linalg.eigvals(closed_loop_matrix(PD, 0.0, k)).real.max() < 0) is stable
    # in a plasma, against a direct minimization of k(x) = (1 + x)^3 / ((1 + K_x x) f(r (1 + x))) over x
    from scipy.optimize import minimize_scalar

    r = 0.25
    direct = minimize_scalar(lambda x: (1 + x) ** 3 / ((1 + C1 / 3 * x) * O.shielding(r * (1 + x))),
                             bounds=(0.0, 0.5), method="bounded", options={"xatol": 1e-12})
    k_r, x_r = O.min_command_gain(r, -1.0, PD)
    assert k_r == pytest.approx(direct.fun, abs=1e-9) and x_r == pytest.approx(direct.x, abs=1e-4)
    assert k_r == pytest.approx(0.98117, abs=1e-5)


def test_offset_small_r_asymptotics():
    for r in (1e-3, 3e-3, 1e-2):
        x = O.equilibrium_offset(r, -1.0, C1 / 3)
        assert x / (3 * r**2 / (2 * (C1 - 9))) - 1 == pytest.approx(0, abs=10 * r)
        assert x / O.first_order_offset(r, -1.0, C1 / 3) - 1 == pytest.approx(0, abs=10 * r**2 + 1e-9)


def test_law_matched_to_the_plasma_has_no_offset():
    for r in (0.05, 0.25, 0.5):
        assert abs(O.equilibrium_offset(r, -1.0 / O.shielding(r), C1 / 3)) < 1e-14


def test_holding_limit_is_the_fold_of_eq_o1():
    r_fold, x_fold = O.holding_limit(0.0, -1.0, PD)
    assert 25.0 / r_fold == pytest.approx(77.8576, abs=1e-3)
    h = 1e-6
    residual = lambda x: O.equilibrium_residual(x, r_fold, -1.0, C1 / 3)  # noqa: E731
    assert abs(residual(x_fold)) < 1e-12
    assert abs((residual(x_fold + h) - residual(x_fold - h)) / (2 * h)) < 1e-6       # a double root: a fold
    assert np.abs(O.offset_poles(x_fold, r_fold, -1.0, PD)).min() < 1e-4             # a pole at 0


def test_table1_offsets_against_the_force_balance_and_nonlinear_simulations(paper_design):
    result = O.offset_study(paper_design)
    rows = {round(r["debye_length_m"]): r["offset_m"] for r in result.rows}
    assert rows[100] == pytest.approx(0.911550, abs=1e-6) and rows[1400] == pytest.approx(0.003944, abs=1e-6)
    assert result.holding_debye_length == pytest.approx(77.8576, abs=1e-3)
    for check in result.checks:                          # RK4 Monte Carlo runs, 5 orbits from the nadir
        assert abs(check["difference_m"]) < 3e-5


def test_beyond_the_fold_the_craft_drift_apart(paper_design):
    lam = 0.97 * O.offset_study(paper_design).holding_debye_length
    assert abs(O._simulated_offset(paper_design, lam)) > 20.0


@pytest.mark.parametrize("period", [0.01, 0.3, 1.7])
def test_python_control_zoh_matches_the_block_exponential(period):
    a, b = S.in_plane(0.4, 0.8)
    for x, y in zip(S.zoh(a, b, period), S.zoh_expm(a, b, period)):
        np.testing.assert_allclose(x, y, rtol=1e-10, atol=1e-12 * max(1, np.abs(y).max()))


def test_small_period_limit_is_second_order():
    decay = np.linalg.eigvals(closed_loop_matrix(PD)).real.max()
    err = [abs(S.spectral_radius(PD, t) - np.exp(decay * t)) for t in (1e-4, 1e-3)]
    assert err[1] / err[0] == pytest.approx(100, rel=0.05)


def test_delayed_loop_matches_python_control_interconnection():
    t = 0.12
    a, b = S.in_plane()
    plant = ct.sample_system(ct.ss(a, b, np.eye(4), np.zeros((4, 1))), t, method="zoh")
    delay = ct.ss([[0.0]], [[1.0]], [[1.0]], [[0.0]], dt=t)
    loop = ct.feedback(plant, delay * ct.ss([], [], [], np.array([PD]), dt=t), sign=-1)
    np.testing.assert_allclose(np.sort_complex(loop.poles()),
                               np.sort_complex(np.linalg.eigvals(S.sampled_closed_loop(PD, t, delay=1))), atol=1e-10)


@pytest.mark.parametrize("delay", [0, 1])
def test_period_bound_agrees_with_the_matrix_exponential_and_is_the_first_crossing(delay):
    t_star = S.max_stable_period(PD, delay)
    assert t_star == pytest.approx(S.max_stable_period(PD, delay, method="expm"), rel=1e-10)
    assert S.spectral_radius(PD, t_star, delay) == pytest.approx(1.0, abs=1e-9)
    assert max(S.spectral_radius(PD, t, delay, method="expm") for t in np.linspace(1e-3, t_star * (1 - 1e-6), 200)) < 1
    assert S.spectral_radius(PD, t_star * (1 + 1e-6), delay) > 1.0
    z = np.linalg.eigvals(S.sampled_closed_loop(PD, t_star, delay))
    critical = z[np.argmin(np.abs(np.abs(z) - 1))]
    if delay == 0:
        assert critical.real == pytest.approx(-1.0, abs=1e-8)      # a flip
    else:
        assert abs(critical.imag) > 0.1                             # a complex pair


def test_table1_bounds_and_nonlinear_runs_either_side(paper_design):
    result = S.sampling_analysis(paper_design)
    assert result.max_period == pytest.approx(0.567048307512 / 7.2915e-5, rel=1e-9)      # 7776.8 s
    assert result.max_period_delayed == pytest.approx(0.157030960850 / 7.2915e-5, rel=1e-9)  # 2153.6 s
    assert result.expm_relative_difference < 1e-10
    assert len(result.checks) == 4
    for c in result.checks:
        assert c["outcome"] == ("converges" if c["period_factor"] < 1 else "diverges")
        assert (c["predicted_growth_per_orbit"] < 1) == (c["period_factor"] < 1)
        assert c["measured_growth_per_orbit"] == pytest.approx(c["predicted_growth_per_orbit"], rel=0.2)


def test_delay_needs_sampled_control(paper_design):
    with pytest.raises(ParameterError, match="delay"):
        nonlinear_response(paper_design, delay=1)


def test_delay_zero_is_the_plain_sampled_loop_and_delay_changes_it(paper_design):
    d = dataclasses.replace(paper_design, simulation=dataclasses.replace(paper_design.simulation,
                                                                         control_period=2000.0, orbits=1.0))
    plain, zero, one = nonlinear_response(d), nonlinear_response(d, delay=0), nonlinear_response(d, delay=1)
    np.testing.assert_array_equal(plain.dL, zero.dL)
    assert one.Q[0] * 1e-12 == pytest.approx(paper_design.formation.reference_charge_product, rel=1e-12)
    assert np.abs(one.dL - plain.dL).max() > 1e-3
