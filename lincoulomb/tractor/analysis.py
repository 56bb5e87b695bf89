r"""Everything ``lincoulomb check`` and ``report`` say about an electrostatic tractor, computed once.

`TractorAnalysis` holds, each computed on first use:

* ``reorbit``: charges, force, servicer thrust, Gauss rate, days to reorbit, propellant and a(t)
  (`lincoulomb.tractor.physics`), instantaneous;
* ``nonlinear``: the inertial simulation of both craft from the hover (`lincoulomb.tractor.nonlinear`):
  the debris's osculating drift against the Gauss rate;
* ``hover_run``: the law flown sampled every ``[simulation] control_period_s`` from the debris offset by
  ``hover_offset_m``: it captures the hover;
* ``hover``: the linearised hover (`lincoulomb.tractor.linear`): poles, Routh–Hurwitz (numeric for the
  verdict, symbolic in the gains for the report), margins;
* ``basilisk``: the law against Basilisk's ``etSphericalControl`` (`lincoulomb.tractor.basilisk`) when
  Basilisk is installed;
* ``basilisk_reorbit``: the exported Basilisk scenario flown for one orbit, its drift against the Gauss
  rate in vacuum (`lincoulomb.tractor.scenario`).

``requirements`` are the built-in ``hover_stability`` (the closed loop's eigenvalues and its Routh array
agree that it is asymptotically stable), ``nonlinear_reorbit_rate`` (the Gauss rate within
`RATE_TOLERANCE` of the simulated drift) and ``hover_capture`` (the run from the offset ends within
`CAPTURE_TOLERANCE` times the separation of the hover point), then the ``[requirements]`` limits.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from ..core.errors import ParameterError, SimulationError
from ..core.text import one_line
from ..core.verdict import Requirement, Verdict
from . import physics

__all__ = ["Reorbit", "TractorAnalysis", "analyze_tractor", "RATE_TOLERANCE", "CAPTURE_TOLERANCE",
           "mission_curve"]

#: Largest relative difference of the Gauss rate and the nonlinear drift accepted.
RATE_TOLERANCE = 1e-3
#: The sampled hover run must end within this fraction of the separation from the hover point.
CAPTURE_TOLERANCE = 1e-2
DAY = physics.SECONDS_PER_DAY
#: Points per axis of the stability-region grid.
REGION_POINTS = 41


@dataclass(frozen=True)
class Reorbit:
    """The reorbit of a design: charges [C], force F [N], thrust [N], da/dt [m/s], duration [s], propellant
    [kg] (None without an Isp) and the isolated-sphere charges [C] for comparison."""

    charges: tuple
    isolated_charges: tuple
    force: float
    vacuum_force: float
    thrust: float
    rate: float
    duration: float
    propellant: float | None
    constant_mass_propellant: float | None
    delta_v: float

    def to_dict(self):
        return {"charges_uC": [q * 1e6 for q in self.charges],
                "isolated_sphere_charges_uC": [q * 1e6 for q in self.isolated_charges],
                "force_mN": self.force * 1e3, "vacuum_force_mN": self.vacuum_force * 1e3,
                "servicer_thrust_mN": self.thrust * 1e3, "da_km_per_day": self.rate * DAY / 1e3,
                "reorbit_days": self.duration / DAY, "propellant_kg": self.propellant,
                "constant_mass_propellant_kg": self.constant_mass_propellant, "delta_v_m_s": self.delta_v}


def _reorbit(design):
    q = physics.charges(design)
    iso = tuple(v * r / design.coulomb_constant for v, r in ((design.servicer_voltage, design.servicer_radius),
                                                              (design.debris_voltage, design.debris_radius)))
    F = float(physics.force(design))
    vacuum = float(-design.coulomb_constant * q[0] * q[1] / design.separation**2)
    T = physics.servicer_thrust(design, F)
    duration = physics.reorbit_time(design, F)
    prop = physics.propellant(design, duration, F)
    const = None if design.servicer_isp is None else T * duration / (physics.G0 * design.servicer_isp)
    return Reorbit((float(q[0]), float(q[1])), iso, F, vacuum, T, physics.gauss_rate(design, attraction=F),
                   duration, prop, const, F / design.debris_mass * duration)


class TractorAnalysis(Verdict):
    """The analyses of a `TractorDesign` (module notes)."""

    def __init__(self, design):
        self.design = design

    @cached_property
    def reorbit(self) -> Reorbit:
        return _reorbit(self.design)

    @cached_property
    def nonlinear(self) -> Any:
        from .nonlinear import simulate

        return simulate(self.design, self.design.simulation.orbits)

    @cached_property
    def hover_run(self) -> Any:
        from .nonlinear import simulate_sampled

        return simulate_sampled(self.design, self.design.simulation.orbits, offset=self.design.simulation.hover_offset)

    @property
    def sampling_offset(self) -> float:
        r"""The hover offset [m] the sampled law leaves, predicted: the thrust is held fixed in inertial space
        for a control period T while the Hill frame turns by nT, so on average it points nT/2 off, a sideways
        force :math:`T_h\,nT/2` that the in-plane stiffness :math:`m_T k_\theta` balances (along theta)."""
        d = self.design
        return (self.reorbit.thrust * d.orbit_rate * d.simulation.control_period / 2.0
                / (d.servicer_mass * d.stiffness_gains[1]))

    @cached_property
    def hover(self) -> Any:
        from .linear import hover_model

        return hover_model(self.design)

    @cached_property
    def hover_verdict(self) -> dict:
        """Eigenvalues and the numeric Routh array of the closed loop at the design's gains."""
        from ..lti.routh import routh_hurwitz

        poles = self.hover.poles
        verdict = routh_hurwitz(list(np.real(np.poly(self.hover.a_closed))))
        return {"poles": poles, "max_real": float(np.max(poles.real)), "routh": verdict,
                "stable": bool(np.max(poles.real) < 0 and verdict == "stable")}

    @cached_property
    def basilisk(self) -> tuple[Any, str | None]:
        """(`lincoulomb.tractor.basilisk.BasiliskLawComparison`, None), or (None, why it is absent)."""
        import importlib.util

        if importlib.util.find_spec("Basilisk") is None:
            return None, "Basilisk is not installed; `pip install 'lincoulomb[basilisk]'`"
        from .basilisk import compare_with_basilisk

        try:
            return compare_with_basilisk(self.design), None
        except (ParameterError, SimulationError, RuntimeError) as exc:
            return None, one_line(str(exc))

    @cached_property
    def mission(self) -> tuple[np.ndarray, np.ndarray]:
        """(days, a [km]) of the debris over the whole reorbit (closed form)."""
        return mission_curve(self.design)

    @cached_property
    def region(self) -> dict:
        """The gains' stability region with the same gains on every axis (k = k_i, p = p_i): a grid of
        (k, p) from -1 to 3 times the design's mean gains, the symbolic Routh verdict at every point
        (`lincoulomb.tractor.linear.HoverModel.routh_stable`) and the slowest decay rate [1/s] (eigenvalues)."""
        h = self.hover
        k0 = float(np.mean(self.design.stiffness_gains))
        p0 = float(np.mean(self.design.damping_gains))
        k = np.linspace(-1.0, 3.0, REGION_POINTS) * k0
        p = np.linspace(-1.0, 3.0, REGION_POINTS) * p0
        kk, pp = np.meshgrid(k, p)
        gains = np.column_stack([kk.ravel()] * 3 + [pp.ravel()] * 3)
        stable = h.routh_stable(gains).reshape(kk.shape)
        decay = np.array([-np.max(np.linalg.eigvals(h.closed_loop_at(g)).real) for g in gains]).reshape(kk.shape)
        return {"k": kk, "p": pp, "stable": stable, "decay": decay, "design": (k0, p0)}

    @cached_property
    def basilisk_reorbit(self) -> tuple[Any, str | None]:
        """(`lincoulomb.tractor.scenario.BasiliskReorbit` of one orbit, None), or (None, why it is absent)."""
        import importlib.util

        if importlib.util.find_spec("Basilisk") is None:
            return None, "Basilisk is not installed; `pip install 'lincoulomb[basilisk]'`"
        from .scenario import basilisk_reorbit

        try:
            return basilisk_reorbit(self.design, 1.0), None
        except (ParameterError, SimulationError, RuntimeError, ValueError) as exc:
            return None, one_line(str(exc))

    @property
    def computed(self) -> tuple[str, ...]:
        return tuple(n for n in ("reorbit", "nonlinear", "hover_run", "hover", "region", "basilisk",
                                 "basilisk_reorbit") if n in self.__dict__)

    @cached_property
    def requirements(self) -> tuple[Requirement, ...]:
        d, r, lim = self.design, self.reorbit, self.design.limits
        hv = self.hover_verdict
        out = [Requirement("hover_stability", hv["routh"], "stable", hv["stable"],
                           f"closed-loop hover: largest real part of the poles {hv['max_real']:.4g} 1/s, "
                           f"Routh–Hurwitz {hv['routh']}", "", "hover")]
        nl = self.nonlinear
        ok = nl.relative_difference <= RATE_TOLERANCE
        out.append(Requirement("nonlinear_reorbit_rate", nl.relative_difference, RATE_TOLERANCE, ok,
                               f"Gauss {nl.gauss_rate * DAY / 1e3:.6g} km/day against the simulated drift "
                               f"{nl.measured_rate * DAY / 1e3:.6g} km/day over {d.simulation.orbits:g} orbits",
                               "", "nonlinear"))
        hr = self.hover_run
        err = float(hr.hover_error[-1]) / d.separation
        out.append(Requirement("hover_capture", err, CAPTURE_TOLERANCE, err <= CAPTURE_TOLERANCE,
                               f"from an offset {list(d.simulation.hover_offset)} m the debris ends "
                               f"{hr.hover_error[-1]:.3g} m from its hover point (over the separation)", "",
                               "hover_run"))
        days = r.duration / DAY
        if lim.max_reorbit_days is not None:
            ok = days <= lim.max_reorbit_days
            out.append(Requirement("max_reorbit_days", days, lim.max_reorbit_days, ok,
                                   f"{days:.4g} days to move the semi-major axis by {d.reorbit / 1e3:g} km"
                                   + ("" if ok else ": too slow"), "days", "reorbit"))
        if lim.max_servicer_thrust_mN is not None:
            t = r.thrust * 1e3
            out.append(Requirement("max_servicer_thrust_mN", t, lim.max_servicer_thrust_mN,
                                   t <= lim.max_servicer_thrust_mN, f"hover thrust {t:.4g} mN", "mN", "reorbit"))
        if lim.max_propellant_kg is not None and r.propellant is not None:
            out.append(Requirement("max_propellant_kg", r.propellant, lim.max_propellant_kg,
                                   r.propellant <= lim.max_propellant_kg,
                                   f"{r.propellant:.4g} kg over the reorbit", "kg", "reorbit"))
        return tuple(out)

    def summary(self) -> dict[str, Any]:
        """The figures of ``lincoulomb check``."""
        d = self.design
        hv = self.hover_verdict
        return {"tractor": {"position": d.position, "separation_m": d.separation,
                            "voltages_kV": [d.servicer_voltage / 1e3, d.debris_voltage / 1e3],
                            "debye_length_m": d.debye_length, **self.reorbit.to_dict(),
                            "nonlinear": self.nonlinear.to_dict(), "hover_run": self.hover_run.to_dict(),
                            "hover": {"poles": [[float(p.real), float(p.imag)] for p in hv["poles"]],
                                      "routh": hv["routh"], "max_real": hv["max_real"]}}}

    def metrics(self) -> dict[str, Any]:
        """Everything the report states, for ``metrics.json`` (under ``tractor``)."""
        out = self.summary()
        t = out["tractor"]
        h = self.hover
        t["hover"].update({"margins": h.margins, "coupling": h.coupling,
                           "open_loop_poles": [[float(p.real), float(p.imag)] for p in h.open_poles],
                           "hover_thrust_mN": [float(v) * 1e3 for v in h.hover_thrust],
                           "routh_conditions": {k: v.reduced_conditions() for k, v in h.routh.items()}})
        comparison, absent = self.basilisk
        t["basilisk"] = comparison.to_dict() if comparison is not None else {"absent": absent}
        scenario, why = self.basilisk_reorbit
        t["basilisk_scenario"] = scenario.to_dict() if scenario is not None else {"absent": why}
        return out

    def __repr__(self) -> str:
        return f"<TractorAnalysis {self.design.name!r}, computed: {', '.join(self.computed) or 'nothing yet'}>"


def analyze_tractor(design) -> TractorAnalysis:
    """The `TractorAnalysis` of a `TractorDesign` (nothing is computed until asked)."""
    return TractorAnalysis(design)


def mission_curve(design, points=201):
    """(days, a [km]) of the debris over the reorbit."""
    r = _reorbit(design)
    t = np.linspace(0.0, r.duration, points)
    return t / DAY, physics.semi_major_axis(design, t, r.force) / 1e3

