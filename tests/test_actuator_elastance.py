"""The elastance model: isolated-sphere limit, the two-sphere closed form, symmetry, forces (issue 15)."""

import numpy as np
import pytest

from lincoulomb.actuator.elastance import (
    K_C, charges_from_voltages, craft_charges_from_voltages, craft_elastance, elastance_matrix, msm_forces,
    two_sphere_charges, two_sphere_voltages, voltages_from_charges,
)
from lincoulomb.actuator.params import ActuatorParams
from lincoulomb.core.errors import ParameterError


def test_isolated_sphere_limit():
    # q = V R / k_c for one sphere, and for two spheres as they move apart (error ~ R/r)
    q = charges_from_voltages([[0, 0, 0]], [0.5], [30e3])
    assert q[0] == pytest.approx(30e3 * 0.5 / K_C, rel=1e-15)
    for r in (1e3, 1e6):
        q = charges_from_voltages([[0, 0, 0], [r, 0, 0]], [1.0, 2.0], [30e3, -10e3])
        assert q == pytest.approx([30e3 * 1.0 / K_C, -10e3 * 2.0 / K_C], rel=3 * 2.0 / r)


def test_two_sphere_closed_form():
    R1, R2, r = 1.0, 0.7, 25.0
    V = np.array([21e3, -13e3])
    q = charges_from_voltages([[0, 0, 0], [0, r, 0]], [R1, R2], V)
    det = K_C * (1 / (R1 * R2) - 1 / r**2)
    expected = [(V[0] / R2 - V[1] / r) / det, (V[1] / R1 - V[0] / r) / det]
    assert q == pytest.approx(expected, rel=1e-13)
    assert two_sphere_charges(V[0], V[1], R1, R2, r) == pytest.approx(expected, rel=1e-13)
    # and back: V_i = k_c (q_i/R_i + q_j/r)
    assert voltages_from_charges([[0, 0, 0], [0, r, 0]], [R1, R2], q) == pytest.approx(V, rel=1e-13)
    assert two_sphere_voltages(q[0], q[1], R1, R2, r) == pytest.approx(V, rel=1e-13)


def test_paper_charges_need_four_percent_less_voltage():
    # Table 1: q = +-1.4419 uC at 25 m between 1 m spheres: V = +-k_c q (1/R - 1/L), 4 % below k_c q / R
    q = 1.4419e-6
    v1, v2 = two_sphere_voltages(q, -q, 1.0, 1.0, 25.0)
    assert v1 == pytest.approx(-v2, rel=1e-15)
    assert v1 == pytest.approx(K_C * q * 0.96, rel=1e-15)
    assert v1 / 1e3 == pytest.approx(12.444, abs=1e-3)


def test_symmetric_spheres_equal_and_opposite():
    # equal spheres, opposite potentials: opposite charges; equal potentials: equal charges (symmetry)
    c = [[0, 0, 0], [5, 0, 0]]
    q = charges_from_voltages(c, [1, 1], [1e3, -1e3])
    assert q[0] == pytest.approx(-q[1], rel=1e-15)
    q = charges_from_voltages(c, [1, 1], [1e3, 1e3])
    assert q[0] == pytest.approx(q[1], rel=1e-15)
    # equal potentials: each charge is V / (k_c (1/R + 1/r))
    assert q[0] == pytest.approx(1e3 / (K_C * (1 + 1 / 5)), rel=1e-14)
    S = elastance_matrix([[0, 0, 0], [3, 1, 0], [-2, 5, 1]], [0.5, 1.0, 0.3])
    assert np.allclose(S, S.T, rtol=0, atol=0)
    assert np.all(np.linalg.eigvalsh(S) > 0)


def test_force_is_point_charge_force_of_solved_charges():
    r = 12.0
    spheres = [(np.array([[0.0, 0, 0]]), np.array([1.0])), (np.array([[r, 0, 0]]), np.array([0.5]))]
    V = [20e3, -15e3]
    total, per = craft_charges_from_voltages(spheres, V)
    forces, torques = msm_forces(spheres, V)
    F = K_C * total[0] * total[1] / r**2       # attractive (negative product): craft 1 pulled towards +x
    assert forces[0] == pytest.approx([-F, 0, 0], rel=1e-14, abs=1e-20)
    assert forces[1] == pytest.approx([F, 0, 0], rel=1e-14, abs=1e-20)
    assert np.allclose(torques[0], 0) and np.allclose(torques[1], np.cross([r, 0, 0], forces[1]))


