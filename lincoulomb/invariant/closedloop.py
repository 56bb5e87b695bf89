r"""The feedback analysis of a held invariant shape (a design with ``[control]``), computed once.

`analyze_control` builds the plant (`lincoulomb.invariant.plant`), the linear model
and its controllability (PBH on the time-invariant model of a circular shape, the
one-period reachability of the periodic sampled model of an elliptic one), the
continuous LQR on the reduced model and what its gain does when sampled, the
discrete hold law (`lincoulomb.invariant.hold.design_hold_law`) with its Floquet
multipliers, the nonlinear proof (the perturbed cases of ``[hold]`` run together
through the batch runner for ``periods`` periods, and the unstable open loop from
the in-plane case for comparison) and the capture limit along the in-plane case.
`ControlResult.to_dict` is the ``control`` object of ``lincoulomb invariant --json``.
"""

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property, lru_cache
from typing import Any

import numpy as np

from ..core.errors import ParameterError
from ..core.fmt import brief, num
from ..core.timing import timed
from ..core.verdict import Requirement

__all__ = ["HoldCase", "ControlResult", "analyze_control", "hold_errors", "hold_requirements", "floquet_requirement",
           "proof_requirements", "LAST_PERIODS"]

#: The proof's errors are measured over the last periods of each run.
LAST_PERIODS = 2.0
#: The capture search stops where the in-plane case would bring a separation below this fraction of its
#: periapsis value or move a craft by more than r12.
CAPTURE_SEPARATION_FRACTION = 0.2


def _c(z):
    z = complex(z)
    return [z.real, z.imag]


@dataclass(frozen=True)
class HoldCase:
    """One case of the nonlinear proof: its initial perturbation, its size [m], its run and metrics."""

    name: str
    perturbation: dict
    size: float
    run: object
    metrics: dict

    def to_dict(self):
        return {"name": self.name, "perturbation": self.perturbation, "initial_position_error_m": self.size,
                **self.metrics}

    def __repr__(self) -> str:
        m = self.metrics
        return brief(self, f"initial error {self.size:.3g} m", "completed" if m.get("completed") else "stopped",
                     f"separation error {num(m.get('max_separation_error_m'), '.3g', ' m')}", title=self.name)


