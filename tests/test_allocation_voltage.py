"""The allocation QP with a voltage bound |V| <= V_max, V = S q (issue 15): bounded, exact when slack, Eqs. 21-22."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from lincoulomb.core.allocation import (ChargeAllocator, pairs_of, two_craft_charges,
                                        two_craft_charges_voltage_bounded)
from lincoulomb.core.errors import ParameterError

K_C = 8.99e9          # N m^2 / C^2, the value of the papers
V_MAX = 30e3          # V


def elastance(centres, radii):
    """V = S q for single spheres: S_ii = k_c / R_i, S_ij = k_c / |c_i - c_j| (built here, independently)."""
    centres = np.asarray(centres, dtype=float)
    n = len(radii)
    s = np.empty((n, n))
    for i in range(n):
        for j in range(n):
            s[i, j] = K_C / radii[i] if i == j else K_C / np.linalg.norm(centres[i] - centres[j])
    return s


def products_of(q):
    return np.array([q[i] * q[j] for i, j in pairs_of(len(q))])


def polygon_maximum(s, v_max, sign):
    """Independent two-craft optimum: the largest sign * q1 q2 with |S q| <= v_max, by enumeration.

    sign * q1 q2 restricted to a line is a quadratic, so its maximum over the polygon is at a vertex
    (two bounds active) or at the stationary point of an edge (one bound active).
    """
    g = np.vstack([s, -s])
    h = np.concatenate([v_max, v_max])
    candidates = []
    for a in range(4):
        for b in range(a + 1, 4):
            m = g[[a, b]]
            if abs(np.linalg.det(m)) > 1e-9 * np.abs(m).max() ** 2:
                candidates.append(np.linalg.solve(m, h[[a, b]]))
        q0 = g[a] * h[a] / (g[a] @ g[a])
        d = np.array([-g[a, 1], g[a, 0]])
        if d[0] * d[1] != 0:
            candidates.append(q0 - d * (d[0] * q0[1] + d[1] * q0[0]) / (2 * d[0] * d[1]))
    feasible = [c for c in candidates if np.all(g @ c <= h * (1 + 1e-12))]
    return max(feasible, key=lambda c: sign * c[0] * c[1])


# --- two craft: the closed form (Eqs. 21-22 under the voltage bound) ------------------------------------------

def test_the_mutual_term_lets_attracting_spheres_hold_four_percent_more():
    # two 1 m spheres 25 m apart: q = s (1, -1) gives V_1 = k_c s (1/R - 1/L), so s = V R / k_c / (1 - R/L)
    s = elastance([[0, 0, 0], [25, 0, 0]], [1.0, 1.0])
    q1, q2 = two_craft_charges_voltage_bounded(-1e-9, s, V_MAX)
    lone = V_MAX * 1.0 / K_C
    assert q1 == pytest.approx(lone / (1 - 1 / 25), rel=1e-14) and q2 == -q1
    assert q1 / lone == pytest.approx(1.0417, abs=1e-4)
    # repelling charges raise each other's potential: s = V R / k_c / (1 + R/L)
    q1, q2 = two_craft_charges_voltage_bounded(1e-9, s, V_MAX)
    assert q1 == pytest.approx(lone / (1 + 1 / 25), rel=1e-14) and q2 == q1
    # inside the bound it is Eqs. 21-22 unchanged
    np.testing.assert_allclose(two_craft_charges_voltage_bounded(-4e-12, s, V_MAX), two_craft_charges(-4e-12),
                               rtol=1e-15)


def test_two_craft_sequence_equals_the_closed_form_for_equal_radii():
    s = elastance([[0, 0, 0], [25, 0, 0]], [1.0, 1.0])
    allocator = ChargeAllocator(2, None, v_max=V_MAX)
    attract, repel = two_craft_charges_voltage_bounded(-1.0, s, V_MAX)[0], two_craft_charges_voltage_bounded(1.0, s, V_MAX)[0]
    for product in np.concatenate([np.linspace(-2e-12, -2e-11, 12), np.linspace(-2e-11, 2e-11, 15)]):
        result = allocator.solve([product], elastance=s)
        closed = two_craft_charges_voltage_bounded(product, s, V_MAX)
        np.testing.assert_allclose(result.charges, closed, rtol=1e-7, atol=1e-15)
        np.testing.assert_allclose(result.voltages, s @ result.charges, rtol=1e-14)
        inside = abs(product) <= (attract if product < 0 else repel) ** 2
        assert result.feasible == inside
        assert result.saturated.all() == (not inside)
        assert np.all(np.abs(result.voltages) <= V_MAX * (1 + 1e-12))


@pytest.mark.parametrize("radii", [(1.0, 0.5), (2.0, 0.7)])
@pytest.mark.parametrize("sign", [-1.0, 1.0])
def test_two_craft_unequal_radii_closed_form_inside_and_the_polygon_optimum_beyond(radii, sign):
    s = elastance([[0, 0, 0], [0, 20, 0]], list(radii))
    limit = two_craft_charges_voltage_bounded(sign, s, V_MAX)[0]
    allocator = ChargeAllocator(2, None, v_max=V_MAX)
    for product in sign * np.array([0.3, 0.9, 0.999]) * limit**2:
        allocator.reset()
        result = allocator.solve([product], elastance=s)
        np.testing.assert_allclose(result.charges, two_craft_charges_voltage_bounded(product, s, V_MAX), rtol=1e-9)
        assert result.feasible
    # beyond: the larger sphere holds more, and the allocator finds the best bounded product (independent enumeration)
    best = polygon_maximum(s, np.full(2, V_MAX), sign)
    allocator.reset()
    result = allocator.solve([sign * 10 * limit**2], elastance=s)
    assert not result.feasible and result.saturated.all()
    assert result.products[0] == pytest.approx(best[0] * best[1], rel=1e-8)
    assert abs(result.products[0]) > 1.4 * limit**2          # more than equal magnitudes can give
    np.testing.assert_allclose(result.charges, np.sign(result.charges[0]) * np.sign(best[0]) * best, rtol=1e-6)


# --- the bound holds, and is invisible when slack -------------------------------------------------------------

@st.composite
def scenes(draw):
    n = draw(st.integers(2, 4))
    radii = draw(st.lists(st.floats(0.5, 2.0), min_size=n, max_size=n))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    centres = [np.zeros(3)]
    while len(centres) < n:                     # 8-40 m from the first, at least 6 m between any two
        c = rng.normal(size=3)
        c *= rng.uniform(8, 40) / np.linalg.norm(c)
        if all(np.linalg.norm(c - o) >= 6 for o in centres):
            centres.append(c)
    lone = V_MAX * np.array(radii) / K_C
    commands = []
    for _ in range(3):
        q = rng.uniform(-3, 3, n) * lone        # up to three times what a lone sphere may hold
        noisy = n > 2 and rng.uniform() < 0.5    # inconsistent products: no charges realize them, bound or not
        noise = rng.normal(scale=0.3, size=n * (n - 1) // 2) if noisy else 0.0
        commands.append((products_of(q) * (1 + noise), not noisy))
    q_max = draw(st.sampled_from([None, 2.0 * float(lone.max())]))
    moves = rng.uniform(0.8, 1.2, size=3)      # the formation breathes between commands
    return n, np.array(radii), np.array(centres), commands, q_max, moves


@settings(max_examples=25, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(scenes())
def test_the_voltages_never_exceed_the_bound(scene):
    n, radii, centres, commands, q_max, moves = scene
    allocator = ChargeAllocator(n, q_max, v_max=V_MAX)
    for (command, consistent), move in zip(commands, moves):
        s = elastance(centres * move, radii)
        result = allocator.solve(command, elastance=s)
        assert np.all(np.abs(result.voltages) <= V_MAX * (1 + 1e-12)), result.voltages
        np.testing.assert_allclose(result.voltages, s @ result.charges, rtol=1e-12, atol=1e-9)
        if q_max is not None:
            assert np.all(np.abs(result.charges) <= q_max * (1 + 1e-12))
        if result.feasible:
            # the solver's tolerance is relative to its charge scale (a lone sphere at the limit), not the command
            scale = max(np.max(np.abs(command)), (V_MAX * radii.min() / K_C) ** 2)
            np.testing.assert_allclose(result.products, command, rtol=0, atol=1e-8 * scale)
        elif consistent:                          # realizable but for the bound: the bound must be what binds
            assert result.saturated.any()


@settings(max_examples=30, deadline=None, derandomize=True)
@given(scenes())
def test_realizable_commands_are_realized_within_the_bound(scene):
    n, radii, centres, _, _, _ = scene
    s = elastance(centres, radii)
    rng = np.random.default_rng(n)
    q = rng.uniform(-1, 1, n) * 1e-6
    q *= 0.98 * V_MAX / np.max(np.abs(s @ q))       # 98 % of the bound on the highest craft
    result = ChargeAllocator(n, None, v_max=V_MAX).solve(products_of(q), elastance=s)
    assert result.feasible
    np.testing.assert_allclose(result.products, products_of(q), rtol=1e-7)
    if n >= 3:                                    # the products fix the charges up to a common sign
        np.testing.assert_allclose(result.charges * np.sign(result.charges[0] * q[0]), q, rtol=1e-6)


@pytest.mark.parametrize("n", [2, 3, 5])
def test_a_slack_bound_gives_the_unbounded_solution(n):
    rng = np.random.default_rng(100 + n)
    centres = np.array([[12.0 * i, 3.0 * (i % 2), 0.0] for i in range(n)])
    s = elastance(centres, np.ones(n))
    for k in range(6):
        q = rng.uniform(-3e-6, 3e-6, n)
        command = products_of(q) * (1 + (0.2 * rng.normal(size=len(pairs_of(n))) if k % 2 else 0.0))
        slack = 2.0 * np.max(np.abs(s @ q))
        # the charge-bounded allocator at the same charge scale (the lone sphere's charge at the slack voltage)
        free = ChargeAllocator(n, slack * 1.0 / K_C).solve(command)
        assert not free.saturated.any() and np.max(np.abs(s @ free.charges)) < 0.9 * slack
        bounded = ChargeAllocator(n, None, v_max=slack).solve(command, elastance=s)
        assert bounded.feasible == free.feasible
        assert not bounded.saturated.any()
        np.testing.assert_allclose(bounded.charges, free.charges, rtol=1e-7, atol=1e-13)
        np.testing.assert_allclose(bounded.products, free.products, rtol=1e-7, atol=1e-20)


# --- three craft at a realistic geometry ----------------------------------------------------------------------

CENTRES = np.array([[0.0, 0, 0], [12, 0, 0], [30, 4, 0]])      # 12, 18.4 and 30.3 m apart, 1 m spheres


def test_three_craft_hold_more_than_a_charge_bound_of_v_r_over_k_allows():
    s = elastance(CENTRES, np.ones(3))
    lone = V_MAX / K_C                                    # 3.337 uC: the isolated-sphere charge at 30 kV
    q = np.array([1.05, -1.08, 0.5]) * lone               # beyond it, but the neighbours' charges lower V
    assert np.max(np.abs(s @ q)) < V_MAX
    command = products_of(q)
    by_voltage = ChargeAllocator(3, None, v_max=V_MAX).solve(command, elastance=s)
    assert by_voltage.feasible and not by_voltage.saturated.any()
    np.testing.assert_allclose(by_voltage.charges * np.sign(by_voltage.charges[0]), q, rtol=1e-8)
    np.testing.assert_allclose(by_voltage.voltages, s @ q, rtol=1e-8)
    by_charge = ChargeAllocator(3, lone).solve(command)   # the isolated-sphere bound refuses it
    assert not by_charge.feasible


def test_three_craft_infeasible_command_returns_best_bounded_voltages():
    s = elastance(CENTRES, np.ones(3))
    lone = V_MAX / K_C
    q = np.array([2.0, -1.6, 1.2]) * lone
    command = products_of(q)
    for q_max in (None, 1.2 * lone):
        result = ChargeAllocator(3, q_max, v_max=V_MAX).solve(command, elastance=s)
        assert not result.feasible and result.saturated.any()
        assert np.all(np.abs(result.voltages) <= V_MAX * (1 + 1e-12))
        assert np.max(np.abs(result.voltages)) == pytest.approx(V_MAX, rel=1e-9)
        if q_max is not None:
            assert np.all(np.abs(result.charges) <= q_max * (1 + 1e-12))

        def error(c):
            return np.sum((products_of(c) - command) ** 2)

        # no bounded charges nearby do better (local check around the answer)
        best, rng, tried = error(result.charges), np.random.default_rng(5), 0
        for _ in range(400):
            trial = result.charges + rng.normal(scale=2e-3 * lone, size=3)
            if np.all(np.abs(s @ trial) <= V_MAX) and (q_max is None or np.all(np.abs(trial) <= q_max)):
                tried += 1
                assert error(trial) >= best * (1 - 1e-8)
        assert tried > 20


def test_the_geometry_may_change_between_calls():
    # the warm start is brought into each call's bound: closing in from 30 m to 8 m, repelling at the limit
    allocator = ChargeAllocator(2, None, v_max=V_MAX)
    for distance in np.linspace(30, 8, 12):
        s = elastance([[0, 0, 0], [distance, 0, 0]], [1.0, 1.0])
        result = allocator.solve([2e-11], elastance=s)
        np.testing.assert_allclose(result.charges, two_craft_charges_voltage_bounded(2e-11, s, V_MAX), rtol=1e-7)
        assert np.all(np.abs(result.voltages) <= V_MAX * (1 + 1e-12))


def test_bad_voltage_arguments_name_the_argument():
    s = elastance(CENTRES, np.ones(3))
    with pytest.raises(ParameterError, match="q_max"):
        ChargeAllocator(3, None)
    with pytest.raises(ParameterError, match="v_max"):
        ChargeAllocator(3, None, v_max=-1.0)
    with pytest.raises(ParameterError, match="v_max"):
        ChargeAllocator(3, None, v_max=[1.0, 2.0])
    with pytest.raises(ParameterError, match="elastance"):
        ChargeAllocator(3, None, v_max=V_MAX).solve([1e-12] * 3)
    with pytest.raises(ParameterError, match="elastance"):
        ChargeAllocator(3, None, v_max=V_MAX).solve([1e-12] * 3, elastance=s[:2])
    with pytest.raises(ParameterError, match="elastance"):
        ChargeAllocator(3, 1e-6).solve([1e-12] * 3, elastance=s)
    with pytest.raises(ParameterError, match="elastance"):
        two_craft_charges_voltage_bounded(1e-12, s, V_MAX)
