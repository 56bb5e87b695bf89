r"""Validated description of an electrostatic tractor: a servicer hovering by a dead satellite at GEO.

The servicer (craft T, for tug) hovers at the centre-to-centre ``separation`` from the debris (craft D)
along the track of a circular orbit, charged to ``servicer_voltage`` while an electron beam holds the
debris at ``debris_voltage`` of the opposite sign; the attraction tugs the debris.  ``position =
"leading"`` puts the servicer ahead of the debris (the pull is along the velocity: the orbit rises),
``"trailing"`` behind it (the orbit is lowered).  Each craft is one conducting sphere.
"""

import math
from dataclasses import dataclass

from ..core.constants import COULOMB_CONSTANT, MU_EARTH, R_EARTH
from ..core.errors import ParameterError
from ..core.validate import check_positive, finite

__all__ = ["TractorDesign", "TractorLimits", "TractorSimulation", "POSITIONS", "BASILISK_K", "BASILISK_P"]

#: Where the servicer hovers: ahead of the debris (raises its orbit) or behind it (lowers it).
POSITIONS = ("leading", "trailing")
#: The gains of Basilisk's ``etSphericalControl`` unit test: K = 4e-7 s^-2, P = 1.85 sqrt(K) s^-1 on each axis.
BASILISK_K = 4e-7
BASILISK_P = 1.85 * math.sqrt(BASILISK_K)


def _gains(field, values):
    try:
        values = tuple(values)
    except TypeError:
        raise ParameterError(field, f"must be three numbers, got {values!r}") from None
    if len(values) != 3:
        raise ParameterError(field, f"must have 3 values (L, theta, phi), got {len(values)}")
    return tuple(check_positive(field, v) for v in values)


@dataclass(frozen=True)
class TractorLimits:
    """The ``[requirements]`` of a tractor design (None: not required)."""

    max_reorbit_days: float | None = None
    max_servicer_thrust_mN: float | None = None
    max_propellant_kg: float | None = None

    def __post_init__(self):
        for name in ("max_reorbit_days", "max_servicer_thrust_mN", "max_propellant_kg"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, check_positive(name, getattr(self, name)))


@dataclass(frozen=True)
class TractorSimulation:
    """The nonlinear check of a tractor: its length [orbits], the debris's initial offset from the hover [m]
    in the servicer's Hill frame (radial, along-track, normal) and the period of the sampled law [s]."""

    orbits: float = 3.0
    hover_offset: tuple = (1.0, 2.0, 0.5)
    control_period: float = 60.0

    def __post_init__(self):
        object.__setattr__(self, "orbits", check_positive("orbits", self.orbits))
        object.__setattr__(self, "control_period", check_positive("control_period", self.control_period))
        try:
            offset = tuple(finite("hover_offset", v) for v in self.hover_offset)
        except TypeError:
            raise ParameterError("hover_offset", f"must be three numbers, got {self.hover_offset!r}") from None
        if len(offset) != 3:
            raise ParameterError("hover_offset", f"must have 3 values, got {len(offset)}")
        object.__setattr__(self, "hover_offset", offset)


