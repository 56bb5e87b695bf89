r"""Validated description of a three-craft invariant shape and of its verification.

`InvariantShape` is the mission designer's input: three masses, the separations
(r12, r23) at apoapsis, optionally those at periapsis (an elliptic shape; the
same ratio chi), the period and the plasma. The charges that hold it are
designed in `lincoulomb.invariant.charges`.

Orbit geometry (Sec. IV): every craft flies a Kepler ellipse about the centre of
mass with the same mean motion :math:`n = 2\pi/P` (Eq. 30) and the same
eccentricity :math:`e = (r_a - r_p)/(r_a + r_p)`; craft i has semi-major axis
:math:`a_i = (r_{p,i} + r_{a,i})/2` (Eq. 31) and effective gravitational parameter
:math:`\mu_i = n^2 a_i^3` (Eq. 20).

Debye shielding: with fixed separations (circular shape) the shielding factors
are constants and are compensated exactly (the products are divided by them).
An elliptic shape cannot be invariant under a shielded force (the force is no
longer an inverse square, so the shape condition would change with the scale);
its charges are designed for an infinite Debye length, as in the paper, and
the verification shows what shielding does to them.
"""

from dataclasses import dataclass

import numpy as np

from ..core.constants import COULOMB_CONSTANT
from ..core.coulomb import debye_factor
from ..core.errors import ParameterError
from ..core.validate import check_positive, positive_tuple
from .shape import craft_positions, mean_motion, semi_major_axis, shape_ratio, vis_viva_speed

__all__ = ["InvariantShape", "VerificationSettings", "InvariantDesign", "ControlSettings", "HoldSettings", "HoldLimits",
           "CHI_RTOL"]

#: Relative tolerance on the equality of the apoapsis and periapsis shape ratios.
CHI_RTOL = 1e-9



