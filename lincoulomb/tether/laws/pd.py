r"""The proportional-derivative separation law of Natarajan & Schaub (2006), Eq. (18).

.. math::

    \delta Q = \frac{m_1 m_2 L_{ref}^2}{(m_1 + m_2) k_c}\left(-C_1\,\delta L - C_2\,\delta\dot L\right)

It cancels the charge coefficient of Eq. (17), so the closed-loop separation
dynamics are Eq. (19). With C1 = C~1 Omega^2 and C2 = C~2 Omega (Eq. 43) and
|Q_ref| from Eq. (7), the law in canonical units reads 3u = -C~1 x - C~2 x'.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ...core.errors import ParameterError
from ...core.validate import finite
from ...core.fmt import UNICODE

if TYPE_CHECKING:
    from ..formation import TwoCraftFormation

__all__ = ["PDLaw", "MAX_GAIN"]

#: Largest magnitude of a nondimensional gain: far beyond any useful design, and it keeps the
#: closed-loop matrices well inside floating point.
MAX_GAIN = 1e6


@dataclass(frozen=True)
class PDLaw:
    """PD charge law on the separation error, in nondimensional gains (immutable).

    Parameters
    ----------
    c1, c2 : float
        Nondimensional gains C~1 = C1/Omega^2 and C~2 = C2/Omega (Eq. 43). Any real
        values are accepted: an unstable design is legal to analyse.
    n, alpha : float, optional
        The scaling factors of Eqs. (46)-(47) the gains were made from, if any
        (see `from_n_alpha`).

    Examples
    --------
    >>> law = PDLaw.from_n_alpha(12, 2.28)
    >>> law.c1, round(law.c2, 6)
    (12.0, 3.949076)
    """

    c1: float
    c2: float
    n: float | None = None
    alpha: float | None = None

    name = "pd"

    def __post_init__(self):
        for field in ("c1", "c2"):
            value = finite(field, getattr(self, field))
            if abs(value) > MAX_GAIN:
                raise ParameterError(field, f"must be finite and at most {MAX_GAIN:g} in magnitude, got {value!r}")
            object.__setattr__(self, field, value)

    @classmethod
    def from_n_alpha(cls, n: float, alpha: float) -> PDLaw:
        r"""Gains C~1 = n, C~2 = alpha sqrt(n - 9) (Eqs. 46-47); requires n > 9."""
        n, alpha = float(n), float(alpha)
        if not math.isfinite(n) or n <= 9.0 or n > MAX_GAIN:
            raise ParameterError("n", f"must be greater than 9 in the (n, alpha) form (Eq. 46) and at most "
                                      f"{MAX_GAIN:g}, got {n!r}")
        if not math.isfinite(alpha) or abs(alpha) * math.sqrt(n - 9.0) > MAX_GAIN:
            raise ParameterError("alpha", f"must be finite, with alpha sqrt(n - 9) at most {MAX_GAIN:g}, got {alpha!r}")
        return cls(n, alpha * math.sqrt(n - 9.0), n, alpha)

    @property
    def gain_nd(self) -> np.ndarray:
        """K over (psi, psi', x, x') with u = -K z: (0, 0, C~1/3, C~2/3)."""
        return np.array([0.0, 0.0, self.c1 / 3.0, self.c2 / 3.0])

    def dimensional_gains(self, formation: TwoCraftFormation) -> tuple[float, float]:
        """(C1 [1/s^2], C2 [1/s]) of Eq. (18)."""
        w = formation.orbit_rate
        return self.c1 * w**2, self.c2 * w

    def charge_product_deviation(self, formation: TwoCraftFormation, dL: Any, dL_dot: Any) -> Any:
        """dQ [C^2] of Eq. (18) for separation error dL [m] and its rate [m/s]."""
        big_c1, big_c2 = self.dimensional_gains(formation)
        scale = formation.reduced_mass * formation.separation**2 / formation.coulomb_constant
        return scale * (-big_c1 * dL - big_c2 * dL_dot)

    def describe(self, symbols: dict[str, str] | None = None) -> str:
        """Short human-readable description (``symbols``: `lincoulomb.core.fmt.UNICODE` by default, or ``ASCII``)."""
        sym = UNICODE if symbols is None else symbols
        gains = f"{sym['C1']} = {self.c1:.6g}, {sym['C2']} = {self.c2:.6g}"
        if self.n is not None:
            alpha = "α" if sym is UNICODE else "alpha"
            return f"PD, n = {self.n:g}, {alpha} = {self.alpha:g} ({gains})"
        return f"PD, {gains}"
