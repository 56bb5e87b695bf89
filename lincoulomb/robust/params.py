r"""What is uncertain about a tether design, and how a Monte Carlo study draws it.

An `Uncertainty` is the validated ``[uncertainty]`` section of a design file. Every
entry is optional; what is absent keeps its nominal value. The distributions are
stated, not configurable:

=============================================  ==============================================
parameter                                      distribution
=============================================  ==============================================
craft masses m1, m2                            normal, :math:`m_i (1 + \sigma_i \xi_i)`, relative std per craft
actuator gain k (the craft realise k Q + b)    normal, mean 1, std ``actuator_gain_std``
charge bias b [C^2]                            normal, mean 0, std ``charge_bias_std``
measurement noise on L, psi, dL/dt, dpsi/dt    normal, mean 0, one draw per control sample
initial dL, psi, theta and their rates         uniform on [low, high]
Debye length                                   log-uniform on [low, high] (equal weight per decade)
chief-orbit eccentricity                       uniform on [low, high] (the run starts at periapsis)
control period                                 uniform on [low, high]
=============================================  ==============================================

Sample i draws from its own generator, ``numpy.random.default_rng(SeedSequence(seed,
spawn_key=(i,)))``: first one standard variate per parameter slot, in the fixed order
of `SLOTS` (a standard normal for normal slots, a standard uniform for the others,
drawn whether the slot is uncertain or not), then the measurement noise. So a
sample's values depend on (seed, i) only: not on how the samples are split into
chunks or workers, nor on which other entries the file sets.
"""

import math
from dataclasses import dataclass

from ..core.errors import ParameterError
from ..core.validate import finite

__all__ = ["Normal", "Uniform", "LogUniform", "SLOTS", "NOISE", "Uncertainty"]


@dataclass(frozen=True)
class Normal:
    """Normal distribution N(mean, std^2); drawn as mean + std * z from a standard normal z."""

    mean: float
    std: float

    kind = "normal"

    def value(self, z):
        return self.mean + self.std * z

    @property
    def fixed(self):
        return self.std == 0.0

    def to_dict(self):
        return {"distribution": "normal", "mean": self.mean, "std": self.std}


@dataclass(frozen=True)
class Uniform:
    """Uniform distribution on [low, high); drawn as low + (high - low) u from a standard uniform u."""

    low: float
    high: float

    kind = "uniform"

    def value(self, u):
        return self.low if self.fixed else self.low + (self.high - self.low) * u

    @property
    def fixed(self):
        return self.low == self.high

    def to_dict(self):
        return {"distribution": "uniform", "low": self.low, "high": self.high}


@dataclass(frozen=True)
class LogUniform:
    r"""Log-uniform distribution on [low, high), 0 < low: :math:`\log X \sim U(\log low, \log high)`.

    Density :math:`1/(x \ln(high/low))`, equal probability per decade (SciPy's ``loguniform``).
    """

    low: float
    high: float

    kind = "uniform"

    def value(self, u):
        if self.fixed:
            return self.low
        return math.exp(math.log(self.low) + (math.log(self.high) - math.log(self.low)) * u)

    @property
    def fixed(self):
        return self.low == self.high

    def to_dict(self):
        return {"distribution": "log-uniform", "low": self.low, "high": self.high}


#: Parameter slots of a sample, in the order their variates are drawn: (name, unit).
SLOTS = (("m1_kg", "kg"), ("m2_kg", "kg"), ("actuator_gain", ""), ("charge_bias_C2", "C^2"),
         ("dL_m", "m"), ("psi_rad", "rad"), ("theta_rad", "rad"), ("dL_dot_m_s", "m/s"),
         ("psi_dot_rad_s", "rad/s"), ("theta_dot_rad_s", "rad/s"), ("debye_length_m", "m"),
         ("eccentricity", ""), ("control_period_s", "s"))

#: Measurement-noise channels, in the order of their draws at each control sample.
NOISE = ("L_m", "psi_rad", "L_dot_m_s", "psi_dot_rad_s")

_INITIAL = ("dL", "psi", "theta", "dL_dot", "psi_dot", "theta_dot")


def _std(name, value, maximum):
    value = finite(name, value)
    if not 0.0 <= value <= maximum:
        raise ParameterError(name, f"must be between 0 and {maximum:g}, got {value!r}")
    return value


def _interval(name, value, positive=False):
    if value is None:
        return None
    try:
        low, high = (finite(name, v) for v in value)
    except (TypeError, ValueError):
        raise ParameterError(name, f"must be a pair [low, high], got {value!r}") from None
    if low > high:
        raise ParameterError(name, f"needs low <= high, got [{low!r}, {high!r}]")
    if positive and low <= 0.0:
        raise ParameterError(name, f"must be positive, got [{low!r}, {high!r}]")
    return (low, high)


