r"""Static nadir equilibria of the two-craft tether: linearized and exact.

Both craft on the orbit radial, separation L, the centre of mass at radius
r_c, the line of craft rotating at the formation rate omega. The paper's Q_ref
(Natarajan & Schaub 2006, Eq. 7) balances the *linearized* (Clohessy-Wiltshire)
gravity gradient. The exact equilibrium balances point-mass gravity on each
craft, with r_1 = r_c + m_2 L / M and r_2 = r_c - m_1 L / M:

.. math::

    m_1(\omega^2 r_1 - \mu/r_1^2) + k_c Q f(L)/L^2 = 0, \qquad
    m_2(\omega^2 r_2 - \mu/r_2^2) - k_c Q f(L)/L^2 = 0

The sum gives the formation rate and the difference the charge product, both in
closed form (written without cancellation, using r_2^3 - r_1^3 = -L(r_1^2 + r_1 r_2 + r_2^2)):

.. math::

    \omega^2 = \frac{\mu}{M r_c}\left(\frac{m_1}{r_1^2} + \frac{m_2}{r_2^2}\right), \qquad
    Q = -\frac{\mu\,\mu_r L^3}{k_c f(L)\, r_c} \frac{r_1^2 + r_1 r_2 + r_2^2}{r_1^2 r_2^2}

which tends to Eq. (7) (divided by f) as L/r_c -> 0. Holding the rate instead of
the radius makes r_c implicit; it is then found with a CasADi rootfinder.
"""

from dataclasses import dataclass

import casadi as ca

from ...core.coulomb import debye_factor
from ...core.errors import ParameterError

__all__ = ["NadirEquilibrium", "linearized_equilibrium", "exact_equilibrium", "reference_equilibrium"]


@dataclass(frozen=True)
class NadirEquilibrium:
    """A static nadir configuration.

    Attributes
    ----------
    charge_product : float
        Q = q1 q2 [C^2].
    formation_rate : float
        Rotation rate omega of the craft line (and of the centre-of-mass orbit) [rad/s].
    orbit_radius : float
        Centre-of-mass radius r_c [m].
    kind : str
        "linearized" or "exact".
    """

    charge_product: float
    formation_rate: float
    orbit_radius: float
    kind: str


def linearized_equilibrium(formation):
    """The paper's equilibrium: Q_ref of Eq. (7) (over the Debye factor, if any) at rate Omega."""
    shield = debye_factor(formation.separation, formation.debye_length, formation.debye_model)
    return NadirEquilibrium(formation.reference_charge_product / shield, formation.orbit_rate,
                            formation.orbit_radius, "linearized")


def _exact_at_radius(formation, r_c):
    m1, m2, big_m, length = formation.m1, formation.m2, formation.total_mass, formation.separation
    mu = formation.mu
    r1 = r_c + m2 * length / big_m
    r2 = r_c - m1 * length / big_m
    rate_sq = mu / (big_m * r_c) * (m1 / r1**2 + m2 / r2**2)
    shield = debye_factor(length, formation.debye_length, formation.debye_model)
    q = (-mu * formation.reduced_mass * length**3 / (formation.coulomb_constant * shield * r_c)
         * (r1**2 + r1 * r2 + r2**2) / (r1**2 * r2**2))
    return q, rate_sq


def exact_equilibrium(formation, hold="radius"):
    """Exact static nadir equilibrium under point-mass gravity.

    Parameters
    ----------
    formation : TwoCraftFormation
    hold : {"radius", "rate"}
        Keep the centre-of-mass radius ``formation.orbit_radius`` and solve for
        the formation rate (closed form), or keep the rate ``formation.orbit_rate``
        and solve for the radius (CasADi rootfinder, Newton).

    Returns
    -------
    NadirEquilibrium
    """
    if hold == "radius":
        r_c = formation.orbit_radius
        q, rate_sq = _exact_at_radius(formation, r_c)
        return NadirEquilibrium(q, rate_sq**0.5, r_c, "exact")
    if hold != "rate":
        raise ParameterError("hold", f"must be 'radius' or 'rate', got {hold!r}")
    # unknown s with r_c = r_nominal (1 + s); residual omega^2(r_c)/Omega^2 - 1
    s = ca.SX.sym("s")
    r_nom = formation.orbit_radius
    _, rate_sq = _exact_at_radius(formation, r_nom * (1 + s))
    residual = ca.Function("residual", [s], [rate_sq / formation.orbit_rate**2 - 1])
    solver = ca.rootfinder("nadir_radius", "newton", residual, {"abstol": 1e-15, "abstolStep": 1e-18})
    r_c = r_nom * (1 + float(solver(0.0)))
    q, rate_sq = _exact_at_radius(formation, r_c)
    return NadirEquilibrium(q, rate_sq**0.5, r_c, "exact")


def reference_equilibrium(formation, kind):
    """The equilibrium a simulation runs about: ``"linearized"`` (the paper's) or ``"exact"``."""
    if kind == "linearized":
        return linearized_equilibrium(formation)
    if kind == "exact":
        return exact_equilibrium(formation)
    raise ParameterError("reference_charge", f"must be 'linearized' or 'exact', got {kind!r}")
