r"""Validated description of a three-craft Coulomb tether at GEO and of its feedback.

Three craft on the orbit radial, at rest in the Hill frame of a circular orbit
(Natarajan & Schaub's two-craft tether with a craft added): craft 1 lowest,
craft 2 in the middle, craft 3 highest, separations :math:`r_{12}` and
:math:`r_{23} = \chi r_{12}`, the centre of mass on the chief's circular orbit.
"""

import math
from dataclasses import dataclass

from ..core.constants import COULOMB_CONSTANT, MU_EARTH
from ..core.errors import ParameterError
from ..core.validate import check_positive, positive_tuple

__all__ = ["TrioTether", "TrioControl", "TrioHold", "TrioLimits", "TrioDesign", "GEO_RATE"]

#: Orbit rate of the geostationary orbit [rad/s] (Natarajan & Schaub 2006, Table 1).
GEO_RATE = 7.2915e-5



@dataclass(frozen=True)
class TrioTether:
    """Three craft on the orbit radial at rest in the Hill frame (immutable, SI units).

    Parameters
    ----------
    masses : (m1, m2, m3)
        Craft masses [kg], craft 1 lowest (towards the Earth), craft 3 highest.
    separations : (r12, r23)
        Separations along the radial [m].
    orbit_rate : float
        Rate Omega of the chief's circular orbit [rad/s] (GEO by default).
    coulomb_constant : float
        k_c [N m^2/C^2].
    mu : float
        Gravitational parameter of the Earth [m^3/s^2].

    Examples
    --------
    >>> t = TrioTether((150, 150, 150), (25, 25))
    >>> t.chi, t.positions.round(3).tolist()
    (1.0, [-25.0, 0.0, 25.0])
    """

    masses: tuple
    separations: tuple
    orbit_rate: float = GEO_RATE
    coulomb_constant: float = COULOMB_CONSTANT
    mu: float = MU_EARTH

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "masses", positive_tuple("masses", self.masses, 3))
        set_(self, "separations", positive_tuple("separations", self.separations, 2))
        for name in ("orbit_rate", "coulomb_constant", "mu"):
            set_(self, name, check_positive(name, getattr(self, name)))
        if sum(self.separations) > 0.01 * self.orbit_radius:
            raise ParameterError("separations", f"r12 + r23 = {sum(self.separations):g} m exceeds 1 % of the orbit "
                                                f"radius ({self.orbit_radius:.4g} m): not a local formation")

    @property
    def chi(self):
        """r23 / r12."""
        return self.separations[1] / self.separations[0]

    @property
    def positions(self):
        """Signed radial positions x_i of the craft, centre of mass at 0 [m]."""
        from ..invariant.shape import craft_positions

        return craft_positions(self.masses, self.separations[0], self.chi)

    @property
    def orbit_radius(self):
        """Radius of the chief's circular orbit, (mu / Omega^2)^(1/3) [m]."""
        return (self.mu / self.orbit_rate**2) ** (1.0 / 3.0)

    @property
    def orbit_period(self):
        """2 pi / Omega [s]."""
        return 2.0 * math.pi / self.orbit_rate

    @property
    def length(self):
        """Length unit of the models: r12 [m]."""
        return self.separations[0]


@dataclass(frozen=True)
class TrioControl:
    """The charge feedback of the tether (``[control]``): Bryson LQR on the in-plane Hill-frame model.

    Parameters
    ----------
    law : str
        ``"lqr"`` (the only law): python-control ``lqr`` on the in-plane linear model, flown as ``dlqr`` on
        its exact discretization (``c2d``).
    max_separation_error : float
        Bryson: allowed radial error of r12 and r23 [m] (0.5).
    max_along_track_error : float, optional
        Bryson: allowed along-track error of craft 2 and 3 relative to 1 (rotation and in-plane bending of the
        line) [m]; the separation error by default. The slowest closed-loop decay is about
        (separation / along-track) Omega, so a larger allowance slows the pitch mode.
    charge_margin : float
        Bryson: allowed charge change over the largest equilibrium charge (0.3); also the bound
        (1 + margin) max|q| when the design gives none.
    q_weights, r_weights : tuple, optional
        Weights instead of Bryson's: 8 on (s_x, s_y, u_x, u_y and their rates) in units of r12 and 1/Omega,
        3 on the products in units of the largest equilibrium product.
    steps : int
        Control steps per orbit (200).
    """

    law: str = "lqr"
    max_separation_error: float = 0.5
    max_along_track_error: float | None = None
    charge_margin: float = 0.3
    q_weights: tuple | None = None
    r_weights: tuple | None = None
    steps: int = 200

    def __post_init__(self):
        set_ = object.__setattr__
        if self.law != "lqr":
            raise ParameterError("law", f"must be 'lqr', got {self.law!r}")
        set_(self, "max_separation_error", check_positive("max_separation_error", self.max_separation_error))
        if self.max_along_track_error is not None:
            set_(self, "max_along_track_error", check_positive("max_along_track_error", self.max_along_track_error))
        set_(self, "charge_margin", check_positive("charge_margin", self.charge_margin))
        if (self.q_weights is None) != (self.r_weights is None):
            raise ParameterError("q_weights" if self.q_weights is None else "r_weights",
                                 "give both LQR weight lists, or neither (Bryson's rule)")
        if self.q_weights is not None:
            q, r = tuple(float(v) for v in self.q_weights), tuple(float(v) for v in self.r_weights)
            if len(q) != 8 or min(q) < 0 or max(q) <= 0:
                raise ParameterError("q_weights", "must be 8 non-negative values, not all zero")
            if len(r) != 3 or min(r) <= 0:
                raise ParameterError("r_weights", "must be 3 positive values")
            set_(self, "q_weights", q)
            set_(self, "r_weights", r)
        if isinstance(self.steps, bool) or not isinstance(self.steps, int) or self.steps < 8:
            raise ParameterError("steps", f"must be an integer >= 8, got {self.steps!r}")

    @property
    def along_track_error(self):
        """The along-track allowance [m] (the separation error when not given)."""
        return self.max_separation_error if self.max_along_track_error is None else self.max_along_track_error