@dataclass(frozen=True)
class ControlResult:
    """Everything about the feedback of one design (see the module notes).

    ``law`` is None when no law can be designed (``error`` says why: a charge bound below the least
    largest equilibrium charge); the other fields are then None too. The open loop and the capture
    search run on first use (a verdict that does not read them never waits for them).
    """

    settings: object
    hold_settings: object
    plant: object
    error: str | None = None
    law: object = None
    sampled: object = None
    uncontrollable: tuple = ()
    reachability: dict | None = None
    reduced: object = None
    continuous: object = None
    continuous_sampled_radius: float | None = None
    momentum_offset: np.ndarray | None = None
    cases: tuple = ()
    run_open_loop: Callable[[], Any] | None = field(default=None, repr=False, compare=False)
    run_capture: Callable[[], dict | None] | None = field(default=None, repr=False, compare=False)

    @cached_property
    def open_loop(self) -> Any:
        """The in-plane case with the design charges held (the unstable open loop), its `TimeHistory`."""
        return None if self.run_open_loop is None else self.run_open_loop()

    @cached_property
    def capture(self) -> dict | None:
        """The capture search along the in-plane case, None when it is off (``[hold] capture``)."""
        return None if self.run_capture is None else self.run_capture()

    @property
    def computed(self) -> tuple[str, ...]:
        """The analyses computed so far."""
        return ("law", "cases") + tuple(n for n in ("open_loop", "capture") if n in self.__dict__)

    def __repr__(self) -> str:
        if self.law is None:
            return brief(self, f"no hold law: {self.error}")
        w = self.worst
        plant: Any = self.plant
        settings: Any = self.settings
        law: Any = self.law
        return brief(self, f"discrete LQR every {plant.shape.period / settings.steps:.6g} s, largest |Floquet "
                           f"multiplier| {law.max_abs_multiplier:.4g}",
                     f"{len(self.cases)} cases: separation error ≤ {num(w['max_separation_error_m'], '.3g', ' m')}, "
                     f"peak |q| {num(w['max_abs_charge_uC'], '.5g', ' μC')}")

    @property
    def worst(self):
        """The worst value of each proof metric over the cases (None when a case did not complete)."""
        out = {}
        for key in ("max_ratio_error", "max_separation_error_m", "max_collinearity_error_m",
                    "max_collinearity_in_plane_m", "max_collinearity_out_of_plane_m", "max_abs_charge_uC",
                    "saturated_fraction", "unconverged_allocations"):
            values = [c.metrics[key] for c in self.cases]
            out[key] = None if any(v is None for v in values) or not all(c.metrics["completed"] for c in self.cases) \
                else max(values)
        return out

    @cached_property
    def case_errors(self):
        """(separation error, craft 2's distance from the line 1-3) [m] at every sample of each case's run
        (`hold_errors`), in the order of ``cases``."""
        return tuple(hold_errors(self.plant, case.run) for case in self.cases)

    @cached_property
    def open_loop_errors(self):
        """`hold_errors` of the open-loop run."""
        return hold_errors(self.plant, self.open_loop)

    def to_dict(self, lazy=True):
        """The ``control`` object of ``lincoulomb invariant --json``; ``lazy=False`` leaves out the open loop and
        the capture search unless they were computed already."""
        plant, s = self.plant, self.settings
        shape = plant.shape
        out = {"law": "discrete LQR" if self.law is not None else None, "designed": self.law is not None,
               "error": self.error, "steps_per_period": s.steps, "control_period_s": shape.period / s.steps,
               "weights": "given" if s.q_weights is not None else "Bryson",
               "max_separation_error_m": s.allowed_error(shape), "charge_margin": s.charge_margin,
               "momentum_feedforward": s.momentum_feedforward, "bending_damper": s.bending_damper}
        if self.law is None:
            return out
        law = self.law
        out["law"] = {"dlqr": "discrete LQR (python-control dlqr) on the exact sampled in-plane shape model",
                      "frozen": "discrete LQR per phase (python-control dlqr on each exact one-step map), "
                                "verified by the Floquet multipliers",
                      "periodic": "exact periodic discrete LQR (python-control dlqr on the cyclic reformulation)"}[
            law.method]
        out["method"] = law.method
        out["charge_bound_uC"] = law.q_max * 1e6
        out["units"] = ("state z: (r12, r23, beta, r12', r23', beta') minus the design, lengths in apoapsis r12 "
                        f"({plant.length:g} m), time in 1/n ({plant.time:.6g} s); input dp: products over "
                        f"{plant.product_scale:.6g} C^2; dp = -K z")
        circular = not shape.elliptic
        out["gain"] = law.gains[0]
        if not circular:
            out["gains"] = law.gains
        out["uncontrollable"] = list(self.uncontrollable)
        out["reachability_rank"] = self.reachability["reachability_rank"]
        out["reduced_rank"] = self.reachability["reduced_rank"]
        mult = law.multipliers
        if circular:
            z = np.linalg.eigvals(self.sampled.f[0] - self.sampled.g[0] @ law.gains[0])
            out["closed_loop_eigenvalues"] = [_c(v) for v in np.log(z.astype(complex)) / law.dt]
            out["closed_loop_eigenvalues_per_step"] = [_c(v) for v in z]
            out["continuous_lqr"] = {"poles": [_c(v) for v in self.continuous.poles],
                                     "slowest_decay": self.continuous.slowest_decay,
                                     "sampled_spectral_radius_per_step": self.continuous_sampled_radius,
                                     "stable_when_sampled": self.continuous_sampled_radius < 1.0}
            out["momentum_offset_m_per_1e-3"] = {"r12": float(self.momentum_offset[0]) * 1e-3 * plant.h0 * plant.length,
                                                 "r23": float(self.momentum_offset[1]) * 1e-3 * plant.h0 * plant.length}
        out["floquet_multipliers"] = [_c(v) for v in mult]
        out["max_abs_floquet_multiplier"] = law.max_abs_multiplier
        omega_b, kappa = law.bending
        out["bending"] = {"frequency_n": omega_b, "stiffness_per_gamma": kappa, "damper_amplitude": law.damper,
                          "predicted_amplitude_ratio_per_period":
                              math.exp(-2 * math.pi * abs(kappa) * law.damper / (4 * omega_b)) if omega_b else None}
        out["reduction_residuals"] = {**self.reduced.residuals, **self.sampled.residuals} if self.reduced else \
            dict(self.sampled.residuals)
        out["nonlinear"] = {"periods": self.hold_settings.periods, "last_periods": LAST_PERIODS, **self.worst,
                            "completed": all(c.metrics["completed"] for c in self.cases),
                            "cases": [c.to_dict() for c in self.cases]}
        if lazy or "open_loop" in self.__dict__:
            ol = self.open_loop
            out["open_loop"] = {"case": "in-plane", "completed_periods": float(ol.t_orbits[-1]),
                                "error": ol.error, "max_separation_error_m": _max_separation_error(plant, ol)}
        if lazy or "capture" in self.__dict__:
            out["capture"] = self.capture
        return out