@dataclass(frozen=True)
class Uncertainty:
    """The uncertain parameters of a tether design and the Monte Carlo settings (immutable, SI units).

    Parameters
    ----------
    samples : int
        Number of Monte Carlo samples (1 to 10^7).
    seed : int
        Root seed (0 to 2^64 - 1): sample i draws from ``SeedSequence(seed, spawn_key=(i,))``.
    mass_rel_std : (float, float)
        Relative standard deviations of m1 and m2 (0 to 0.1).
    actuator_gain_std : float
        Standard deviation of the actuator gain k about 1 (0 to 0.3).
    charge_bias_std : float
        Standard deviation of the charge-product bias b [C^2].
    noise_L, noise_psi, noise_L_dot, noise_psi_dot : float
        Standard deviations of the measurement noise on L [m], psi [rad], dL/dt [m/s] and
        dpsi/dt [rad/s], drawn at every control sample (they need a control period).
    dL, psi, theta, dL_dot, psi_dot, theta_dot : (float, float), optional
        Ranges [low, high] of the initial state (uniform).
    debye_length : (float, float), optional
        Range of the plasma Debye length [m] (log-uniform). The law keeps the equilibrium
        charge of the design's nominal plasma (``formation.debye_length``, vacuum if None).
    eccentricity : (float, float), optional
        Range of the chief-orbit eccentricity (uniform), semi-major axis the nominal radius.
    control_period : (float, float), optional
        Range of the sample-and-hold period [s] (uniform).
    settling_band_dL : float, optional
        A sample has settled once |dL| stays within this band [m]; None: 1 % of L_ref.
    settling_band_psi : float
        The same band for |psi| [rad] (0.02 by default).
    """

    samples: int = 1000
    seed: int = 0
    mass_rel_std: tuple = (0.0, 0.0)
    actuator_gain_std: float = 0.0
    charge_bias_std: float = 0.0
    noise_L: float = 0.0
    noise_psi: float = 0.0
    noise_L_dot: float = 0.0
    noise_psi_dot: float = 0.0
    dL: tuple | None = None
    psi: tuple | None = None
    theta: tuple | None = None
    dL_dot: tuple | None = None
    psi_dot: tuple | None = None
    theta_dot: tuple | None = None
    debye_length: tuple | None = None
    eccentricity: tuple | None = None
    control_period: tuple | None = None
    settling_band_dL: float | None = None
    settling_band_psi: float = 0.02

    def __post_init__(self):
        if isinstance(self.samples, bool) or not isinstance(self.samples, int) or not 1 <= self.samples <= 10**7:
            raise ParameterError("samples", f"must be an integer from 1 to 10^7, got {self.samples!r}")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or not 0 <= self.seed < 2**64:
            raise ParameterError("seed", f"must be an integer from 0 to 2^64 - 1, got {self.seed!r}")
        try:
            stds = tuple(self.mass_rel_std)
        except TypeError:
            stds = (self.mass_rel_std,)
        if len(stds) != 2:
            raise ParameterError("mass_rel_std", f"must be two values (m1, m2), got {self.mass_rel_std!r}")
        object.__setattr__(self, "mass_rel_std", tuple(_std("mass_rel_std", v, 0.1) for v in stds))
        object.__setattr__(self, "actuator_gain_std", _std("actuator_gain_std", self.actuator_gain_std, 0.3))
        for name in ("charge_bias_std", "noise_L", "noise_psi", "noise_L_dot", "noise_psi_dot"):
            object.__setattr__(self, name, _std(name, getattr(self, name), math.inf))
        for name in _INITIAL + ("eccentricity", "control_period"):
            object.__setattr__(self, name, _interval(name, getattr(self, name), positive=name == "control_period"))
        object.__setattr__(self, "debye_length", _interval("debye_length", self.debye_length, positive=True))
        if self.eccentricity is not None and not (0.0 <= self.eccentricity[0] and self.eccentricity[1] < 1.0):
            raise ParameterError("eccentricity", f"must lie in [0, 1), got {list(self.eccentricity)!r}")
        if self.settling_band_dL is not None:
            band = finite("settling_band_dL", self.settling_band_dL)
            if band <= 0:
                raise ParameterError("settling_band_dL", f"must be positive, got {band!r}")
            object.__setattr__(self, "settling_band_dL", band)
        band = finite("settling_band_psi", self.settling_band_psi)
        if band <= 0:
            raise ParameterError("settling_band_psi", f"must be positive, got {band!r}")
        object.__setattr__(self, "settling_band_psi", band)

    @property
    def noise(self):
        """Standard deviations of the noise on (L, psi, dL/dt, dpsi/dt), the order of `NOISE`."""
        return (self.noise_L, self.noise_psi, self.noise_L_dot, self.noise_psi_dot)

    @property
    def has_noise(self):
        return any(v > 0.0 for v in self.noise)

    def distributions(self, design):
        """The distribution of every slot of `SLOTS` for ``design`` (nominal values where nothing is uncertain).

        Returns a tuple of `Normal`, `Uniform` or `LogUniform`, one per slot.
        """
        f, init = design.formation, design.initial
        period = design.simulation.control_period
        lam = f.debye_length
        out = [Normal(f.m1, f.m1 * self.mass_rel_std[0]), Normal(f.m2, f.m2 * self.mass_rel_std[1]),
               Normal(1.0, self.actuator_gain_std), Normal(0.0, self.charge_bias_std)]
        for name in _INITIAL:
            span = getattr(self, name)
            nominal = getattr(init, name)
            out.append(Uniform(*span) if span is not None else Uniform(nominal, nominal))
        out.append(LogUniform(*self.debye_length) if self.debye_length is not None
                   else LogUniform(lam, lam) if lam is not None else Uniform(math.inf, math.inf))
        out.append(Uniform(*self.eccentricity) if self.eccentricity is not None else Uniform(0.0, 0.0))
        if self.control_period is not None:
            out.append(Uniform(*self.control_period))
        else:
            out.append(Uniform(period, period) if period is not None else Uniform(0.0, 0.0))
        return tuple(out)