@dataclass(frozen=True)
class InvariantShape:
    """A desired spinning collinear shape of three craft in deep space (immutable, SI units).

    Parameters
    ----------
    masses : (m1, m2, m3)
        Craft masses [kg]; craft 2 flies between craft 1 and craft 3.
    separations : (r12, r23)
        Separations [m]: the fixed ones of a circular shape, the apoapsis ones of an elliptic shape.
    period : float
        Period of the spin (and of every craft's orbit) [s].
    periapsis_separations : (r12, r23), optional
        Separations at periapsis [m] for an elliptic shape: not larger than
        ``separations`` and with the same ratio chi. None (or equal values) is circular.
    debye_length : float, optional
        Plasma Debye length [m]; None for no shielding (the paper's assumption).
    coulomb_constant : float, optional
        k_c [N m^2/C^2], 8.99e9 by default (the paper's value).

    Raises
    ------
    ParameterError
        Naming the field: not three masses, a non-positive value, periapsis
        separations larger than the apoapsis ones or with another chi.

    Examples
    --------
    >>> s = InvariantShape((100, 75, 50), (50, 25), 4 * 3600)
    >>> s.chi, s.semi_major_axes.round(3).tolist()
    (0.5, [33.333, 16.667, 41.667])
    """

    masses: tuple
    separations: tuple
    period: float
    periapsis_separations: tuple | None = None
    debye_length: float | None = None
    coulomb_constant: float = COULOMB_CONSTANT

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "masses", positive_tuple("masses", self.masses, 3))
        set_(self, "separations", positive_tuple("separations", self.separations, 2))
        set_(self, "period", check_positive("period", self.period))
        set_(self, "coulomb_constant", check_positive("coulomb_constant", self.coulomb_constant))
        if self.debye_length is not None:
            set_(self, "debye_length", check_positive("debye_length", self.debye_length))
        if self.periapsis_separations is not None:
            peri = positive_tuple("periapsis_separations", self.periapsis_separations, 2)
            apo = self.separations
            for name, p, a in zip(("r12", "r23"), peri, apo):
                if p > a:
                    raise ParameterError("periapsis_separations",
                                         f"{name} at periapsis ({p:g} m) exceeds the apoapsis value ({a:g} m)")
            chi_p, chi_a = shape_ratio(*peri), shape_ratio(*apo)
            if abs(chi_p - chi_a) > CHI_RTOL * chi_a:
                raise ParameterError("periapsis_separations",
                                     f"shape ratio r23/r12 = {chi_p:.10g} differs from the apoapsis ratio "
                                     f"{chi_a:.10g}: chi is invariant")
            set_(self, "periapsis_separations", peri)

    # --- geometry -------------------------------------------------------------------------
    @property
    def chi(self):
        """Shape ratio r23/r12 (Eq. 8)."""
        return shape_ratio(*self.separations)

    @property
    def elliptic(self):
        """True when the periapsis separations differ from the apoapsis ones."""
        return self.periapsis_separations is not None and self.periapsis_separations[0] < self.separations[0]

    @property
    def periapsis(self):
        """(r12, r23) at periapsis [m] (the separations themselves for a circular shape)."""
        return self.periapsis_separations if self.elliptic else self.separations

    @property
    def eccentricity(self):
        """Common eccentricity of the craft orbits, (r_a - r_p)/(r_a + r_p)."""
        ra, rp = self.separations[0], self.periapsis[0]
        return (ra - rp) / (ra + rp)

    @property
    def mean_motion(self):
        """n = 2 pi / P [rad/s] (Eq. 30)."""
        return mean_motion(self.period)

    @property
    def apoapsis_positions(self):
        """Signed positions of the craft on the line at apoapsis, centre of mass at 0 [m]."""
        return craft_positions(self.masses, self.separations[0], self.chi)

    @property
    def periapsis_positions(self):
        """Signed positions at periapsis [m] (the initial positions of the verification)."""
        return craft_positions(self.masses, self.periapsis[0], self.chi)

    @property
    def semi_major_axes(self):
        """a_i = (r_p,i + r_a,i)/2 (Eq. 31) [m], Tables 1 and 3."""
        return semi_major_axis(np.abs(self.periapsis_positions), np.abs(self.apoapsis_positions))

    @property
    def mu(self):
        """Effective gravitational parameters mu_i = n^2 a_i^3 (Eq. 20) [m^3/s^2]."""
        return self.mean_motion**2 * self.semi_major_axes**3

    @property
    def periapsis_speeds(self):
        """Speeds at periapsis from vis-viva, v_i = sqrt(2 mu_i / r_p,i - mu_i / a_i) (Eq. 32) [m/s]."""
        rp = np.abs(self.periapsis_positions)
        return np.array([vis_viva_speed(mu, r, a) if r > 0 else 0.0
                         for mu, r, a in zip(self.mu, rp, self.semi_major_axes)])

    @property
    def pair_distances(self):
        """Design distances (r12, r13, r23) at apoapsis [m]."""
        r12, r23 = self.separations
        return np.array([r12, r12 + r23, r23])

    @property
    def shielding_compensated(self):
        """True when a finite Debye length is built into the charges (circular shapes only)."""
        return self.debye_length is not None and not self.elliptic

    @property
    def design_shielding(self):
        """Shielding factors g_ij of (Q12, Q13, Q23) used in the charge design (1 when not compensated)."""
        if not self.shielding_compensated:
            return np.ones(3)
        return debye_factor(self.pair_distances, self.debye_length)


@dataclass(frozen=True)
class VerificationSettings:
    """How the design is simulated and what it must achieve.

    Parameters
    ----------
    periods : float
        Length of the verification window in periods (3 by default).
    samples_per_period : int
        Output samples per period (400 by default).
    max_ratio_error : float
        Largest allowed |r23/r12 - chi| over the window (1e-5).
    max_collinearity_error : float, optional
        Largest distance of craft 2 from the line of craft 1 and 3 [m] (1e-5 r12).
    max_separation_error : float, optional
        Largest departure of r12 or r23 from the design [m] (1e-5 r12).
    """

    periods: float = 3.0
    samples_per_period: int = 400
    max_ratio_error: float = 1e-5
    max_collinearity_error: float | None = None
    max_separation_error: float | None = None

    def __post_init__(self):
        object.__setattr__(self, "periods", check_positive("periods", self.periods))
        if isinstance(self.samples_per_period, bool) or not isinstance(self.samples_per_period, int) \
                or self.samples_per_period < 8:
            raise ParameterError("samples_per_period", f"must be an integer >= 8, got {self.samples_per_period!r}")
        object.__setattr__(self, "max_ratio_error", check_positive("max_ratio_error", self.max_ratio_error))
        for name in ("max_collinearity_error", "max_separation_error"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, check_positive(name, getattr(self, name)))

    def limits(self, shape):
        """(ratio, collinearity [m], separation [m]) limits for ``shape``, defaults filled in."""
        default = 1e-5 * shape.separations[0]
        return (self.max_ratio_error,
                default if self.max_collinearity_error is None else self.max_collinearity_error,
                default if self.max_separation_error is None else self.max_separation_error)


