"""Every analysis of a design's actuators, each computed once: `ActuatorAnalysis`, with `ActuatorCheck`.

The voltages at the reference charges (`lincoulomb.actuator.closedloop.reference_voltages`), their margin
to ``max_abs_voltage_kV``, the largest tolerable charging time constant (`lincoulomb.actuator.lag`: the
closed form C̃2/(C̃1 Ω) for the PD law, the Routh bisection for other laws, both checked against the
eigenvalues of the lag-augmented loop just below and above the bound) and the settling and peak voltage
of the nonlinear closed loop with the actuator (`lincoulomb.actuator.closedloop.actuator_response`).
`ActuatorAnalysis` adds, on first use, the studies a report shows (the lag sweep, the capture and
current-limit searches, the comparison with Basilisk) and the verdicts on ``max_abs_voltage_kV`` and
``min_lag_margin``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..core.timing import timed_property
from ..core.errors import ParameterError, SimulationError
from ..core.verdict import Requirement
from ..core.fmt import UNICODE, brief, num
from ..core.text import one_line

if TYPE_CHECKING:
    from ..tether.params import TetherDesign
    from ..core.history import TimeHistory

__all__ = ["ActuatorAnalysis", "ActuatorCheck", "actuator_check", "actuator_rows", "lag_bound"]


@dataclass(frozen=True)
class LagBound:
    """The largest tolerable charging lag of a law: τ̃* = Ω τ_c* and how it was found."""

    tau_nd: float
    tau_s: float
    method: str                      # "closed form C2/C1" or "Routh bisection"
    conditions: tuple[str, ...]      # reduced Routh-Hurwitz conditions (PD law, in C1, C2, tau), or in tau alone
    eigen_below: float               # max Re(pole) at 0.999 tau* (negative: stable)
    eigen_above: float | None        # max Re(pole) at 1.001 tau* (positive: unstable); None if tau* is infinite

    def __repr__(self) -> str:
        return brief(self, f"largest charging time constant {self.tau_s:.5g} s (τ̃* = {self.tau_nd:.5g})", self.method)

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
    nonlinear: TimeHistory | None
    nonlinear_error: str | None
    nonlinear_skipped: str | None = None     # why the loop was not simulated (multi-sphere craft)
    max_abs_current_A: float | None = None

    def __repr__(self) -> str:
        v = ", ".join(f"{x / 1e3:+.6g}" for x in self.reference_voltages_V)
        return brief(self, f"reference voltages {v} kV" + ("" if self.max_abs_voltage_V is None else
                                                           f" (limit {self.max_abs_voltage_V / 1e3:.4g} kV)"),
                     f"largest charging time constant {self.lag.tau_s:.5g} s, lag margin {num(self.lag_margin, '.4g')}",
                     "nonlinear loop " + ("run" if self.nonlinear is not None else
                                          f"not run ({self.nonlinear_error or self.nonlinear_skipped})"))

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
            peak = max(peak, self.figures["peak_commanded_voltage_kV"] * 1e3)
        return peak

    @property
    def figures(self) -> dict[str, Any]:
        """Peaks and saturated fractions of the nonlinear loop (`lincoulomb.actuator.closedloop.actuator_figures`)."""
        from .closedloop import actuator_figures

        if self.nonlinear is None:
            return {}
        return actuator_figures(self.nonlinear, self.max_abs_voltage_V, self.max_abs_current_A)

    def to_dict(self):
        nl = self.nonlinear
        return {
            "reference_voltages_kV": [v / 1e3 for v in self.reference_voltages_V],
            "max_abs_voltage_kV": None if self.max_abs_voltage_V is None else self.max_abs_voltage_V / 1e3,
            "voltage_margin": self.voltage_margin,
            "lag": self.lag.to_dict(),
            "charging_time_constant_s": self.charging_time_constant_s,
            "lag_margin": _finite(self.lag_margin),
            "nonlinear": None if nl is None else self.figures,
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
        except ParameterError as exc:         # not simulated: multi-sphere craft
            skipped = exc.message
    return ActuatorCheck(reference_voltages_V=(float(v[0]), float(v[1])), max_abs_voltage_V=a.max_abs_voltage_V,
                         lag=lag_bound(design.law, design.formation.orbit_rate),
                         charging_time_constant_s=a.charging_time_constant_s, nonlinear=response,
                         nonlinear_error=error, nonlinear_skipped=skipped, max_abs_current_A=a.max_abs_current_A)


def actuator_rows(a, sym=None):
    """(figure, value) rows of an `ActuatorCheck`: what ``check`` prints and the report tabulates.

    ``sym``: the symbols of `lincoulomb.core.fmt.symbols` (Unicode by default).
    """
    sym = UNICODE if sym is None else sym
    none = sym["none"]
    tau = "tau~*" if sym is not UNICODE else "τ̃*"
    ua = "uA" if sym["uC"] == "uC" else "μA"
    v1, v2 = a.reference_voltages_V
    rows = [("voltages at the reference charges [kV]", f"{v1 / 1e3:+.4f}, {v2 / 1e3:+.4f}")]
    if a.max_abs_voltage_V is not None:
        rows.append(("voltage limit [kV], margin", f"{a.max_abs_voltage_V / 1e3:g}, {a.voltage_margin:.1%} left"))
    lag = a.lag
    bound = f"{lag.tau_s:.5g}" if np.isfinite(lag.tau_s) else "none (any lag)"
    rows.append(("largest tolerable charging time constant [s]", f"{bound} ({tau} = {lag.tau_nd:.5g}, {lag.method})"))
    if a.charging_time_constant_s is not None:
        rows.append(("charging time constant [s], lag margin",
                     f"{a.charging_time_constant_s:g}, {num(a.lag_margin, '.4g', none='inf')}"))
    nl = a.nonlinear
    if nl is not None:
        f = a.figures
        rows.append(("nonlinear loop with the actuator: peak |V| [kV] (commanded)",
                     f"{f['peak_voltage_kV']:.4f} ({f['peak_commanded_voltage_kV']:.4f})"))
        rows.append((f"nonlinear loop with the actuator: settling {sym['dL']}, {sym['psi']} [orbits]",
                     f"{num(f['settling_orbits_dL'], '.3f', none=none)}, "
                     f"{num(f['settling_orbits_psi'], '.3f', none=none)}"))
        rows.append((f"nonlinear loop with the actuator: peak |dq/dt| [{ua}]", f"{f['peak_current_uA']:.4g}"))
    elif a.nonlinear_error is not None:
        rows.append(("nonlinear loop with the actuator", f"failed: {a.nonlinear_error}"))
    elif a.nonlinear_skipped is not None:
        rows.append(("nonlinear loop with the actuator", f"not simulated: {a.nonlinear_skipped}"))
    return rows


def actuator_requirements(design: TetherDesign, a: ActuatorCheck) -> tuple[Requirement, ...]:
    """The verdicts on ``max_abs_voltage_kV`` and ``min_lag_margin`` (the rows a design sets)."""
    req = design.requirements
    rows = []
    if req.max_abs_voltage_kV is not None:
        peak = a.peak_commanded_voltage_V / 1e3
        where = "at the reference charges" + ("" if a.nonlinear is None else " and over the nonlinear run")
        ok = peak <= req.max_abs_voltage_kV and a.nonlinear_error is None      # a failed run fails the limit
        note = ""
        if a.nonlinear_error is not None:
            note = f"; the nonlinear loop failed: {a.nonlinear_error}"
        elif a.nonlinear_skipped is not None:
            note = f"; the nonlinear loop is not simulated ({a.nonlinear_skipped}): judged at the reference only"
        rows.append(Requirement("max_abs_voltage_kV", peak, req.max_abs_voltage_kV, ok,
                                f"largest |V| the law asks for, {where}{note}", "kV", "actuator.check"))
    if req.min_lag_margin is not None:
        margin = a.lag_margin
        rows.append(Requirement("min_lag_margin", _finite(margin), req.min_lag_margin,
                                margin is not None and margin >= req.min_lag_margin,
                                f"largest tolerable charging time constant {a.lag.tau_s:.5g} s over the "
                                f"actual {a.charging_time_constant_s:g} s", "", "actuator.check"))
    return tuple(rows)


class ActuatorAnalysis:
    """The actuator analyses of a design with ``[actuator]``, computed lazily and once.

    Parameters
    ----------
    design : TetherDesign
        With an ``actuator`` section.
    """

    #: The analyses' names in the timings of an evaluation (`lincoulomb.core.timing`).
    timing_prefix = "actuator."

    def __init__(self, design: TetherDesign) -> None:
        if design.actuator is None:
            raise ParameterError("actuator", "the design has no [actuator] section")
        self.design = design

    def __repr__(self) -> str:
        done = [n for n in ("check", "lag_sweep", "capture", "current_limit", "basilisk") if n in self.__dict__]
        return f"<ActuatorAnalysis {self.design.name!r}, computed: {', '.join(done) or 'nothing yet'}>"

    @timed_property
    def check(self) -> ActuatorCheck:
        """Voltages at the reference, the lag bound and the nonlinear loop with the actuator."""
        return actuator_check(self.design)

    @property
    def requirements(self) -> tuple[Requirement, ...]:
        """The verdicts on ``max_abs_voltage_kV`` and ``min_lag_margin`` the design sets."""
        req = self.design.requirements
        if req.max_abs_voltage_kV is None and req.min_lag_margin is None:
            return ()
        return actuator_requirements(self.design, self.check)

    @timed_property
    def lag_sweep(self) -> Any:
        """(tau_c [s], max Re(pole) [Ω]) of the lag-augmented loop over a log grid around the bound
        (`lincoulomb.actuator.lag.lag_sweep`)."""
        from .lag import lag_sweep

        act = self.design.actuator
        assert act is not None
        tau_c = act.charging_time_constant_s
        w = self.design.formation.orbit_rate
        return lag_sweep(self.design.law, w, self.check.lag.tau_nd, None if tau_c is None else tau_c * w)

    @timed_property
    def capture(self) -> Any:
        """Largest initial δL the loop with the actuator still captures (`lincoulomb.actuator.closedloop.
        CaptureSearch`), None when the actuator loop is not simulated."""
        if self.check.nonlinear is None:
            return None
        from .closedloop import capture_dL

        return capture_dL(self.design)

    @timed_property
    def current_limit(self) -> Any:
        """The current-limit study (`lincoulomb.actuator.closedloop.CurrentLimitStudy`), None when the actuator
        loop is not simulated."""
        if self.capture is None:
            return None
        from .closedloop import current_limit_study

        return current_limit_study(self.design)

    @timed_property
    def basilisk(self) -> tuple[Any, str | None]:
        """(`lincoulomb.actuator.basilisk.BasiliskComparison`, None) for single-sphere craft when Basilisk is
        installed, else (None, why not)."""
        import importlib.util

        if importlib.util.find_spec("Basilisk") is None:
            return None, "Basilisk is not installed; `pip install 'lincoulomb[basilisk]'`"
        act = self.design.actuator
        assert act is not None
        if not act.single_spheres:
            return None, ("the exported scenario flies one sphere per craft at its centre; this design's craft "
                          "have several or offset spheres")
        from .basilisk import basilisk_comparison

        try:
            return basilisk_comparison(self.design), None
        except (ParameterError, SimulationError) as exc:     # e.g. a Debye length: Basilisk's MSM has none
            return None, one_line(str(exc))

    def metrics(self) -> dict[str, Any]:
        """The actuator's part of ``metrics.json``."""
        return {"check": self.check.to_dict(),
                "capture": None if self.capture is None else self.capture.to_dict(),
                "current_limit": None if self.current_limit is None else self.current_limit.to_dict()}
