r"""Physics of the spinning three-craft collinear invariant shape (pure functions).

Hogan & Schaub, "Collinear Invariant Shapes for Three-Craft Coulomb Formations",
AAS/AIAA Astrodynamics Specialists Conference, 2010, paper AIAA 10-7954.

Three point masses m1, m2, m3 lie on a line, craft 2 between craft 1 and 3,
with separations r12 and r23 = chi r12 (Eq. 8), in deep space (no gravity).
With constant charges the line spins and breathes about the fixed centre of
mass while every craft flies a Kepler orbit about it (Eq. 19). The charges enter
only through the charge products :math:`Q_{ij} = q_i q_j`, in which the two design
conditions are linear:

* the shape condition (Eq. 18): all three craft share the same ratio of Coulomb
  acceleration to distance from the centre of mass, so the line stays straight
  and the ratio chi constant;
* the mu1 condition (Eqs. 20-21): craft 1 has the effective gravitational
  parameter :math:`\mu_1 = n^2 a_1^3` of the desired orbit.

The solution set is a line in Q space (Eqs. 22-25); the charges follow from the
products (Eqs. 11, 27) when :math:`Q_{12} Q_{13} Q_{23} > 0` (Eq. 26).

Every formula here was re-derived from Newton's law with the Coulomb force of
Eq. (4). Corrections to the printed equations:

* Eq. (21) prints :math:`(m_1+m_2+m_3)^3` in the denominator of the Q13 term; the
  derivation (and dimensional consistency with the Q12 term) gives
  :math:`(m_1+m_2+m_3)^2`. With the printed power the nominal products and
  charges of Tables 2 and 4 are not reproduced; with the corrected one they are.
* Eq. (4) prints the shielding factor as :math:`e^{+r/\lambda_d}`; the gradient of
  the Debye-Hueckel potential of Eq. (2) gives :math:`e^{-r/\lambda_d}(1 + r/\lambda_d)`.
  Eq. (3) likewise lacks the minus sign of :math:`E = -\nabla\phi`.
"""

import math

import numpy as np

from ..core.constants import COULOMB_CONSTANT
from ..core.coulomb import debye_factor
from ..core.errors import ParameterError

__all__ = [
    "PAIRS",
    "shape_ratio",
    "craft_positions",
    "shape_condition_row",
    "mu1_row",
    "system_matrix",
    "nominal_products",
    "null_vector",
    "products_on_line",
    "reality_product",
    "charges_from_products",
    "charge_magnitudes",
    "coulomb_accelerations",
    "effective_mu",
    "mean_motion",
    "semi_major_axis",
    "vis_viva_speed",
]

#: Order of the charge products everywhere in this package: (Q12, Q13, Q23).
PAIRS = ((0, 1), (0, 2), (1, 2))


def shape_ratio(r12, r23):
    r"""Shape ratio :math:`\chi = r_{23} / r_{12} > 0` (Hogan & Schaub, Eq. 8)."""
    return r23 / r12


def craft_positions(masses, r12, chi):
    r"""Signed positions of the craft on the line, centre of mass at the origin [m].

    Craft 1 is on the negative side, craft 2 at :math:`x_1 + r_{12}` and craft 3
    at :math:`x_2 + \chi r_{12}`; :math:`\sum m_i x_i = 0` gives

    .. math:: x_1 = -\frac{m_2 + (1+\chi) m_3}{M} r_{12}, \quad
              x_3 = \frac{(1+\chi) m_1 + \chi m_2}{M} r_{12}

    with :math:`M = m_1 + m_2 + m_3`. The distances :math:`|x_i|` are the orbit
    radii of Tables 1 and 3 (derived here; the paper states only the results).

    Examples
    --------
    Table 1 (100, 75, 50 kg; r12 = 50 m, chi = 0.5): a = 33.3, 16.6, 41.6 m.

    >>> abs(craft_positions((100, 75, 50), 50.0, 0.5)).round(4).tolist()
    [33.3333, 16.6667, 41.6667]
    """
    m1, m2, m3 = masses
    total = m1 + m2 + m3
    x1 = -(m2 + (1.0 + chi) * m3) / total * r12
    x2 = x1 + r12
    x3 = x2 + chi * r12
    return np.array([x1, x2, x3])


