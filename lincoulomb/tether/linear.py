r"""Linearized two-craft Coulomb tether dynamics as python-control state-space systems.

Natarajan & Schaub (2006), Eqs. (17), (41a-c) and (42)-(43). The motion about the
static nadir configuration is described by the in-plane yaw angle psi, the
separation error dL = L - L_ref and the out-of-plane pitch angle theta:

.. math::

    \ddot\theta + 4\Omega^2\theta &= 0 \\
    \ddot\psi + \frac{2\Omega}{L_{ref}}\,\delta\dot L + 3\Omega^2\psi &= 0 \\
    \delta\ddot L - 2\Omega L_{ref}\,\dot\psi - 9\Omega^2\,\delta L &= b\,\delta Q,
    \qquad b = \frac{k_c}{L_{ref}^2}\frac{m_1+m_2}{m_1 m_2}

In the canonical units of Eq. (42) (tau = Omega t, x = dL/L_ref, u = dQ/|Q_ref|)
the model loses every formation parameter:

.. math:: \psi'' = -3\psi - 2x', \qquad x'' = 2\psi' + 9x + 3u, \qquad \theta'' = -4\theta

`canonical_model` builds this form directly; `nondimensionalize` derives it from
`dimensional_model`, and the test suite proves the two agree for any formation.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from control import StateSpace

    from .formation import TwoCraftFormation
    from .params import ChargeLaw

__all__ = [
    "DIMENSIONAL_STATES",
    "CANONICAL_STATES",
    "IN_PLANE",
    "canonical_matrices",
    "dimensional_matrices",
    "closed_loop_matrix",
    "dimensional_model",
    "canonical_model",
    "nondimensionalize",
    "state_scaling",
    "closed_loop",
    "in_plane",
    "uncontrollable_modes",
]

DIMENSIONAL_STATES = ("psi", "psi_dot", "dL", "dL_dot", "theta", "theta_dot")
CANONICAL_STATES = ("psi", "psi'", "x", "x'", "theta", "theta'")
#: Indices of the in-plane (psi, dL) states, the part the charge can control.
IN_PLANE = slice(0, 4)


def dimensional_matrices(formation):
    """(A, B) of `dimensional_model` as NumPy arrays (Eqs. 17, 41a-c)."""
    w = formation.orbit_rate
    length = formation.separation
    b = formation.coulomb_constant / length**2 / formation.reduced_mass
    a = np.zeros((6, 6))
    a[0, 1] = a[2, 3] = a[4, 5] = 1.0
    a[1, 0] = -3.0 * w**2           # Eq. (41b)
    a[1, 3] = -2.0 * w / length
    a[3, 1] = 2.0 * w * length      # Eq. (17)
    a[3, 2] = 9.0 * w**2
    a[5, 4] = -4.0 * w**2           # Eq. (41a)
    bm = np.zeros((6, 1))
    bm[3, 0] = b
    return a, bm


def dimensional_model(formation: TwoCraftFormation) -> StateSpace:
    """Open-loop linear model in SI units (time in s), Eqs. (17) and (41a-c).

    States psi [rad], psi_dot [rad/s], dL [m], dL_dot [m/s], theta [rad],
    theta_dot [rad/s]; input dQ [C^2], the charge-product deviation of Eq. (16b);
    outputs equal the states.

    The dL row is Eq. (17) before the feedback of Eq. (18) is substituted: the
    9 Omega^2 comes from 3 Omega^2 (gravity gradient) plus 6 Omega^2 (the
    linearized 1/L^2 of the Coulomb force at Q_ref).
    """
    import control as ct

    a, bm = dimensional_matrices(formation)
    return ct.ss(a, bm, np.eye(6), np.zeros((6, 1)), states=list(DIMENSIONAL_STATES),
                 inputs=["dQ"], outputs=list(DIMENSIONAL_STATES), name="tether_dimensional")


def canonical_matrices() -> tuple[np.ndarray, np.ndarray]:
    """(A, B) of `canonical_model` as NumPy arrays (Eq. 43 with the charge input written out)."""
    a = np.zeros((6, 6))
    a[0, 1] = a[2, 3] = a[4, 5] = 1.0
    a[1, 0], a[1, 3] = -3.0, -2.0
    a[3, 1], a[3, 2] = 2.0, 9.0
    a[5, 4] = -4.0
    bm = np.zeros((6, 1))
    bm[3, 0] = 3.0
    return a, bm


def canonical_model() -> StateSpace:
    """Open-loop linear model in the canonical nondimensional units of Eq. (42).

    States psi, psi', x = dL/L_ref, x', theta, theta' (primes: d/dtau, tau = Omega t);
    input u = dQ/|Q_ref|. It holds for every formation (Eq. 43 with the charge
    input written out): psi'' = -3 psi - 2 x', x'' = 2 psi' + 9 x + 3 u, theta'' = -4 theta.
    """
    import control as ct

    a, bm = canonical_matrices()
    return ct.ss(a, bm, np.eye(6), np.zeros((6, 1)), states=list(CANONICAL_STATES),
                 inputs=["u"], outputs=list(CANONICAL_STATES), name="tether_canonical")


def state_scaling(formation: TwoCraftFormation) -> np.ndarray:
    """Diagonal T with canonical state = T @ dimensional state (Eq. 42)."""
    w, length = formation.orbit_rate, formation.separation
    return np.diag([1.0, 1.0 / w, 1.0 / length, 1.0 / (length * w), 1.0, 1.0 / w])


def nondimensionalize(sys: StateSpace, formation: TwoCraftFormation) -> StateSpace:
    """Map a `dimensional_model` to canonical units.

    With z = T s (`state_scaling`), dQ = |Q_ref| u and d/dtau = (1/Omega) d/dt:
    A' = T A T^-1 / Omega, B' = T B |Q_ref| / Omega.
    """
    import control as ct

    t = state_scaling(formation)
    t_inv = np.linalg.inv(t)
    w = formation.orbit_rate
    q_scale = abs(formation.reference_charge_product)
    a = t @ sys.A @ t_inv / w
    b = t @ sys.B * q_scale / w
    return ct.ss(a, b, np.eye(6), np.zeros((6, 1)), states=list(CANONICAL_STATES),
                 inputs=["u"], outputs=list(CANONICAL_STATES), name="tether_nondimensionalized")


def closed_loop_matrix(law: ChargeLaw) -> np.ndarray:
    """The canonical closed-loop matrix A - B K6 (6 x 6, NumPy), K6 the law's gain on the in-plane states."""
    a, bm = canonical_matrices()
    k6 = np.zeros((1, 6))
    k6[0, IN_PLANE] = np.asarray(law.gain_nd, dtype=float)
    return a - bm @ k6


