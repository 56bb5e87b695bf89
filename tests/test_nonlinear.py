"""Nonlinear two-craft model: kinematics, numerics, equilibria and the invariants of internal forces."""

import dataclasses

import casadi as ca
import numpy as np
import pytest
from scipy.integrate import solve_ivp

import lincoulomb as lc
from lincoulomb.core.coulomb import debye_factor
from lincoulomb.tether.params import SimulationSettings
from lincoulomb.tether.stability import coupled_poles
from lincoulomb.tether.nonlinear import (exact_equilibrium, initial_state, integrate, linearized_equilibrium,
                                  nonlinear_response, tether_model)

RNG = np.random.default_rng(3)


def with_initial(design, **kw):
    return dataclasses.replace(design, initial=dataclasses.replace(design.initial, **kw))


def with_sim(design, **kw):
    return dataclasses.replace(design, simulation=dataclasses.replace(design.simulation, **kw))


@pytest.mark.parametrize("kind", ["linearized", "exact"])
def test_initial_state_round_trips_through_exact_hill_coordinates(paper_design, kind):
    f = paper_design.formation
    model = tether_model(f)
    eq = linearized_equilibrium(f) if kind == "linearized" else exact_equilibrium(f)
    for _ in range(20):
        ini = lc.InitialState(dL=RNG.uniform(-10, 10), psi=RNG.uniform(-1.5, 1.5), theta=RNG.uniform(-1.2, 1.2),
                              dL_dot=RNG.normal(0, 1e-3), psi_dot=RNG.normal(0, 1e-4), theta_dot=RNG.normal(0, 1e-4))
        hill = np.asarray(model.hill(initial_state(f, ini, eq))).ravel()
        w, length = f.orbit_rate, f.separation
        got = [hill[0] * length - length, hill[1], hill[2], hill[3] * length * w, hill[4] * w, hill[5] * w]
        expected = [ini.dL, ini.psi, ini.theta, ini.dL_dot, ini.psi_dot, ini.theta_dot]
        np.testing.assert_allclose(got, expected, rtol=1e-10, atol=1e-13)


def encke_reference(design, t_eval):
    """Independent computation: each craft's deviation from the reference circular orbit (Encke),
    SI units, integrated by scipy's DOP853 at tight tolerance."""
    f = design.formation
    mu, w, r_c = f.mu, f.orbit_rate, f.orbit_radius
    m1, m2, big_m = f.m1, f.m2, f.total_mass
    law = design.law
    c1, c2 = law.dimensional_gains(f)
    scale = f.reduced_mass * f.separation**2 / f.coulomb_constant
    q_ref = f.reference_charge_product

    def ref(t):
        c, s = np.cos(w * t), np.sin(w * t)
        return np.array([r_c * c, r_c * s, 0.0])

    def encke(r0, d):
        # g(r0 + d) - g(r0) without cancellation
        r = r0 + d
        n, n0 = np.linalg.norm(r), np.linalg.norm(r0)
        cube = -np.dot(d, 2 * r0 + d) * (n**2 + n * n0 + n0**2) / (n + n0)    # n0^3 - n^3
        return -mu * (d / n**3 + r0 * cube / (n**3 * n0**3))

    def rhs(t, y):
        d1, d2, v1, v2 = y[0:3], y[3:6], y[6:9], y[9:12]
        rho, rho_dot = d1 - d2, v1 - v2
        length = np.linalg.norm(rho)
        q = q_ref + scale * (-c1 * (length - f.separation) - c2 * np.dot(rho, rho_dot) / length)
        force = f.coulomb_constant * q / length**3 * rho
        r0 = ref(t)
        return np.concatenate([v1, v2, encke(r0, d1) + force / m1, encke(r0, d2) - force / m2])

    x0 = initial_state(f, design.initial, linearized_equilibrium(f))
    rho0 = x0[6:9] * f.separation
    rho_dot0 = x0[9:12] * f.separation * w
    d1, d2 = m2 / big_m * rho0, -m1 / big_m * rho0
    v1, v2 = m2 / big_m * rho_dot0, -m1 / big_m * rho_dot0
    sol = solve_ivp(rhs, (0, t_eval[-1]), np.concatenate([d1, d2, v1, v2]), method="DOP853", t_eval=t_eval,
                    rtol=1e-13, atol=1e-12)
    assert sol.success
    return np.linalg.norm(sol.y[0:3] - sol.y[3:6], axis=0) - f.separation


