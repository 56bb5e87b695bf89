"""Orbit elements <-> inertial states (Schaub & Kim 2004, Eqs. 40-43): textbook cases, round trips, offsets."""

import mpmath as mp
import numpy as np
import pytest

from lincoulomb.barycenter.elements import (element_differences, elements_to_state, kepler_eccentric_anomaly,
                                            mean_anomaly, state_offset, state_to_elements, true_anomaly)
from lincoulomb.core.errors import ParameterError

DEG = np.pi / 180
MU_VALLADO = 398600.4418e9
TABLE1 = np.array([6739.6e3, 9e-4, 51.7 * DEG, 14.6 * DEG, -33.0 * DEG, -19.0 * DEG])


def test_kepler_vallado_example_2_1():
    # Vallado (2013), Example 2-1: M = 235.4 deg, e = 0.4 -> E = 220.512074767522 deg
    E = kepler_eccentric_anomaly(235.4 * DEG, 0.4)
    assert np.degrees(E) == pytest.approx(220.512074767522, abs=1e-10)


def test_kepler_residual_at_round_off_for_all_eccentricities():
    rng = np.random.default_rng(3)
    M = rng.uniform(-20, 20, 5000)
    e = np.concatenate([rng.uniform(0, 0.999, 4990), [0.0, 1e-12, 0.9999, 0.9999, 0.5, 0, 0, 0, 0, 0]])
    E = kepler_eccentric_anomaly(M, e)
    assert np.max(np.abs(E - e * np.sin(E) - M) / (1 + np.abs(M))) < 1e-14
    assert E.shape == M.shape


def test_vallado_example_2_6_elements_to_state():
    # p = 11067.790 km, e = 0.83285, i = 87.87, raan = 227.89, argp = 53.38, f = 92.335 deg
    p, e = 11067.790e3, 0.83285
    el = [p / (1 - e**2), e, 87.87 * DEG, 227.89 * DEG, 53.38 * DEG, mean_anomaly(92.335 * DEG, e)]
    X = elements_to_state(el, MU_VALLADO) / 1e3
    assert X[:3] == pytest.approx([6525.368, 6861.532, 6449.119], abs=2e-3)
    assert X[3:] == pytest.approx([4.902279, 5.533140, -1.975710], abs=2e-6)


def test_vallado_example_2_5_state_to_elements():
    X = np.array([6524.834, 6862.875, 6448.296, 4.901327, 5.533756, -1.976341]) * 1e3
    a, e, i, raan, argp, M = state_to_elements(X, MU_VALLADO)
    assert a / 1e3 == pytest.approx(36127.343, abs=0.01)
    assert e == pytest.approx(0.832853, abs=1e-6)
    # Vallado prints raan truncated to 227.89 (227.898 to the digits of a and e)
    assert np.degrees([i, raan % (2 * np.pi), argp]) == pytest.approx([87.870, 227.89, 53.38], abs=1e-2)
    assert np.degrees(true_anomaly(M, e)) == pytest.approx(92.335, abs=1e-3)


def test_curtis_example_4_3_state_to_elements():
    X = np.array([-6045.0, -3490.0, 2500.0, -3.457, 6.618, 2.533]) * 1e3
    a, e, i, raan, argp, M = state_to_elements(X, 398600e9)
    assert e == pytest.approx(0.1712, abs=1e-4)
    assert a / 1e3 == pytest.approx(8788, abs=1)
    assert np.degrees([i, raan % (2 * np.pi), argp]) == pytest.approx([153.2, 255.3, 20.07], abs=0.05)
    assert np.degrees(true_anomaly(M, e)) == pytest.approx(28.45, abs=0.01)


def _random_elements(rng, n, e):
    return np.column_stack([rng.uniform(6.6e6, 4.2e7, n), e, rng.uniform(0.01, np.pi - 0.01, n),
                            rng.uniform(-np.pi, np.pi, (n, 3))])


@pytest.mark.parametrize("e", [0.7, 0.1, 9e-4, 1e-7, 1e-12])
def test_state_round_trip(e):
    rng = np.random.default_rng(7)
    el = _random_elements(rng, 400, np.full(400, e))
    X = elements_to_state(el)
    back = state_to_elements(X)
    X2 = elements_to_state(back)
    scale = np.concatenate([np.linalg.norm(X[:, :3], axis=1, keepdims=True)] * 3
                           + [np.linalg.norm(X[:, 3:], axis=1, keepdims=True)] * 3, axis=1)
    assert np.max(np.abs(X2 - X) / scale) < 1e-14
    d = element_differences(back, el)
    assert np.max(np.abs(d[:, 0]) / el[:, 0]) < 1e-13
    assert np.max(np.abs(d[:, 1])) < 1e-15
    assert np.max(np.abs(d[:, 2:4])) < 1e-13
    # argp and M are individually ill-conditioned as e -> 0; their sum and the e vector are not
    assert np.max(np.abs(np.angle(np.exp(1j * (d[:, 4] + d[:, 5]))))) < 1e-13
    ev = back[:, 1] * np.exp(1j * back[:, 4]) - el[:, 1] * np.exp(1j * el[:, 4])
    assert np.max(np.abs(ev)) < 4e-15
    if e >= 9e-4:
        assert np.max(np.abs(d[:, 4:])) < 1e-10