def test_multi_sphere_craft_share_potential_and_newton_third_law():
    rng = np.random.default_rng(4)
    spheres = [(rng.normal(size=(3, 3)) * 0.8 + [0, 0, 0], np.array([0.3, 0.25, 0.2])),
               (rng.normal(size=(2, 3)) * 0.8 + [9, 2, 0], np.array([0.4, 0.3]))]
    V = np.array([25e3, -8e3])
    total, per = craft_charges_from_voltages(spheres, V)
    centres = np.vstack([s[0] for s in spheres])
    radii = np.concatenate([s[1] for s in spheres])
    potentials = voltages_from_charges(centres, radii, np.concatenate(per))
    assert potentials == pytest.approx([V[0]] * 3 + [V[1]] * 2, rel=1e-12)
    # craft capacitance: total charges = inv(S_c) V
    assert np.linalg.solve(craft_elastance(spheres), V) == pytest.approx(total, rel=1e-12)
    forces, torques = msm_forces(spheres, V)
    assert forces[0] == pytest.approx(-forces[1], rel=1e-12)
    # total angular momentum: torques about a common point cancel
    assert torques[0] + torques[1] == pytest.approx(np.zeros(3), abs=1e-12 * np.abs(torques).max())


@pytest.mark.parametrize("centres,radii", [
    ([[0, 0, 0], [1.5, 0, 0]], [1.0, 1.0]),      # overlap
    ([[0, 0, 0], [2.0, 0, 0]], [1.0, 1.0]),      # touching
    ([[0, 0, 0]], [-1.0]),
    ([[0, 0]], [1.0]),
    ([[0, 0, 0], [5, 0, 0]], [1.0]),
    ([[0, 0, np.nan]], [1.0]),
])
def test_invalid_spheres_raise(centres, radii):
    with pytest.raises(ParameterError):
        elastance_matrix(centres, radii)


def test_actuator_params_validate_and_place_spheres():
    a = ActuatorParams(sphere_radii_m=((1.0,), (1.0,)), max_abs_voltage_kV=30.0, charging_time_constant_s=50.0)
    assert a.single_spheres and a.max_abs_voltage_V == 30e3
    S = a.craft_elastance([[0, 0, 0], [25, 0, 0]])
    assert S == pytest.approx(K_C * np.array([[1, 0.04], [0.04, 1]]), rel=1e-15)
    m = ActuatorParams(sphere_radii_m=((0.5, 0.5), (1.0,)), sphere_offsets_m=(((0, 1, 0), (0, -1, 0)), ((0, 0, 0),)))
    spheres = m.craft_spheres([[0, 0, 0], [20, 0, 0]])
    assert spheres[0][0].tolist() == [[0, 1, 0], [0, -1, 0]]
    for kwargs, key in [
        (dict(sphere_radii_m=((1.0,), (-1.0,))), "sphere_radii_m"),
        (dict(sphere_radii_m=()), "sphere_radii_m"),
        (dict(sphere_radii_m=((1.0,), (1.0,)), max_abs_voltage_kV=0.0), "max_abs_voltage_kV"),
        (dict(sphere_radii_m=((1.0,), (1.0,)), charging_time_constant_s=float("nan")), "charging_time_constant_s"),
        (dict(sphere_radii_m=((1.0,), (1.0,)), max_abs_current_uA="x"), "max_abs_current_uA"),
        (dict(sphere_radii_m=((1.0, 1.0), (1.0,))), "sphere_offsets_m"),          # two spheres at one point
        (dict(sphere_radii_m=((1.0,), (1.0,)), sphere_offsets_m=(((0, 0),), ((0, 0, 0),))), "sphere_offsets_m"),
    ]:
        with pytest.raises(ParameterError) as err:
            ActuatorParams(**kwargs)
        assert err.value.field == key
