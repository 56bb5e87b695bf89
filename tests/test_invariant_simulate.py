"""Nonlinear verification of the invariant shapes: Eq. (4) integrated with CasADi/CVODES."""

import math

import numpy as np
import pytest

from lincoulomb.core.errors import SimulationError
from lincoulomb.invariant import (InvariantShape, design_charges, floquet_multipliers, integrate,
                                  relative_equilibrium_eigenvalues, verify_design)
from lincoulomb.invariant.simulate import design_separations, initial_state, trajectory_deviations

MASSES = (100.0, 75.0, 50.0)
CIRCULAR = InvariantShape(MASSES, (50.0, 25.0), 14400.0)
ELLIPTIC = InvariantShape(MASSES, (50.0, 25.0), 14400.0, (40.0, 20.0))


@pytest.fixture(scope="module")
def circular():
    return verify_design(CIRCULAR, design_charges(CIRCULAR).products, periods=3.0)


@pytest.fixture(scope="module")
def elliptic():
    return verify_design(ELLIPTIC, design_charges(ELLIPTIC).products, periods=3.0)


def test_fig8_circular_shape_holds_over_three_periods(circular):
    d = circular.deviations
    assert circular.window.t[-1] - circular.window.t[0] == pytest.approx(3 * 14400.0)
    assert d["max_ratio_error"] < 1e-5
    assert d["max_collinearity_error_m"] < 1e-3
    assert d["max_separation_error_m"] < 1e-3
    assert d["separation_range_m"]["r12"] == pytest.approx([50.0, 50.0], abs=1e-3)
    assert d["separation_range_m"]["r23"] == pytest.approx([25.0, 25.0], abs=1e-3)


def test_fig11_elliptic_separations_breathe_between_design_values(elliptic):
    d = elliptic.deviations
    assert d["max_ratio_error"] < 1e-5
    assert d["max_collinearity_error_m"] < 1e-3
    assert d["max_separation_error_m"] < 1e-3
    assert d["separation_range_m"]["r12"] == pytest.approx([40.0, 50.0], abs=1e-3)
    assert d["separation_range_m"]["r23"] == pytest.approx([20.0, 25.0], abs=1e-3)


def test_first_integrals_conserved(circular, elliptic):
    for v in (circular, elliptic):
        assert v.deviations["max_energy_drift_rel"] < 1e-8
        assert v.deviations["max_angular_momentum_drift_rel"] < 1e-8


def test_forward_run_holds_one_period_then_grows_at_floquet_rate(circular, elliptic):
    """Forward from the design the shape holds to 1e-9 for a period; the departure then grows
    by the largest Floquet multiplier per period: the shape is open-loop unstable."""
    for v in (circular, elliptic):
        first, second = v.forward_deviations[0], v.forward_deviations[1]
        assert first["max_ratio_error"] < 1e-8
        growth = second["max_ratio_error"] / first["max_ratio_error"]
        assert math.log(growth) == pytest.approx(math.log(v.stability.largest), rel=0.15)
        assert v.stability.largest > 1e5


def test_monodromy_matches_spinning_frame_eigenvalue():
    products = design_charges(CIRCULAR).products
    lam = relative_equilibrium_eigenvalues(CIRCULAR, products).real.max()
    mu = np.abs(floquet_multipliers(CIRCULAR, products)).max()
    assert mu == pytest.approx(math.exp(2 * math.pi * lam), rel=1e-6)
    assert lam == pytest.approx(2.384, abs=1e-3)


def test_gamma_changes_the_instability_but_not_the_orbit():
    """Along the null space the forces at the design shape do not change, but their gradients do."""
    d = design_charges(CIRCULAR)
    lam_opt = relative_equilibrium_eigenvalues(CIRCULAR, d.products).real.max()
    lam_nom = relative_equilibrium_eigenvalues(CIRCULAR, d.nominal).real.max()
    assert lam_nom == pytest.approx(1.829, abs=1e-3) and lam_opt > lam_nom
    traj = integrate(CIRCULAR, d.nominal, 14400.0, 100)
    assert trajectory_deviations(CIRCULAR, d.nominal, traj)["max_ratio_error"] < 1e-8


def test_spinning_and_inertial_frames_agree():
    products = design_charges(CIRCULAR).products
    a = integrate(CIRCULAR, products, 7200.0, 40, frame="spinning")
    b = integrate(CIRCULAR, products, 7200.0, 40, frame="inertial")
    assert np.max(np.abs(a.r - b.r)) < 1e-6
    assert np.max(np.abs(a.v - b.v)) < 1e-9


def test_kepler_design_separations():
    t = np.array([0.0, 0.25, 0.5]) * ELLIPTIC.period
    seps = design_separations(ELLIPTIC, t)
    assert seps[0] == pytest.approx([40.0, 20.0], rel=1e-14)
    assert seps[2] == pytest.approx([50.0, 25.0], rel=1e-14)
    assert seps[1, 0] == pytest.approx(45.0 * (1 - ELLIPTIC.eccentricity * math.cos(1.6817)), rel=1e-3)


def test_debye_compensated_circular_shape_holds():
    shape = InvariantShape(MASSES, (50.0, 25.0), 14400.0, debye_length=100.0)
    v = verify_design(shape, design_charges(shape).products, periods=3.0)
    assert v.deviations["max_ratio_error"] < 1e-5
    assert v.deviations["max_separation_error_m"] < 1e-3


def test_debye_breaks_the_elliptic_shape():
    """Not compensable: with a shielded force the elliptic shape is not invariant."""
    shape = InvariantShape(MASSES, (50.0, 25.0), 14400.0, (40.0, 20.0), debye_length=100.0)
    assert not shape.shielding_compensated
    v = verify_design(shape, design_charges(shape).products, periods=1.0, samples_per_period=100)
    assert v.deviations["max_ratio_error"] > 1e-2


def test_collision_is_a_simulation_error():
    """Released at rest, attracting craft fall together: reported, never integrated through."""
    products = -np.abs(design_charges(CIRCULAR).products)
    positions, velocities = initial_state(CIRCULAR)
    with pytest.raises(SimulationError, match="collide|CVODES"):
        integrate(CIRCULAR, products, 14400.0, 400, state=(positions, 0 * velocities), frame="inertial")
