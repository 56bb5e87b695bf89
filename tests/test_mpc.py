"""The model predictive law: unconstrained it is the discrete LQR; constrained it never leaves the bound and
captures where the clipped laws do not."""

import dataclasses

import numpy as np
import pytest

import lincoulomb as lc
from lincoulomb.core.errors import DesignFileError, ParameterError, SimulationError
from lincoulomb.tether.laws import LQRLaw, PDLaw
from lincoulomb.tether.laws.mpc import MPCLaw, MPCPolicy, sampled_plant
from lincoulomb.tether.nonlinear import nonlinear_response, nonlinear_responses
from lincoulomb.tether.saturation import converges

from conftest import DESIGNS


@pytest.fixture(scope="module")
def design():
    return lc.load_tether_design(DESIGNS / "natarajan2006-mpc.toml")


def _law(design, **kw):
    law = design.law
    return MPCLaw.from_weights(law.q_diag, law.r, law.period_nd, kw.pop("horizon", law.horizon), **kw)


def test_the_sampled_plant_is_the_zero_order_hold_of_the_canonical_model(design):
    """A_d = exp(A T) and B_d = int_0^T exp(A s) ds B, by SciPy's block exponential."""
    from scipy.linalg import expm

    from lincoulomb.tether.laws.lqr import in_plane_plant

    a, b = in_plane_plant()
    t = design.law.period_nd
    block = expm(np.block([[a, b], [np.zeros((1, 5))]]) * t)
    a_d, b_d = sampled_plant(t)
    np.testing.assert_allclose(a_d, block[:4, :4], rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(b_d, block[:4, 4:], rtol=1e-12, atol=1e-14)


def test_the_terminal_cost_solves_the_discrete_riccati_equation(design):
    a, b = sampled_plant(design.law.period_nd)
    p, q, r = np.array(design.law.riccati), np.diag(design.law.q_diag), design.law.r
    k = np.linalg.solve(r + b.T @ p @ b, b.T @ p @ a)
    residual = a.T @ p @ a - p - a.T @ p @ b @ k + q
    assert np.max(np.abs(residual)) < 1e-9 * np.max(np.abs(p))
    np.testing.assert_allclose(k.ravel(), design.law.gain, rtol=1e-9)


@pytest.mark.parametrize("horizon", [1, 5, 30])
def test_unconstrained_mpc_is_the_discrete_lqr_whatever_the_horizon(design, horizon):
    """Through the QP itself (a state box too wide to act keeps OSQP solving) and through the rollout."""
    rng = np.random.default_rng(horizon)
    loose = MPCPolicy(_law(design, horizon=horizon, box_x=0.02, box_psi=0.5), -1.0, None)
    free = MPCPolicy(_law(design, horizon=horizon), -1.0, None)
    for _ in range(20):
        z = rng.normal(size=4) * (0.1, 0.05, 0.02, 0.01)
        lqr = -float(design.law.gain_nd @ z)
        assert free.deviation(z) == pytest.approx(lqr, rel=1e-12, abs=1e-15)
    for _ in range(20):
        z = rng.normal(size=4) * (0.01, 0.005, 0.002, 0.001)
        # the box does not bind, but a rollout inside it is checked, so the QP runs only where it must:
        loose._rollout_box = [(rows, limit * 0.0 - 1.0) for rows, limit in loose._rollout_box]   # force the QP
        assert loose.deviation(z) == pytest.approx(-float(design.law.gain_nd @ z), rel=1e-6, abs=1e-8)
    assert loose.stats.solves == 20 and loose.stats.not_converged == 0
    assert free.stats.solves == 0 and free.stats.steps == 20


def test_the_input_bound_is_a_hard_constraint_of_the_qp(design):
    bound = 1.05
    policy = MPCPolicy(design.law, -1.0, bound)
    rng = np.random.default_rng(7)
    commands = [policy.command(rng.normal(size=4) * (0.2, 0.1, 0.05, 0.05)) for _ in range(200)]
    assert max(abs(c) for c in commands) <= bound + 1e-12
    assert policy.stats.solves > 50                          # many steps had a bound active
    assert policy.stats.not_converged <= 0.01 * policy.stats.solves    # far states: a rare solve is cut short
    assert any(abs(abs(c) - bound) < 1e-9 for c in commands)     # and the bound is used, not avoided


def test_a_solve_cut_short_is_counted_and_still_applies_a_charge_within_the_bound(design):
    policy = MPCPolicy(design.law, -1.0, 1.05)
    policy._solver.update_settings(max_iter=1, polishing=False)
    z = np.array([0.2, 0.0, 0.05, 0.02])
    command = policy.command(z)
    assert policy.stats.not_converged == 1
    assert abs(command) <= 1.05 + 1e-12


def test_with_a_slack_bound_the_flown_mpc_is_the_discrete_lqr_on_the_nonlinear_plant(design):
    """The same sampled loop, the same δL history: the QP never binds, so the law is u = -K_d z."""
    loose = dataclasses.replace(design, max_abs_charge=None, initial=dataclasses.replace(design.initial, dL=0.5))
    mpc = nonlinear_response(loose, orbits=1.0)
    lqr = nonlinear_response(dataclasses.replace(loose, law=design.law.linear_equivalent()), orbits=1.0)
    assert np.max(np.abs(mpc.dL - lqr.dL)) < 1e-9


def test_the_mpc_never_exceeds_the_bound_on_the_nonlinear_plant(design):
    response = nonlinear_response(design)
    bound = design.max_abs_charge * 1e6
    assert np.max(np.abs(response.Q_cmd)) <= bound**2 * (1 + 1e-9)
    assert np.max(np.abs(response.q1)) <= bound * (1 + 1e-12)
    assert np.isclose(np.min(response.Q_cmd), -bound**2, rtol=1e-6)          # it plans on the bound
    assert converges(design, response)


def test_the_shipped_manoeuvre_is_captured_by_the_mpc_and_lost_by_the_clipped_pd(design):
    pd = dataclasses.replace(design, law=PDLaw.from_n_alpha(12.0, 2.28))
    (run,) = nonlinear_responses(pd, [pd.initial])
    assert isinstance(run, SimulationError) or not converges(pd, run)
    assert converges(design, nonlinear_response(design))


@pytest.mark.slow
def test_at_the_tight_bound_the_mpc_capture_interval_contains_the_clipped_pd_one(design):
    from lincoulomb.tether.constrained import mpc_study

    study = mpc_study(design, factors=(1.0,), rounds=6)
    (pd_lo, pd_hi), (mpc_lo, mpc_hi) = study.at_design_bound("pd_clipped"), study.at_design_bound("mpc")
    assert mpc_lo <= pd_lo and mpc_hi >= pd_hi
    assert mpc_lo < design.initial.dL < pd_lo                # the shipped δL(0) is between the two
    stats = study.solve_stats
    assert stats["steps"] > stats["qp_solves"] > 0 and stats["not_converged"] == 0
    assert stats["max_solve_s"] > 0


def test_the_design_file_names_each_mpc_key(tmp_path):
    text = (DESIGNS / "natarajan2006-mpc.toml").read_text()
    cases = {
        'control_period_s = 600.0': ("# none", "control.law"),
        'horizon_steps = 30': ("horizon_steps = 0", "control.horizon_steps"),
        'max_dQ_C2 = 6.2e-13': ("max_dQ_C2 = 6.2e-13\nbound_dL_m = -1.0", "control.bound_dL_m"),
        'max_psi_rad = 0.1': ("max_psi_rad = 0.1\nbound_psi_rad = 4.0", "control.bound_psi_rad"),
        'law = "mpc"': ('law = "lqr"', "control.horizon_steps"),
    }
    for old, (new, key) in cases.items():
        path = tmp_path / "x.toml"
        path.write_text(text.replace(old, new, 1))
        with pytest.raises(DesignFileError) as info:
            lc.load_tether_design(path)
        assert key in str(info.value), str(info.value)
    path.write_text(text + "\n[uncertainty]\nsamples = 10\n")
    with pytest.raises(DesignFileError, match="uncertainty"):
        lc.load_tether_design(path)


def test_the_law_refuses_bad_parameters(design):
    law = design.law
    with pytest.raises(ParameterError, match="horizon_steps"):
        MPCLaw.from_weights(law.q_diag, law.r, law.period_nd, 0)
    with pytest.raises(ParameterError, match="box_x"):
        MPCLaw.from_weights(law.q_diag, law.r, law.period_nd, 10, box_x=-1.0)
    with pytest.raises(ParameterError, match="control_period"):
        nonlinear_response(dataclasses.replace(design, simulation=dataclasses.replace(design.simulation,
                                                                                        control_period=300.0)))


def test_the_linear_equivalent_is_an_lqr_law_with_the_discrete_gain(design):
    eq = design.law.linear_equivalent()
    assert isinstance(eq, LQRLaw)
    np.testing.assert_array_equal(eq.gain_nd, design.law.gain_nd)


def test_near_the_static_capture_limit_on_the_paper_manoeuvre_the_clipped_pd_converges_and_the_mpc_does_not(design):
    """What the README says linear MPC does not do: at 1.48 μC from δL(0) = +0.5 m the PD law, which lets ψ
    swing, converges; the MPC and its clipped discrete LQR, which weight ψ, lose the formation."""
    paper = dataclasses.replace(design, max_abs_charge=1.48e-6, initial=dataclasses.replace(design.initial, dL=0.5))
    outcome = {}
    for name, law in (("pd", PDLaw.from_n_alpha(12.0, 2.28)), ("lqr", design.law.linear_equivalent()),
                      ("mpc", design.law)):
        trial = dataclasses.replace(paper, law=law)
        (run,) = nonlinear_responses(trial, [trial.initial], orbits=4.0)
        outcome[name] = not isinstance(run, SimulationError) and converges(trial, run)
    assert outcome == {"pd": True, "lqr": False, "mpc": False}


def test_the_product_range_of_bounded_potentials_is_that_of_the_potential_box_corners():
    """`product_limits` against a brute-force search over the box of potentials (two-sphere elastance)."""
    from lincoulomb.actuator.closedloop import product_limits
    from lincoulomb.actuator.elastance import two_sphere_charges

    k_c, v_max, q_scale = 8.99e9, 14e3, 2.07911e-12
    for r1, r2, length in ((1.0, 1.0, 25.0), (1.0, 1.5, 12.0), (0.5, 2.0, 6.0)):
        grid = np.linspace(-v_max, v_max, 401)
        v1, v2 = np.meshgrid(grid, grid)
        q1, q2 = two_sphere_charges(v1, v2, r1, r2, length, k_c)
        products = q1 * q2 / q_scale
        lowest, highest = product_limits((r1, r2, v_max, k_c), length, q_scale)
        assert lowest == pytest.approx(products.min(), rel=1e-9)
        assert highest == pytest.approx(products.max(), rel=1e-9)
        assert product_limits((r1, r2, v_max, k_c), length, q_scale, charge_bound=0.5) == (max(lowest, -0.5),
                                                                                          min(highest, 0.5))


def test_with_an_actuator_the_mpc_plans_within_the_voltage_limit_on_the_nonlinear_plant(design, tmp_path):
    from lincoulomb.actuator.closedloop import actuator_response

    path = tmp_path / "mpc-voltage.toml"
    text = (DESIGNS / "natarajan2006-mpc.toml").read_text().replace("dL_m = -5.0", "dL_m = -3.0")
    path.write_text(text + "\n[actuator]\nsphere_radii_m = [1.0, 1.0]\nmax_abs_voltage_kV = 14.0\n")
    with_actuator = lc.load_tether_design(path)
    history = actuator_response(with_actuator)
    peak = max(np.max(np.abs(history.V1)), np.max(np.abs(history.V2)))
    assert 13.5 < peak <= 14.0 * (1 + 1e-9)             # the limit is used, never passed
    assert converges(with_actuator, history)
