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

Voltage bound. A craft commands its potential, and the potential, not the
charge, saturates. The potentials are linear in the charges, V = S q, with S
the elastance matrix (single spheres: S_ii = k_c/R_i, S_ij = k_c/|c_i - c_j|),
so the bound |V_i| <= V_max,i is a set of linear constraints on the step,

.. math:: -V_{max} - S q^k \le S\,\delta \le V_{max} - S q^k

and each step is still a QP (OSQP), alone or together with the charge bound.
S depends on the geometry, so it is given with every command
(``solve(products, elastance=S)``). The variables are scaled by the charge
scale q_s = min(q_max, min_i V_max,i / S_ii) (the charge of the smallest lone
sphere at its limit) and the voltage rows by V_max,i, so the constraint matrix
diag(q_s / V_max) S has entries of order one. After every step the charges are
clipped to q_max and, if a voltage still exceeds its bound by the solver's
tolerance, scaled down uniformly (V is linear in q), so the returned voltages
never exceed the bound. A craft made of several spheres is one conductor: the
caller reduces the sphere elastance to the per-craft map S_c = (B^T S^-1 B)^-1
(B marks which craft each sphere belongs to; `lincoulomb.actuator.elastance.craft_elastance`)
and passes that n x n matrix; the allocation then bounds the craft potentials
for the craft's total charges.
"""

from dataclasses import dataclass
from itertools import combinations

from typing import Any

import numpy as np

from .errors import ParameterError

__all__ = ["AllocationResult", "ChargeAllocator", "pairs_of", "two_craft_charges",
           "two_craft_charges_voltage_bounded"]


def pairs_of(n_craft):
    """The pairs (i, j), i < j, in the order of the commanded products."""
    return list(combinations(range(n_craft), 2))


def two_craft_charges(product, q_max=None):
    """Closed form for two craft: q1 = sqrt|Q| (clipped to q_max), q2 = sign(Q) q1 (Eqs. 21-22)."""
    q1 = np.sqrt(np.abs(product))
    if q_max is not None:
        q1 = np.minimum(q1, q_max)
    return q1, np.where(np.asarray(product) < 0, -q1, q1)


def two_craft_charges_voltage_bounded(product, elastance, v_max, q_max=None):
    r"""Eqs. 21-22 under a voltage bound: q1 = min(sqrt|Q|, s_max), q2 = sign(Q) q1.

    With equal magnitudes, q = s (1, σ), σ = sign(Q), the potentials are
    V = S q = s (S_11 + σ S_12, S_21 + σ S_22); for single spheres
    V_i = k_c (q_i/R_i + q_j/L). The largest s with |V_i| <= V_max,i for both craft
    (and s <= q_max if given) is

    .. math:: s_{max} = \min_i \frac{V_{max,i}}{|S_{i1} + \sigma S_{i2}|}

    so an attractive command (σ = -1) may hold more charge than a lone sphere
    (V R / k_c), the other craft's opposite charge lowering each potential.

    For equal radii this is the least-squares answer of `ChargeAllocator` with the
    voltage bound: the bound is symmetric under q1 <-> q2 and the set of charges with
    σ q1 q2 >= t is convex in each quadrant, so the mean of an optimum and its mirror
    image, which has equal magnitudes, does at least as well. For unequal radii the
    closed form is exact while |Q| <= s_max^2; beyond that the larger sphere can hold
    more charge than the smaller and the allocator realizes a larger |Q| than s_max^2.

    Parameters
    ----------
    product : float or array_like
        Commanded product Q = q1 q2 [C^2].
    elastance : array_like, shape (2, 2)
        The map V = S q [V/C] at the current geometry.
    v_max : float or array_like (2,)
        Voltage bound per craft [V].
    q_max : float, optional
        Charge bound [C].

    Returns
    -------
    q1, q2 : float or ndarray
        Charges [C].

    Examples
    --------
    Two 1 m spheres 25 m apart at 30 kV, attracting: each may hold
    V_max / (k_c (1/R - 1/L)) = 3.476 µC, 4 % more than a lone sphere's 3.337 µC.

    >>> k = 8.99e9
    >>> S = k * np.array([[1.0, 1 / 25.0], [1 / 25.0, 1.0]])
    >>> q1, q2 = two_craft_charges_voltage_bounded(-1e-10, S, 30e3)
    >>> round(float(q1) * 1e6, 3), round(float(q2) * 1e6, 3)
    (3.476, -3.476)
    """
    s = np.asarray(elastance, dtype=float)
    if s.shape != (2, 2) or not np.all(np.isfinite(s)):
        raise ParameterError("elastance", f"must be a finite 2 x 2 matrix, got shape {s.shape}")
    v = np.broadcast_to(np.asarray(v_max, dtype=float), (2,))
    if not np.all(np.isfinite(v) & (v > 0)):
        raise ParameterError("v_max", f"must be positive and finite, got {np.asarray(v_max).tolist()}")
    product = np.asarray(product, dtype=float)
    sigma = np.where(product < 0, -1.0, 1.0)
    with np.errstate(divide="ignore"):
        limit = np.minimum(v[0] / np.abs(s[0, 0] + sigma * s[0, 1]), v[1] / np.abs(s[1, 0] + sigma * s[1, 1]))
    if q_max is not None:
        limit = np.minimum(limit, q_max)
    q1 = np.minimum(np.sqrt(np.abs(product)), limit)
    return q1, sigma * q1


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
        Which charges sit on their bound (with a voltage bound: whose charge or voltage does).
    iterations : int
        SQP iterations taken.
    voltages : ndarray (N,) or None
        V = S q [V] with a voltage bound, None without.
    converged : bool
        Every QP of the solve reached its solution (OSQP solved it and its polishing found the exact
        active-set solution); a step that did not is still applied, and counted by the allocator.
    """

    charges: np.ndarray
    products: np.ndarray
    feasible: bool
    saturated: np.ndarray
    iterations: int
    voltages: np.ndarray | None = None
    converged: bool = True


