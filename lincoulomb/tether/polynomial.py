"""The PD closed loop's characteristic polynomial in the gain symbols (Natarajan & Schaub 2006, Eq. 44).

Derived in CasADi from the canonical model and the law, not typed in; its
Routh array in (C1, C2) reduces to Eq. (45), C~1 > 9 and C~2 > 0.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import casadi as ca
import numpy as np

from ..lti.routh import routh_array
from ..lti.symbolic import characteristic_polynomial
from .linear import IN_PLANE, canonical_matrices

__all__ = ["pd_gain_symbols", "pd_characteristic_polynomial", "pd_routh_array", "pd_routh_stable"]

_GAINS = (ca.SX.sym("C1"), ca.SX.sym("C2"))


def pd_gain_symbols():
    """CasADi symbols (C1, C2) for the nondimensional PD gains C~1, C~2 (always the same two)."""
    return _GAINS


def pd_characteristic_polynomial(c1: Any = None, c2: Any = None) -> list[Any]:
    """Characteristic polynomial of the coupled psi-dL closed loop under the PD law.

    Built from the canonical model (`lincoulomb.tether.linear.canonical_model`) and the
    law 3u = -C~1 x - C~2 x', so it is derived, not typed in. Natarajan & Schaub
    (2006), Eq. (44):

        lambda^4 + C~2 lambda^3 + (C~1 - 2) lambda^2 + 3 C~2 lambda + 3 (C~1 - 9)

    Parameters
    ----------
    c1, c2 : casadi.SX or float, optional
        The gains; CasADi symbols C1, C2 by default.

    Returns
    -------
    list of casadi.SX
        Five coefficients, highest power first.
    """
    if c1 is None or c2 is None:
        s1, s2 = pd_gain_symbols()
        c1 = s1 if c1 is None else c1
        c2 = s2 if c2 is None else c2
    a_np, b_np = canonical_matrices()
    a = ca.SX(a_np[IN_PLANE, IN_PLANE])
    b = ca.SX(b_np[IN_PLANE, :])
    k = ca.horzcat(0, 0, c1 / 3, c2 / 3)
    return list(characteristic_polynomial(a - ca.mtimes(b, k)))


@lru_cache(maxsize=1)
def pd_routh_array():
    """The symbolic Routh array of Eq. (44) in (C1, C2), built once: it is the same for every PD design."""
    return routh_array(pd_characteristic_polynomial(), symbols=list(pd_gain_symbols()))


def pd_routh_stable(c1, c2):
    """The Routh-Hurwitz verdict of the PD law over arrays of gains, from the CasADi conditions.

    Evaluates `pd_routh_array`'s ``stable_function`` at every point at once (CasADi
    ``map``): True where every first-column condition is positive, which is
    C~1 > 9 and C~2 > 0 (Eq. 45). Points on a boundary (a vanishing entry) are
    False: not asymptotically stable.

    >>> pd_routh_stable([12.0, 8.0, 12.0], [3.9, 3.9, -0.1]).tolist()
    [True, False, False]
    """
    c1, c2 = np.broadcast_arrays(np.asarray(c1, dtype=float), np.asarray(c2, dtype=float))
    if c1.size == 0:
        return np.zeros(c1.shape, dtype=bool)
    batch = pd_routh_array().stable_function().map(c1.size)
    return np.asarray(batch(c1.reshape(1, -1), c2.reshape(1, -1))).reshape(c1.shape) > 0.5
