"""What charges can and cannot control in a spinning three-craft shape; the LQR and its Floquet multipliers."""

import control as ct
import numpy as np
import pytest

from conftest import DESIGNS

from lincoulomb.design import load_design
from lincoulomb.invariant import InvariantShape
from lincoulomb.invariant.control import (bryson_weights, closed_loop_multipliers, controllability,
                                          cyclic_periodic_lqr, frozen_lqr, lifted_periodic_lqr, lqr_design,
                                          periodic_controllability, reduced_model, sampled_model,
                                          sampled_spectral_radius)
from lincoulomb.invariant.hold import design_hold_law
from lincoulomb.invariant.linearize import circular_model
from lincoulomb.invariant.plant import ShapePlant


@pytest.fixture(scope="module")
def circular():
    return ShapePlant(load_design(DESIGNS / "hogan2010-circular.toml", "invariant").shape)


@pytest.fixture(scope="module")
def elliptic():
    return ShapePlant(load_design(DESIGNS / "hogan2010-elliptic.toml", "invariant").shape)


def _mode(report, lam):
    return min(report.modes, key=lambda m: abs(m["eigenvalue"] - lam))


def test_momentum_and_out_of_plane_uncontrollable_in_plane_shape_controllable(circular):
    c = controllability(circular_model(circular))
    assert c.kalman_rank == 7              # 12 - H_z level - tilt of the spin plane (2) - out-of-plane bending (2)
    zero = _mode(c, 0.0)
    assert zero["multiplicity"] == 2 and zero["pbh_deficiency"] == 1
    assert list(zero["left_vectors"][0]) == ["Hz"]                   # the angular-momentum level, nothing else
    tilt = _mode(c, 1j)                    # +-i: in-plane Kepler breathing (controllable) and the tilt (not)
    assert tilt["multiplicity"] == 2 and tilt["pbh_deficiency"] == 1
    assert set(tilt["left_vectors"][0]) <= {"zeta_s", "zeta_u", "zeta_s'", "zeta_u'"}
    bend = [m for m in c.uncontrollable if abs(m["eigenvalue"].imag) > 1.5]
    assert len(bend) == 2 and all(set(m["left_vectors"][0]) <= {"zeta_s", "zeta_u", "zeta_s'", "zeta_u'"}
                                  for m in bend)
    assert bend[0]["eigenvalue"].imag == pytest.approx(1.92300, abs=1e-5)
    for lam in (2.384, -2.384, 1.9964j):                              # every in-plane shape mode is controllable
        assert _mode(c, lam)["pbh_deficiency"] == 0
    assert c.phase_controllable            # the spin phase is a symmetry, not an uncontrollable mode
    assert c.reduced_rank == 6             # both separations and the in-plane bend


def test_periodic_reachability_of_the_elliptic_shape(elliptic):
    """The same structure for the periodic sampled system: reachable 7 of 12, H_z and the out-of-plane block not."""
    r = periodic_controllability(sampled_model(elliptic, 50))
    assert r["reachability_rank"] == 7 and r["reduced_rank"] == 6
    directions = sorted(m["direction"] for m in r["modes"])
    assert directions.count("angular-momentum level H_z") == 1
    assert directions.count("out-of-plane bending") == 2 and directions.count("tilt of the spin plane (H_x, H_y)") == 2
    for m in r["modes"]:
        assert abs(complex(*m["floquet_multiplier"])) == pytest.approx(1.0, abs=1e-6)   # nothing damps them


def test_reduction_drops_only_rounding(circular):
    red = reduced_model(circular_model(circular))
    assert max(red.residuals.values()) < 1e-14
    assert np.allclose(sorted(np.linalg.eigvals(red.a).real), [-2.38399, 0, 0, 0, 0, 2.38399], atol=1e-5)


def test_lqr_poles_and_the_sampled_continuous_gain(circular):
    """Continuous LQR (Bryson 5 cm, 10 %) is stable, but flown with a zero-order hold at P/100 it diverges."""
    red = reduced_model(circular_model(circular))
    d = lqr_design(red, *bryson_weights(circular, 0.05, 0.1))
    assert d.poles.real.max() < 0 and d.slowest_decay == pytest.approx(0.7454, abs=1e-3)
    assert sampled_spectral_radius(red, d.gain, 2 * np.pi / 100) > 1.0
    assert sampled_spectral_radius(red, d.gain, 2 * np.pi / 400) < 1.0


def test_sampled_model_matches_c2d(circular):
    """Exact discretization two ways: CVODES sensitivities of the nonlinear flow and c2d (zoh) of the reduced model."""
    red = reduced_model(circular_model(circular))
    sm = sampled_model(circular, 100)
    sysd = ct.c2d(red.ss(), sm.dt, "zoh")
    assert np.max(np.abs(sysd.A - sm.f[0])) < 1e-9
    assert np.max(np.abs(sysd.B - sm.g[0])) < 1e-9