@dataclass(frozen=True)
class TractorDesign:
    """An electrostatic tractor (immutable, SI units; module notes).

    Parameters
    ----------
    name : str
    orbit_radius : float
        Radius of the debris's circular orbit [m].
    servicer_mass, debris_mass : float
        [kg].
    servicer_radius, debris_radius : float
        Radius of each craft's sphere [m].
    separation : float
        Centre-to-centre distance of the hover [m], more than the sum of the radii.
    servicer_voltage, debris_voltage : float
        Craft potentials [V], of opposite signs (an attraction).
    position : {"leading", "trailing"}
    reorbit : float
        Change of the debris's semi-major axis to reach [m] (positive; its sign follows ``position``).
    debye_length : float or None
        Debye length of the plasma [m]; None: vacuum.
    servicer_isp : float or None
        Specific impulse of the servicer's thrusters [s] (for the propellant).
    stiffness_gains, damping_gains : (3,) floats
        Diagonals of Hogan & Schaub's K [1/s^2] and P [1/s] on (L, theta, phi).
    coulomb_constant, mu : float
    limits : TractorLimits
    simulation : TractorSimulation

    >>> d = TractorDesign("t", 42164e3, 500, 1000, 1.5, 2.0, 15.0, 20e3, -20e3)
    >>> d.reference_theta, d.direction
    (0.0, 1.0)
    """

    name: str
    orbit_radius: float
    servicer_mass: float
    debris_mass: float
    servicer_radius: float
    debris_radius: float
    separation: float
    servicer_voltage: float
    debris_voltage: float
    position: str = "leading"
    reorbit: float = 300e3
    debye_length: float | None = None
    servicer_isp: float | None = None
    stiffness_gains: tuple = (BASILISK_K,) * 3
    damping_gains: tuple = (BASILISK_P,) * 3
    coulomb_constant: float = COULOMB_CONSTANT
    mu: float = MU_EARTH
    limits: TractorLimits = TractorLimits()
    simulation: TractorSimulation = TractorSimulation()

    def __post_init__(self):
        set_ = object.__setattr__
        for name in ("orbit_radius", "servicer_mass", "debris_mass", "servicer_radius", "debris_radius", "separation",
                     "reorbit", "coulomb_constant", "mu"):
            set_(self, name, check_positive(name, getattr(self, name)))
        for name in ("debye_length", "servicer_isp"):
            if getattr(self, name) is not None:
                set_(self, name, check_positive(name, getattr(self, name)))
        if self.orbit_radius <= R_EARTH:
            raise ParameterError("orbit_radius", f"must exceed the Earth's radius {R_EARTH:g} m, "
                                                 f"got {self.orbit_radius:g} m")
        if self.separation <= self.servicer_radius + self.debris_radius:
            raise ParameterError("separation", f"must exceed the sum of the radii "
                                               f"{self.servicer_radius + self.debris_radius:g} m (the spheres "
                                               f"would touch), got {self.separation:g} m")
        if self.separation > 1e-3 * self.orbit_radius:
            raise ParameterError("separation", f"must be at most 0.1 % of the orbit radius "
                                               f"({1e-3 * self.orbit_radius:g} m) for the Hill-frame hover, got "
                                               f"{self.separation:g} m")
        for name in ("servicer_voltage", "debris_voltage"):
            set_(self, name, finite(name, getattr(self, name)))
        if self.servicer_voltage == 0.0:
            raise ParameterError("servicer_voltage", "must not be zero: the servicer pulls by its charge")
        if not self.servicer_voltage * self.debris_voltage < 0:
            raise ParameterError("debris_voltage", f"must have the sign opposite to the servicer's "
                                                   f"({self.servicer_voltage:g} V): the {self.position} tractor "
                                                   f"pulls by attraction, got {self.debris_voltage:g} V")
        if self.position not in POSITIONS:
            raise ParameterError("position", f"must be one of {', '.join(repr(p) for p in POSITIONS)}, "
                                             f"got {self.position!r}")
        if self.direction < 0 and self.reorbit >= self.orbit_radius - R_EARTH:
            raise ParameterError("reorbit", f"lowers the orbit below the Earth's surface ({self.reorbit:g} m)")
        set_(self, "stiffness_gains", _gains("stiffness_gains", self.stiffness_gains))
        set_(self, "damping_gains", _gains("damping_gains", self.damping_gains))
        if not isinstance(self.limits, TractorLimits):
            raise ParameterError("limits", "must be a TractorLimits")

    @property
    def direction(self) -> float:
        """+1 when the tractor raises the orbit (leading), -1 when it lowers it (trailing)."""
        return 1.0 if self.position == "leading" else -1.0

    @property
    def reference_theta(self) -> float:
        r"""Hogan & Schaub's in-plane angle of the hover, :math:`\theta = \mathrm{atan2}(x, -y)` of the debris
        seen from the servicer: 0 when the servicer leads (the debris at -y), pi when it trails."""
        return 0.0 if self.position == "leading" else math.pi

    @property
    def orbit_rate(self) -> float:
        """Mean motion n of the circular orbit [rad/s]."""
        return math.sqrt(self.mu / self.orbit_radius**3)

    @property
    def orbit_period(self) -> float:
        return 2.0 * math.pi / self.orbit_rate
