r"""Equilibrium charges of the three-craft tether at rest on the orbit radial.

At rest in the Hill frame the Clohessy-Wiltshire equations (Natarajan & Schaub
2006, Eq. 2a) leave :math:`-3\Omega^2 x_i = a_i`, the Coulomb acceleration of
craft i along the radial:

.. math::
    -3\Omega^2 x_1 = -\frac{k_c}{m_1}\left(\frac{Q_{12}}{r_{12}^2} + \frac{Q_{13}}{r_{13}^2}\right),\qquad
    -3\Omega^2 x_3 = \frac{k_c}{m_3}\left(\frac{Q_{13}}{r_{13}^2} + \frac{Q_{23}}{r_{23}^2}\right)

and craft 2's balance follows from the other two (internal forces sum to zero
and :math:`\sum m_i x_i = 0`): two independent equations for three products, a
one-parameter family :math:`Q = \hat Q + \gamma N` with Hogan & Schaub's null
vector :math:`N = (1/\chi^2, -(1+\chi)^2/\chi^2, 1)` (Eq. 24), along which the
force on every craft vanishes. These are exactly the conditions of a spinning
invariant shape (Hogan & Schaub 2010) with :math:`n^2 = 3\Omega^2`: there craft i
needs :math:`-n^2 x_i`. `equilibrium` checks its own solution against
`lincoulomb.invariant.charges.charge_design` at :math:`n = \sqrt3\,\Omega` and
against the bracketing search for the member of least largest charge.
"""

import math
from dataclasses import dataclass

import numpy as np

from ..core.fmt import brief, vector
from ..invariant.linf import bracketing_minimum, candidate_minimum
from ..invariant.shape import charges_from_products, coulomb_accelerations, null_vector

__all__ = ["Equilibrium", "equilibrium", "force_balance_residual"]


@dataclass(frozen=True)
class Equilibrium:
    """The equilibrium family and its member of least largest charge.

    Attributes
    ----------
    matrix : ndarray (2, 3)
        Rows: the force balances of craft 1 and 3, coefficients of (Q12, Q13, Q23) [1/m^2].
    rhs : ndarray (2,)
        Their right-hand sides [kg m / s^2 / k_c].
    nominal : ndarray (3,)
        Minimum-norm solution (rows normalized) [C^2].
    null : ndarray (3,)
        Eq. (24) null vector.
    gamma : float
        Null-space parameter of least largest charge (Eq. 29 candidates) [C^2].
    products, charges : ndarray (3,)
        The L-infinity-optimal products [C^2] and charges [C] (q1 > 0).
    bracketing_max_abs_charge : float
        Least largest charge by the independent bracketing search [C].
    invariant_products : ndarray (3,)
        Hogan & Schaub's design at n = sqrt(3) Omega [C^2].
    residual : float
        Largest relative residual of all three force balances (`force_balance_residual`).
    """

    matrix: np.ndarray
    rhs: np.ndarray
    nominal: np.ndarray
    null: np.ndarray
    gamma: float
    products: np.ndarray
    charges: np.ndarray
    bracketing_max_abs_charge: float
    invariant_products: np.ndarray
    residual: float

    @property
    def max_abs_charge(self):
        """Largest |q| of the optimal member [C]."""
        return float(np.max(np.abs(self.charges)))

    def __repr__(self) -> str:
        return brief(self, f"charges q1, q2, q3 = [{vector(np.asarray(self.charges) * 1e6)}] μC (least largest "
                           f"{self.max_abs_charge * 1e6:.6g} μC)", f"γ = {self.gamma:.6g} C²",
                     f"force balance residual {self.residual:.1e}")

    def to_dict(self):
        return {"force_balance_matrix_1_m2": self.matrix, "rhs": self.rhs, "nominal_products_C2": self.nominal,
                "null_vector": self.null, "gamma_C2": self.gamma, "charge_products_C2": self.products,
                "charges_uC": self.charges * 1e6, "max_abs_charge_uC": self.max_abs_charge * 1e6,
                "bracketing_max_abs_charge_uC": self.bracketing_max_abs_charge * 1e6,
                "invariant_shape_products_C2": self.invariant_products,
                "invariant_shape_relative_difference": float(np.max(np.abs(self.products - self.invariant_products))
                                                             / np.max(np.abs(self.products))),
                "force_balance_residual": self.residual}


def force_balance_residual(tether, products):
    """Largest |a_i + 3 Omega^2 x_i| / (3 Omega^2 max|x_i|) over the three craft, with the Coulomb accelerations
    of `lincoulomb.invariant.shape.coulomb_accelerations` (independent of the equations solved)."""
    x = tether.positions
    pos = np.zeros((3, 3))
    pos[:, 0] = x
    acc = coulomb_accelerations(np.asarray(tether.masses, float), pos, products, tether.coulomb_constant)[:, 0]
    w2 = 3 * tether.orbit_rate**2
    return float(np.max(np.abs(acc + w2 * x)) / (w2 * np.max(np.abs(x))))


def equilibrium(tether):
    """The `Equilibrium` of a `TrioTether` (module notes)."""
    from ..invariant.charges import charge_design

    m1, _, m3 = tether.masses
    r12, r23 = tether.separations
    r13 = r12 + r23
    x = tether.positions
    w2 = 3 * tether.orbit_rate**2
    kc = tether.coulomb_constant
    matrix = np.array([[1 / r12**2, 1 / r13**2, 0.0], [0.0, 1 / r13**2, 1 / r23**2]])
    rhs = np.array([w2 * x[0] * m1 / kc, -w2 * x[2] * m3 / kc])
    norms = np.linalg.norm(matrix, axis=1)
    nominal = np.linalg.pinv(matrix / norms[:, None]) @ (rhs / norms)
    null = null_vector(tether.chi)
    best = candidate_minimum(nominal, null)
    search = bracketing_minimum(nominal, null)
    products = nominal + best.gamma * null
    invariant = charge_design(tether.masses, tether.chi, abs(x[0]), math.sqrt(3) * tether.orbit_rate, kc)
    return Equilibrium(matrix, rhs, nominal, null, float(best.gamma), products, charges_from_products(products),
                       float(search.max_abs_charge), np.asarray(invariant.products),
                       force_balance_residual(tether, products))
