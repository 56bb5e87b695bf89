"""Benchmark: the 1000 x 1000 (n, alpha) grid of slowest decay rates.

Vectorized closed-form quartic roots (`lincoulomb.tether.rootlocus.decay_rate_grid`)
against the strongest baseline a user would write, NumPy's eigenvalues of all
10^6 closed-loop matrices stacked into one (10^6, 4, 4) array (`np.linalg.eigvals`,
timed with building the stack), and against a plain loop of python-control pole
computations (`StateSpace(A_cl).poles()`, timed on a random subsample and scaled
to the full grid). The results are compared point by point.

Run: python benchmarks/rootlocus_grid.py
"""

import time

import control as ct
import numpy as np

from lincoulomb import PDLaw, closed_loop
from lincoulomb.tether.linear import IN_PLANE, closed_loop_matrix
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

    t0 = time.perf_counter()
    nn, aa = np.meshgrid(n_values, alpha_values)
    a_open = closed_loop_matrix(PDLaw(0.0, 0.0))[IN_PLANE, IN_PLANE]
    stack = np.broadcast_to(a_open, (nn.size, 4, 4)).copy()
    stack[:, 3, 2] -= nn.ravel()                                  # x'' = ... - C1 x - C2 x'  (3u = -C1 x - C2 x')
    stack[:, 3, 3] -= (aa * np.sqrt(nn - 9.0)).ravel()
    stacked = -np.linalg.eigvals(stack).real.max(axis=1).reshape(nn.shape)
    t_stacked = time.perf_counter() - t0
    error_stacked = np.max(np.abs(stacked - grid))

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
    print(f"  stacked np.linalg.eigvals: {t_stacked:.3f} s -> {t_stacked / t_grid:.1f}x; largest difference "
          f"{error_stacked:.2e}")
    print(f"  python-control loop: {t_loop:.1f} s for the full grid (timed on {SUBSAMPLE} points) -> "
          f"{t_loop / t_grid:.0f}x; largest difference on the subsample {error:.2e}")


if __name__ == "__main__":
    main()