def test_elliptic_sampled_model_residuals(elliptic):
    r = sampled_model(elliptic, 20).residuals
    assert r["phase_column"] < 1e-10 and r["hz_row"] < 1e-10 and r["out_of_plane"] < 1e-20
    assert r["design_propagation"] < 1e-9


def test_shipped_designs_multipliers_inside_the_unit_circle(circular, elliptic):
    assert design_hold_law(circular).max_abs_multiplier == pytest.approx(0.00925, abs=2e-4)
    assert design_hold_law(elliptic).max_abs_multiplier == pytest.approx(0.00518, abs=2e-4)


def test_random_unequal_mass_circular_shapes():
    rng = np.random.default_rng(14)
    for _ in range(10):
        masses = tuple(10 ** rng.uniform(1, 2.7, 3))
        r12, chi = rng.uniform(20, 80), 10 ** rng.uniform(-0.5, 0.5)
        law = design_hold_law(ShapePlant(InvariantShape(masses, (r12, chi * r12), 14400.0)))
        assert law.max_abs_multiplier < 0.1, (masses, r12, chi)


def test_random_unequal_mass_elliptic_shapes():
    rng = np.random.default_rng(2010)
    for _ in range(2):
        masses = tuple(10 ** rng.uniform(1, 2.7, 3))
        r12, chi, peri = rng.uniform(20, 80), 10 ** rng.uniform(-0.5, 0.5), rng.uniform(0.7, 0.95)
        shape = InvariantShape(masses, (r12, chi * r12), 14400.0, (peri * r12, peri * chi * r12))
        law = design_hold_law(ShapePlant(shape), steps=60)
        assert law.max_abs_multiplier < 0.1, (masses, r12, chi, peri)


def test_one_period_lifted_dare_is_ill_posed_here(circular):
    """Why the elliptic law is not the one-period lifted DARE: over a period the open loop grows by 3e6 and
    the optimal closed loop shrinks by ~1e-30, and SciPy's DARE gives up; on a benign problem it equals dlqr."""
    sm = sampled_model(circular, 50)
    f, g = sm.periodic()
    q, r = bryson_weights(circular, 0.05, 0.1)
    with pytest.raises(np.linalg.LinAlgError):
        lifted_periodic_lqr(f, g, q * sm.dt, r * sm.dt, phases=[0])
    f, g = np.repeat(sm.f, 5, axis=0), np.repeat(sm.g, 5, axis=0)
    qs, rs = np.eye(6) * 1e-2, np.eye(3)
    k_l = lifted_periodic_lqr(f, g, qs, rs, phases=[0])
    k_d = np.asarray(ct.dlqr(f[0], g[0], qs, rs)[0])
    assert np.max(np.abs(k_l[0] - k_d)) < 1e-6 * np.max(np.abs(k_d))


def test_kepler_breathing_and_rigid_tilt_in_every_circular_shape():
    """The homothetic (Kepler) breathing at +-i is in every reduced model, the rigid tilt at +-i out of plane."""
    rng = np.random.default_rng(7)
    for _ in range(4):
        masses = tuple(10 ** rng.uniform(1, 2.7, 3))
        r12, chi = rng.uniform(20, 80), 10 ** rng.uniform(-0.5, 0.5)
        m = circular_model(ShapePlant(InvariantShape(masses, (r12, chi * r12), 14400.0)))
        for block in (reduced_model(m).a, m.a_y[8:, 8:]):
            p = np.real(np.poly(block))
            _, rem = np.polydiv(p, [1, 0, 1])
            assert np.max(np.abs(rem)) < 1e-9 * np.max(np.abs(p))


@pytest.mark.slow
def test_frozen_gains_near_the_exact_periodic_optimum(elliptic):
    """Cyclic-reformulation DARE (the exact periodic LQR, 300 states) against the frozen-phase gains."""
    sm = sampled_model(elliptic, 50)
    q, r = bryson_weights(elliptic, 0.05, 0.1)
    q, r = q * sm.dt, r * sm.dt
    k_cyc, off = cyclic_periodic_lqr(sm.f, sm.g, q, r)
    k_frz = frozen_lqr(sm.f, sm.g, q, r)
    assert off < 1e-8
    assert np.max(np.abs(k_frz - k_cyc)) < 0.03 * np.max(np.abs(k_cyc))
    mu_c = np.abs(closed_loop_multipliers(sm.f, sm.g, k_cyc)).max()
    mu_f = np.abs(closed_loop_multipliers(sm.f, sm.g, k_frz)).max()
    assert mu_c < 0.01 and mu_f < 0.01