def shape_condition_row(masses, chi):
    r"""Coefficients of (Q12, Q13, Q23) in the shape condition (Eq. 18, equivalently Eq. 9).

    .. math::
        Q_{12}\frac{\chi^2(1+\chi)^2[m_1 + \chi(m_1+m_2)]}{m_1 m_2}
        + Q_{13}\frac{\chi^2(\chi m_3 - m_1)}{m_1 m_3}
        - Q_{23}\frac{(1+\chi)^2(m_2 + m_3 + \chi m_3)}{m_2 m_3} = 0

    Derivation: the Coulomb accelerations along the line, :math:`f_i`, must be
    proportional to the positions, :math:`f_1 / x_1 = f_3 / x_3` (the centre of mass
    then gives the same ratio for craft 2), which multiplied by
    :math:`\chi^2 (1+\chi)^2 / m_2` is the equation above. The expanded
    polynomials printed in Eq. (18) are the same coefficients.
    """
    m1, m2, m3 = masses
    a = chi**2 * (1 + chi) ** 2 * (m1 + chi * (m1 + m2)) / (m1 * m2)
    b = chi**2 * (chi * m3 - m1) / (m1 * m3)
    c = -(1 + chi) ** 2 * (m2 + m3 + chi * m3) / (m2 * m3)
    return np.array([a, b, c])


def mu1_row(masses, chi, coulomb_constant=COULOMB_CONSTANT):
    r"""Coefficients of (Q12, Q13, Q23) in :math:`\mu_1` (Eq. 21, corrected).

    .. math::
        \mu_1 = -\frac{k_c (m_2 + (1+\chi) m_3)^2}{m_1 M^2}
                \left(Q_{12} + \frac{Q_{13}}{(1+\chi)^2}\right)

    Derivation: craft 1 at distance :math:`|x_1| = (m_2 + (1+\chi) m_3) r_{12} / M`
    from the centre of mass feels :math:`-k_c(Q_{12}/r_{12}^2 + Q_{13}/r_{13}^2)/m_1`
    along the line, and Kepler's :math:`\ddot r = -\mu r / |r|^3` gives
    :math:`\mu_1 = -f_1 |x_1|^3 / x_1`. The paper
    prints :math:`M^3` in the Q13 term, a misprint: the two terms must have the
    same dimensions, and only :math:`M^2` reproduces Tables 2 and 4.
    """
    m1, m2, m3 = masses
    total = m1 + m2 + m3
    k = coulomb_constant * (m2 + (1 + chi) * m3) ** 2 / (m1 * total**2)
    return np.array([-k, -k / (1 + chi) ** 2, 0.0])


def system_matrix(masses, chi, coulomb_constant=COULOMB_CONSTANT, shielding=(1.0, 1.0, 1.0)):
    r"""The 2x3 matrix :math:`[X_*]` of Eq. (22), rows Eq. (18) and Eq. (21).

    ``shielding`` holds the Debye factors :math:`g_{ij}` (`lincoulomb.coulomb.debye_factor`) of
    the three pairs at fixed separations; they scale the columns, so the physical
    products solve :math:`[X_*]\,\mathrm{diag}(g)\,Q = b`. It is (1, 1, 1) for
    the paper's unshielded model.
    """
    g = np.asarray(shielding, dtype=float)
    return np.vstack([shape_condition_row(masses, chi), mu1_row(masses, chi, coulomb_constant)]) * g


def nominal_products(matrix, mu1):
    r"""Pseudo-inverse (minimum-norm) solution :math:`\hat Q = [X_*]^+ b`, :math:`b = (0, \mu_1)` (Eq. 23) [C^2].

    The rows of :math:`[X_*]` differ in scale by some nine orders of magnitude
    (:math:`k_c` is in the mu1 row only), which would cost about that many digits
    in the shape condition (its residual, 1e-7 relative, makes the simulated shape
    drift away within a period). Each row is therefore normalized first: for a
    consistent full-rank system the minimum-norm solution does not change,
    :math:`(DX)^+ D b = X^T (X X^T)^{-1} b = X^+ b`, but it is computed with a
    condition number of order one.
    """
    matrix = np.asarray(matrix, dtype=float)
    norms = np.linalg.norm(matrix, axis=1)
    return np.linalg.pinv(matrix / norms[:, None]) @ (np.array([0.0, mu1]) / norms)


def null_vector(chi, shielding=(1.0, 1.0, 1.0)):
    r"""Null space of :math:`[X_*]`: :math:`(1/\chi^2, -(1+\chi)^2/\chi^2, 1)` (Eq. 24).

    It does not depend on the masses: along it the Coulomb force on every craft
    vanishes (craft 1 by the mu1 row, then craft 3 by the shape row, craft 2 by
    momentum). With shielding factors the entries are divided by :math:`g_{ij}`.
    """
    n = np.array([1.0 / chi**2, -((1.0 + chi) ** 2) / chi**2, 1.0])
    return n / np.asarray(shielding, dtype=float)


