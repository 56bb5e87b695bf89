r"""Nonlinear two-craft equations of motion as CasADi SX expressions.

Natarajan & Schaub (2006), Eq. (48): each craft feels point-mass gravity and the
Coulomb force of the other,

.. math::

    \ddot{\mathbf r}_1 + \frac{\mu}{r_1^3}\mathbf r_1 = \frac{k_c}{m_1}\frac{Q f(L)}{L^3}(\mathbf r_1 - \mathbf r_2),
    \qquad
    \ddot{\mathbf r}_2 + \frac{\mu}{r_2^3}\mathbf r_2 = \frac{k_c}{m_2}\frac{Q f(L)}{L^3}(\mathbf r_2 - \mathbf r_1)

with f the Debye factor of `lincoulomb.coulomb.debye_factor` (1 without shielding).

At GEO the craft are 4.2e7 m from Earth and 25 m apart, so integrating r1 and r2
would leave the separation at the mercy of round-off in numbers 1e6 times
larger. The state is instead the centre of mass R and the relative vector
rho = r1 - r2, in canonical units (lengths of R in r_c, of rho in L_ref, time
tau = Omega t), and the differential gravity g(r1) - g(r2) is written without
cancellation:

.. math::

    g(\mathbf r_1) - g(\mathbf r_2) = -\mu\left[\frac{\boldsymbol\rho}{r_1^3}
      - \mathbf r_2\,\frac{\boldsymbol\rho\cdot(\mathbf r_1+\mathbf r_2)\,(r_1^2 + r_1 r_2 + r_2^2)}
      {(r_1 + r_2)\,r_1^3 r_2^3}\right]

using :math:`r_2^2 - r_1^2 = -\boldsymbol\rho\cdot(\mathbf r_1 + \mathbf r_2)`
(`lincoulomb.core.gravity.differential_gravity`, shared with the three-craft tether). With
:math:`|Q_{ref}| = 3\Omega^2 L^3 \mu_r / k_c` the Coulomb term on rho becomes
:math:`3\,(Q/|Q_{ref}|)\, f\, \tilde{\boldsymbol\rho}/|\tilde{\boldsymbol\rho}|^3`.
"""

from dataclasses import dataclass

import casadi as ca

from ...core.coulomb import debye_factor, shielding
from ...core.gravity import differential_gravity

__all__ = ["TetherModel", "tether_model", "STATE_SIZE", "PARAMETERS"]

#: R (3), R' (3), rho (3), rho' (3)
STATE_SIZE = 12
#: The model's parameters when it is built parametric (`tether_model`): the mass fractions m1/M and
#: m2/M, the Coulomb scale mu_r0/mu_r (the law's charge is sized for the nominal reduced mass), and the
#: Debye ratio L_ref/lambda of the plasma (0: vacuum).
PARAMETERS = ("w1", "w2", "coulomb_scale", "debye_ratio")


def _norm(v):
    return ca.sqrt(ca.dot(v, v))


@dataclass(frozen=True)
class TetherModel:
    """CasADi pieces of the nonlinear tether model in canonical units.

    Attributes
    ----------
    x : casadi.SX
        State (12): R, R', rho, rho' (R in r_c, rho in L_ref, time in 1/Omega).
    q : casadi.SX
        Charge product relative to |Q_ref|: Q / |Q_ref| (Q_ref of Eq. 7).
    p : casadi.SX
        The `PARAMETERS` of a parametric model (empty otherwise).
    ode : casadi.SX
        dx/dtau for given q (and p).
    gravity_ode : casadi.SX
        dx/dtau of the nominal formation with the Coulomb term removed (the exact kinematic
        derivative of the Hill-frame coordinates does not depend on q).
    hill : casadi.Function
        x -> (L/L_ref, psi, theta, L'/L_ref, psi', theta'), the exact spherical
        coordinates of rho in the Hill frame of the actual centre of mass
        (Natarajan & Schaub, Eq. 9 inverted, no small angles), with the nominal masses' kinematics.
    """

    x: ca.SX
    q: ca.SX
    p: ca.SX
    ode: ca.SX
    gravity_ode: ca.SX
    hill: ca.Function
    hill_expr: ca.SX


