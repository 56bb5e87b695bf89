r"""The electrostatic tractor's physics in small pure functions (SI units; floats, NumPy arrays or CasADi).

**Charges.** Each craft is one conducting sphere; at potentials :math:`V_T, V_D` the charges follow the
two-sphere elastance matrix (`lincoulomb.actuator.elastance.two_sphere_charges`), not the isolated-sphere
:math:`q = VR/k_c`: the neighbour's charge shifts each craft's potential by :math:`k_c q_j / L`.

**Force.** The attraction between the charges with the Debye shielding factor :math:`f` of
`lincoulomb.core.coulomb.debye_factor` (Hogan & Schaub 2013 model the force the same way):

.. math:: F = -k_c \frac{q_T q_D}{L^2} f(L/\lambda_d) > 0

**Servicer thrust.** At the hover both craft share the debris's acceleration :math:`F/m_D`; the servicer
feels :math:`-F` towards the debris, so its thrusters push away from the debris with

.. math:: T = F \left(1 + \frac{m_T}{m_D}\right)

which is :math:`\mathbf T = -m_T(\mathbf u + \mathbf F_c(1/m_T + 1/m_D))` of Basilisk's corrected Eq. (45) at
rest (``u = 0``, :math:`\mathbf F_c` the force on the servicer).

**Reorbit (Gauss).** The Gauss variational equation of the semi-major axis,
:math:`\dot a = \frac{2a^2}{h}\left(e \sin f\, a_r + \frac{p}{r} a_\theta\right)`, on a circular orbit
(:math:`e = 0`, :math:`p = r = a`, :math:`h = \sqrt{\mu a}`, :math:`v = \sqrt{\mu/a}`) with the tangential
acceleration :math:`a_\theta = \pm F/m_D` of the debris is

.. math:: \dot a = \frac{2 a^2 v}{\mu} a_\theta = \pm\frac{2 a^{3/2}}{\sqrt\mu}\,\frac{F}{m_D}

(+ leading, - trailing). With F constant (the hover holds L and the voltages) it integrates in closed
form: :math:`a^{-1/2}` changes linearly, :math:`\frac{d}{dt} a^{-1/2} = \mp F/(m_D\sqrt\mu)`, so

.. math:: a(t) = \left(a_0^{-1/2} \mp \frac{F t}{m_D \sqrt\mu}\right)^{-2}, \qquad
          t_\Delta = \frac{m_D \sqrt\mu}{F}\left|a_0^{-1/2} - (a_0 \pm \Delta a)^{-1/2}\right|

**Propellant.** The servicer's mass m falls as it thrusts, :math:`\dot m = -T/(g_0 I_{sp}) =
-\frac{F}{m_D g_0 I_{sp}}(m_D + m)`, which integrates exactly:

.. math:: m_p = (m_{T,0} + m_D)\left(1 - e^{-F t/(m_D g_0 I_{sp})}\right)

(less than the constant-mass :math:`T t / (g_0 I_{sp})`, since a lighter servicer needs less thrust).
"""

import math

import numpy as np

from ..actuator.elastance import two_sphere_charges
from ..core.coulomb import debye_factor

__all__ = ["G0", "charges", "force", "servicer_thrust", "gauss_rate", "reorbit_time", "semi_major_axis",
           "propellant", "osculating_semi_major_axis"]

#: Standard gravity [m/s^2], for the specific impulse.
G0 = 9.80665
SECONDS_PER_DAY = 86400.0


def charges(design, separation=None):
    """(q_T, q_D) [C] of the servicer and the debris at their voltages, from the two-sphere elastance."""
    L = design.separation if separation is None else separation
    return two_sphere_charges(design.servicer_voltage, design.debris_voltage, design.servicer_radius,
                              design.debris_radius, L, design.coulomb_constant)


def force(design, separation=None):
    """The attraction F > 0 [N] between the craft at ``separation`` (the design's by default), Debye-shielded."""
    L = design.separation if separation is None else separation
    q_t, q_d = charges(design, L)
    return -design.coulomb_constant * q_t * q_d / L**2 * debye_factor(L, design.debye_length)


def servicer_thrust(design, attraction=None):
    """Thrust magnitude T = F (1 + m_T/m_D) [N] that holds the hover."""
    F = force(design) if attraction is None else attraction
    return F * (1.0 + design.servicer_mass / design.debris_mass)


def gauss_rate(design, semi_major_axis=None, attraction=None):
    """da/dt [m/s] of the debris under the tangential pull (+ leading, - trailing), Gauss's equation."""
    a = design.orbit_radius if semi_major_axis is None else semi_major_axis
    F = force(design) if attraction is None else attraction
    return float(design.direction * 2.0 * a**1.5 / math.sqrt(design.mu) * F / design.debris_mass)


def reorbit_time(design, attraction=None):
    """Seconds to change the semi-major axis by ``design.reorbit`` (closed form, module notes)."""
    F = force(design) if attraction is None else attraction
    a0 = design.orbit_radius
    a1 = a0 + design.direction * design.reorbit
    return float(design.debris_mass * math.sqrt(design.mu) / F * abs(a0**-0.5 - a1**-0.5))


def semi_major_axis(design, t, attraction=None):
    """a(t) [m] of the debris over the mission (array of times [s])."""
    F = force(design) if attraction is None else attraction
    t = np.asarray(t, dtype=float)
    return (design.orbit_radius**-0.5 - design.direction * F * t / (design.debris_mass * math.sqrt(design.mu)))**-2


def propellant(design, duration, attraction=None):
    """Servicer propellant [kg] over ``duration`` [s] (None without ``servicer_isp``), mass decreasing."""
    if design.servicer_isp is None:
        return None
    F = force(design) if attraction is None else attraction
    return (design.servicer_mass + design.debris_mass) * (
        1.0 - math.exp(-F * duration / (design.debris_mass * G0 * design.servicer_isp)))


def osculating_semi_major_axis(position, velocity, mu):
    """Osculating semi-major axis [m] by the vis-viva equation, a = 1/(2/r - v^2/mu), over rows of states."""
    r = np.linalg.norm(np.asarray(position, dtype=float), axis=-1)
    v2 = np.sum(np.asarray(velocity, dtype=float) ** 2, axis=-1)
    return 1.0 / (2.0 / r - v2 / mu)
