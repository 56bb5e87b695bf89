"""Benchmark: the 1000 x 1000 (n, alpha) grid of slowest decay rates.

Vectorized closed-form quartic roots (`lincoulomb.rootlocus.decay_rate_grid`)
against the baseline a user would write: a plain loop of python-control pole
computations (`StateSpace(A_cl).poles()`), timed on a random subsample and
scaled to the full grid. The two are also compared point by point.

Run: python benchmarks/rootlocus_grid.py
"""

import time

import control as ct
import numpy as np

from lincoulomb import PDLaw, closed_loop
from lincoulomb.tether.rootlocus import decay_rate_grid

N = 1000
SUBSAMPLE = 2000


def main():
    n_values = np.linspace(9.0, 20.0, N + 1)[1:]
    alpha_values = np.linspace(0.0, 4.0, N + 1)[1:]
    decay_rate_grid(n_values[:10], alpha_values[:10])   # warm-up (CasADi derivation, cached)
    t0 = time.perf_counter()
    grid = decay_rate_grid(n_values, alpha_values)
    t_grid = time.perf_counter() - t0

    rng = np.random.default_rng(0)
    i_alpha = rng.integers(0, N, SUBSAMPLE)
    i_n = rng.integers(0, N, SUBSAMPLE)
    t0 = time.perf_counter()
    loop = np.empty(SUBSAMPLE)
    for k, (ia, i_n_k) in enumerate(zip(i_alpha, i_n)):
        n, alpha = n_values[i_n_k], alpha_values[ia]
        a = closed_loop(PDLaw(n, alpha * np.sqrt(n - 9.0))).A[:4, :4]
        loop[k] = -ct.ss(a, np.zeros((4, 1)), np.eye(4), 0).poles().real.max()
    t_loop = (time.perf_counter() - t0) / SUBSAMPLE * N * N
    error = np.max(np.abs(loop - grid[i_alpha, i_n]))
    print(f"{N} x {N} grid of slowest decay rates")
    print(f"  vectorized (closed-form quartic): {t_grid:.3f} s")
    print(f"  python-control loop: {t_loop:.1f} s for the full grid (timed on {SUBSAMPLE} points)")
    print(f"  speed-up: {t_loop / t_grid:.0f}x; largest difference on the subsample {error:.2e}")


if __name__ == "__main__":
    main()