def test_separation_precision_against_independent_encke_integration(paper_design):
    # 5 orbits at GEO: dL from the CasADi (centre of mass + relative vector) model agrees with an
    # independent Encke formulation integrated by scipy to better than 1e-6 m
    design = with_sim(paper_design, samples_per_orbit=50)
    response = nonlinear_response(design, orbits=5)
    reference = encke_reference(design, response.t)
    error = np.max(np.abs(response.dL - reference))
    assert error < 1e-6, error


def raw_balance_equilibrium(formation):
    """Independent: solve both craft's radial force balance for (omega^2, Q) with a CasADi rootfinder."""
    f = formation
    r_c, length = f.orbit_radius, f.separation
    r1, r2 = r_c + f.m2 * length / f.total_mass, r_c - f.m1 * length / f.total_mass
    q_ref = f.reference_charge_product
    unknown = ca.SX.sym("v", 2)        # relative corrections of omega^2 and Q
    rate_sq = f.orbit_rate**2 * (1 + unknown[0])
    q = q_ref * (1 + unknown[1])
    shield = debye_factor(length, f.debye_length)
    coulomb = f.coulomb_constant * q * shield / length**2
    g1, g2 = f.mu / r1**2, f.mu / r2**2
    residual = ca.vertcat((f.m1 * (rate_sq * r1 - g1) + coulomb) / (f.m1 * g1),
                          (f.m2 * (rate_sq * r2 - g2) - coulomb) / (f.m2 * g2))
    solver = ca.rootfinder("balance", "newton", ca.Function("res", [unknown], [residual]),
                           {"abstol": 1e-16, "abstolStep": 1e-18})
    v = np.asarray(solver([0.0, 0.0])).ravel()
    return q_ref * (1 + v[1]), f.orbit_rate**2 * (1 + v[0])


@pytest.mark.parametrize("masses, length, debye", [((150, 150), 25, None), ((40, 400), 60, None),
                                                    ((100, 250), 30, 200.0)])
def test_exact_equilibrium_closed_form_matches_rootfinder(masses, length, debye):
    f = lc.TwoCraftFormation(masses[0], masses[1], length, 7.2915e-5, debye_length=debye)
    eq = exact_equilibrium(f)
    q, rate_sq = raw_balance_equilibrium(f)
    assert eq.charge_product == pytest.approx(q, rel=1e-7)
    assert eq.formation_rate**2 == pytest.approx(rate_sq, rel=1e-12)
    held = exact_equilibrium(f, hold="rate")
    assert held.formation_rate == pytest.approx(f.orbit_rate, rel=1e-15)
    assert held.charge_product == pytest.approx(eq.charge_product, rel=1e-9)


def test_exact_charge_tends_to_eq7():
    # Table 1: the exact product differs from Q_ref by a few parts in 1e13
    f = lc.TwoCraftFormation(150, 150, 25, 7.2915e-5)
    rel = (exact_equilibrium(f).charge_product - f.reference_charge_product) / abs(f.reference_charge_product)
    assert 0 < abs(rel) < 1e-12
    # unequal masses: a first-order difference in L / r_c, halving with L
    rels = []
    for length in (200.0, 100.0):
        g = lc.TwoCraftFormation(50, 450, length, 7.2915e-5)
        rels.append((exact_equilibrium(g).charge_product - g.reference_charge_product) / abs(g.reference_charge_product))
    assert rels[0] / rels[1] == pytest.approx(2.0, rel=1e-3)


def test_exact_reference_holds_the_static_formation(paper_design):
    # from zero errors, the loop around the exact equilibrium stays static; unequal masses make
    # the linearized Q_ref visibly off
    f = lc.TwoCraftFormation(50, 450, 200, 7.2915e-5)
    design = dataclasses.replace(paper_design, formation=f, initial=lc.InitialState())
    offsets = {}
    for kind in ("linearized", "exact"):
        r = nonlinear_response(with_sim(design, reference_charge=kind, rel_tol=1e-12, abs_tol=1e-14), orbits=2)
        offsets[kind] = np.max(np.abs(r.dL))
    assert offsets["exact"] < 3e-7               # 1.5e-9 of L_ref: integrator error (Adams, functional iteration)
    assert 5e-4 < offsets["linearized"] < 2e-3   # Q_ref is off at first order in L/r_c


