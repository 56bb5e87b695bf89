r"""Charge allocation: realize commanded charge products with bounded charges (OSQP).

A formation of N craft commands one charge product per pair, Q_ij = q_i q_j
(the two-craft tether has one, N craft have N(N-1)/2), while every charge is
bounded, |q_i| <= q_max. The charges are found by sequential quadratic
programming: about the current charges q^k the products are linearized,

.. math:: q_i q_j \approx q_i^k q_j^k + q_j^k\,\delta_i + q_i^k\,\delta_j

and each step solves, with OSQP (warm-started from the previous step and the
previous control step),

.. math::

    \min_\delta\ \|J\delta - (Q - P(q^k))\|^2 + \epsilon\,\|\delta\|^2
    \quad\text{s.t.}\quad -q_{max} \le q^k + \delta \le q_{max}

(damped Gauss-Newton, i.e. Levenberg-Marquardt, with box constraints).

Tie-break: the iteration starts from the previous control step's charges and
the damping makes every step the least change that reduces the error, so
among charges that realize the products equally well it stays nearest to the
previous ones. The first solve, and any command whose signs the previous
charges cannot follow, starts from equal magnitudes (q_1 = sqrt|Q_12|,
q_2 = sign(Q_12) q_1 for two craft, Natarajan & Schaub Eqs. 21-22;
q_1 = sqrt|Q_12 Q_13 / Q_23| and q_j = Q_1j / q_1 otherwise); from there the
two-craft steps are symmetric, so two craft keep equal magnitudes. A command that
the bounds cannot realize returns the best bounded charges (least-squares
products) with ``feasible = False``; it never raises inside a simulation.
Everything is scaled by q_max, so the QP is well conditioned in C and C^2.
"""

from dataclasses import dataclass
from itertools import combinations

import numpy as np

from .errors import ParameterError

__all__ = ["AllocationResult", "ChargeAllocator", "pairs_of", "two_craft_charges"]


def pairs_of(n_craft):
    """The pairs (i, j), i < j, in the order of the commanded products."""
    return list(combinations(range(n_craft), 2))


def two_craft_charges(product, q_max=None):
    """Closed form for two craft: q1 = sqrt|Q| (clipped to q_max), q2 = sign(Q) q1 (Eqs. 21-22)."""
    q1 = np.sqrt(np.abs(product))
    if q_max is not None:
        q1 = np.minimum(q1, q_max)
    return q1, np.where(np.asarray(product) < 0, -q1, q1)


@dataclass(frozen=True)
class AllocationResult:
    """Charges found for a command.

    Attributes
    ----------
    charges : ndarray (N,)
        q_i [C].
    products : ndarray (M,)
        Achieved q_i q_j [C^2], in the order of `pairs_of`.
    feasible : bool
        Whether the command is met to the tolerance within the bounds.
    saturated : ndarray of bool (N,)
        Which charges sit on their bound.
    iterations : int
        SQP iterations taken.
    """

    charges: np.ndarray
    products: np.ndarray
    feasible: bool
    saturated: np.ndarray
    iterations: int


