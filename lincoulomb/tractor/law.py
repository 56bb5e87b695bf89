r"""Hogan & Schaub's relative-motion law of the electrostatic tractor, as Basilisk's ``etSphericalControl`` flies it.

Hogan & Schaub (JGCD 36(1), 2013, doi 10.2514/1.56118) write the debris's position relative to the servicer,
:math:`\boldsymbol\rho = \mathbf r_D - \mathbf r_T`, in the servicer's Hill frame H (radial x, along-track y,
orbit normal z) in spherical coordinates :math:`X = (L, \theta, \phi)`,

.. math:: L = \lVert\boldsymbol\rho\rVert, \qquad \theta = \mathrm{atan2}(x, -y), \qquad \phi = \arcsin(-z/L)

(:math:`\theta = 0` with the debris behind the servicer: the servicer leads).  The Clohessy–Wiltshire
relative motion in these coordinates is :math:`\ddot X = F(X, \dot X) + G\,\mathbf u_S` with
:math:`G^{-1} = \mathrm{diag}(1, L\cos\phi, -L)` and, n the servicer's mean motion,

.. math::

    F = \begin{pmatrix}
      \tfrac{L}{4}\left[n^2(-6\cos 2\theta\cos^2\phi + 5\cos 2\phi + 1) + 4\dot\theta\cos^2\phi(2n + \dot\theta)
         + 4\dot\phi^2\right] \\
      3n^2\sin\theta\cos\theta + 2\dot\phi\tan\phi\,(n + \dot\theta) - 2\frac{\dot L}{L}(n + \dot\theta) \\
      \tfrac14\sin 2\phi\left[n^2(3\cos 2\theta - 5) - 2\dot\theta(2n + \dot\theta)\right] - 2\frac{\dot L}{L}\dot\phi
    \end{pmatrix}

:math:`\mathbf u_S` being the relative acceleration in the spherical frame S (rows of :math:`[SH]`:
the unit vectors along L, theta, phi).  The law asks for :math:`\ddot X = -P\dot X - K(X - X_r)`:

.. math:: \mathbf u_S = G^{-1}\left(-P\dot X - K(X - X_r) - F\right), \qquad
          \mathbf T = -m_T\left(\mathbf u + \mathbf F_c\left(\frac{1}{m_T} + \frac{1}{m_D}\right)\right)

with :math:`\mathbf F_c` the measured electrostatic force on the servicer.  The thrust is Eq. (45) of the
paper as Basilisk's documentation corrects it (the paper's sign of the Coulomb term is wrong); written here
from the module's C source (``src/fswAlgorithms/formationFlying/etSphericalControl/etSphericalControl.c``),
line by line, including its use of the osculating semi-major axis of the servicer (vis-viva) for n and of
the Hill frame :math:`[HN] = (\hat r;\ \hat h\times\hat r;\ \hat h)` of the servicer's inertial state.

One deviation, named ``wrap``: Basilisk subtracts :math:`\theta - \theta_r` as it is, so a trailing hover
(:math:`\theta_r = \pi`) sees an error of :math:`2\pi` as soon as the debris drifts below the servicer
(atan2 jumps from pi to -pi) and commands a full turn. lincoulomb wraps the error into
:math:`(-\pi, \pi]` by default; ``wrap=False`` is Basilisk's arithmetic (identical whenever
:math:`|\theta - \theta_r| < \pi`).
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np

__all__ = ["hogan_schaub_function", "thrust_command", "hill_frame"]


def hill_frame(r, v):
    """[HN] (rows: radial, along-track, orbit normal) of an inertial state, as Basilisk's ``hillFrame``."""
    r, v = np.asarray(r, dtype=float), np.asarray(v, dtype=float)
    ir = r / np.linalg.norm(r)
    h = np.cross(r, v)
    ih = h / np.linalg.norm(h)
    return np.vstack([ir, np.cross(ih, ir), ih])