def products_on_line(nominal, null, gamma):
    r"""Charge products :math:`Q = \hat Q + \gamma N` (Eq. 25); ``gamma`` may be an array (then 3 x len)."""
    gamma = np.asarray(gamma, dtype=float)
    out = np.asarray(nominal, dtype=float)[:, None] + np.asarray(null, dtype=float)[:, None] * gamma.reshape(1, -1)
    return out[:, 0] if gamma.ndim == 0 else out


def reality_product(products):
    r""":math:`Q_{12} Q_{13} Q_{23}`; real charges need it positive (Eq. 26)."""
    q = np.asarray(products, dtype=float)
    return q[0] * q[1] * q[2]


def charge_magnitudes(products):
    r"""Charge magnitudes :math:`(|q_1|, |q_2|, |q_3|)` from the products (Eq. 27) [C].

    .. math:: |q_1| = \sqrt{Q_{12}Q_{13}/Q_{23}},\ |q_2| = \sqrt{Q_{12}Q_{23}/Q_{13}},\
              |q_3| = \sqrt{Q_{13}Q_{23}/Q_{12}}

    Meaningful where `reality_product` is positive (the radicands are then
    positive); works column-wise on a 3 x n array.
    """
    q12, q13, q23 = np.asarray(products, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.sqrt(np.abs(np.array([q12 * q13 / q23, q12 * q23 / q13, q13 * q23 / q12])))


def charges_from_products(products):
    r"""Signed charges (q1, q2, q3) [C] with :math:`q_1 > 0` (Eqs. 11a-11c).

    .. math:: q_1 = \sqrt{Q_{12}Q_{13}/Q_{23}},\quad q_2 = Q_{12}/q_1,\quad q_3 = Q_{13}/q_1

    Raises
    ------
    ParameterError
        If :math:`Q_{12} Q_{13} Q_{23} \le 0` (the charges would be imaginary or zero).
    """
    q12, q13, q23 = (float(v) for v in products)
    if not q12 * q13 * q23 > 0:
        raise ParameterError("products", f"Q12 Q13 Q23 = {q12 * q13 * q23:.6g} C^6 is not positive: no real charges")
    q1 = math.sqrt(q12 * q13 / q23)
    return np.array([q1, q12 / q1, q13 / q1])


def coulomb_accelerations(masses, positions, products, coulomb_constant=COULOMB_CONSTANT, debye_length=None):
    r"""Accelerations of the three craft under their mutual Coulomb forces (Eq. 4) [m/s^2].

    .. math:: \ddot{\mathbf r}_i = \sum_{j \ne i} \frac{k_c Q_{ij}}{m_i r_{ij}^2}
              \left(1 + \frac{r_{ij}}{\lambda_d}\right) e^{-r_{ij}/\lambda_d} \hat{\mathbf n}_{ji}

    with :math:`\hat{\mathbf n}_{ji}` the unit vector from craft j to craft i.
    ``positions`` is 3 x d (d = 1, 2 or 3).
    """
    r = np.asarray(positions, dtype=float)
    r = r.reshape(3, -1)
    acc = np.zeros_like(r)
    for (i, j), q in zip(PAIRS, products):
        d = r[i] - r[j]
        dist = np.linalg.norm(d)
        f = coulomb_constant * q * debye_factor(dist, debye_length) * d / dist**3
        acc[i] += f / masses[i]
        acc[j] -= f / masses[j]
    return acc


def effective_mu(masses, positions, products, coulomb_constant=COULOMB_CONSTANT, debye_length=None):
    r"""Effective gravitational parameters :math:`\mu_i` of Eq. (19) from the forces [m^3/s^2].

    :math:`\mu_i = -f_i |x_i|^3 / x_i` for collinear signed positions ``x_i`` on the
    line and Coulomb accelerations ``f_i`` along it. An invariant shape has
    :math:`\mu_i / |x_i|^3` equal for all craft (the common mean motion squared).
    Entries are NaN for a craft at the centre of mass.
    """
    x = np.asarray(positions, dtype=float)
    f = coulomb_accelerations(masses, x, products, coulomb_constant, debye_length)[:, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(x != 0.0, -f * np.abs(x) ** 3 / x, np.nan)


def mean_motion(period):
    r"""Mean motion :math:`n = 2\pi / P` [rad/s] (Eq. 30).

    >>> round(mean_motion(4 * 3600) * 7200 / math.pi, 12)
    1.0
    """
    return 2.0 * math.pi / period


def semi_major_axis(periapsis, apoapsis):
    r"""Semi-major axis :math:`a = (r_p + r_a)/2` (Eq. 31)."""
    return 0.5 * (periapsis + apoapsis)


def vis_viva_speed(mu, radius, semi_major):
    r"""Orbital speed :math:`v = \sqrt{2\mu/r - \mu/a}` (vis-viva, Eq. 32) [m/s]."""
    return math.sqrt(mu * (2.0 / radius - 1.0 / semi_major))