@dataclass(frozen=True)
class ControlSettings:
    """The charge feedback that holds the shape (`lincoulomb.invariant.hold`), from a design's ``[control]``.

    Parameters
    ----------
    law : str
        ``"lqr"``: discrete LQR on the exact sampled in-plane shape model (the only law).
    max_separation_error : float, optional
        Bryson's rule: allowed error of r12, r23 and of craft 2's distance from the line [m]; 1e-3 of the
        apoapsis r12 by default (`allowed_error`; 5 cm for the paper's shapes).
    charge_margin : float
        Bryson's rule: allowed charge change over the largest design charge (0.1); also sets the
        charge bound (1 + margin) max|q| when the design gives none.
    q_weights, r_weights : tuple, optional
        LQR weights instead of Bryson's: 6 diagonal entries on (r12, r23, beta, rates) in units of r12,
        rad and 1/n, and 3 on the products in units of the largest design product.
    steps : int
        Control steps per period (100): the control period is P / steps.
    method : {"frozen", "periodic"}
        Elliptic shapes: one DARE per phase (default) or the exact periodic LQR.
    momentum_feedforward : bool
        Scale the products by the measured angular momentum (True).
    bending_damper : float
        Fraction of the charge margin spent damping the out-of-plane bending (0: off), below 1.
    """

    law: str = "lqr"
    max_separation_error: float | None = None
    charge_margin: float = 0.1
    q_weights: tuple | None = None
    r_weights: tuple | None = None
    steps: int = 100
    method: str = "frozen"
    momentum_feedforward: bool = True
    bending_damper: float = 0.0

    def __post_init__(self):
        set_ = object.__setattr__
        if self.law != "lqr":
            raise ParameterError("law", f"must be 'lqr', got {self.law!r}")
        if self.method not in ("frozen", "periodic"):
            raise ParameterError("method", f"must be 'frozen' or 'periodic', got {self.method!r}")
        if self.max_separation_error is not None:
            set_(self, "max_separation_error", check_positive("max_separation_error", self.max_separation_error))
        set_(self, "charge_margin", check_positive("charge_margin", self.charge_margin))
        if (self.q_weights is None) != (self.r_weights is None):
            raise ParameterError("q_weights" if self.q_weights is None else "r_weights",
                                 "give both LQR weight lists, or neither (Bryson's rule)")
        if self.q_weights is not None:
            q = tuple(float(v) for v in self.q_weights)
            r = tuple(float(v) for v in self.r_weights)
            if len(q) != 6 or min(q) < 0 or max(q[:3]) <= 0:
                raise ParameterError("q_weights", "must be 6 non-negative values with a positive weight on r12, r23 "
                                                  "or beta")
            if len(r) != 3 or min(r) <= 0:
                raise ParameterError("r_weights", "must be 3 positive values")
            set_(self, "q_weights", q)
            set_(self, "r_weights", r)
        if isinstance(self.steps, bool) or not isinstance(self.steps, int) or self.steps < 8:
            raise ParameterError("steps", f"must be an integer >= 8, got {self.steps!r}")
        if not 0.0 <= float(self.bending_damper) < 1.0:
            raise ParameterError("bending_damper", f"must be in [0, 1), got {self.bending_damper!r}")

    def allowed_error(self, shape):
        """The allowed separation error [m]: ``max_separation_error`` or 1e-3 of the apoapsis r12."""
        return 1e-3 * shape.separations[0] if self.max_separation_error is None else self.max_separation_error

    def weights(self):
        """(Q, R) diagonal matrices, or None for Bryson's rule."""
        if self.q_weights is None:
            return None
        return np.diag(self.q_weights), np.diag(self.r_weights)