def hold_errors(plant, run):
    """Separation error (the larger of r12's and r23's from the design at the same time) and craft 2's
    distance from the line 1-3 [m], at each sample of a held-shape run (its `TimeHistory`)."""
    length = plant.length
    s, u = run.x[:, 0:3] * length, run.x[:, 3:6] * length
    design = plant.design_state(run.t / plant.time)
    sep = np.maximum(np.abs(np.linalg.norm(s, axis=1) - np.linalg.norm(design[0:3], axis=0) * length),
                     np.abs(np.linalg.norm(u, axis=1) - np.linalg.norm(design[3:6], axis=0) * length))
    line = (s + u) / np.linalg.norm(s + u, axis=1)[:, None]
    off = s - np.sum(s * line, axis=1)[:, None] * line
    return sep, np.linalg.norm(off, axis=1)


def _max_separation_error(plant, run):
    s = np.linalg.norm(run.x[:, 0:3], axis=1) * plant.length
    u = np.linalg.norm(run.x[:, 3:6], axis=1) * plant.length
    d = plant.design_state(run.t / plant.time)
    return float(max(np.max(np.abs(s - np.linalg.norm(d[0:3], axis=0) * plant.length)),
                     np.max(np.abs(u - np.linalg.norm(d[3:6], axis=0) * plant.length))))


def _capture_limit(plant, case):
    """Largest multiple of the in-plane case searched: the separations stay above a fraction of their periapsis
    values, no craft moves by more than r12, the bend stays below 1.2 rad."""
    peri = np.asarray(plant.shape.periapsis)
    hi = math.inf
    for dr, r in zip((case.get("dr12", 0.0), case.get("dr23", 0.0)), peri):
        if dr < 0:
            hi = min(hi, (1 - CAPTURE_SEPARATION_FRACTION) * r / -dr)
    from .hold import perturbation_size

    size = perturbation_size(plant, **case)
    hi = min(hi, plant.length / size)
    if case.get("bend_in"):
        hi = min(hi, 1.2 / abs(case["bend_in"]))
    return hi


