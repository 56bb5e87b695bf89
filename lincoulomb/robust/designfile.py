"""The ``[uncertainty]`` table of a two-craft design file (read by `lincoulomb.tether.designfile`).

::

    [uncertainty]                     # every key optional
    samples = 1000
    seed = 2006
    mass_rel_std = [0.05, 0.05]       # normal, relative std of m1, m2
    actuator_gain_std = 0.02          # normal: the craft realise k Q + b, k ~ N(1, std)
    charge_bias_std_C2 = 0.0          # normal: b ~ N(0, std) [C^2]
    noise_L_m = 0.01                  # normal, per control sample (needs a control period)
    noise_psi_rad = 0.0
    noise_L_dot_m_s = 2e-5
    noise_psi_dot_rad_s = 0.0
    dL_m = [0.3, 0.7]                 # uniform ranges of the initial state (also the other [simulation] keys)
    debye_length_m = [100.0, 1400.0]  # log-uniform
    eccentricity = [0.0, 0.001]       # uniform; the chief starts at periapsis
    control_period_s = [300.0, 900.0] # uniform
    settling_band_dL_m = 0.25         # success: |dL| and |psi| settle within these bands
    settling_band_psi_rad = 0.02

Every number has a documented range (`BOUNDS`, and the README); a value outside it
is a `DesignFileError` naming the key.
"""

import math

from ..core.designfile import context
from .params import Uncertainty

__all__ = ["KEYS", "BOUNDS", "uncertainty_from_table"]

KEYS = ("samples", "seed", "mass_rel_std", "actuator_gain_std", "charge_bias_std_C2", "noise_L_m", "noise_psi_rad",
        "noise_L_dot_m_s", "noise_psi_dot_rad_s", "dL_m", "psi_rad", "theta_rad", "dL_dot_m_s", "psi_dot_rad_s",
        "theta_dot_rad_s", "debye_length_m", "eccentricity", "control_period_s", "settling_band_dL_m",
        "settling_band_psi_rad")

#: Largest Monte Carlo sample count of a design file.
MAX_SAMPLES = 10**7

#: The documented range of every numeric key (inclusive).
BOUNDS = {
    "uncertainty.samples": (1, MAX_SAMPLES),
    "uncertainty.seed": (0, 2**64 - 1),
    "uncertainty.mass_rel_std": (0.0, 0.1),
    "uncertainty.actuator_gain_std": (0.0, 0.3),
    "uncertainty.charge_bias_std_C2": (0.0, "|Q_ref|"),
    "uncertainty.noise_L_m": (0.0, "separation_m"),
    "uncertainty.noise_psi_rad": (0.0, 1.0),
    "uncertainty.noise_L_dot_m_s": (0.0, 1.0),
    "uncertainty.noise_psi_dot_rad_s": (0.0, 0.01),
    "uncertainty.debye_length_m": ("separation_m / 50", 1e12),
    "uncertainty.eccentricity": (0.0, 0.5),
    "uncertainty.control_period_s": ("0 (exclusive)", "as simulation.control_period_s"),
    "uncertainty.settling_band_dL_m": ("0 (exclusive)", "10 separation_m"),
    "uncertainty.settling_band_psi_rad": ("0 (exclusive)", "pi"),
}

_FIELDS = {"samples": "samples", "seed": "seed", "mass_rel_std": "mass_rel_std",
           "actuator_gain_std": "actuator_gain_std", "charge_bias_std": "charge_bias_std_C2",
           "noise_L": "noise_L_m", "noise_psi": "noise_psi_rad", "noise_L_dot": "noise_L_dot_m_s",
           "noise_psi_dot": "noise_psi_dot_rad_s", "dL": "dL_m", "psi": "psi_rad", "theta": "theta_rad",
           "dL_dot": "dL_dot_m_s", "psi_dot": "psi_dot_rad_s", "theta_dot": "theta_dot_rad_s",
           "debye_length": "debye_length_m", "eccentricity": "eccentricity", "control_period": "control_period_s",
           "settling_band_dL": "settling_band_dL_m", "settling_band_psi": "settling_band_psi_rad"}


def _range(t, key, **bounds):
    values = t.numbers(key, count=2, **bounds)
    if values is None:
        return None
    if values[0] > values[1]:
        raise t.error(key, f"must be [low, high] with low <= high, got {values!r}")
    return tuple(values)


