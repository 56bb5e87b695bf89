"""Parameters of the two-craft Coulomb tether and its static nadir equilibrium.

Natarajan & Schaub, "Linear Dynamics and Stability Analysis of a Two-Craft
Coulomb Tether Formation", JGCD 29(4), 2006, Sec. II.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from typing import Any

import numpy as np

from ..core.allocation import two_craft_charges
from ..core.constants import COULOMB_CONSTANT, MU_EARTH
from ..core.coulomb import DEFAULT_DEBYE_MODEL, check_debye_model
from ..core.errors import ParameterError
from ..core.validate import check_positive

__all__ = [
    "TwoCraftFormation",
    "reference_charge_product",
    "equal_magnitude_charges",
    "orbit_rate_from_radius",
]


def orbit_rate_from_radius(radius: float, mu: float = MU_EARTH) -> float:
    r"""Circular orbit rate :math:`\Omega = \sqrt{\mu / r_c^3}` [rad/s] (Natarajan & Schaub, Eq. 39)."""
    return math.sqrt(mu / radius**3)


def reference_charge_product(m1: float, m2: float, separation: float, orbit_rate: float,
                             coulomb_constant: float = COULOMB_CONSTANT) -> float:
    r"""Charge product of the static nadir formation [C^2].

    Natarajan & Schaub (2006), Eq. (7):

    .. math:: Q_{ref} = q_1 q_2 = -3\Omega^2 \frac{L^3}{k_c} \frac{m_1 m_2}{m_1 + m_2}

    It makes the Coulomb force cancel the linearized (Clohessy-Wiltshire)
    gravity gradient on both craft; it is negative, so the charges have opposite signs.

    Examples
    --------
    Table 1 of the paper (150 kg, 150 kg, 25 m, GEO):

    >>> round(reference_charge_product(150, 150, 25, 7.2915e-5) * 1e12, 5)
    -2.07911
    """
    reduced_mass = m1 * m2 / (m1 + m2)
    return -3.0 * orbit_rate**2 * separation**3 / coulomb_constant * reduced_mass


def equal_magnitude_charges(charge_product: Any) -> tuple[Any, Any]:
    r"""Equal-magnitude charges :math:`q_1 = \sqrt{|Q|},\ q_2 = -q_1` [C] (Eqs. 21-22).

    The sign convention of the paper gives ``q1 > 0``; for a repulsive product
    (Q > 0) both charges take the sign of ``q1``. Works on scalars and arrays.

    >>> q1, q2 = equal_magnitude_charges(-2.07911e-12)
    >>> round(q1 * 1e6, 4), round(q2 * 1e6, 4)
    (1.4419, -1.4419)
    """
    q1, q2 = two_craft_charges(charge_product)
    if np.ndim(q1) == 0:
        return float(q1), float(q2)
    return q1, q2


@dataclass(frozen=True)
class TwoCraftFormation:
    """Two point masses flying a Coulomb tether along the orbit nadir (immutable).

    Parameters
    ----------
    m1, m2 : float
        Craft masses [kg]; they may differ.
    separation : float
        Reference separation L_ref [m].
    orbit_rate : float
        Orbit rate Omega of the (circular) centre-of-mass orbit [rad/s]. Use
        `from_orbit_radius` to give the orbit radius instead.
    coulomb_constant : float, optional
        k_c [N m^2 / C^2], 8.99e9 by default.
    mu : float, optional
        Gravitational parameter of the central body [m^3/s^2], Earth's by default.
        It only matters for the orbit radius and the nonlinear (inertial) model.
    debye_length : float, optional
        Plasma Debye length lambda_d [m]; None (the default) for no shielding. It
        enters the nonlinear model and the equilibrium charges
        (`lincoulomb.core.coulomb.debye_factor`); the linear models and Eq. (7) are the
        paper's, unshielded.
    debye_model : str, optional
        How the plasma shields the force, wherever a Debye length applies (this one, the robustness
        studies' and the Monte Carlo's): ``"potential-gradient"`` (default), the force of a shielded
        charge, (1 + L/lambda) e^(-L/lambda); or ``"paper"``, Natarajan & Schaub's Eq. (2), e^(-L/lambda)
        (`lincoulomb.core.coulomb.DEBYE_MODELS`).

    Raises
    ------
    ParameterError
        If any value is not positive and finite.

    Examples
    --------
    >>> f = TwoCraftFormation(150, 150, 25, 7.2915e-5)
    >>> round(f.reference_charge_product * 1e12, 5)
    -2.07911
    """

    m1: float
    m2: float
    separation: float
    orbit_rate: float
    coulomb_constant: float = COULOMB_CONSTANT
    mu: float = MU_EARTH
    debye_length: float | None = None
    debye_model: str = DEFAULT_DEBYE_MODEL

    def __post_init__(self):
        for field in ("m1", "m2", "separation", "orbit_rate", "coulomb_constant", "mu"):
            object.__setattr__(self, field, check_positive(field, getattr(self, field)))
        if self.debye_length is not None:
            object.__setattr__(self, "debye_length", check_positive("debye_length", self.debye_length))
        check_debye_model(self.debye_model)
        try:
            derived = (self.reference_charge_product, self.orbit_radius, self.coulomb_constant / self.separation**2)
        except (OverflowError, ZeroDivisionError):
            derived = (math.nan,)
        if not all(math.isfinite(v) and v != 0.0 for v in derived):
            raise ParameterError("separation", "with this orbit rate and these masses the reference charge "
                                               "product or orbit radius is not a finite number")

    @classmethod
    def from_orbit_radius(cls, m1: float, m2: float, separation: float, orbit_radius: float,
                          coulomb_constant: float = COULOMB_CONSTANT, mu: float = MU_EARTH,
                          debye_length: float | None = None,
                          debye_model: str = DEFAULT_DEBYE_MODEL) -> TwoCraftFormation:
        """Build the formation from the orbit radius r_c [m] instead of the rate."""
        radius = check_positive("orbit_radius", orbit_radius)
        return cls(m1, m2, separation, orbit_rate_from_radius(radius, check_positive("mu", mu)),
                   coulomb_constant, mu, debye_length, debye_model)

    @property
    def total_mass(self):
        """m1 + m2 [kg]."""
        return self.m1 + self.m2

    @property
    def reduced_mass(self):
        """m1 m2 / (m1 + m2) [kg]."""
        return self.m1 * self.m2 / (self.m1 + self.m2)

    @property
    def orbit_radius(self):
        r"""Radius of the circular centre-of-mass orbit, :math:`(\mu/\Omega^2)^{1/3}` [m]."""
        return (self.mu / self.orbit_rate**2) ** (1.0 / 3.0)

    @property
    def orbit_period(self):
        """Orbit period 2 pi / Omega [s]."""
        return 2.0 * math.pi / self.orbit_rate

    @property
    def reference_charge_product(self):
        """Q_ref of Eq. (7) [C^2]."""
        return reference_charge_product(self.m1, self.m2, self.separation, self.orbit_rate,
                                        self.coulomb_constant)

    @property
    def reference_charges(self):
        """Equal-magnitude reference charges (q1, q2) of Eqs. (21)-(22) with dQ = 0 [C]."""
        return equal_magnitude_charges(self.reference_charge_product)

    @property
    def nadir_positions(self):
        """Distances of craft 1 (outward) and craft 2 (inward) from the centre of mass, Eqs. (5c)-(5d) [m]."""
        return (self.m2 / self.total_mass * self.separation,
                -self.m1 / self.total_mass * self.separation)
