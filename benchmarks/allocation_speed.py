"""Benchmark: warm-started OSQP charge allocation per control step against a general NLP and a closed form.

For 2, 3, 5 and 10 craft a sequence of control steps commands slowly varying
(consistent) charge products; `lincoulomb.core.allocation.ChargeAllocator` solves
each step warm-started from the last, the baseline solves the same bounded
least-squares problem, min sum (q_i q_j - Q_ij)^2 with |q_i| <= q_max, with
scipy's SLSQP from the previous charges. Both must reach the same products.
For two craft the closed form (`two_craft_charges`, Eqs. 21-22 with the bound)
beats both, so the two-craft simulations use it.

Run: python benchmarks/allocation_speed.py
"""

import time

import numpy as np
from scipy.optimize import minimize

from lincoulomb.core.allocation import ChargeAllocator, pairs_of, two_craft_charges

STEPS = 200
Q_MAX = 2e-6


def commands(n, rng):
    q = rng.uniform(-1.2e-6, 1.2e-6, n)
    drift = rng.normal(scale=2e-9, size=(STEPS, n)).cumsum(axis=0)
    return [np.array([(q + d)[i] * (q + d)[j] for i, j in pairs_of(n)]) for d in drift]


def slsqp(n):
    pairs = pairs_of(n)
    rows = np.array([p[0] for p in pairs])
    cols = np.array([p[1] for p in pairs])
    state = {"q": None}

    def solve(target):
        t = target / Q_MAX**2

        def f(x):
            r = x[rows] * x[cols] - t
            g = np.zeros(n)
            np.add.at(g, rows, 2 * r * x[cols])
            np.add.at(g, cols, 2 * r * x[rows])
            return float(r @ r), g

        x0 = state["q"] if state["q"] is not None else np.ones(n) * 0.5
        res = minimize(f, x0, jac=True, method="SLSQP", bounds=[(-1, 1)] * n,
                       options={"ftol": 1e-20, "maxiter": 500})
        state["q"] = res.x
        return res.x * Q_MAX
    return solve


def run(n, rng):
    cmds = commands(n, rng)
    alloc = ChargeAllocator(n, Q_MAX)
    alloc.solve(cmds[0])
    t0 = time.perf_counter()
    ours = [alloc.solve(c) for c in cmds]
    t_osqp = (time.perf_counter() - t0) / STEPS
    base = slsqp(n)          # keeps its own warm start, like the allocator
    base(cmds[0])
    t0 = time.perf_counter()
    theirs = [base(c) for c in cmds]
    t_nlp = (time.perf_counter() - t0) / STEPS
    err_ours = max(np.max(np.abs(r.products - c)) for r, c in zip(ours, cmds)) / Q_MAX**2
    pairs = pairs_of(n)
    err_theirs = max(np.max(np.abs(np.array([q[i] * q[j] for i, j in pairs]) - c))
                     for q, c in zip(theirs, cmds)) / Q_MAX**2
    return t_osqp, t_nlp, err_ours, err_theirs


def closed_form(rng):
    cmds = commands(2, rng)
    t0 = time.perf_counter()
    out = [two_craft_charges(c[0], Q_MAX) for c in cmds]
    t = (time.perf_counter() - t0) / STEPS
    err = max(abs(q1 * q2 - c[0]) for (q1, q2), c in zip(out, cmds)) / Q_MAX**2
    return t, err


def main():
    rng = np.random.default_rng(1)
    print(f"{STEPS} control steps per formation; time per step, product error relative to q_max^2")
    for n in (2, 3, 5, 10):
        t_osqp, t_nlp, e1, e2 = run(n, rng)
        print(f"  {n:2d} craft: OSQP SQP {t_osqp * 1e3:7.3f} ms (error {e1:.1e}), "
              f"SLSQP {t_nlp * 1e3:7.3f} ms (error {e2:.1e}), ratio {t_nlp / t_osqp:5.1f}x")
        if n == 2:
            t_cf, e_cf = closed_form(np.random.default_rng(1))
            print(f"     2 craft, closed form: {t_cf * 1e3:7.4f} ms (error {e_cf:.1e}): {t_osqp / t_cf:.0f}x the "
                  f"OSQP allocator, {t_nlp / t_cf:.0f}x SLSQP")


if __name__ == "__main__":
    main()