def _dynamics(x, q, mu, masses, offsets, coulomb_scale, shield_of):
    """dx/dtau of Eq. (48) in canonical units.

    ``masses`` (m1, m2, M) weight the craft's gravity in the centre of mass's (m1 r1 + m2 r2)/M;
    ``offsets`` (o1, o2) place the craft at r1 = R + o2 rho, r2 = R - o1 rho (o_i = eps m_i/M);
    ``shield_of(l)`` is the Debye factor at l = L/L_ref.
    """
    big_r, big_v, rho, rho_dot = x[0:3], x[3:6], x[6:9], x[9:12]
    m1, m2, total = masses
    r1 = big_r + offsets[1] * rho
    r2 = big_r - offsets[0] * rho
    n1, n2 = _norm(r1), _norm(r2)
    com_acc = -mu * (m1 * r1 / n1**3 + m2 * r2 / n2**3)
    if not (isinstance(total, float) and total == 1.0):
        com_acc = com_acc / total
    length = _norm(rho)
    # r1 - r2 = eps rho in units of r_c; (g1 - g2) / eps is the acceleration of rho in L_ref Omega^2
    grav_rel = differential_gravity(r1, r2, rho, mu)
    coulomb = 3.0 * coulomb_scale * q * shield_of(length) * rho / length**3
    return ca.vertcat(big_v, com_acc, rho_dot, grav_rel + coulomb), ca.vertcat(big_v, com_acc, rho_dot, grav_rel)


def tether_model(formation, gravity=True, parametric=False):
    """Build the nonlinear tether model of a `lincoulomb.TwoCraftFormation`.

    Parameters
    ----------
    formation : TwoCraftFormation
        Its ``debye_length`` (None: no shielding) sets the Debye factor of the nominal model, its
        ``debye_model`` the form of every Debye factor (the parametric model's too).
    gravity : bool
        False switches gravity off (for the invariants of internal forces).
    parametric : bool
        Make the masses, the Coulomb scale and the plasma inputs (`PARAMETERS`, the symbol ``p``): the
        robustness studies fly perturbed formations with this one model. The Hill coordinates keep the
        nominal masses' kinematics (what the craft measure does not depend on the masses).
    """
    big_m = formation.total_mass
    eps = formation.separation / formation.orbit_radius
    mu = formation.mu / (formation.orbit_rate**2 * formation.orbit_radius**3) if gravity else 0.0
    x = ca.SX.sym("x", STATE_SIZE)
    q = ca.SX.sym("q")
    masses = (formation.m1, formation.m2, big_m)
    offsets = (eps * formation.m1 / big_m, eps * formation.m2 / big_m)
    ode, gravity_ode = _dynamics(x, q, mu, masses, offsets, 1.0,
                                 lambda length: debye_factor(length * formation.separation, formation.debye_length,
                                                             formation.debye_model))
    p = ca.SX.sym("p", 0)
    if parametric:
        p = ca.SX.sym("p", len(PARAMETERS))
        ode, _ = _dynamics(x, q, mu, (p[0], p[1], 1.0), (eps * p[0], eps * p[1]), p[2],
                           lambda length: shielding(p[3] * length, formation.debye_model))
    hill_expr = _hill_coordinates(x, gravity_ode)
    hill = ca.Function("hill", [x], [hill_expr], ["x"], ["hill"])
    return TetherModel(x=x, q=q, p=p, ode=ode, gravity_ode=gravity_ode, hill=hill, hill_expr=hill_expr)


def _hill_coordinates(x, kinematic_ode):
    """(L, psi, theta) of rho in the Hill frame of R, V and their exact tau-derivatives."""
    big_r, big_v, rho = x[0:3], x[3:6], x[6:9]
    o_r = big_r / _norm(big_r)
    h = ca.cross(big_r, big_v)
    o_h = h / _norm(h)
    o_t = ca.cross(o_h, o_r)
    cx, cy, cz = ca.dot(rho, o_r), ca.dot(rho, o_t), ca.dot(rho, o_h)
    length = _norm(rho)
    # rho along b1 = (cos th cos psi, cos th sin psi, -sin th) in Hill components, Eq. (9)
    psi = ca.atan2(cy, cx)
    theta = ca.atan2(-cz, ca.sqrt(cx**2 + cy**2))
    coords = ca.vertcat(length, psi, theta)
    rates = ca.jtimes(coords, x, kinematic_ode)
    return ca.vertcat(coords, rates)