def test_exact_reference_with_debye_shielding_holds(paper_design):
    f = dataclasses.replace(paper_design.formation, debye_length=150.0)
    design = dataclasses.replace(paper_design, formation=f, initial=lc.InitialState())
    r = nonlinear_response(with_sim(design, reference_charge="exact", rel_tol=1e-12, abs_tol=1e-14), orbits=2)
    assert np.max(np.abs(r.dL)) < 1e-7           # 2e-9 of L_ref: integrator error (Adams, functional iteration)
    assert r.Q[0] * 1e-12 == pytest.approx(f.reference_charge_product / debye_factor(25.0, 150.0), rel=1e-9)


def test_debye_factor_is_the_gradient_of_the_shielded_potential():
    # F = -q2 d/dr (k q1 e^{-r/lambda} / r), by central differences
    lam = 80.0
    for r in (5.0, 25.0, 120.0):
        h = 1e-4
        phi = lambda s: np.exp(-s / lam) / s  # noqa: E731
        force = -(phi(r + h) - phi(r - h)) / (2 * h)
        assert force * r**2 == pytest.approx(debye_factor(r, lam), rel=1e-8)


def eq48_inertial(formation, q_of_state):
    """Eq. (48) verbatim, gravity off: r1, r2, v1, v2 in SI units (an independent formulation)."""
    f = formation
    y = ca.SX.sym("y", 12)
    r1, r2, v1, v2 = y[0:3], y[3:6], y[6:9], y[9:12]
    rho = r1 - r2
    length = ca.norm_2(rho)
    q = q_of_state(rho / f.separation, (v1 - v2) / (f.separation * f.orbit_rate)) * abs(f.reference_charge_product)
    acc = f.coulomb_constant * q / length**3 * rho
    return y, ca.vertcat(v1, v2, acc / f.m1, -acc / f.m2)


def test_internal_forces_conserve_momentum_without_gravity(paper_design):
    # gravity off, charges varying wildly with the state: the centre of mass moves uniformly and the
    # total angular momentum is constant; Eq. (48) integrated directly agrees
    f = lc.TwoCraftFormation(120, 300, 25, 7.2915e-5)
    model = tether_model(f, gravity=False)
    x = model.x

    def wild(rho, rho_dot):
        return -1.0 + 0.8 * ca.sin(5 * rho[0] + 3 * rho_dot[1]) + 0.5 * ca.cos(7 * rho[2])

    q_expr = wild(x[6:9], x[9:12])
    ini = lc.InitialState(dL=2.0, psi=0.4, theta=0.3, dL_dot=1e-3, psi_dot=2e-4, theta_dot=-1e-4)
    x0 = initial_state(f, ini, linearized_equilibrium(f))
    tau = np.linspace(0, 4 * np.pi, 400)
    settings = SimulationSettings(rel_tol=1e-12, abs_tol=1e-14)
    states, q = integrate(model, x0, tau, q_expr, settings)
    assert np.ptp(q) > 1.0     # the charges really do vary
    r_c, length, w = f.orbit_radius, f.separation, f.orbit_rate
    big_r, big_v = states[0:3] * r_c, states[3:6] * r_c * w
    rho, rho_dot = states[6:9] * length, states[9:12] * length * w
    np.testing.assert_allclose(big_v, big_v[:, :1] * np.ones_like(big_v), rtol=0, atol=1e-9)
    np.testing.assert_allclose(big_r, big_r[:, :1] + big_v[:, :1] * (tau / w), rtol=1e-13)
    h = f.total_mass * np.cross(big_r.T, big_v.T) + f.reduced_mass * np.cross(rho.T, rho_dot.T)
    np.testing.assert_allclose(h, np.tile(h[0], (tau.size, 1)), rtol=1e-9, atol=1e-9 * np.abs(h[0]).max())
    # the same motion from Eq. (48) written in r1, r2
    y, ode = eq48_inertial(f, wild)
    m1, m2, big_m = f.m1, f.m2, f.total_mass
    y0 = np.concatenate([big_r[:, 0] + m2 / big_m * rho[:, 0], big_r[:, 0] - m1 / big_m * rho[:, 0],
                         big_v[:, 0] + m2 / big_m * rho_dot[:, 0], big_v[:, 0] - m1 / big_m * rho_dot[:, 0]])
    # craft positions relative to the initial centre of mass keep the direct integration well scaled
    shift = np.concatenate([big_r[:, 0], big_r[:, 0], np.zeros(6)])
    g = ca.integrator("eq48", "cvodes", {"x": y, "ode": ode}, 0.0, list(tau[1:] / w),
                      {"reltol": 1e-12, "abstol": 1e-12})
    ys = np.hstack([(y0 - shift)[:, None], np.asarray(g(x0=y0 - shift)["xf"])])
    rho_direct = ys[0:3] - ys[3:6]
    np.testing.assert_allclose(rho_direct, rho, rtol=1e-8, atol=1e-6)   # 1e-9 of the 1 km reached


