r"""The hover linearised: Clohessy–Wiltshire with the Coulomb force and Hogan & Schaub's feedback.

State :math:`\mathbf x = (\boldsymbol\rho, \boldsymbol\rho')` of the debris relative to the servicer in the
servicer's Hill frame (radial x, along-track y, normal z), input the servicer's thrust
:math:`\mathbf T` [N] (Hill components).  The relative acceleration is

.. math:: \boldsymbol\rho'' = \mathrm{CW}(\boldsymbol\rho, \boldsymbol\rho')
          - \mathbf F_c(\boldsymbol\rho)\left(\frac{1}{m_T} + \frac{1}{m_D}\right) - \frac{\mathbf T}{m_T},
   \qquad \mathrm{CW} = (3n^2x + 2ny',\ -2nx',\ -n^2 z)

with :math:`\mathbf F_c` the Debye-shielded force on the servicer at the current separation (charges from
the two-sphere elastance at that separation).  The open loop (`plant`) holds the hover thrust; the closed
loop puts the law of `lincoulomb.tractor.law` (evaluated on the servicer's circular reference orbit,
where [HN] is the identity at t = 0) in the loop.  Both are CasADi Jacobians at the hover
:math:`\boldsymbol\rho = (0, \mp L, 0)`, the closed one symbolic in the gain diagonals
:math:`k_L, k_\theta, k_\phi, p_L, p_\theta, p_\phi`; its characteristic polynomial splits into the in-plane
(x, y) and out-of-plane (z) blocks, whose Routh–Hurwitz arrays (`lincoulomb.lti.routh`) are built in those
symbols.  Because the law cancels F and the measured Coulomb force, each spherical coordinate closes as
:math:`s^2 + p_i s + k_i`: the conditions reduce to every gain positive, which the Routh arrays prove
from the Jacobian rather than assume.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from ..core.coulomb import debye_factor
from ..lti.routh import routh_array
from ..lti.symbolic import characteristic_polynomial
from .law import hogan_schaub_function
from .physics import charges

__all__ = ["HoverModel", "hover_model", "IN_PLANE", "OUT_OF_PLANE", "GAIN_NAMES"]

IN_PLANE = [0, 1, 3, 4]
OUT_OF_PLANE = [2, 5]
#: Entries of the closed loop below this fraction of their scale are round-off (see `hover_model`).
CLEAN = 1e-9
GAIN_NAMES = ("k_L", "k_theta", "k_phi", "p_L", "p_theta", "p_phi")


def _dynamics(design, ca, rho, rhop, k, p, thrust=None):
    a, n = design.orbit_radius, design.orbit_rate
    m_t, m_d = design.servicer_mass, design.debris_mass
    L = ca.norm_2(rho)
    q_t, q_d = charges(design, L)
    fc = -design.coulomb_constant * q_t * q_d * debye_factor(L, design.debye_length) * rho / L**3
    if thrust is None:
        rs = ca.DM([a, 0.0, 0.0])
        vs = ca.DM([0.0, n * a, 0.0])
        omega = ca.DM([0.0, 0.0, n])
        thrust = hogan_schaub_function(True)(rs, vs, rs + rho, vs + rhop + ca.cross(omega, rho), fc,
                                             ca.DM([m_t, m_d]), k, p,
                                             ca.DM([design.separation, design.reference_theta, 0.0]), design.mu)
    cw = ca.vertcat(3 * n**2 * rho[0] + 2 * n * rhop[1], -2 * n * rhop[0], -n**2 * rho[2])
    return ca.vertcat(rhop, cw - fc * (1.0 / m_t + 1.0 / m_d) - thrust / m_t), thrust


@dataclass(frozen=True)
class HoverModel:
    """The linearised hover of a `TractorDesign` (module notes).

    Attributes
    ----------
    a_open, b : ndarray
        Open loop (hover thrust held) and thrust input matrix [1/kg].
    gain : ndarray (3, 6)
        The law's linearisation: T - T0 = -gain @ x.
    a_closed : ndarray
        A_open - b @ gain, at the design's gains.
    a_symbolic : casadi.SX
        The closed loop, symbolic in `GAIN_NAMES`.
    hover_thrust : ndarray
        T0 [N], Hill components.
    """

    design: Any
    a_open: np.ndarray
    b: np.ndarray
    gain: np.ndarray
    a_closed: np.ndarray
    a_symbolic: Any
    symbols: tuple
    hover_thrust: np.ndarray

    @property
    def gains(self):
        return tuple(self.design.stiffness_gains) + tuple(self.design.damping_gains)

    def state_space(self, closed=True):
        """python-control state space (output: the full state)."""
        import control

        a = self.a_closed if closed else self.a_open
        return control.ss(a, self.b, np.eye(6), np.zeros((6, 3)))

    @cached_property
    def poles(self):
        return np.linalg.eigvals(self.a_closed)

    @cached_property
    def open_poles(self):
        return np.linalg.eigvals(self.a_open)

    @cached_property
    def coupling(self):
        """Largest |entry| of the closed loop coupling the in-plane and out-of-plane blocks, over the largest."""
        a = self.a_closed
        off = np.concatenate([a[np.ix_(IN_PLANE, OUT_OF_PLANE)].ravel(), a[np.ix_(OUT_OF_PLANE, IN_PLANE)].ravel()])
        return float(np.max(np.abs(off)) / np.max(np.abs(a)))

    @cached_property
    def routh(self):
        """Symbolic Routh arrays {"in_plane": ..., "out_of_plane": ...} in (k_L, k_theta, p_L, p_theta) and
        (k_phi, p_phi)."""
        import casadi as ca

        s = self.symbols
        out = {}
        for name, idx, syms in (("in_plane", IN_PLANE, [s[0], s[1], s[3], s[4]]),
                                ("out_of_plane", OUT_OF_PLANE, [s[2], s[5]])):
            block = self.a_symbolic[idx, idx]
            coeffs = [ca.simplify(c) for c in characteristic_polynomial(block)]
            out[name] = routh_array(coeffs, symbols=syms)
        return out

    def routh_stable(self, gains):
        """Routh verdict (both blocks) at gain rows (..., 6) in `GAIN_NAMES` order: a bool array."""
        g = np.atleast_2d(np.asarray(gains, dtype=float))
        r = self.routh
        fin = r["in_plane"].stable_function().map(g.shape[0])
        fout = r["out_of_plane"].stable_function().map(g.shape[0])
        ins = np.asarray(fin(*(g[:, i].reshape(1, -1) for i in (0, 1, 3, 4)))).ravel() > 0.5
        outs = np.asarray(fout(*(g[:, i].reshape(1, -1) for i in (2, 5)))).ravel() > 0.5
        return ins & outs

    def closed_loop_at(self, gains):
        """The closed-loop matrix at the gains (6 values in `GAIN_NAMES` order)."""
        return np.asarray(self._a_function(*[float(v) for v in gains]), dtype=float)

    @cached_property
    def _a_function(self):
        import casadi as ca

        return ca.Function("a_cl", list(self.symbols), [self.a_symbolic])

    @cached_property
    def margins(self):
        """Loop-at-a-time margins at the thrust input (each Hill axis opened, the others closed): per axis
        the gain margin (None when the phase never crosses -180 deg, or crosses it only at an open-loop pole
        on the imaginary axis, the normal axis's n), phase margin [deg] and crossover [rad/s] (python-control
        ``stability_margins``)."""
        import control

        out = {}
        for i, axis in enumerate(("radial", "along-track", "normal")):
            others = [j for j in range(3) if j != i]
            a_i = self.a_open - self.b[:, others] @ self.gain[others, :]
            loop = control.ss(a_i, self.b[:, [i]], self.gain[[i], :], 0.0)
            gm, pm, _, _, wc, _ = control.stability_margins(loop)
            # no phase crossover (inf), or one at an open-loop pole on the imaginary axis (gm -> 0): none
            gm = float(gm) if np.isfinite(gm) and gm > 1e-6 else None
            out[axis] = {"gain_margin": gm, "phase_margin_deg": float(pm), "crossover_rad_s": float(wc)}
        return out


def hover_model(design) -> HoverModel:
    """Linearise the hover of ``design`` (module notes)."""
    import casadi as ca

    rho, rhop = ca.SX.sym("rho", 3), ca.SX.sym("rhop", 3)
    syms = tuple(ca.SX.sym(n) for n in GAIN_NAMES)
    k, p = ca.vertcat(*syms[:3]), ca.vertcat(*syms[3:])
    x = ca.vertcat(rho, rhop)
    x0 = ca.DM([0.0, -design.direction * design.separation, 0.0, 0.0, 0.0, 0.0])
    ode, thrust = _dynamics(design, ca, rho, rhop, k, p)
    jac = ca.Function("hover_jacobians", [x, *syms], [ca.jacobian(ode, x), ca.jacobian(thrust, x), thrust])
    values = list(design.stiffness_gains) + list(design.damping_gains)
    a_cl, tj, t0 = (np.asarray(v, dtype=float) for v in jac(x0, *values))
    # the law is linear in its gains: A_cl = A_0 + sum_i g_i A_i, rebuilt from those numeric matrices with
    # the round-off of the law's cancellation of the CW terms (1e-23 against n^2 = 5e-9 at GEO) set to zero
    a0 = np.asarray(jac(x0, *([0.0] * 6))[0], dtype=float)
    floor = CLEAN * design.orbit_rate**2
    a_sym = ca.SX(np.where(np.abs(a0) < floor, 0.0, a0))
    for i, s in enumerate(syms):
        unit = [1.0 if j == i else 0.0 for j in range(6)]
        ai = np.asarray(jac(x0, *unit)[0], dtype=float) - a0
        a_sym = a_sym + s * ca.SX(np.where(np.abs(ai) < CLEAN * np.max(np.abs(ai)), 0.0, ai))
    u = ca.SX.sym("u", 3)
    ode_open, _ = _dynamics(design, ca, rho, rhop, k, p, thrust=u)
    fo = ca.Function("open", [x, u], [ca.jacobian(ode_open, x), ca.jacobian(ode_open, u)])
    a_open, b = (np.asarray(v, dtype=float) for v in fo(x0, t0))
    return HoverModel(design, a_open, b, -tj, a_cl, a_sym, syms, t0.ravel())
