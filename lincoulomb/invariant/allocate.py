r"""Three charges for commanded charge products within :math:`|q_i| \le q_{max}`.

A three-craft law commands the products :math:`Q = (Q_{12}, Q_{13}, Q_{23})`. At
the collinear design the Coulomb forces do not change along Hogan & Schaub's null
vector :math:`N = (1/\chi^2, -(1+\chi)^2/\chi^2, 1)` (Eq. 24: it is the null space of
the input matrix B of the linear model, a test checks it), so every member
:math:`Q + \gamma N` applies the same forces to first order. `ProductAllocator.solve`:

1. shifts the command along N to the member of least largest charge, with the
   closed-form candidates of Eqs. (28)-(29) (`lincoulomb.invariant.linf.least_largest_charge`);
   ``use_null_space=False`` keeps the commanded products as they are;
2. if that member has :math:`Q_{12}Q_{13}Q_{23} > 0` and its charges (Eq. 11,
   :math:`q_1 = \sqrt{Q_{12}Q_{13}/Q_{23}},\ q_2 = Q_{12}/q_1,\ q_3 = Q_{13}/q_1`) respect the
   bound, those are the charges: exact, not saturated;
3. otherwise the OSQP sequential-QP allocator (`lincoulomb.core.allocation.ChargeAllocator`,
   warm-started from the previous step's charges) returns the bounded charges whose products
   are nearest in the least-squares sense, and the step is reported as saturated.

Off the design geometry the null direction does exert a force, bilinear in
:math:`\gamma` and the shape error (second order); the simulations use it as they
would in flight.
"""

from dataclasses import dataclass

import numpy as np

from ..core.allocation import ChargeAllocator
from .linf import least_largest_charge

__all__ = ["Allocation", "ProductAllocator", "closed_form_charges", "products_of"]


def products_of(charges):
    """(q1 q2, q1 q3, q2 q3) of charges (q1, q2, q3)."""
    q = np.asarray(charges, dtype=float)
    return np.array([q[0] * q[1], q[0] * q[2], q[1] * q[2]])


def closed_form_charges(products):
    r"""Charges (q1 > 0) realizing the products exactly (Hogan & Schaub Eq. 11), or None when
    :math:`Q_{12}Q_{13}Q_{23} \le 0` (no real charges).

    >>> closed_form_charges([-2.0, 6.0, -3.0]).tolist()
    [2.0, -1.0, 3.0]
    """
    q12, q13, q23 = (float(v) for v in products)
    if not q12 * q13 * q23 > 0:
        return None
    q1 = np.sqrt(q12 * q13 / q23)
    return np.array([q1, q12 / q1, q13 / q1])


@dataclass(frozen=True)
class Allocation:
    """Charges for one command: ``charges`` [C], realized ``products`` [C^2], ``saturated`` (the bound or the
    signs bite: OSQP was used), ``method`` ("closed form" or "osqp"), the null-space shift ``gamma`` [C^2] and whether every QP of
    the OSQP solve reached its solution (``converged``)."""

    charges: np.ndarray
    products: np.ndarray
    saturated: bool
    method: str
    gamma: float
    converged: bool = True


class ProductAllocator:
    """Closed form where possible, the OSQP allocator (warm-started) when the bound or the signs bite.

    Parameters
    ----------
    null : (3,) array
        Null vector of the solution line (Eq. 24; `ShapePlant.null`).
    q_max : float
        Charge bound [C].
    use_null_space : bool
        Shift the command along N to the member of least largest charge (default True).
    """

    def __init__(self, null, q_max, use_null_space=True):
        self.null = np.asarray(null, dtype=float)
        self.q_max = float(q_max)
        self.use_null_space = use_null_space
        self._osqp = ChargeAllocator(3, self.q_max)
        self._closed: np.ndarray | None = None     # the last closed-form charges, the next OSQP solve's start

    def reset(self):
        """Forget the warm start."""
        self._closed = None
        self._osqp.reset()

    def solve(self, products, extra=None):
        """Allocation for commanded products (Q12, Q13, Q23) [C^2].

        ``extra`` (C^2, optional) is added after the null-space shift has been chosen for
        ``products``: the bending damper's null-space modulation, which the least-largest-charge
        choice would otherwise undo (it is the same line).
        """
        products = np.asarray(products, dtype=float)
        gamma = 0.0
        if self.use_null_space:
            best, largest = least_largest_charge(products, self.null)
            raw = closed_form_charges(products)
            raw_max = np.inf if raw is None else np.max(np.abs(raw))
            if np.isfinite(best) and largest < raw_max:
                gamma = float(best)
        target = products + gamma * self.null
        if extra is not None:
            target = target + np.asarray(extra, dtype=float)
        q = closed_form_charges(target)
        if q is not None and max(abs(q[0]), abs(q[1]), abs(q[2])) <= self.q_max:
            self._closed = q.copy()            # a later saturated step starts from these charges
            return Allocation(q, products_of(q), False, "closed form", gamma)
        if self._closed is not None:
            self._osqp.warm_start(self._closed)
            self._closed = None
        res = self._osqp.solve(target)
        return Allocation(res.charges, res.products, True, "osqp", gamma, res.converged)