def test_sample_and_hold_converges_to_continuous_control(paper_design):
    # zero-order hold delays the law by about half a period: the error is first order in the period
    cont = nonlinear_response(paper_design, orbits=1.5)
    errors = {}
    for period in (30.0, 60.0, 3000.0):
        held = nonlinear_response(with_sim(paper_design, control_period=period), orbits=1.5)
        errors[period] = np.max(np.abs(held.dL - cont.dL))
    assert errors[30.0] < 5e-3
    assert errors[60.0] / errors[30.0] == pytest.approx(2.0, rel=0.15)
    assert errors[3000.0] > 10 * errors[30.0]
    slow = held
    # the held charge is piecewise constant: one value per 3000 s period
    n_periods = int(np.ceil(slow.t[-1] / 3000.0))
    assert len(np.unique(slow.Q)) <= n_periods + 1


def test_collision_is_a_simulation_error(paper_design):
    design = dataclasses.replace(with_initial(paper_design, dL=-10.0, dL_dot=-5e-3), law=lc.PDLaw(-200.0, -50.0))
    with pytest.raises(lc.SimulationError, match="collided|integration failed|non-finite"):
        nonlinear_response(design, orbits=1)


def test_stiff_high_gain_loops_are_integrated_with_newton_iteration(paper_design):
    """Functional iteration serves the non-stiff loops only: a 1e6 gain still integrates (and settles)."""
    from lincoulomb.core.integrate import FUNCTIONAL_ITERATION_LIMIT, options

    stiff = dataclasses.replace(paper_design, law=lc.PDLaw(1e6, 1e6))
    assert np.max(np.abs(coupled_poles(stiff.law))) > FUNCTIONAL_ITERATION_LIMIT
    assert "nonlinear_solver_iteration" not in options(stiffness=1e3)
    assert options(stiffness=2.0)["nonlinear_solver_iteration"] == "functional"
    r = nonlinear_response(stiff, orbits=1)
    assert abs(r.dL[-1]) < 0.01 * abs(r.dL[0])


def test_functional_and_newton_iteration_agree_to_the_tolerance(paper_design):
    from lincoulomb.core.integrate import FUNCTIONAL_ITERATION_LIMIT
    import lincoulomb.core.integrate as integrate

    fast = nonlinear_response(paper_design, orbits=2)
    try:
        integrate.FUNCTIONAL_ITERATION_LIMIT = 0.0          # every loop counts as stiff: Newton iteration
        from lincoulomb.tether.nonlinear.simulate import _tether_simulator
        _tether_simulator.cache_clear()
        newton = nonlinear_response(paper_design, orbits=2)
    finally:
        integrate.FUNCTIONAL_ITERATION_LIMIT = FUNCTIONAL_ITERATION_LIMIT
        _tether_simulator.cache_clear()
    assert np.max(np.abs(fast.dL - newton.dL)) < 1e-6


def test_batch_runs_equal_single_runs_and_isolate_failures(paper_design):
    """The batch runner (a CasADi thread map) gives each sample the numbers of its single run."""
    from lincoulomb.tether.nonlinear import nonlinear_responses

    initials = [dataclasses.replace(paper_design.initial, dL=x, psi=p) for x, p in ((0.5, 0.1), (-0.3, 0.0),
                                                                                   (1.0, -0.2), (0.1, 0.05))]
    for initial, response in zip(initials, nonlinear_responses(paper_design, initials, orbits=1)):
        single = nonlinear_response(dataclasses.replace(paper_design, initial=initial), orbits=1)
        for name in ("dL", "psi", "theta", "dL_dot", "Q"):
            np.testing.assert_array_equal(getattr(response, name), getattr(single, name))
    unstable = dataclasses.replace(paper_design, law=lc.PDLaw(-200.0, -50.0))
    mixed = [dataclasses.replace(paper_design.initial, dL=-10.0, dL_dot=-5e-3), paper_design.initial,
             dataclasses.replace(paper_design.initial, dL=0.1)]
    outcomes = nonlinear_responses(unstable, mixed, orbits=1)
    assert isinstance(outcomes[0], lc.SimulationError)
    single = nonlinear_response(dataclasses.replace(unstable, initial=mixed[2]), orbits=1)
    np.testing.assert_array_equal(outcomes[2].dL, single.dL)
