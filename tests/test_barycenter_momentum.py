"""Charged N-craft formation: angular momentum (Eq. 31) and the OEB sum of the CB's elements (Eq. 30)."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from lincoulomb.barycenter.elements import state_to_elements
from lincoulomb.core.constants import J2_EARTH, R_EARTH
from lincoulomb.barycenter.momentum import (ChargedFormation, initial_relative_states,
                                            formation_summary, oeb_scaling, simulate_formation)
from lincoulomb.core.constants import MU_EARTH
from lincoulomb.core.errors import ParameterError

DEG = np.pi / 180
TABLE1 = np.array([6739.6e3, 9e-4, 51.7 * DEG, 14.6 * DEG, -33.0 * DEG, -19.0 * DEG])
BASE = dict(masses=(50.0, 75.0, 100.0), positions=((20.0, 0.0, 5.0), (-10.0, 25.0, -5.0), (0.0, -20.0, 10.0)),
            charge_amplitudes=(4e-6, -3e-6, 3.6e-6), charge_periods=(1800.0, 2700.0, 3600.0),
            charge_phases=(0.0, 0.5, 1.0))


def formation(**changes):
    return ChargedFormation(**{**BASE, **changes})


@pytest.fixture(scope="module")
def j2_run():
    return simulate_formation(TABLE1, formation(j2=True))


def test_initial_states_are_barycentric():
    X, r, v = initial_relative_states(TABLE1, formation())
    m = np.array(BASE["masses"])
    assert np.abs(m @ r).max() < 1e-12 and np.abs(m @ v).max() < 1e-15
    assert state_to_elements(X) == pytest.approx(TABLE1, rel=1e-12)


def test_momentum_changes_only_by_the_gravity_torque(j2_run):
    s = formation_summary(j2_run)
    # J2 turns H by ~5e10 kg m^2/s in an orbit; one craft's Coulomb torque about the Earth moves
    # ~1e6 of it; the total changes by neither beyond the integrator's 1e-13 relative accuracy
    assert s["max_gravity_impulse_kg_m2_s"] > 1e10
    assert s["max_craft_coulomb_impulse_kg_m2_s"] > 1e5
    assert s["max_momentum_residual_kg_m2_s"] < 1e-12 * s["H0_kg_m2_s"]
    assert s["max_momentum_residual_kg_m2_s"] < 1e-4 * s["max_craft_coulomb_impulse_kg_m2_s"]
    assert s["max_coulomb_impulse_kg_m2_s"] < 1e-9


def test_point_mass_gravity_exerts_no_torque():
    h = simulate_formation(TABLE1, formation(orbits=0.5, samples=51))
    s = formation_summary(h)
    assert s["max_gravity_impulse_kg_m2_s"] < 1e-6 * s["max_craft_coulomb_impulse_kg_m2_s"]
    assert np.max(np.linalg.norm(h.H - h.H[0], axis=1)) < 1e-12 * s["H0_kg_m2_s"]


def test_charges_act_at_first_order(j2_run):
    idle = simulate_formation(TABLE1, formation(j2=True, charge_amplitudes=(0.0, 0.0, 0.0)))
    moved = np.max(np.linalg.norm(j2_run.r - idle.r, axis=-1))
    assert moved > 5.0                                                       # metres, of ~30 m separations
    change = np.max(np.abs(j2_run.element_differences - idle.element_differences), axis=(0, 1))
    s = formation_summary(j2_run)["max_abs_oeb_sum"]
    # charging moves each craft's elements by first-order amounts, the mass-weighted sum far less
    assert np.all(change > 10 * s)


def test_oeb_sum_grows_with_the_square_of_the_separations():
    res = oeb_scaling(TABLE1, formation(j2=True, scales=(0.5, 1.0, 2.0, 4.0), samples=101))
    assert res.exponents == pytest.approx(2.0, abs=0.02)
    assert res.difference_exponents == pytest.approx(1.0, abs=0.02)
    assert res.momentum_exponent == pytest.approx(2.0, abs=0.01)            # H - H_cb, Eq. (38)
    normalised = res.max_abs_oeb_sum / res.scales[:, None]**2
    assert np.ptp(normalised, axis=0) / normalised.mean(axis=0) == pytest.approx(np.zeros(6), abs=0.03)


def _absolute_rhs(f):
    m = np.array(f.masses)

    def rhs(t, y):
        R, V = y.reshape(-1, 6)[:, :3], y.reshape(-1, 6)[:, 3:]
        q = np.array(f.charge_amplitudes) * np.cos(2 * np.pi * t / np.array(f.charge_periods)
                                                  + np.array(f.charge_phases))
        r = np.linalg.norm(R, axis=1, keepdims=True)
        z2 = (R[:, 2:3] / r)**2
        acc = -MU_EARTH * R / r**3 - 1.5 * J2_EARTH * MU_EARTH * R_EARTH**2 / r**5 * R * np.hstack(
            [1 - 5 * z2, 1 - 5 * z2, 3 - 5 * z2])
        for i in range(len(m)):
            for j in range(len(m)):
                if i != j:
                    d = R[i] - R[j]
                    acc[i] += f.coulomb_constant * q[i] * q[j] * d / np.linalg.norm(d)**3 / m[i]
        return np.hstack([V, acc]).ravel()
    return rhs


def test_relative_motion_agrees_with_an_absolute_state_integration():
    f = formation(j2=True, orbits=0.25, samples=11)
    h = simulate_formation(TABLE1, f)
    X, r, v = initial_relative_states(TABLE1, f)
    y0 = np.hstack([X[:3] + r, X[3:] + v]).ravel()
    sol = solve_ivp(_absolute_rhs(f), (0, h.t[-1]), y0, method="DOP853", t_eval=h.t, rtol=1e-13, atol=1e-9)
    R = sol.y.T.reshape(len(h.t), 3, 6)[:, :, :3]
    m = np.array(f.masses)
    cb = np.einsum("i,tij->tj", m, R) / m.sum()
    assert np.max(np.abs(R - cb[:, None, :] - h.r)) < 1e-7                   # metres (measured 4e-9)
    assert np.max(np.abs(cb - h.barycenter[:, :3])) < 1e-4                   # (measured 5e-6)


def test_formation_settings_are_checked():
    with pytest.raises(ParameterError, match="at least two"):
        formation(masses=(50.0,), positions=((1.0, 0.0, 0.0),))
    with pytest.raises(ParameterError, match="same place"):
        formation(positions=((1.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)))
    with pytest.raises(ParameterError, match="charge_periods"):
        formation(charge_periods=(1.0, 2.0))
