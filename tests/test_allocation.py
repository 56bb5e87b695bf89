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


def test_every_qp_step_is_the_exact_active_set_solution_and_is_counted(monkeypatch):
    """Each Gauss-Newton step is a box-bounded QP of three variables: OSQP with polishing must give its exact
    solution (checked against every one of the 3^3 active sets), and the allocator counts the steps."""
    import itertools

    allocator = ChargeAllocator(3, Q_MAX)
    solver = allocator._solver
    steps = []
    real_update, real_solve = solver.update, solver.solve
    problem = {}

    def update(**kw):
        problem.update(kw)
        return real_update(**kw)

    def solve(**kw):
        result = real_solve(**kw)
        steps.append((dict(problem), result.x.copy()))
        return result

    monkeypatch.setattr(solver, "update", update)
    monkeypatch.setattr(solver, "solve", solve)
    rng = np.random.default_rng(7)
    for _ in range(30):
        q = rng.uniform(-2.0, 2.0, 3) * Q_MAX           # often beyond the bound: the box binds
        result = allocator.solve(np.array([q[i] * q[j] for i, j in pairs_of(3)]))
        assert result.converged
    assert allocator.qp_solves == len(steps) > 30 and allocator.unconverged == 0
    rows, cols = allocator._px_rows, allocator._px_cols
    for p, x in steps:
        hessian = np.zeros((3, 3))
        hessian[rows, cols] = p["Px"]
        hessian = hessian + np.triu(hessian, 1).T
        best = None
        for active in itertools.product((0, 1, 2), repeat=3):          # free, at the lower, at the upper bound
            y = np.where(np.array(active) == 1, p["l"], np.where(np.array(active) == 2, p["u"], 0.0))
            free = [i for i in range(3) if active[i] == 0]
            if free:
                fixed = [i for i in range(3) if active[i] != 0]
                rhs = -p["q"][free] - hessian[np.ix_(free, fixed)] @ y[fixed]
                y[free] = np.linalg.solve(hessian[np.ix_(free, free)], rhs)
            if np.all(y >= p["l"] - 1e-12) and np.all(y <= p["u"] + 1e-12):
                value = 0.5 * y @ hessian @ y + p["q"] @ y
                best = (value, y) if best is None or value < best[0] else best
        np.testing.assert_allclose(x, best[1], atol=1e-12)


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