@dataclass(frozen=True)
class HoldSettings:
    """The nonlinear proof of a held shape: the perturbed initial states, the run length, the capture search.

    Parameters
    ----------
    periods : float
        Length of every closed-loop run [periods] (20); errors are measured over its last 2 periods.
    separation_errors : (dr12, dr23)
        Initial separation errors of the in-plane case [m] (5 cm, -3 cm).
    bend : float
        Initial in-plane bend of the in-plane case [rad] (1 mrad).
    out_of_plane_bend : float
        Initial out-of-plane bend of the out-of-plane case [rad] (1 mrad; 0 skips the case).
    angular_momentum_error : float
        Relative angular-momentum mismatch of the momentum case (1e-3; 0 skips the case).
    capture : bool
        Search the largest multiple of the in-plane case that the loop still captures (True).
    capture_periods : float
        Length of each capture run [periods] (5); held means errors within 1e-3 r12 over the last period.
    """

    periods: float = 20.0
    separation_errors: tuple = (0.05, -0.03)
    bend: float = 1e-3
    out_of_plane_bend: float = 1e-3
    angular_momentum_error: float = 1e-3
    capture: bool = True
    capture_periods: float = 5.0

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "periods", check_positive("periods", self.periods))
        set_(self, "capture_periods", check_positive("capture_periods", self.capture_periods))
        values = tuple(float(v) for v in self.separation_errors)
        if len(values) != 2:
            raise ParameterError("separation_errors", "must have 2 values (dr12, dr23)")
        set_(self, "separation_errors", values)
        if not any(values) and self.bend == 0.0:
            raise ParameterError("separation_errors", "the in-plane case needs a separation error or a bend")

    def cases(self):
        """The perturbed initial states of the proof: name -> keyword arguments of `perturbed_state`."""
        dr12, dr23 = self.separation_errors
        out = {"in-plane": {"dr12": dr12, "dr23": dr23, "bend_in": self.bend}}
        if self.out_of_plane_bend:
            out["out-of-plane"] = {"bend_out": self.out_of_plane_bend}
        if self.angular_momentum_error:
            out["angular momentum"] = {"dh": self.angular_momentum_error}
        if len(out) > 1:
            out["combined"] = {k: v for case in out.values() for k, v in case.items()}
        return out


@dataclass(frozen=True)
class HoldLimits:
    """What the held shape must achieve over the last 2 periods of every case of the nonlinear proof.

    Parameters
    ----------
    max_ratio_error : float, optional
        Largest |r23/r12 - chi| (default: the control's allowed separation error / r12).
    max_separation_error : float, optional
        Largest error of r12 or r23 [m] (default: the control's allowed separation error).
    max_collinearity_error : float, optional
        Largest distance of craft 2 from the line 1-3 [m] (default: the allowed separation error).
    max_saturated_fraction : float, optional
        Largest fraction of control steps whose allocation saturates (no limit by default).
    min_capture : float, optional
        Smallest acceptable capture limit, as the largest initial position error [m] (no limit by default).
    max_floquet_multiplier : float, optional
        Largest |Floquet multiplier| of the sampled closed loop per period (default: below 1, stable).
    """

    max_ratio_error: float | None = None
    max_separation_error: float | None = None
    max_collinearity_error: float | None = None
    max_saturated_fraction: float | None = None
    min_capture: float | None = None
    max_floquet_multiplier: float | None = None

    def __post_init__(self):
        for name in ("max_ratio_error", "max_separation_error", "max_collinearity_error", "min_capture"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, check_positive(name, getattr(self, name)))
        if self.max_saturated_fraction is not None and not 0.0 <= self.max_saturated_fraction <= 1.0:
            raise ParameterError("max_saturated_fraction", f"must be in [0, 1], got {self.max_saturated_fraction!r}")
        if self.max_floquet_multiplier is not None and not 0.0 < self.max_floquet_multiplier <= 1.0:
            raise ParameterError("max_floquet_multiplier", f"must be in (0, 1], got {self.max_floquet_multiplier!r}")

    def resolved(self, shape, control):
        """(ratio, separation [m], collinearity [m]) limits with the defaults filled in."""
        allowed = control.allowed_error(shape)
        return (allowed / shape.separations[0] if self.max_ratio_error is None else self.max_ratio_error,
                allowed if self.max_separation_error is None else self.max_separation_error,
                allowed if self.max_collinearity_error is None else self.max_collinearity_error)


@dataclass(frozen=True)
class InvariantDesign:
    """A complete invariant-shape design file: the shape, an optional charge bound, the verification, and
    optionally the feedback that holds the shape (``[control]``) with its nonlinear proof (``[hold]``)."""

    name: str
    shape: InvariantShape
    max_abs_charge: float | None = None
    verification: VerificationSettings = VerificationSettings()
    control: ControlSettings | None = None
    hold: HoldSettings = HoldSettings()
    hold_limits: HoldLimits = HoldLimits()

    def __post_init__(self):
        if self.max_abs_charge is not None:
            object.__setattr__(self, "max_abs_charge", check_positive("max_abs_charge", self.max_abs_charge))