@dataclass(frozen=True)
class TrioHold:
    """The nonlinear proof (``[hold]``): perturbed initial states, run length, capture search.

    Parameters
    ----------
    orbits : float
        Length of every closed-loop run [orbits] (20); errors are measured over its last 2 orbits.
    separation_errors : (dr12, dr23)
        Initial separation errors of the in-plane case [m] (0.5, -0.3).
    pitch : float
        Initial in-plane rotation psi of the line [rad] (0.1).
    bend : float
        Initial in-plane bend [rad] (0.01).
    tilt : float
        Initial out-of-plane rotation theta of the out-of-plane case [rad] (0.05; 0 skips the case).
    out_of_plane_bend : float
        Initial out-of-plane bend [rad] (0.01; 0 skips the case).
    capture : bool
        Search the largest multiple of the in-plane case still captured (True).
    capture_orbits : float
        Length of each capture run [orbits] (4).
    """

    orbits: float = 20.0
    separation_errors: tuple = (0.5, -0.3)
    pitch: float = 0.1
    bend: float = 0.01
    tilt: float = 0.05
    out_of_plane_bend: float = 0.01
    capture: bool = True
    capture_orbits: float = 4.0

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "orbits", check_positive("orbits", self.orbits))
        set_(self, "capture_orbits", check_positive("capture_orbits", self.capture_orbits))
        values = tuple(float(v) for v in self.separation_errors)
        if len(values) != 2:
            raise ParameterError("separation_errors", "must have 2 values (dr12, dr23)")
        set_(self, "separation_errors", values)
        if not any(values) and not self.pitch and not self.bend:
            raise ParameterError("separation_errors", "the in-plane case needs a separation error, a pitch or a bend")

    def cases(self):
        """The perturbed initial states: name -> keyword arguments of `lincoulomb.trio.nonlinear.initial_state`."""
        dr12, dr23 = self.separation_errors
        out = {"in-plane": {"dr12": dr12, "dr23": dr23, "psi": self.pitch, "bend_in": self.bend}}
        if self.tilt:
            out["out-of-plane tilt"] = {"theta": self.tilt}
        if self.out_of_plane_bend:
            out["out-of-plane bend"] = {"bend_out": self.out_of_plane_bend}
        if len(out) > 1:
            out["combined"] = {k: v for case in out.values() for k, v in case.items()}
        return out


@dataclass(frozen=True)
class TrioLimits:
    """What the held tether must achieve over the last 2 orbits of every case.

    Parameters
    ----------
    max_separation_error : float, optional
        Largest error of r12 or r23 [m] (default: the control's separation allowance).
    max_pitch : float, optional
        Largest in-plane rotation psi [rad] (default: along-track allowance / (r12 + r23)).
    max_bend : float, optional
        Largest in-plane distance of craft 2 from the line 1-3 [m] (default: the along-track allowance).
    max_saturated_fraction, min_capture, max_floquet_multiplier : float, optional
        As for the invariant shapes (no limit, no limit, below 1).
    """

    max_separation_error: float | None = None
    max_pitch: float | None = None
    max_bend: float | None = None
    max_saturated_fraction: float | None = None
    min_capture: float | None = None
    max_floquet_multiplier: float | None = None

    def __post_init__(self):
        for name in ("max_separation_error", "max_pitch", "max_bend", "min_capture"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, check_positive(name, getattr(self, name)))
        if self.max_saturated_fraction is not None and not 0.0 <= self.max_saturated_fraction <= 1.0:
            raise ParameterError("max_saturated_fraction", f"must be in [0, 1], got {self.max_saturated_fraction!r}")
        if self.max_floquet_multiplier is not None and not 0.0 < self.max_floquet_multiplier <= 1.0:
            raise ParameterError("max_floquet_multiplier", f"must be in (0, 1], got {self.max_floquet_multiplier!r}")

    def resolved(self, tether, control):
        """(separation [m], pitch [rad], bend [m]) limits with the defaults filled in."""
        along = control.along_track_error
        return (control.max_separation_error if self.max_separation_error is None else self.max_separation_error,
                along / sum(tether.separations) if self.max_pitch is None else self.max_pitch,
                along if self.max_bend is None else self.max_bend)


@dataclass(frozen=True)
class TrioDesign:
    """A three-craft tether design file: the tether, an optional charge bound, the feedback and its proof."""

    name: str
    tether: TrioTether
    max_abs_charge: float | None = None
    control: TrioControl = TrioControl()
    hold: TrioHold = TrioHold()
    limits: TrioLimits = TrioLimits()

    def __post_init__(self):
        if self.max_abs_charge is not None:
            object.__setattr__(self, "max_abs_charge", check_positive("max_abs_charge", self.max_abs_charge))