class ChargeAllocator:
    """Sequential-QP charge allocator with OSQP, warm-started across calls.

    Parameters
    ----------
    n_craft : int
        Number of craft (>= 2).
    q_max : float
        Charge bound [C].
    epsilon : float
        Levenberg-Marquardt damping of the steps, in the allocator's units (q_max = 1).
    tol : float
        Convergence and feasibility tolerance on the products, relative to q_max^2.
    max_iterations : int
        SQP iterations per solve.
    """

    def __init__(self, n_craft, q_max, epsilon=1e-3, tol=1e-10, max_iterations=50):
        if not isinstance(n_craft, int) or n_craft < 2:
            raise ParameterError("n_craft", f"must be an integer >= 2, got {n_craft!r}")
        if not (np.isfinite(q_max) and q_max > 0):
            raise ParameterError("q_max", f"must be positive and finite, got {q_max!r}")
        self.n = n_craft
        self.q_max = float(q_max)
        self.pairs = pairs_of(n_craft)
        self.epsilon = epsilon
        self.tol = tol
        self.max_iterations = max_iterations
        self._rows = np.array([p[0] for p in self.pairs])
        self._cols = np.array([p[1] for p in self.pairs])
        self._previous = None
        import osqp
        import scipy.sparse as sparse

        self._solver = osqp.OSQP()
        dense = np.ones((n_craft, n_craft))
        self._solver.setup(sparse.csc_matrix(np.triu(dense)), np.zeros(n_craft), sparse.eye(n_craft, format="csc"),
                           -np.ones(n_craft), np.ones(n_craft), verbose=False, warm_starting=True, polishing=False,
                           eps_abs=1e-12, eps_rel=1e-12, max_iter=20000)
        # the CSC data of the upper triangle, column by column, as OSQP stores it
        rows, cols = np.triu_indices(n_craft)
        order = np.lexsort((rows, cols))
        self._px_rows, self._px_cols = rows[order], cols[order]

    def reset(self):
        """Forget the previous charges (the next solve starts from equal magnitudes)."""
        self._previous = None

    def warm_start(self, charges):
        """Start the next solve from ``charges`` [C] (N values), as if they were the previous control step's."""
        q = np.asarray(charges, dtype=float).ravel() / self.q_max
        if q.size != self.n or not np.all(np.isfinite(q)):
            raise ParameterError("charges", f"must be {self.n} finite values")
        self._previous = np.clip(q, -1.0, 1.0)

    def _products(self, q):
        return q[self._rows] * q[self._cols]

    def _jacobian(self, q):
        j = np.zeros((len(self.pairs), self.n))
        m = np.arange(len(self.pairs))
        j[m, self._rows] = q[self._cols]
        j[m, self._cols] = q[self._rows]
        return j

    def _start(self, target):
        if self.n == 2:
            q = np.array(two_craft_charges(target[0]), dtype=float)
        else:
            q12, q13, q23 = target[0], target[1], target[self.pairs.index((1, 2))]
            q1 = np.sqrt(abs(q12 * q13 / q23)) if q23 != 0 else np.sqrt(abs(q12))
            q = np.concatenate([[q1], target[: self.n - 1] / q1 if q1 > 0 else np.zeros(self.n - 1)])
        if not np.any(q):
            q = np.full(self.n, 1e-3)
        return np.clip(q, -1.0, 1.0)

    def _iterate(self, q, target):
        iterations = 0
        for iterations in range(1, self.max_iterations + 1):
            j = self._jacobian(q)
            residual = target - self._products(q)
            if np.max(np.abs(residual)) <= self.tol:
                break
            hessian = 2.0 * (j.T @ j + self.epsilon * np.eye(self.n))
            self._solver.update(Px=hessian[self._px_rows, self._px_cols], q=-2.0 * (j.T @ residual),
                                l=-1.0 - q, u=1.0 - q)
            step = self._solver.solve(raise_error=False).x
            if step is None or not np.all(np.isfinite(step)):
                break
            q = np.clip(q + step, -1.0, 1.0)
            if np.max(np.abs(step)) < 1e-13:
                break
        return q, iterations

    def solve(self, products):
        """Charges for commanded products (M values in the order of `pairs_of`) [C^2]."""
        target = np.asarray(products, dtype=float).ravel() / self.q_max**2
        if target.size != len(self.pairs):
            raise ParameterError("products", f"must have {len(self.pairs)} values for {self.n} craft")
        start = self._previous
        if not np.any(target):
            start = np.zeros(self.n)          # all charges off: exact, and Gauss-Newton is singular there
        elif start is None or np.any(np.sign(self._products(start)) * np.sign(target) <= 0):
            start = self._start(target)
        q, iterations = self._iterate(start.copy(), target)

        def error(x):
            return np.max(np.abs(self._products(x) - target))

        if error(q) > 10 * self.tol and start is self._previous:
            # the warm start led astray (a local minimum): try the equal-magnitude start, keep the better
            q2, more = self._iterate(self._start(target), target)
            iterations += more
            if error(q2) < error(q):
                q = q2
        self._previous = q
        achieved = self._products(q)
        feasible = bool(error(q) <= 10 * self.tol)
        return AllocationResult(charges=q * self.q_max, products=achieved * self.q_max**2, feasible=feasible,
                                saturated=np.abs(q) >= 1.0 - 1e-9, iterations=iterations)