def closed_loop(law: ChargeLaw, formation: TwoCraftFormation | None = None) -> StateSpace:
    """Closed loop under a state-feedback charge law.

    Parameters
    ----------
    law : object with ``gain_nd``
        A charge law (`lincoulomb.laws.PDLaw`, `lincoulomb.laws.LQRLaw`) whose
        ``gain_nd`` K (4 values) acts on the in-plane canonical states:
        u = -K [psi, psi', x, x'].
    formation : TwoCraftFormation, optional
        If given, the closed loop is dimensional (time in s) and its extra output
        is dQ [C^2]; otherwise it is canonical and the extra output is u.

    Returns
    -------
    StateSpace
        Six states, one exogenous input added to the control (``"u_ext"`` or
        ``"dQ_ext"``), outputs the states followed by the control.
    """
    import control as ct

    k6 = np.zeros((1, 6))
    k6[0, IN_PLANE] = np.asarray(law.gain_nd, dtype=float)
    if formation is None:
        open_loop, names, control = canonical_model(), CANONICAL_STATES, "u"
        k = k6
    else:
        open_loop, names, control = dimensional_model(formation), DIMENSIONAL_STATES, "dQ"
        k = abs(formation.reference_charge_product) * k6 @ state_scaling(formation)
    a = open_loop.A - open_loop.B @ k
    c = np.vstack([np.eye(6), -k])
    d = np.vstack([np.zeros((6, 1)), [[1.0]]])
    return ct.ss(a, open_loop.B, c, d, states=list(names), inputs=[control + "_ext"],
                 outputs=list(names) + [control], name="tether_closed_loop")


def in_plane(sys):
    """The coupled psi-dL part of a tether model (first four states), same inputs.

    Outputs are the four in-plane states.
    """
    import control as ct

    names = [sys.state_labels[i] for i in range(4)]
    return ct.ss(sys.A[IN_PLANE, IN_PLANE], sys.B[IN_PLANE, :], np.eye(4), np.zeros((4, sys.ninputs)),
                 states=names, inputs=list(sys.input_labels), outputs=names,
                 name=sys.name + "_in_plane")


def uncontrollable_modes(sys, tol=1e-9):
    """Eigenvalues of A that the input cannot move (PBH rank test).

    ``sys`` is a state-space system or an (A, B) pair. An eigenvalue lambda is
    uncontrollable when rank [lambda I - A, B] < n. Returns them as a complex
    array (for the tether: theta's +-2i Omega).
    """
    a, b = (sys.A, sys.B) if hasattr(sys, "A") else (np.asarray(sys[0]), np.asarray(sys[1]))
    n = a.shape[0]
    out = []
    scale = max(1.0, np.abs(a).max())
    for lam in np.linalg.eigvals(a):
        pbh = np.hstack([lam * np.eye(n) - a, b]) / scale
        s = np.linalg.svd(pbh, compute_uv=False)
        if s[-1] < tol:
            out.append(lam)
    return np.array(out, dtype=complex)