class ChargeAllocator:
    """Sequential-QP charge allocator with OSQP, warm-started across calls.

    Parameters
    ----------
    n_craft : int
        Number of craft (>= 2).
    q_max : float or None
        Charge bound [C]; None for none (then ``v_max`` is required).
    epsilon : float
        Levenberg-Marquardt damping of the steps, in the allocator's units (charge scale = 1).
    tol : float
        Convergence and feasibility tolerance on the products, relative to the charge scale squared
        (q_max^2; with a voltage bound min(q_max, min_i V_max,i / S_ii)^2).
    max_iterations : int
        SQP iterations per solve.
    v_max : float or array_like (N,), optional
        Voltage bound per craft [V]: |V_i| <= v_max_i with V = S q, the elastance S given with every
        `solve`. Without it the allocator bounds charges only, exactly as before.
    """

    # Each step's QP has N variables and box (or voltage-row) bounds. Where the damped Gauss-Newton step keeps
    # the bounds it is the QP's solution. Otherwise OSQP's ADMM to 1e-6 (in charge-scale units) guesses the
    # active set within a few tens of iterations, and its polishing then solves the reduced KKT system on that
    # set exactly: the step equals the exact active-set solution to round-off (measured against all 3^N
    # active sets on 600 steps of a held shape: 4e-16), at 0.1 ms a solve. ADMM alone to 1e-12 ran into its
    # 20000-iteration limit on most steps. A QP whose polishing fails (the guessed set was wrong) is counted
    # in `unconverged`, and its ADMM step applied.
    _EPS = 1e-6
    _MAX_ITER = 4000
    _VOLTAGE_STEP_TOL = 1e-10

    def __init__(self, n_craft: int, q_max: float | None, epsilon: float = 1e-3, tol: float = 1e-10,
                 max_iterations: int = 50, v_max: Any = None) -> None:
        if not isinstance(n_craft, int) or n_craft < 2:
            raise ParameterError("n_craft", f"must be an integer >= 2, got {n_craft!r}")
        if v_max is None or q_max is not None:
            if q_max is None or not (np.isfinite(q_max) and q_max > 0):
                raise ParameterError("q_max", f"must be positive and finite, got {q_max!r}")
        self.n = n_craft
        self.q_max = None if q_max is None else float(q_max)
        self.v_max = None
        if v_max is not None:
            v = np.asarray(v_max, dtype=float)
            if v.ndim > 1 or (v.ndim == 1 and v.size != n_craft) or not np.all(np.isfinite(v) & (v > 0)):
                raise ParameterError("v_max", f"must be positive and finite, one value or {n_craft}, got {v.tolist()}")
            self.v_max = np.broadcast_to(v, (n_craft,)).copy()
        self.pairs = pairs_of(n_craft)
        self.epsilon = epsilon
        self.tol = tol
        self.max_iterations = max_iterations
        self._rows = np.array([p[0] for p in self.pairs])
        self._cols = np.array([p[1] for p in self.pairs])
        self._previous = None
        self._unit = self.q_max                 # the charge scale _previous is expressed in [C]
        #: QPs solved, and those that stopped short of their solution (not solved, or polishing failed).
        self.qp_solves = 0
        self.unconverged = 0
        import osqp
        import scipy.sparse as sparse

        dense = np.ones((n_craft, n_craft))
        # the CSC data of the upper triangle, column by column, as OSQP stores it
        rows, cols = np.triu_indices(n_craft)
        order = np.lexsort((rows, cols))
        self._px_rows, self._px_cols = rows[order], cols[order]
        settings = dict(verbose=False, warm_starting=True, polishing=True, eps_abs=self._EPS, eps_rel=self._EPS,
                        max_iter=self._MAX_ITER)
        if self.v_max is None:
            self._solver = osqp.OSQP()
            self._solver.setup(sparse.csc_matrix(np.triu(dense)), np.zeros(n_craft),
                               sparse.eye(n_craft, format="csc"), -np.ones(n_craft), np.ones(n_craft), **settings)
            return
        # voltage rows (dense: every charge sets every potential), below the charge rows if charges are bounded
        pattern = dense if self.q_max is None else np.vstack([np.eye(n_craft), dense])
        a = sparse.csc_matrix(pattern)
        self._ax_rows = a.indices.copy()
        self._ax_cols = np.repeat(np.arange(n_craft), np.diff(a.indptr))
        self._solver = osqp.OSQP()
        self._solver.setup(sparse.csc_matrix(np.triu(dense)), np.zeros(n_craft), a, -np.ones(pattern.shape[0]),
                           np.ones(pattern.shape[0]), **settings)

    def reset(self):
        """Forget the previous charges (the next solve starts from equal magnitudes)."""
        self._previous = None

    def warm_start(self, charges):
        """Start the next solve from ``charges`` [C] (N values), as if they were the previous control step's."""
        if self.q_max is None:
            q = np.asarray(charges, dtype=float).ravel()
            if q.size != self.n or not np.all(np.isfinite(q)):
                raise ParameterError("charges", f"must be {self.n} finite values")
            self._previous, self._unit = q, 1.0      # in coulombs; brought into the bounds at the next solve
            return
        q = np.asarray(charges, dtype=float).ravel() / self.q_max
        if q.size != self.n or not np.all(np.isfinite(q)):
            raise ParameterError("charges", f"must be {self.n} finite values")
        self._previous, self._unit = np.clip(q, -1.0, 1.0), self.q_max

    def _products(self, q):
        return q[self._rows] * q[self._cols]

    def _jacobian(self, q):
        j = np.zeros((len(self.pairs), self.n))
        m = np.arange(len(self.pairs))
        j[m, self._rows] = q[self._cols]
        j[m, self._cols] = q[self._rows]
        return j

    def _equal_start(self, target):
        if self.n == 2:
            q = np.array(two_craft_charges(target[0]), dtype=float)
        else:
            q12, q13, q23 = target[0], target[1], target[self.pairs.index((1, 2))]
            q1 = np.sqrt(abs(q12 * q13 / q23)) if q23 != 0 else np.sqrt(abs(q12))
            q = np.concatenate([[q1], target[: self.n - 1] / q1 if q1 > 0 else np.zeros(self.n - 1)])
        if not np.any(q):
            q = np.full(self.n, 1e-3)
        return q

    def _start(self, target):
        return np.clip(self._equal_start(target), -1.0, 1.0)

    def _iterate(self, q, target, constraints=None, into_bounds=None, step_tol=1e-13):
        """Damped Gauss-Newton steps from ``q``, each an OSQP QP with ``-1 <= C (q + step) <= 1``.

        Without ``constraints`` C is the identity (the charge box) and every step is clipped to it;
        with them (the voltage bound) ``into_bounds`` brings every step back inside.
        """
        iterations = 0
        self._short = 0
        for iterations in range(1, self.max_iterations + 1):
            j = self._jacobian(q)
            residual = target - self._products(q)
            if np.max(np.abs(residual)) <= self.tol:
                break
            hessian = 2.0 * (j.T @ j + self.epsilon * np.eye(self.n))
            gradient = -2.0 * (j.T @ residual)
            now = q if constraints is None else constraints @ q
            # the damped Gauss-Newton step itself where it keeps the bounds (the QP's exact solution then);
            # OSQP where a bound binds
            step = np.linalg.solve(hessian, -gradient)
            moved = now + (step if constraints is None else constraints @ step)
            if not np.all(np.abs(moved) <= 1.0):
                self._solver.update(Px=hessian[self._px_rows, self._px_cols], q=gradient, l=-1.0 - now, u=1.0 - now)
                result = self._solver.solve(raise_error=False)
                self.qp_solves += 1
                if result.info.status != "solved" or result.info.status_polish != 1:
                    self.unconverged += 1
                    self._short += 1
                step = result.x
            if step is None or not np.all(np.isfinite(step)):
                break
            q = np.clip(q + step, -1.0, 1.0) if into_bounds is None else into_bounds(q + step)
            if np.max(np.abs(step)) < step_tol:
                break
        return q, iterations

    # --- the voltage bound ------------------------------------------------------------------------------------

    def _voltage_map(self, elastance):
        """The constraint rows in scaled units (charge scale, V_max = 1), the charge scale [C] and bound."""
        if elastance is None:
            raise ParameterError("elastance", "is required with a voltage bound (V = S q at the current geometry)")
        s = np.asarray(elastance, dtype=float)
        if s.shape != (self.n, self.n) or not np.all(np.isfinite(s)):
            raise ParameterError("elastance", f"must be a finite {self.n} x {self.n} matrix, got shape {s.shape}")
        if np.any(np.diag(s) <= 0):
            raise ParameterError("elastance", "must have positive self-elastances (diagonal), k_c / R_i")
        scale = float(np.min(self.v_max / np.diag(s)))
        if self.q_max is not None:
            scale = min(scale, self.q_max)
        voltage_rows = (scale / self.v_max)[:, None] * s
        charge_bound = np.inf if self.q_max is None else self.q_max / scale
        if self.q_max is None:
            constraints = voltage_rows
        else:
            constraints = np.vstack([np.eye(self.n) / charge_bound, voltage_rows])
        return s, voltage_rows, constraints, scale, charge_bound

    @staticmethod
    def _into_bounds(q, voltage_rows, charge_bound):
        """Clip to the charge bound, then scale down uniformly until no voltage exceeds its bound."""
        q = np.clip(q, -charge_bound, charge_bound)
        worst = np.max(np.abs(voltage_rows @ q))
        return q / worst if worst > 1.0 else q

    def solve(self, products: Any, elastance: Any = None) -> AllocationResult:
        """Charges for commanded products (M values in the order of `pairs_of`) [C^2].

        With a voltage bound, ``elastance`` is the map V = S q [V/C] (N x N) at the current geometry.
        """
        if self.v_max is None:
            if elastance is not None:
                raise ParameterError("elastance", "is given but the allocator has no voltage bound (v_max)")
            return self._solve_charges(products)
        return self._solve_voltages(products, elastance)

    def _solve_charges(self, products):
        target = np.asarray(products, dtype=float).ravel() / self.q_max**2
        if target.size != len(self.pairs):
            raise ParameterError("products", f"must have {len(self.pairs)} values for {self.n} craft")
        start = self._previous
        if not np.any(target):
            start = np.zeros(self.n)          # all charges off: exact, and Gauss-Newton is singular there
        elif start is None or np.any(np.sign(self._products(start)) * np.sign(target) <= 0):
            start = self._start(target)
        q, iterations = self._iterate(start.copy(), target)
        short = self._short

        def error(x):
            return np.max(np.abs(self._products(x) - target))

        if error(q) > 10 * self.tol and start is self._previous:
            # the warm start led astray (a local minimum): try the equal-magnitude start, keep the better
            q2, more = self._iterate(self._start(target), target)
            iterations += more
            if error(q2) < error(q):
                q, short = q2, self._short
        self._previous = q
        achieved = self._products(q)
        feasible = bool(error(q) <= 10 * self.tol)
        return AllocationResult(charges=q * self.q_max, products=achieved * self.q_max**2, feasible=feasible,
                                saturated=np.abs(q) >= 1.0 - 1e-9, iterations=iterations, converged=short == 0)

    def _solve_voltages(self, products, elastance):
        products = np.asarray(products, dtype=float).ravel()
        if products.size != len(self.pairs):
            raise ParameterError("products", f"must have {len(self.pairs)} values for {self.n} craft")
        s, voltage_rows, constraints, scale, charge_bound = self._voltage_map(elastance)
        self._solver.update(Ax=constraints[self._ax_rows, self._ax_cols])
        target = products / scale**2

        def iterate(start):
            return self._iterate(start, target, constraints,
                                 lambda x: self._into_bounds(x, voltage_rows, charge_bound), self._VOLTAGE_STEP_TOL)

        def equal_start():
            return self._into_bounds(self._equal_start(target), voltage_rows, charge_bound)

        def error(x):
            return np.max(np.abs(self._products(x) - target))

        warm = False
        if not np.any(target):
            start = np.zeros(self.n)          # all charges off: exact, and Gauss-Newton is singular there
        elif self._previous is None or np.any(np.sign(self._products(self._previous)) * np.sign(target) <= 0):
            start = equal_start()
        else:
            # the previous charges, in this call's scale and within this geometry's bounds
            start, warm = self._into_bounds(self._previous * (self._unit / scale), voltage_rows, charge_bound), True
        q, iterations = iterate(start.copy())
        short = self._short
        if error(q) > 10 * self.tol and warm:
            # the warm start led astray (a local minimum): try the equal-magnitude start, keep the better
            q2, more = iterate(equal_start())
            iterations += more
            if error(q2) < error(q):
                q, short = q2, self._short
        self._previous, self._unit = q, scale
        charges = q * scale
        voltages = s @ charges
        feasible = bool(error(q) <= 10 * self.tol)
        saturated = (np.abs(q) >= charge_bound * (1.0 - 1e-9)) | (np.abs(voltage_rows @ q) >= 1.0 - 1e-9)
        return AllocationResult(charges=charges, products=self._products(q) * scale**2, feasible=feasible,
                                saturated=saturated, iterations=iterations, voltages=voltages, converged=short == 0)