def uncertainty_from_table(t, formation, settings, max_control_steps):
    """Validate an ``[uncertainty]`` `lincoulomb.core.designfile.Table` into an `Uncertainty` (None if absent).

    Parameters
    ----------
    t : Table or None
    formation : TwoCraftFormation
        Scales of the bounds (L_ref, |Q_ref|, the orbit period).
    settings : SimulationSettings
        The run length and nominal control period (noise needs a control period).
    max_control_steps : int
        Largest number of control steps of one sample's run.
    """
    if t is None:
        return None
    length = formation.separation
    half_pi = 0.5 * math.pi
    masses = t.numbers("mass_rel_std", count=2, minimum=0.0, maximum=0.1)
    theta = _range(t, "theta_rad", minimum=-half_pi, maximum=half_pi)
    if theta is not None and max(abs(v) for v in theta) == half_pi:
        raise t.error("theta_rad", "must stay strictly between -pi/2 and pi/2 (the 3-2-1 angles are singular there)")
    dL = _range(t, "dL_m", maximum=10.0 * length)
    if dL is not None and length + dL[0] <= 0.0:
        raise t.error("dL_m", f"gives the initial separation separation_m + dL_m = {length + dL[0]:.4g} m; it must "
                              "be positive")
    debye = _range(t, "debye_length_m", minimum=length / 50.0, maximum=1e12)
    period = _range(t, "control_period_s", positive=True, maximum=1e9)
    if period is not None:
        steps = settings.orbits * formation.orbit_period / period[0]
        if steps > max_control_steps:
            raise t.error("control_period_s", f"gives {steps:.4g} control steps over the run; at most "
                                              f"{max_control_steps:g} (a period of at least "
                                              f"{settings.orbits * formation.orbit_period / max_control_steps:.4g} s)")
    eccentricity = _range(t, "eccentricity", minimum=0.0, maximum=0.5)
    if eccentricity is not None and formation.orbit_radius * (1.0 - eccentricity[1]) <= 6378137.0:
        raise t.error("eccentricity", "puts the periapsis below the Earth's surface")
    noise = {key: t.number(key, default=0.0, minimum=0.0, maximum=limit)
             for key, limit in (("noise_L_m", length), ("noise_psi_rad", 1.0), ("noise_L_dot_m_s", 1.0),
                                ("noise_psi_dot_rad_s", 0.01))}
    if any(noise.values()) and period is None and settings.control_period is None:
        key = next(k for k, v in noise.items() if v)
        raise t.error(key, "measurement noise is drawn at every control sample: give simulation.control_period_s "
                           "or uncertainty.control_period_s")
    with context(t, _FIELDS):
        return Uncertainty(
            samples=t.integer("samples", default=1000, minimum=1, maximum=MAX_SAMPLES),
            seed=t.integer("seed", default=0, minimum=0, maximum=2**64 - 1),
            mass_rel_std=(0.0, 0.0) if masses is None else tuple(masses),
            actuator_gain_std=t.number("actuator_gain_std", default=0.0, minimum=0.0, maximum=0.3),
            charge_bias_std=t.number("charge_bias_std_C2", default=0.0, minimum=0.0,
                                     maximum=abs(formation.reference_charge_product)),
            noise_L=noise["noise_L_m"], noise_psi=noise["noise_psi_rad"], noise_L_dot=noise["noise_L_dot_m_s"],
            noise_psi_dot=noise["noise_psi_dot_rad_s"],
            dL=dL, psi=_range(t, "psi_rad", minimum=-math.pi, maximum=math.pi), theta=theta,
            dL_dot=_range(t, "dL_dot_m_s", minimum=-1e3, maximum=1e3),
            psi_dot=_range(t, "psi_dot_rad_s", minimum=-1.0, maximum=1.0),
            theta_dot=_range(t, "theta_dot_rad_s", minimum=-1.0, maximum=1.0),
            debye_length=debye, eccentricity=eccentricity, control_period=period,
            settling_band_dL=t.number("settling_band_dL_m", positive=True, maximum=10.0 * length),
            settling_band_psi=t.number("settling_band_psi_rad", default=0.02, positive=True, maximum=math.pi),
        )
