r"""Linear-quadratic regulators on the canonical in-plane tether model, and the PD law that best matches them.

The plant is the in-plane part of `lincoulomb.linear.canonical_model`:
z = (psi, psi', x = dL/L_ref, x'), u = dQ/|Q_ref|, time tau = Omega t. The LQR
(python-control `lqr`) minimizes

.. math:: J = \int_0^\infty \left(z^T Q z + r\,u^2\right) d\tau

with u = -K z, and its cost from z0 is z0^T S z0, S the Riccati solution.
Bryson's rule builds the weights from allowed excursions:
Q = diag(1/psi_max^2, 0, 1/x_max^2, 0), r = 1/u_max^2.

The PD law measures only dL and its rate; `best_pd_gains` finds the (C~1, C~2)
that minimize the same cost, so the engineer sees what full-state feedback buys.
"""

import math
from dataclasses import dataclass

import numpy as np

from ...core.errors import ParameterError, SimulationError
from ..linear import IN_PLANE, canonical_matrices
from .pd import PDLaw

__all__ = ["LQRLaw", "lq_cost", "best_pd_gains", "in_plane_plant", "bryson_weights"]


def in_plane_plant():
    """(A, B) of the canonical in-plane model."""
    a, b = canonical_matrices()
    return a[IN_PLANE, IN_PLANE], b[IN_PLANE, :]


@dataclass(frozen=True)
class LQRLaw:
    """An LQR charge law in canonical units (immutable, hashable).

    Build it with `from_weights` or `from_bryson`.

    Attributes
    ----------
    q_diag : tuple of 4 floats
        State weights on (psi, psi', x, x').
    r : float
        Input weight on u = dQ/|Q_ref|.
    gain : tuple of 4 floats
        K with u = -K z.
    riccati : tuple of tuples
        The Riccati solution S (4 x 4), so the optimal cost from z0 is z0^T S z0.
    """

    q_diag: tuple
    r: float
    gain: tuple
    riccati: tuple

    name = "lqr"

    @classmethod
    def from_weights(cls, q_diag, r):
        """LQR for diagonal state weights ``q_diag`` (4 values >= 0) and input weight ``r`` > 0."""
        q_diag, r = checked_weights(q_diag, r)
        import control as ct

        a, b = in_plane_plant()
        k, s = solved_gain(lambda: ct.lqr(a, b, np.diag(q_diag), np.array([[r]])), "LQR",
                           lambda k: np.max(np.linalg.eigvals(a - b @ k[None, :]).real) < 0)
        return cls(q_diag, r, k, s)

    @classmethod
    def from_bryson(cls, formation, max_dL, max_psi, max_dQ):
        """Bryson's rule from the allowed |dL| [m], |psi| [rad] and |dQ| [C^2]."""
        for field, value in (("max_dL_m", max_dL), ("max_psi_rad", max_psi), ("max_dQ_C2", max_dQ)):
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ParameterError(field, f"must be positive and finite, got {value!r}")
        return cls.from_weights(*bryson_weights(formation, max_dL, max_psi, max_dQ))

    @property
    def gain_nd(self):
        """K over (psi, psi', x, x') with u = -K z."""
        return np.array(self.gain)

    def cost(self, z0):
        """Optimal cost z0^T S z0 from the canonical in-plane state z0."""
        z0 = np.asarray(z0, dtype=float)
        return float(z0 @ np.array(self.riccati) @ z0)

    def describe(self, symbols=None):
        """Short human-readable description (the same in every alphabet)."""
        return (f"LQR, q = [{', '.join(f'{v:.4g}' for v in self.q_diag)}], r = {self.r:.4g} "
                f"(K = [{', '.join(f'{v:.4g}' for v in self.gain)}])")


def checked_weights(q_diag, r):
    """(q_diag, r) as floats: four non-negative finite state weights and a positive finite input weight."""
    q_diag = tuple(float(v) for v in q_diag)
    if len(q_diag) != 4 or any(not math.isfinite(v) or v < 0 for v in q_diag):
        raise ParameterError("q_diag", f"must be four non-negative finite numbers, got {q_diag!r}")
    r = float(r)
    if not math.isfinite(r) or r <= 0:
        raise ParameterError("r", f"must be positive and finite, got {r!r}")
    return q_diag, r