def analyze_control(design, charges, capture=None):
    """The `ControlResult` of an `InvariantDesign` with a ``[control]`` section.

    Parameters
    ----------
    design : InvariantDesign
    charges : ChargeDesign
        Its charge design (`lincoulomb.invariant.design_charges`).
    capture : bool, optional
        Run the capture search (default: the design's ``[hold] capture``).
    """
    from .control import (bryson_weights, controllability, lqr_design, periodic_controllability, reduced_model,
                          sampled_model, sampled_momentum_offset, sampled_spectral_radius, uncontrollable_summary)
    from .hold import design_hold_law, hold_metrics, hold_capture, perturbation_size, perturbed_state, \
        simulate_hold
    from .linearize import circular_model
    from .plant import ShapePlant

    s, h = design.control, design.hold
    shape = design.shape
    plant = ShapePlant(shape, tuple(charges.products))
    allowed = s.allowed_error(shape)
    try:
        from .hold import check_charge_bound

        if design.max_abs_charge is not None:
            check_charge_bound(plant, design.max_abs_charge)
    except ParameterError as exc:
        return ControlResult(s, h, plant, error=exc.message)
    with timed("control.law"):
        sm = sampled_model(plant, s.steps)
        weights = s.weights() or bryson_weights(plant, allowed, s.charge_margin)
        law = design_hold_law(plant, s.steps, allowed, s.charge_margin, design.max_abs_charge, s.method, weights,
                              s.momentum_feedforward, s.bending_damper, sampled=sm)
    reduced = continuous = radius = offset = None
    with timed("control.closed_loop"):
        if not shape.elliptic:
            model = circular_model(plant)
            report = controllability(model)
            uncontrollable = tuple(uncontrollable_summary(report))
            reachability = {"reachability_rank": report.kalman_rank, "reduced_rank": report.reduced_rank,
                            "phase_controllable": report.phase_controllable}
            reduced = reduced_model(model)
            continuous = lqr_design(reduced, *weights)
            radius = sampled_spectral_radius(reduced, continuous.gain, sm.dt)
            offset = sampled_momentum_offset(sm, law.gains[0])
        else:
            reachability = periodic_controllability(sm)
            uncontrollable = tuple(reachability["modes"])
    cases = h.cases()
    with timed("control.cases"):
        runs = simulate_hold(law, np.column_stack([perturbed_state(plant, **kw) for kw in cases.values()]),
                             h.periods)
    held = tuple(HoldCase(name, dict(kw), perturbation_size(plant, **kw), run, hold_metrics(law, run, LAST_PERIODS))
                 for (name, kw), run in zip(cases.items(), runs))

    @lru_cache(maxsize=1)
    def open_loop():
        with timed("control.open_loop"):
            return simulate_hold(law, perturbed_state(plant, **cases["in-plane"]), h.periods, open_loop=True)[0]

    @lru_cache(maxsize=1)
    @timed("control.capture")
    def search_capture():
        case = cases["in-plane"]
        hi = _capture_limit(plant, case)
        limits = {"max_separation_error_m": allowed, "max_collinearity_error_m": allowed}

        def scaled(a):
            return {k: a * v for k, v in case.items()}

        search = hold_capture(law, lambda a: perturbed_state(plant, **scaled(a)), 1.0, hi,
                                  periods=h.capture_periods, limits=limits)

        def size(a):
            return None if a is None else perturbation_size(plant, **scaled(a))

        return {"direction": "in-plane case", "periods": h.capture_periods, "criterion_m": allowed,
                "largest_perturbation_m": size(search["captured"]), "smallest_failed_m": size(search["failed"]),
                "search_limit_m": size(hi), "limited_by_search": search["failed"] is None,
                "scale": search["captured"], "runs": len(search["runs"])}

    searched = h.capture if capture is None else capture
    return ControlResult(s, h, plant, None, law, sm, uncontrollable, reachability, reduced, continuous, radius,
                         offset, held, open_loop, search_capture if searched else None)


def floquet_requirement(mu, limit, per):
    """The sampled closed loop's stability: largest |Floquet multiplier| ``mu`` below ``limit`` (1 when None)."""
    bound = 1.0 if limit is None else limit
    ok = mu < bound if limit is None else mu <= bound
    return Requirement("max_floquet_multiplier", mu, bound, ok, "" if ok else (
        f"the sampled closed loop {'is unstable' if mu >= 1 else 'decays too slowly'}: largest |Floquet "
        f"multiplier| {mu:.4g} per {per}, limit {bound:.4g}"), analysis="control.law")


