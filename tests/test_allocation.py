import numpy as np
import pytest

from lincoulomb.core.allocation import ChargeAllocator, pairs_of, two_craft_charges

RNG = np.random.default_rng(17)
Q_MAX = 2e-6


@pytest.mark.parametrize("product", [-2.07911e-12, -1e-14, -3.9e-12, 1e-12, 3.99e-12, -2.2e-12])
def test_two_craft_matches_closed_form_inside_bounds(product):
    allocator = ChargeAllocator(2, Q_MAX)
    result = allocator.solve([product])
    q1, q2 = two_craft_charges(product)
    np.testing.assert_allclose(result.charges, [q1, q2], rtol=1e-8)
    assert result.feasible and not result.saturated.any()


def test_two_craft_sequence_keeps_equal_magnitudes_and_saturates():
    allocator = ChargeAllocator(2, Q_MAX)
    for product in np.concatenate([np.linspace(-2e-12, -6e-12, 16), np.linspace(-6e-12, 3e-12, 16)]):
        result = allocator.solve([product])
        q1, q2 = two_craft_charges(product, Q_MAX)
        np.testing.assert_allclose(result.charges, [q1, q2], rtol=1e-7, atol=1e-15)
        inside = abs(product) <= Q_MAX**2
        assert result.feasible == inside
        assert result.saturated.all() == (not inside)


@pytest.mark.parametrize("n", [3, 5, 10])
def test_consistent_products_are_realized(n):
    allocator = ChargeAllocator(n, Q_MAX)
    for _ in range(5):
        q = RNG.uniform(-1.5e-6, 1.5e-6, n)
        products = np.array([q[i] * q[j] for i, j in pairs_of(n)])
        result = allocator.solve(products)
        assert result.feasible
        np.testing.assert_allclose(result.products, products, rtol=1e-7, atol=1e-20)
        # the products fix the charges up to a common sign
        np.testing.assert_allclose(np.abs(result.charges), np.abs(q), rtol=1e-6)


def test_infeasible_command_returns_best_bounded_charges_and_a_flag():
    allocator = ChargeAllocator(3, Q_MAX)
    q = np.array([3e-6, -2.5e-6, 1e-6])            # beyond the bound
    products = np.array([q[i] * q[j] for i, j in pairs_of(3)])
    result = allocator.solve(products)
    assert not result.feasible
    assert np.all(np.abs(result.charges) <= Q_MAX * (1 + 1e-12))
    assert result.saturated.any()
    # no bounded charges do better (local check around the answer)
    def error(c):
        return np.sum((np.array([c[i] * c[j] for i, j in pairs_of(3)]) - products) ** 2)
    best = error(result.charges)
    for _ in range(200):
        trial = np.clip(result.charges + RNG.normal(scale=2e-8, size=3), -Q_MAX, Q_MAX)
        assert error(trial) >= best * (1 - 1e-9)


def test_bad_allocator_arguments():
    with pytest.raises(ValueError):
        ChargeAllocator(1, Q_MAX)
    with pytest.raises(ValueError, match="q_max"):
        ChargeAllocator(2, -1.0)
    with pytest.raises(ValueError, match="products"):
        ChargeAllocator(3, Q_MAX).solve([1e-12])


def test_a_misleading_warm_start_is_recovered():
    allocator = ChargeAllocator(3, 1.0)
    allocator.solve([0.0024 * -0.219, 0.0024 * -0.122, -0.219 * -0.122])       # previous charges
    result = allocator.solve([-0.001885, -0.528491, 0.002597])
    assert result.feasible
    np.testing.assert_allclose(result.products, [-0.001885, -0.528491, 0.002597], rtol=1e-8)


def test_warm_start_keeps_the_nearest_of_equally_good_charges():
    """Three products fix the charges up to a common sign: the warm start picks which."""
    alloc = ChargeAllocator(3, Q_MAX)
    target = np.array([1.5, -1.0, -1.5]) * 1e-12                    # q = (1, 1.5, -1) uC up to the sign
    alloc.warm_start([-1e-6, -1.5e-6, 1e-6])
    flipped = alloc.solve(target).charges
    alloc.warm_start([1e-6, 1.5e-6, -1e-6])
    straight = alloc.solve(target).charges
    np.testing.assert_allclose(straight, [1e-6, 1.5e-6, -1e-6], rtol=1e-8)
    np.testing.assert_allclose(flipped, -straight, rtol=1e-8)
    with pytest.raises(ValueError, match="charges"):
        alloc.warm_start([1.0, 2.0])