def solved_gain(solve, what, stable):
    """(K, S) as tuples from python-control's ``solve()`` (``lqr`` or ``dlqr``), refused unless finite and
    ``stable(K)`` holds (an unstable mode the weights do not see)."""
    try:
        k, s, _ = solve()
    except (ValueError, np.linalg.LinAlgError) as exc:
        raise ParameterError("q_diag", f"no stabilizing {what} solution for these weights ({exc})") from None
    k = np.asarray(k).ravel()
    if not np.all(np.isfinite(k)) or not np.all(np.isfinite(s)):
        raise ParameterError("q_diag", "the weights give a non-finite LQR gain (scale them down)")
    if not stable(k):
        raise ParameterError("q_diag", "the weights leave an unstable mode undetected (weight psi or x)")
    return tuple(float(v) for v in k), tuple(tuple(float(v) for v in row) for row in np.asarray(s))


def bryson_weights(formation, max_dL, max_psi, max_dQ):
    """Bryson's (q_diag, r) from the allowed |dL| [m], |psi| [rad] and |dQ| [C^2]:
    Q = diag(1/psi_max^2, 0, 1/x_max^2, 0), r = 1/u_max^2 in canonical units."""
    x_max = max_dL / formation.separation
    u_max = max_dQ / abs(formation.reference_charge_product)
    return (1.0 / max_psi**2, 0.0, 1.0 / x_max**2, 0.0), 1.0 / u_max**2


def _weights(q_diag, r):
    return np.diag(np.asarray(q_diag, dtype=float)), float(r)


def lq_cost(law, q_diag, r, z0):
    r"""LQ cost :math:`z_0^T P z_0` of any stabilizing state-feedback law.

    P solves :math:`A_{cl}^T P + P A_{cl} + Q + r K^T K = 0` (SciPy's Lyapunov
    solver); infinite for a law that does not stabilize.
    """
    from scipy.linalg import solve_continuous_lyapunov

    a, b = in_plane_plant()
    q, r = _weights(q_diag, r)
    k = np.atleast_2d(np.asarray(law.gain_nd, dtype=float))
    a_cl = a - b @ k
    if np.max(np.linalg.eigvals(a_cl).real) >= 0:
        return math.inf
    p = solve_continuous_lyapunov(a_cl.T, -(q + r * k.T @ k))
    z0 = np.asarray(z0, dtype=float)
    return float(z0 @ p @ z0)


def best_pd_gains(q_diag, r, z0, start=(12.0, 2.28 * math.sqrt(3.0))):
    r"""The PD gains (C~1, C~2) that minimize the LQ cost from z0, found with CasADi (IPOPT).

    The cost z0^T P z0 comes from the Lyapunov equation, solved inside the NLP
    (vectorized: (I kron A_cl^T + A_cl^T kron I) vec P = -vec(Q + r K^T K)), and
    the gains are kept inside the Routh-Hurwitz region of Eq. (45) (C~1 > 9,
    C~2 > 0) with a small margin.

    Returns
    -------
    law : PDLaw
    cost : float
    """
    import casadi as ca

    a, b = in_plane_plant()
    q, r = _weights(q_diag, r)
    z0 = np.asarray(z0, dtype=float)
    g = ca.MX.sym("g", 2)
    k = ca.horzcat(0, 0, g[0] / 3, g[1] / 3)
    a_cl = ca.DM(a) - ca.mtimes(ca.DM(b), k)
    eye = ca.DM.eye(4)
    lyap = ca.kron(eye, a_cl.T) + ca.kron(a_cl.T, eye)
    m = ca.DM(q) + r * ca.mtimes(k.T, k)
    p = ca.reshape(ca.solve(lyap, -ca.vec(m)), 4, 4)
    scale = max(1e-12, float(z0 @ z0))
    cost = ca.mtimes([ca.DM(z0).T, p, ca.DM(z0)]) / scale
    solver = ca.nlpsol("best_pd", "ipopt", {"x": g, "f": cost},
                       {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
                        "ipopt.tol": 1e-10})
    best = None
    for guess in (start, (10.0, 2.0), (15.0, 5.0), (30.0, 10.0)):
        sol = solver(x0=list(guess), lbx=[9.0 + 1e-6, 1e-6], ubx=[1e6, 1e6])
        if not solver.stats()["success"]:
            continue
        value = float(sol["f"]) * scale
        if best is None or value < best[1]:
            best = (np.asarray(sol["x"]).ravel(), value)
    if best is None:
        raise SimulationError("IPOPT found no PD gains minimizing this LQ cost from any of its starting points")
    (c1, c2), value = best
    return PDLaw(float(c1), float(c2)), value