def proof_requirements(cases, worst, specs, window, what, q_max, max_saturated_fraction, min_capture, capture):
    """The verdicts of a nonlinear proof of a held formation (its cases run on the sampled-data engine).

    Parameters
    ----------
    cases : sequence
        The proof's cases (``name`` and ``metrics``).
    worst : dict
        Worst metric over the cases (None where a case did not complete).
    specs : sequence of (metric key, requirement name, limit, unit, what it measures)
    window : str
        Over what the errors are measured ("the last 2 of 20 periods").
    what : str
        What is held ("held shape", "held tether").
    q_max : float
        The charge bound of the law [C].
    max_saturated_fraction, min_capture : float or None
        The optional limits on the saturated control steps and on the capture [m].
    capture : callable
        () -> the capture search's result (``largest_perturbation_m``), None when it is off; called only when
        ``min_capture`` is set (the search takes long).
    """
    out = []
    failed = [c for c in cases if not c.metrics["completed"]]
    for key, name, limit, unit, label in specs:
        if failed:
            out.append(Requirement(name, None, limit, False, f"the {failed[0].name} case did not complete: "
                                                             f"{failed[0].metrics['error']}", unit.strip(),
                                   "control.cases"))
            continue
        value = worst[key]
        case = max(cases, key=lambda c: c.metrics[key])
        ok = value <= limit
        out.append(Requirement(name, value, limit, ok, "" if ok else (
            f"the {what}'s {label} reaches {value:.3g}{unit} over {window} ({case.name} case), limit "
            f"{limit:.3g}{unit}"), unit.strip(), "control.cases"))
    peak = worst["max_abs_charge_uC"]
    if peak is not None:
        ok = peak <= q_max * 1e6 * (1 + 1e-9)
        out.append(Requirement("hold_max_abs_charge_uC", peak, q_max * 1e6, ok, "" if ok else
                               f"a charge reaches {peak:.6g} μC, above the bound {q_max * 1e6:.6g} μC", "μC",
                               "control.cases"))
    if max_saturated_fraction is not None:
        value = worst["saturated_fraction"]
        ok = value is not None and value <= max_saturated_fraction
        out.append(Requirement("hold_max_saturated_fraction", value, max_saturated_fraction, ok,
                               "" if ok else f"the allocation saturates in {value:.3g} of the control steps, "
                                             f"limit {max_saturated_fraction:.3g}", analysis="control.cases"))
    if min_capture is not None:
        capture = capture()
        value = None if capture is None else capture["largest_perturbation_m"]
        ok = value is not None and value >= min_capture
        detail = "" if ok else ("the capture search is off ([hold] capture = false)" if capture is None else
                                f"the loop captures the in-plane case up to {value or 0:.4g} m of initial "
                                f"displacement, below {min_capture:.4g} m")
        out.append(Requirement("min_capture_m", value, min_capture, ok, detail, "m", "control.capture"))
    return out


def hold_requirements(design, control):
    """The requirements of a held shape as `Requirement` objects (``[requirements]`` hold keys).

    Always: a law exists within the charge bound, the sampled closed loop is stable (largest |Floquet
    multiplier| below ``max_floquet_multiplier``, 1 by default), every case of the proof completes with
    the shape within the limits over its last periods and the charges within the bound. Optional: the
    saturated fraction and the capture limit.
    """
    if control.law is None:
        return [Requirement("hold_law", None, None, False, f"no hold law: {control.error}", analysis="control")]
    limits = design.hold_limits
    ratio, separation, collinearity = limits.resolved(design.shape, design.control)
    law = control.law
    specs = (("max_ratio_error", "hold_max_ratio_error", ratio, "", "ratio error"),
             ("max_separation_error_m", "hold_max_separation_error_m", separation, " m", "separation error"),
             ("max_collinearity_error_m", "hold_max_collinearity_error_m", collinearity, " m", "collinearity error"))
    window = f"the last {LAST_PERIODS:g} of {control.hold_settings.periods:g} periods"
    return [floquet_requirement(law.max_abs_multiplier, limits.max_floquet_multiplier, "period")] + \
        proof_requirements(control.cases, control.worst, specs, window, "held shape", law.q_max,
                           limits.max_saturated_fraction, limits.min_capture, lambda: control.capture)
