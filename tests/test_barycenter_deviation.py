"""Barycenters and their deviation (Schaub & Kim 2004, Eqs. 2-3, 30, 45-48, Appendix Eqs. 52-63)."""

import numpy as np
import pytest

from lincoulomb.barycenter.deviation import (approximate_deviation, barycenter_deviation, cartesian_barycenter,
                                             deviation_constants, element_barycenter_residual,
                                             orbit_element_barycenter, second_order_deviation, state_hessian)
from lincoulomb.barycenter.elements import elements_to_state, state_to_elements, true_anomaly
from lincoulomb.core.errors import ParameterError

DEG = np.pi / 180
TABLE1 = np.array([6739.6e3, 9e-4, 51.7 * DEG, 14.6 * DEG, -33.0 * DEG, -19.0 * DEG])


def _hessian_norms(el):
    H = state_hessian(el)
    return np.array([[np.linalg.norm(H[:3, j, j]), np.linalg.norm(H[3:, j, j])] for j in range(6)])


@pytest.mark.parametrize("e", [0.0, 9e-4, 0.1, 0.6])
@pytest.mark.parametrize("M_deg", [-19.0, 40.0, 123.0, 200.0])
def test_appendix_constants_match_automatic_differentiation(e, M_deg):
    el = TABLE1.copy()
    el[1], el[5] = e, M_deg * DEG
    ours, ad = deviation_constants(el), _hessian_norms(el)
    assert ours[0, 0] == 0.0 and ad[0, 0] < 1e-20                 # Eq. (58): R is linear in a
    assert ours[1:, 0] == pytest.approx(ad[1:, 0], rel=1e-11)       # Eqs. (59)-(63)
    assert ours[:, 1] == pytest.approx(ad[:, 1], rel=1e-11)         # Eqs. (52)-(57)


def test_printed_eq59_is_low_by_one_minus_e_squared():
    for e in (9e-4, 0.3, 0.7):
        el = TABLE1.copy()
        el[1] = e
        f = true_anomaly(el[5], e)
        p = el[0] * (1 - e**2)
        printed = (p / (1 + e * np.cos(f)) * abs(np.sin(f)) / (np.sqrt(8) * (1 - e**2))
                   * np.sqrt(20 - 12 * np.cos(2 * f) + 8 * e * (5 * np.cos(f) - np.cos(3 * f))
                             + e**2 * (33 - np.cos(4 * f))))
        assert printed / _hessian_norms(el)[1, 0] == pytest.approx(1 - e**2, rel=1e-12)


def test_oeb_satisfies_eq30_across_the_angle_cut():
    craft = np.array([TABLE1, TABLE1, TABLE1])
    craft[:, 5] = [np.pi - 0.01, -np.pi + 0.02, np.pi - 0.005]
    craft[:, 0] += [100.0, -50.0, 20.0]
    m = [1.0, 2.0, 3.0]
    oeb = orbit_element_barycenter(craft, m)
    assert np.abs(element_barycenter_residual(craft, m, oeb)).max() < 1e-15
    expected_M = np.angle(np.exp(1j * (np.pi - 0.01 + (2 * 0.03 + 3 * 0.005) / 6)))
    assert oeb[5] == pytest.approx(expected_M, abs=1e-15)
    assert oeb[0] == pytest.approx(TABLE1[0] + (100 - 100 + 60) / 6)


def test_exact_deviation_equals_cb_of_craft_states():
    rng = np.random.default_rng(2)
    m = np.array([1.0, 2.0, 1.5])
    d = rng.normal(size=(3, 6)) * [300, 3e-5, 4e-5, 4e-5, 4e-5, 4e-5]
    d -= m @ d / m.sum()                                            # Eq. (30)
    dev = barycenter_deviation(TABLE1, d, m)
    cb = cartesian_barycenter(elements_to_state(TABLE1 + d), m)     # Eqs. (2)-(3), states subtracted plainly
    plain = cb - elements_to_state(TABLE1)
    assert dev[:3] == pytest.approx(plain[:3], abs=2e-8)
    assert dev[3:] == pytest.approx(plain[3:], abs=2e-11)


def test_second_order_deviation_is_the_leading_term():
    rng = np.random.default_rng(4)
    m = np.array([2.0, 1.0, 1.0, 3.0])
    d0 = rng.normal(size=(4, 6)) * [500, 5e-5, 7e-5, 7e-5, 7e-5, 7e-5]
    d0 -= m @ d0 / m.sum()
    errors = []
    for s in (1.0, 0.5, 0.25):
        exact, approx = barycenter_deviation(TABLE1, s * d0, m), second_order_deviation(TABLE1, s * d0, m)
        errors.append(np.linalg.norm(exact[:3] - approx[:3]) / np.linalg.norm(exact[:3]))
    # the remainder is third order: its relative size halves with the differences
    assert errors[0] < 1e-3
    assert errors[0] / errors[1] == pytest.approx(2, rel=0.05) and errors[1] / errors[2] == pytest.approx(2, rel=0.05)


def test_symmetric_pair_deviation_is_exactly_a_rotation_chord():
    # +-d in argp rotates R by +-d about the orbit normal: Delta R = r (1 - cos d) = 2 r sin^2(d/2) exactly
    d = 1.5e-4
    dev = barycenter_deviation(TABLE1, [[0, 0, 0, 0, d, 0], [0, 0, 0, 0, -d, 0]], [1, 1])
    r = np.linalg.norm(elements_to_state(TABLE1)[:3])
    assert np.linalg.norm(dev[:3]) == pytest.approx(2 * r * np.sin(d / 2)**2, rel=1e-12)
    approx = approximate_deviation(TABLE1, 4, [d, -d], [1, 1])[0]
    eps = 1 - approx / np.linalg.norm(dev[:3])
    assert eps == pytest.approx(-d**2 / 12, rel=1e-3)              # odd orders cancel: a fourth-order remainder


def test_semimajor_axis_differences_leave_the_position_unchanged():
    dev = barycenter_deviation(TABLE1, [[1000, 0, 0, 0, 0, 0], [-1000, 0, 0, 0, 0, 0]], [1, 1])
    assert np.all(dev[:3] == 0)                                     # Eq. (58)
    assert np.linalg.norm(dev[3:]) > 0


def test_cb_osculating_elements_differ_from_oeb_at_second_order():
    # Sec. III: the CB of a leader-follower pair on one circular orbit lies inside the orbit, and its
    # osculating elements predict it to move faster. CB at r cos d with speed v cos d gives
    # 1/a_CB = (2/cos d - cos^2 d)/r, so a - a_CB = 2 a d^2 to leading order; the OEB keeps a.
    circ = np.array([7e6, 0.0, 0.5, 0.2, 0.0, 0.0])
    craft = np.array([circ, circ])
    d = 1e-4
    craft[:, 5] = [d, -d]
    cb_el = state_to_elements(cartesian_barycenter(elements_to_state(craft), [1, 1]))
    assert circ[0] - cb_el[0] == pytest.approx(2 * circ[0] * d**2, rel=1e-3)
    assert orbit_element_barycenter(craft, [1, 1])[0] == circ[0]


def test_masses_are_checked():
    with pytest.raises(ParameterError, match="at least two"):
        barycenter_deviation(TABLE1, [[0, 0, 0, 0, 0, 0]], [1.0])
    with pytest.raises(ParameterError, match="positive"):
        orbit_element_barycenter([TABLE1, TABLE1], [1.0, -1.0])