def test_circular_and_equatorial_conventions():
    el = np.array([7e6, 0.0, 0.0, 0.3, 0.4, 0.5])   # raan + argp + M = 1.2 is the true longitude
    back = state_to_elements(elements_to_state(el))
    assert back[1] == pytest.approx(0.0, abs=1e-15) and back[2] == pytest.approx(0.0, abs=1e-15)
    assert back[3] == 0.0 and back[4] == 0.0
    assert back[3] + back[4] + back[5] == pytest.approx(1.2, abs=1e-14)


def _gamma_mp(el, mu):
    a, e, i, O, w, M = el
    E = mp.findroot(lambda x: x - e * mp.sin(x) - M, M)
    eta = mp.sqrt(1 - e * e)
    xi = [a * (mp.cos(E) - e), a * eta * mp.sin(E)]
    k = mp.sqrt(mu * a) / (a * (1 - e * mp.cos(E)))
    vxi = [-k * mp.sin(E), k * eta * mp.cos(E)]
    cO, sO, ci, si, cw, sw = mp.cos(O), mp.sin(O), mp.cos(i), mp.sin(i), mp.cos(w), mp.sin(w)
    P = [cO * cw - sO * sw * ci, sO * cw + cO * sw * ci, sw * si]
    Q = [-cO * sw - sO * cw * ci, -sO * sw + cO * cw * ci, cw * si]
    return [xi[0] * P[j] + xi[1] * Q[j] for j in range(3)] + [vxi[0] * P[j] + vxi[1] * Q[j] for j in range(3)]


def test_state_offset_matches_40_digit_reference():
    mp.mp.dps = 40
    mu = 3.986004418e14
    rng = np.random.default_rng(0)
    for e in (9e-4, 0.1, 0.7):
        for _ in range(6):
            base = TABLE1.copy()
            base[1], base[5] = e, rng.uniform(-np.pi, np.pi)
            d = rng.normal(size=6) * np.array([1000, 1e-4, 1.5e-4, 1.5e-4, 1.5e-4, 1.5e-4])
            ours = state_offset(base, d, mu)
            bm, dm = [mp.mpf(float(x)) for x in base], [mp.mpf(float(x)) for x in d]
            g0, g1 = _gamma_mp(bm, mu), _gamma_mp([x + y for x, y in zip(bm, dm)], mu)
            ref = np.array([float(g1[j] - g0[j]) for j in range(6)])
            assert np.linalg.norm(ours[:3] - ref[:3]) < 4e-15 * np.linalg.norm(ref[:3])
            assert np.linalg.norm(ours[3:] - ref[3:]) < 4e-15 * np.linalg.norm(ref[3:])


def test_state_offset_agrees_with_state_difference_and_broadcasts():
    rng = np.random.default_rng(1)
    base = _random_elements(rng, 50, rng.uniform(0, 0.8, 50))
    d = rng.normal(size=(50, 6)) * np.array([1e5, 1e-2, 1e-2, 1e-2, 1e-2, 1e-2])
    d[:, 1] = np.clip(d[:, 1], -base[:, 1], 0.1)
    plain = elements_to_state(base + d) - elements_to_state(base)
    ours = state_offset(base, d)
    assert np.max(np.abs(ours - plain) / np.abs(plain).max(axis=1, keepdims=True)) < 1e-9
    assert state_offset(TABLE1, np.zeros((4, 3, 6))).shape == (4, 3, 6)
    assert np.all(state_offset(TABLE1, np.zeros(6)) == 0)


@pytest.mark.parametrize("bad, field", [([7e6, 1.0, 0, 0, 0, 0], "elements.e"),
                                        ([7e6, -0.1, 0, 0, 0, 0], "elements.e"),
                                        ([-7e6, 0.1, 0, 0, 0, 0], "elements.a")])
def test_non_elliptic_elements_are_rejected(bad, field):
    with pytest.raises(ParameterError) as info:
        elements_to_state(bad)
    assert info.value.field == field


def test_hyperbolic_state_is_rejected():
    with pytest.raises(ParameterError, match="not an elliptic orbit"):
        state_to_elements([7e6, 0, 0, 0, 12e3, 0])
