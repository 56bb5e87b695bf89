"""What ``check`` reports about a design's actuators, computed once: `ActuatorCheck`.

The voltages at the reference charges (`lincoulomb.actuator.closedloop.reference_voltages`), their margin
to ``max_abs_voltage_kV``, the largest tolerable charging time constant (`lincoulomb.actuator.lag`: the
closed form C̃2/(C̃1 Ω) for the PD law, the Routh bisection for other laws, both checked against the
eigenvalues of the lag-augmented loop just below and above the bound) and the settling and peak voltage
of the nonlinear closed loop with the actuator (`lincoulomb.actuator.closedloop.actuator_response`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..core.errors import ParameterError, SimulationError

if TYPE_CHECKING:
    from ..tether.params import TetherDesign
    from .closedloop import ActuatorResponse

__all__ = ["ActuatorCheck", "actuator_check", "lag_bound"]


@dataclass(frozen=True)
class LagBound:
    """The largest tolerable charging lag of a law: τ̃* = Ω τ_c* and how it was found."""

    tau_nd: float
    tau_s: float
    method: str                      # "closed form C2/C1" or "Routh bisection"
    conditions: tuple[str, ...]      # reduced Routh-Hurwitz conditions (PD law, in C1, C2, tau), or in tau alone
    eigen_below: float               # max Re(pole) at 0.999 tau* (negative: stable)
    eigen_above: float | None        # max Re(pole) at 1.001 tau* (positive: unstable); None if tau* is infinite

    def to_dict(self):
        return {"max_lag_nd": _finite(self.tau_nd), "max_charging_time_constant_s": _finite(self.tau_s),
                "method": self.method, "conditions": list(self.conditions),
                "max_real_pole_below_nd": self.eigen_below, "max_real_pole_above_nd": self.eigen_above}


def _finite(x):
    return float(x) if x is not None and np.isfinite(x) else None


def _unique(items):
    return tuple(dict.fromkeys(items))


def lag_bound(law, orbit_rate) -> LagBound:
    """`LagBound` of a law (PDLaw: closed form; others: Routh bisection), eigenvalue-checked."""
    from .lag import lag_routh_array, law_lag_routh_array, max_lag_nd, max_real_pole, pd_max_lag_nd

    gain = tuple(float(k) for k in law.gain_nd)
    c1, c2 = getattr(law, "c1", None), getattr(law, "c2", None)
    if c1 is not None and c2 is not None:
        tau, method = pd_max_lag_nd(c1, c2), "closed form C2/C1"
        conditions = _unique(lag_routh_array().reduced_conditions())
    else:
        tau, _ = max_lag_nd(gain)
        method = "Routh bisection"
        conditions = _unique(law_lag_routh_array(gain).reduced_conditions())
    if tau == 0.0:
        below, above = max_real_pole(gain, 0.0), None
    elif np.isfinite(tau):
        below, above = max_real_pole(gain, 0.999 * tau), max_real_pole(gain, 1.001 * tau)
    else:
        below, above = max_real_pole(gain, 1.0), None
    return LagBound(tau_nd=float(tau), tau_s=float(tau) / orbit_rate, method=method, conditions=conditions,
                    eigen_below=below, eigen_above=above)


@dataclass(frozen=True)
class ActuatorCheck:
    """The actuator figures of a design with ``[actuator]``."""

    reference_voltages_V: tuple[float, float]
    max_abs_voltage_V: float | None
    lag: LagBound
    charging_time_constant_s: float | None
    nonlinear: ActuatorResponse | None
    nonlinear_error: str | None
    nonlinear_skipped: str | None = None     # why the loop was not simulated (multi-sphere craft, sampled control)

    @property
    def voltage_margin(self) -> float | None:
        """1 - max|V_ref|/V_max (fraction of the limit left at the reference charges), None without a limit."""
        if self.max_abs_voltage_V is None:
            return None
        return 1.0 - max(abs(v) for v in self.reference_voltages_V) / self.max_abs_voltage_V

    @property
    def lag_margin(self) -> float | None:
        """τ_c*/τ_c, None without a charging time constant."""
        if self.charging_time_constant_s is None:
            return None
        return self.lag.tau_s / self.charging_time_constant_s

    @property
    def peak_commanded_voltage_V(self) -> float:
        """Largest |V| the law asks for: at the reference, and over the nonlinear run."""
        peak = max(abs(v) for v in self.reference_voltages_V)
        if self.nonlinear is not None:
            peak = max(peak, self.nonlinear.peak_commanded_voltage)
        return peak

    def to_dict(self):
        nl = self.nonlinear
        return {
            "reference_voltages_kV": [v / 1e3 for v in self.reference_voltages_V],
            "max_abs_voltage_kV": None if self.max_abs_voltage_V is None else self.max_abs_voltage_V / 1e3,
            "voltage_margin": self.voltage_margin,
            "lag": self.lag.to_dict(),
            "charging_time_constant_s": self.charging_time_constant_s,
            "lag_margin": _finite(self.lag_margin),
            "nonlinear": None if nl is None else nl.to_dict(),
            "nonlinear_error": self.nonlinear_error,
            "nonlinear_not_simulated": self.nonlinear_skipped,
        }


def actuator_check(design: TetherDesign, nonlinear: bool = True) -> ActuatorCheck:
    """The `ActuatorCheck` of a design (``nonlinear=False`` skips the simulation)."""
    a = design.actuator
    if a is None:
        raise ParameterError("actuator", "the design has no [actuator] section")
    from .closedloop import actuator_response, reference_voltages

    v = reference_voltages(design)
    response, error, skipped = None, None, None
    if nonlinear:
        try:
            response = actuator_response(design)
        except SimulationError as exc:
            error = str(exc)
        except ParameterError as exc:         # not simulated: multi-sphere craft or sampled control
            skipped = exc.message
    return ActuatorCheck(reference_voltages_V=(float(v[0]), float(v[1])), max_abs_voltage_V=a.max_abs_voltage_V,
                         lag=lag_bound(design.law, design.formation.orbit_rate),
                         charging_time_constant_s=a.charging_time_constant_s, nonlinear=response,
                         nonlinear_error=error, nonlinear_skipped=skipped)