def _law(ca, rs, vs, rd, vd, fc, masses, k, p, ref, mu, wrap):
    """The law as CasADi SX expressions (module notes): thrust on the servicer in the inertial frame."""
    def unit(v):
        return v / ca.norm_2(v)

    ir = unit(rs)
    hvec = ca.cross(rs, vs)
    ih = unit(hvec)
    it = ca.cross(ih, ir)
    hn = ca.horzcat(ir, it, ih).T
    rho_n = rd - rs
    rho_h = hn @ rho_n
    omega = hvec / ca.dot(rs, rs)
    rho_prime = hn @ (vd - vs - ca.cross(omega, rho_n))
    x, y, z = rho_h[0], rho_h[1], rho_h[2]
    L = ca.norm_2(rho_h)
    theta = ca.atan2(x, -y)
    phi = ca.asin(ca.fmin(ca.fmax(-z / L, -1.0), 1.0))
    ct, st, cp, sp = ca.cos(theta), ca.sin(theta), ca.cos(phi), ca.sin(phi)
    sh = ca.vertcat(ca.horzcat(cp * st, -ct * cp, -sp), ca.horzcat(ct, st, 0.0), ca.horzcat(st * sp, -ct * sp, cp))
    transf = ca.vertcat(ca.horzcat(cp * st, -ct * cp, -sp), ca.horzcat(ct / cp / L, st / cp / L, 0.0),
                        ca.horzcat(-st * sp / L, ct * sp / L, -cp / L))
    xdot = transf @ rho_prime
    ldot, tdot, pdot = xdot[0], xdot[1], xdot[2]
    r_mag = ca.norm_2(rs)
    a = 1.0 / (2.0 / r_mag - ca.dot(vs, vs) / mu)
    n = ca.sqrt(mu / a**3)
    f = ca.vertcat(
        0.25 * L * (n**2 * (-6.0 * ca.cos(2 * theta) * cp**2 + 5.0 * ca.cos(2 * phi) + 1.0)
                    + 4.0 * tdot * cp**2 * (2.0 * n + tdot) + 4.0 * pdot**2),
        (3.0 * n**2 * st * ct + 2.0 * pdot * ca.tan(phi) * (n + tdot)) - 2.0 * ldot / L * (n + tdot),
        0.25 * ca.sin(2 * phi) * (n**2 * (3.0 * ca.cos(2 * theta) - 5.0) - 2.0 * tdot * (2.0 * n + tdot))
        - 2.0 * ldot / L * pdot)
    dtheta = theta - ref[1]
    if wrap:
        dtheta = ca.atan2(ca.sin(dtheta), ca.cos(dtheta))
    err = ca.vertcat(L - ref[0], dtheta, phi - ref[2])
    u_s = ca.diag(ca.vertcat(1.0, L * cp, -L)) @ (-p * xdot - k * err - f)
    sn = sh @ hn
    fc_s = sn @ fc
    t_s = -masses[0] * (u_s + (1.0 / masses[0] + 1.0 / masses[1]) * fc_s)
    return sn.T @ t_s


@lru_cache(maxsize=2)
def hogan_schaub_function(wrap: bool = True) -> Any:
    """The law as a CasADi Function (rs, vs, rd, vd, fc, masses, k, p, ref, mu) -> T_N [N].

    Inputs: servicer and debris inertial positions [m] and velocities [m/s], the electrostatic force on
    the servicer (inertial) [N], (m_T, m_D) [kg], the diagonals of K [1/s^2] and P [1/s], the reference
    (L_r [m], theta_r, phi_r [rad]) and mu [m^3/s^2].  Every argument may be symbolic.
    """
    import casadi as ca

    names = ("rs", "vs", "rd", "vd", "fc", "masses", "k", "p", "ref", "mu")
    sizes = (3, 3, 3, 3, 3, 2, 3, 3, 3, 1)
    syms = [ca.SX.sym(n, s) for n, s in zip(names, sizes)]
    rs, vs, rd, vd, fc, masses, k, p, ref, mu = syms
    thrust = _law(ca, rs, vs, rd, vd, fc, masses, k, p, ref, mu, wrap)
    return ca.Function("hogan_schaub", syms, [thrust], list(names), ["thrust"])


def thrust_command(design, rs, vs, rd, vd, fc, wrap: bool = True):
    """The commanded servicer force [N] (inertial) of a `TractorDesign` for one pair of inertial states."""
    fun = hogan_schaub_function(wrap)
    out = fun(rs, vs, rd, vd, fc, [design.servicer_mass, design.debris_mass], list(design.stiffness_gains),
              list(design.damping_gains), [design.separation, design.reference_theta, 0.0], design.mu)
    return np.asarray(out, dtype=float).ravel()
