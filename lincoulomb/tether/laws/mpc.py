r"""Linear model predictive control of the two-craft tether: the charge bound as a constraint, not a clip.

The plant is the canonical in-plane model z = (psi, psi', x = dL/L_ref, x'), u = dQ/|Q_ref|
(`lincoulomb.tether.laws.lqr.in_plane_plant`), sampled with a zero-order hold at the control period
T (python-control ``sample_system``; T in tau = Omega t): z_{k+1} = A_d z_k + B_d u_k. At every
control instant the law solves, from the measured z_0,

.. math::

    \min_{u_0..u_{N-1},\,s}\ \sum_{k=0}^{N-1} \left(z_k^T Q z_k + r u_k^2\right) + z_N^T P z_N
        + \sum_k \left(\rho_2 s_k^2 + \rho_1 s_k\right)

    \text{s.t.}\quad z_{k+1} = A_d z_k + B_d u_k, \qquad
    -b_{max} \le q_{eq} + u_k \le b_{max}, \qquad |x_k| \le x_{max} + s_k,\ |\psi_k| \le \psi_{max} + s_k,
    \ s_k \ge 0

and applies u_0 (held for one period). P is the discrete Riccati solution of (A_d, B_d, Q, r)
(python-control ``dlqr``), so the cost-to-go beyond the horizon is exact when no bound is active:
the unconstrained MPC *is* the discrete LQR u = -K_d z, whatever N. The charge bound
b_max = q_max^2/|Q_ref| is the largest product two craft bounded by q_max make (with equal
magnitudes, `lincoulomb.core.allocation.two_craft_charges`); q_eq is the equilibrium product the law
regulates about. A state box (a δL or ψ bound), where a design sets one, is softened by the slacks
s_k, so the problem is always feasible.

Where the unconstrained optimum (the discrete-LQR rollout u_k = -K_d (A_d - B_d K_d)^k z_0) keeps every
input and every boxed state inside its bound, it is the QP's solution (the QP is convex and its
minimizer without constraints is feasible), and it is used as it is: the rollout is one product with
a matrix built once, and OSQP is called only at the steps where a bound would be active.

The QP is OSQP's: set up once in its sparse form (states and inputs as variables, the dynamics as
equality rows); only the first equality row's bounds (A_d z_0) change per step, and OSQP warm-starts
from the previous solution. A step whose solve does not reach OSQP's tolerance applies the
best charge it has, clipped into the bound (or, with no usable iterate, the clipped discrete-LQR
command), and is counted; the law never raises.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...core.errors import ParameterError
from ...core.fmt import UNICODE
from .lqr import LQRLaw, checked_weights, in_plane_plant, solved_gain

__all__ = ["MPCLaw", "MPCPolicy", "MPCStats", "sampled_plant", "MAX_HORIZON"]

#: Largest prediction horizon [control steps].
MAX_HORIZON = 500
#: OSQP settings of every MPC solve.
OSQP_SETTINGS = {"eps_abs": 1e-9, "eps_rel": 1e-9, "max_iter": 4000, "polishing": True, "verbose": False,
                 "warm_starting": True}
#: Slack weights of the softened state box: linear, relative to the largest state weight times the widest box
#: (the slope of the state cost at the box's edge, so the penalty is exact while the box can be held), and
#: quadratic, relative to the largest state weight.
SLACK_WEIGHTS = (1e3, 1e2)


def sampled_plant(period_nd: float) -> tuple[np.ndarray, np.ndarray]:
    """(A_d, B_d) of the canonical in-plane model under a zero-order hold of ``period_nd`` (tau units)."""
    import control as ct

    a, b = in_plane_plant()
    sys = ct.sample_system(ct.ss(a, b, np.eye(4), np.zeros((4, 1))), period_nd, method="zoh")
    return np.asarray(sys.A, dtype=float), np.asarray(sys.B, dtype=float)


@dataclass(frozen=True)
class MPCLaw:
    """A linear MPC charge law in canonical units (immutable, hashable).

    Build it with `from_weights`. Its ``gain_nd`` is the discrete LQR gain K_d of the same weights and
    period: the law's unconstrained linear equivalent, which the linear analyses (poles, margins,
    linear responses) use.

    Attributes
    ----------
    q_diag : tuple of 4 floats
        State weights on (psi, psi', x, x') per step.
    r : float
        Input weight on u = dQ/|Q_ref| per step.
    period_nd : float
        Control period in tau = Omega t.
    horizon : int
        Prediction horizon [control steps].
    box_x, box_psi : float or None
        Soft state box on x = dL/L_ref and psi [rad] (None: no bound).
    gain : tuple of 4 floats
        K_d, with the unconstrained law u = -K_d z.
    riccati : tuple of tuples
        P, the discrete Riccati solution (the terminal cost).
    """

    q_diag: tuple
    r: float
    period_nd: float
    horizon: int
    box_x: float | None = None
    box_psi: float | None = None
    gain: tuple = field(default=(), compare=False)
    riccati: tuple = field(default=(), compare=False)

    name = "mpc"

    @classmethod
    def from_weights(cls, q_diag, r, period_nd, horizon, box_x=None, box_psi=None):
        """MPC with diagonal state weights ``q_diag``, input weight ``r``, period ``period_nd`` [tau] and
        ``horizon`` steps; the terminal cost from python-control ``dlqr``."""
        q_diag, r = checked_weights(q_diag, r)
        period_nd = float(period_nd)
        if not math.isfinite(period_nd) or period_nd <= 0:
            raise ParameterError("control_period", f"must be positive and finite, got {period_nd!r}")
        if isinstance(horizon, bool) or int(horizon) != horizon or not 1 <= horizon <= MAX_HORIZON:
            raise ParameterError("horizon_steps", f"must be a whole number of steps from 1 to {MAX_HORIZON}, "
                                                  f"got {horizon!r}")
        for name, value in (("box_x", box_x), ("box_psi", box_psi)):
            if value is not None and (not math.isfinite(value) or value <= 0):
                raise ParameterError(name, f"must be positive and finite, got {value!r}")
        import control as ct

        a_d, b_d = sampled_plant(period_nd)
        k, s = solved_gain(lambda: ct.dlqr(a_d, b_d, np.diag(q_diag), np.array([[r]])), "discrete LQR",
                           lambda k: np.max(np.abs(np.linalg.eigvals(a_d - b_d @ k[None, :]))) < 1.0)
        return cls(q_diag, r, period_nd, int(horizon), None if box_x is None else float(box_x),
                   None if box_psi is None else float(box_psi), k, s)

    @property
    def gain_nd(self) -> np.ndarray:
        """K_d over (psi, psi', x, x'): the unconstrained law u = -K_d z."""
        return np.array(self.gain)

    def linear_equivalent(self) -> LQRLaw:
        """The unconstrained law as a fixed-gain law: the discrete LQR u = -K_d z (flown at any period)."""
        return LQRLaw(self.q_diag, self.r, self.gain, self.riccati)

    def describe(self, symbols: dict[str, str] | None = None) -> str:
        """Short human-readable description."""
        sym = UNICODE if symbols is None else symbols
        box = []
        if self.box_x is not None:
            box.append(f"|x| ≤ {self.box_x:.4g}" if sym is UNICODE else f"|x| <= {self.box_x:.4g}")
        if self.box_psi is not None:
            box.append(f"|{sym['psi']}| ≤ {self.box_psi:.4g}" if sym is UNICODE
                       else f"|{sym['psi']}| <= {self.box_psi:.4g}")
        soft = f", soft {', '.join(box)}" if box else ""
        return (f"MPC, {self.horizon} steps of {self.period_nd:.4g}/Ω, q = [{', '.join(f'{v:.4g}' for v in self.q_diag)}], "
                f"r = {self.r:.4g}{soft} (unconstrained: K = [{', '.join(f'{v:.4g}' for v in self.gain)}])")


@dataclass
class MPCStats:
    """What the solves of one `MPCPolicy` cost and how they ended."""

    steps: int = 0
    solves: int = 0
    not_converged: int = 0
    fallbacks: int = 0
    seconds: list = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        times = np.asarray(self.seconds, dtype=float)
        return {"steps": self.steps, "qp_solves": self.solves, "not_converged": self.not_converged, "fallbacks": self.fallbacks,
                "median_solve_s": float(np.median(times)) if times.size else None,
                "max_solve_s": float(np.max(times)) if times.size else None}


class MPCPolicy:
    """The OSQP problem of an `MPCLaw` at a charge bound, set up once and solved at every control step.

    Parameters
    ----------
    law : MPCLaw
    q_eq : float
        The equilibrium product Q_eq/|Q_ref| the law regulates about.
    bound : float or None
        Largest |Q|/|Q_ref| (q_max^2/|Q_ref|); None leaves the input free.
    """

    def __init__(self, law: MPCLaw, q_eq: float, bound: float | None) -> None:
        import osqp
        from scipy import sparse

        self.law, self.q_eq, self.bound = law, float(q_eq), bound
        self.stats = MPCStats()
        n, nz = law.horizon, 4
        a_d, b_d = sampled_plant(law.period_nd)
        self.a_d = a_d
        q = np.diag(law.q_diag)
        p_term = np.array(law.riccati)
        limits = {i: float(v) for i, v in ((2, law.box_x), (0, law.box_psi)) if v is not None}
        boxed = list(limits)
        n_s = len(boxed) * n
        # cost 1/2 v^T H v + c^T v, v = (z_1..z_N, u_0..u_{N-1}, s)
        blocks = [sparse.csc_matrix(2.0 * q)] * (n - 1) + [sparse.csc_matrix(2.0 * p_term)]
        weights = [2.0 * law.r] * n
        lin, quad = 0.0, 0.0
        if boxed:
            weight = max(max(law.q_diag), 1e-12)
            lin = SLACK_WEIGHTS[0] * weight * max(limits[i] for i in boxed)
            quad = SLACK_WEIGHTS[1] * weight
        hess = sparse.block_diag(blocks + [sparse.diags(weights + [2.0 * quad] * n_s)], format="csc")
        cost = np.concatenate([np.zeros(nz * n + n), np.full(n_s, lin)])
        # dynamics: z_{k+1} - A z_k - B u_k = 0 (k = 0: = A z_0)
        rows = [sparse.kron(sparse.eye(n), sparse.eye(nz)) - sparse.kron(sparse.eye(n, k=-1), sparse.csc_matrix(a_d)),
                sparse.kron(sparse.eye(n), sparse.csc_matrix(-b_d)), sparse.csc_matrix((nz * n, n_s))]
        dyn = sparse.hstack(rows)
        lo_u, hi_u = -np.inf, np.inf
        if bound is not None:
            lo_u, hi_u = -bound - self.q_eq, bound - self.q_eq
        self._u_limits = (lo_u, hi_u)
        box_u = sparse.hstack([sparse.csc_matrix((n, nz * n)), sparse.eye(n), sparse.csc_matrix((n, n_s))])
        parts, lower, upper = [dyn, box_u], [np.zeros(nz * n), np.full(n, lo_u)], [np.zeros(nz * n), np.full(n, hi_u)]
        for j, i in enumerate(boxed):
            pick = sparse.kron(sparse.eye(n), sparse.csc_matrix(np.eye(nz)[i:i + 1]))
            slack = sparse.hstack([sparse.csc_matrix((n, nz * n + n + j * n)), sparse.eye(n),
                                   sparse.csc_matrix((n, n_s - (j + 1) * n))])
            upper_row = sparse.hstack([pick, sparse.csc_matrix((n, n + n_s))]) - slack
            lower_row = sparse.hstack([pick, sparse.csc_matrix((n, n + n_s))]) + slack
            parts += [upper_row, lower_row]
            lower += [np.full(n, -np.inf), np.full(n, -limits[i])]
            upper += [np.full(n, limits[i]), np.full(n, np.inf)]
        if n_s:
            parts.append(sparse.hstack([sparse.csc_matrix((n_s, nz * n + n)), sparse.eye(n_s)]))
            lower.append(np.zeros(n_s))
            upper.append(np.full(n_s, np.inf))
        self._a = sparse.vstack(parts, format="csc")
        self._l, self._u = np.concatenate(lower), np.concatenate(upper)
        self._solver = osqp.OSQP()
        self._solver.setup(sparse.triu(hess, format="csc"), cost, self._a, self._l.copy(), self._u.copy(),
                           **OSQP_SETTINGS)
        self._u0 = nz * n                                 # u_0 among the variables
        self._input_rows = slice(nz * n, nz * n + n)      # the input box among the constraints
        # the unconstrained rollout: u_k = rows of -K (A - B K)^k z_0, boxed states of (A - B K)^(k+1) z_0
        k_d = np.asarray(law.gain)[None, :]
        closed = a_d - b_d @ k_d
        powers = [np.eye(nz)]
        for _ in range(n):
            powers.append(closed @ powers[-1])
        self._rollout_u = np.vstack([-k_d @ powers[k] for k in range(n)])
        self._rollout_box = [(np.vstack([powers[k + 1][i] for k in range(n)]), limits[i]) for i in boxed]

    def _clip(self, u: float) -> float:
        lo, hi = self._u_limits
        return float(min(max(u, lo), hi))

    def limit(self, lowest: float, highest: float) -> None:
        """Bound the product Q/|Q_ref| to [lowest, highest] from now on (over the whole horizon): the voltage limit
        of real spheres, whose largest product changes with the separation."""
        lo, hi = float(lowest) - self.q_eq, float(highest) - self.q_eq
        if lo > hi:
            raise ParameterError("bound", f"the product bounds are empty: [{lowest!r}, {highest!r}]")
        self._u_limits = (lo, hi)
        self._l[self._input_rows], self._u[self._input_rows] = lo, hi

    def deviation(self, z0: np.ndarray) -> float:
        """u_0 = dQ/|Q_ref| from the measured canonical state ``z0`` (4,)."""
        z0 = np.asarray(z0, dtype=float)
        self.stats.steps += 1
        lo, hi = self._u_limits
        free = self._rollout_u @ z0
        if (np.all(free >= lo) and np.all(free <= hi)
                and all(np.all(np.abs(rows @ z0) <= limit) for rows, limit in self._rollout_box)):
            return float(free[0])
        first = self.a_d @ z0
        self._l[:4] = first
        self._u[:4] = first
        self._solver.update(l=self._l, u=self._u)
        start = time.perf_counter()
        result = self._solver.solve(raise_error=False)
        self.stats.seconds.append(time.perf_counter() - start)
        self.stats.solves += 1
        status = result.info.status
        x = result.x
        usable = x is not None and np.all(np.isfinite(x))
        if status == "solved" and usable:
            return self._clip(float(x[self._u0]))
        self.stats.not_converged += 1
        if usable and status in ("solved inaccurate", "maximum iterations reached"):
            return self._clip(float(x[self._u0]))
        self.stats.fallbacks += 1
        return self._clip(float(-np.dot(self.law.gain_nd, z0)))

    def command(self, z0: np.ndarray) -> float:
        """The commanded product Q/|Q_ref| = q_eq + u_0 from the measured canonical state ``z0``."""
        return self.q_eq + self.deviation(z0)
