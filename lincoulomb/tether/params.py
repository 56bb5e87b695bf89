"""Validated, immutable description of a two-craft tether design.

A `TetherDesign` is what a two-craft design file becomes (`lincoulomb.design`) and
what every analysis takes: the formation, the charge law, the initial
condition, the simulation settings and the requirements.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol

import numpy as np

from ..core.errors import ParameterError
from ..core.validate import finite
from .formation import TwoCraftFormation

if TYPE_CHECKING:
    from ..actuator.params import ActuatorParams
    from ..robust.params import Uncertainty
    from .laws.modulation import LibrationLaw
    from .manoeuvre import Manoeuvre

__all__ = ["ChargeLaw", "InitialState", "SimulationSettings", "Requirements", "TetherDesign"]


class ChargeLaw(Protocol):
    """What every charge law offers (`lincoulomb.tether.laws.PDLaw`, `LQRLaw`)."""

    name: str

    @property
    def gain_nd(self) -> np.ndarray:
        """K over the canonical in-plane states (psi, psi', x, x'), u = -K z."""
        ...

    def describe(self, symbols: dict | None = None) -> str:
        """A short human-readable description (in `lincoulomb.core.fmt` symbols, Unicode by default)."""
        ...


@dataclass(frozen=True)
class InitialState:
    """Initial departure from the nadir equilibrium (SI units).

    Parameters
    ----------
    dL : float
        Separation error L - L_ref [m].
    psi, theta : float
        In-plane (yaw) and out-of-plane (pitch) angles [rad] (3-2-1 Euler angles of Eq. 9).
    dL_dot, psi_dot, theta_dot : float
        Their rates [m/s, rad/s, rad/s].
    """

    dL: float = 0.0
    psi: float = 0.0
    theta: float = 0.0
    dL_dot: float = 0.0
    psi_dot: float = 0.0
    theta_dot: float = 0.0

    def __post_init__(self):
        for name in ("dL", "psi", "theta", "dL_dot", "psi_dot", "theta_dot"):
            object.__setattr__(self, name, finite(name, getattr(self, name)))

    def dimensional_vector(self):
        """(psi, psi_dot, dL, dL_dot, theta, theta_dot), the state order of `lincoulomb.linear`."""
        return [self.psi, self.psi_dot, self.dL, self.dL_dot, self.theta, self.theta_dot]


REFERENCE_CHARGES = ("linearized", "exact")
INTEGRATORS = ("cvodes", "idas")


@dataclass(frozen=True)
class SimulationSettings:
    """How the design is simulated.

    Parameters
    ----------
    orbits : float
        Simulated time in orbit periods (3 by default).
    samples_per_orbit : int
        Output samples per orbit period (200 by default).
    reference_charge : {"linearized", "exact"}
        Charge product the nonlinear loop runs about: the paper's Q_ref of Eq. (7)
        (default) or the exact nonlinear nadir equilibrium
        (`lincoulomb.nonlinear.equilibrium.exact_equilibrium`).
    control_period : float, optional
        Sample-and-hold period of the charge law [s]; None (default) evaluates the
        law continuously inside the integration.
    integrator : {"cvodes", "idas"}
        CasADi integrator plugin: SUNDIALS CVODES (default, Adams-Moulton) or IDAS (BDF).
    rel_tol, abs_tol : float
        Integrator tolerances on the canonical state (lengths in r_c and L_ref,
        time in 1/Omega): 1e-10 and 1e-12 by default.
    """

    orbits: float = 3.0
    samples_per_orbit: int = 200
    reference_charge: str = "linearized"
    control_period: float | None = None
    integrator: str = "cvodes"
    rel_tol: float = 1e-10
    abs_tol: float = 1e-12

    def __post_init__(self):
        orbits = finite("orbits", self.orbits)
        if orbits <= 0:
            raise ParameterError("orbits", f"must be positive, got {orbits!r}")
        object.__setattr__(self, "orbits", orbits)
        if not isinstance(self.samples_per_orbit, int) or self.samples_per_orbit < 2:
            raise ParameterError("samples_per_orbit", f"must be an integer >= 2, got {self.samples_per_orbit!r}")
        if self.reference_charge not in REFERENCE_CHARGES:
            raise ParameterError("reference_charge", f"must be one of {REFERENCE_CHARGES}, got {self.reference_charge!r}")
        if self.integrator not in INTEGRATORS:
            raise ParameterError("integrator", f"must be one of {INTEGRATORS}, got {self.integrator!r}")
        if self.control_period is not None:
            period = finite("control_period", self.control_period)
            if period <= 0:
                raise ParameterError("control_period", f"must be positive, got {period!r}")
            object.__setattr__(self, "control_period", period)
        for name in ("rel_tol", "abs_tol"):
            value = finite(name, getattr(self, name))
            if not 0 < value < 1:
                raise ParameterError(name, f"must be between 0 and 1, got {value!r}")
            object.__setattr__(self, name, value)


@dataclass(frozen=True)
class Requirements:
    """Optional limits a design must meet; asymptotic stability is always required.

    Parameters
    ----------
    min_gain_margin_db : float, optional
        Smallest distance, in dB, from unit loop gain to the nearest destabilizing gain.
    min_phase_margin_deg : float, optional
        Smallest phase margin [deg], loop broken at the charge input.
    min_decay_rate_nd : float, optional
        Smallest decay rate -max Re(pole) of the coupled modes, in units of Omega.
    max_settling_orbits : float, optional
        Largest 2 % settling time of dL and psi in the linear simulation [orbits]; also the
        settling limit of every Monte Carlo sample (`lincoulomb.robust`).
    min_success_rate : float, optional
        Smallest Monte Carlo success rate, judged on the lower end of its 95 % confidence
        interval (`lincoulomb.robust`).
    min_debye_length_m : float, optional
        The design must stay stable down to this Debye length [m] (`lincoulomb.robust`).
    min_control_period_s : float, optional
        The sampled loop must stay stable at least up to this control period [s] (`lincoulomb.robust`).
    max_abs_voltage_kV : float, optional
        Hard limit on every craft's potential [kV]: the voltages at the reference charges and the peak of
        the nonlinear loop with the actuator must stay within it (needs ``[actuator]``).
    min_lag_margin : float, optional
        Smallest ratio of the largest tolerable charging time constant to the actual one (needs
        ``[actuator] charging_time_constant_s``).
    max_libration_rad : float, optional
        Largest out-of-plane libration amplitude (max |theta| over the 20th orbit of the nonlinear flight
        with the separation modulation) [rad] (needs ``[libration]``).
    """

    min_gain_margin_db: float | None = None
    min_phase_margin_deg: float | None = None
    min_decay_rate_nd: float | None = None
    max_settling_orbits: float | None = None
    min_success_rate: float | None = None
    min_debye_length_m: float | None = None
    min_control_period_s: float | None = None
    max_abs_voltage_kV: float | None = None
    min_lag_margin: float | None = None
    max_libration_rad: float | None = None

    def __post_init__(self):
        for name in ("min_gain_margin_db", "min_phase_margin_deg", "min_decay_rate_nd",
                     "max_settling_orbits", "min_success_rate", "min_debye_length_m", "min_control_period_s",
                     "max_abs_voltage_kV", "min_lag_margin", "max_libration_rad"):
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, finite(name, value))


@dataclass(frozen=True)
class TetherDesign:
    """A complete two-craft tether design.

    Parameters
    ----------
    name : str
    formation : TwoCraftFormation
    law : charge law
        `lincoulomb.laws.PDLaw` or another law with ``gain_nd``.
    initial : InitialState
    simulation : SimulationSettings
    requirements : Requirements
    max_abs_charge : float, optional
        Bound on every craft's |q| [C]; None for unbounded charges.
    alternatives : tuple of str
        Design files to compare this design with in its report (paths as given,
        resolved against the design file's folder).
    uncertainty : lincoulomb.robust.params.Uncertainty, optional
        What is uncertain about the design (``[uncertainty]``), for `lincoulomb.robust`; None if nothing.
    actuator : lincoulomb.actuator.params.ActuatorParams, optional
        The craft's spheres, voltage limit and charging dynamics (``[actuator]``); None: charges appear
        as commanded.  The tether's craft hold their body frames aligned with the orbit frame (x radial
        outward, y along-track, z orbit normal), so sphere offsets are given in it.
    libration : lincoulomb.tether.laws.modulation.LibrationLaw, optional
        The separation modulation added to the law's command on the nonlinear plant (``[libration]``),
        which drains the out-of-plane libration; None: the law alone.
    manoeuvre : lincoulomb.tether.manoeuvre.Manoeuvre, optional
        A reconfiguration to another separation (``[manoeuvre]``), flown by nonlinear MPC and by the
        law tracking a reference (`lincoulomb.tether.reconfigure`); None: none.
    export_c : bool
        ``[export] c = true``: the report states the law's C flight code (`lincoulomb.flight`).
    """

    name: str
    formation: TwoCraftFormation
    law: ChargeLaw
    initial: InitialState = field(default_factory=InitialState)
    simulation: SimulationSettings = field(default_factory=SimulationSettings)
    requirements: Requirements = field(default_factory=Requirements)
    max_abs_charge: float | None = None
    alternatives: tuple = ()
    uncertainty: Uncertainty | None = None
    actuator: ActuatorParams | None = None
    libration: LibrationLaw | None = None
    manoeuvre: Manoeuvre | None = None
    export_c: bool = False

    def __post_init__(self):
        if self.max_abs_charge is not None:
            value = finite("max_abs_charge", self.max_abs_charge)
            if value <= 0:
                raise ParameterError("max_abs_charge", f"must be positive, got {value!r}")
            object.__setattr__(self, "max_abs_charge", value)

    @property
    def charge_bound_nd(self):
        """Largest |Q|/|Q_ref| the bounded charges can make (q_max^2/|Q_ref|), None if unbounded."""
        if self.max_abs_charge is None:
            return None
        return self.max_abs_charge**2 / abs(self.formation.reference_charge_product)
