r"""Everything ``lincoulomb trio`` reports about a three-craft tether design, as one result object.

`analyze_trio` computes the equilibrium family and its member of least largest
charge (`lincoulomb.trio.charges`), the Hill-frame linear model checked by
finite differences, the open-loop stability of the in-plane and out-of-plane
blocks (eigenvalues and Routh-Hurwitz) with a mode table saying which modes the
gravity gradient restores and which need the charges, the LQR (continuous and
sampled) with its closed-loop stability, the nonlinear proof with point-mass
gravity (the perturbed cases of ``[hold]`` together through the batch runner, and
the open loop for comparison) and the capture limit. `TrioResult.to_dict` is the
JSON of ``lincoulomb trio --json``.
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
from ..core.verdict import Requirement, Verdict

__all__ = ["TrioCase", "TrioResult", "analyze_trio", "LAST_ORBITS"]

#: The proof's errors are measured over the last orbits of each run.
LAST_ORBITS = 2.0
#: The capture search stops where the in-plane case would bring a separation below this fraction of its value.
CAPTURE_SEPARATION_FRACTION = 0.2


def _c(z):
    z = complex(z)
    return [z.real, z.imag]


def _stability_dict(s):
    return {"characteristic_polynomial": s["characteristic_polynomial"], "eigenvalues": [_c(v) for v in s["eigenvalues"]],
            "max_real": s["max_real"], "rhp_eigenvalues": s["rhp_eigenvalues"], "routh_verdict": s["routh_verdict"],
            "routh_rhp_roots": s["routh_rhp_roots"]}


@dataclass(frozen=True)
class TrioCase:
    """One case of the nonlinear proof: its initial perturbation, size [m], run and metrics."""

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


@dataclass(frozen=True, repr=False)
class TrioResult(Verdict):
    """The analyses of a `TrioDesign` (module notes); ``law`` is None when no law fits the charge bound."""

    design: object
    equilibrium: object
    model: object
    fd_errors: dict
    open_in_plane: dict
    open_out_of_plane: dict
    modes: list
    factors: dict
    q_max: float
    law: object
    error: str | None
    closed_loop: dict | None
    cases: tuple
    run_open_loop: Callable[[], Any] | None = field(repr=False, compare=False)
    run_capture: Callable[[], dict | None] | None = field(repr=False, compare=False)
    requirements: tuple = ()

    @cached_property
    def open_loop(self) -> Any:
        """The in-plane case with the equilibrium charges held (the open loop), its `TimeHistory`."""
        return None if self.run_open_loop is None else self.run_open_loop()

    @cached_property
    def capture(self) -> dict | None:
        """The capture search along the in-plane case, None when it is off (``[hold] capture``)."""
        return None if self.run_capture is None else self.run_capture()

    @property
    def worst(self):
        """Worst value of each proof metric over the cases (None when a case did not complete)."""
        keys = ("max_separation_error_m", "max_ratio_error", "max_pitch_rad", "max_tilt_rad", "max_collinearity_error_m",
                "max_bend_in_plane_m", "max_bend_out_of_plane_m", "max_abs_charge_uC", "saturated_fraction",
                "unconverged_allocations")
        ok = all(c.metrics["completed"] for c in self.cases)
        return {k: (max(c.metrics[k] for c in self.cases) if ok and self.cases else None) for k in keys}

    @cached_property
    def case_errors(self):
        """`lincoulomb.trio.nonlinear.hold_errors` of each case's run, in the order of ``cases``."""
        from .nonlinear import hold_errors

        return tuple(hold_errors(self.design.tether, case.run) for case in self.cases)

    @cached_property
    def open_loop_errors(self):
        """`lincoulomb.trio.nonlinear.hold_errors` of the open-loop run."""
        from .nonlinear import hold_errors

        return hold_errors(self.design.tether, self.open_loop)

    @property
    def computed(self):
        """The analyses computed so far."""
        return ("equilibrium", "linear") + (("control", "cases") if self.law is not None else ()) + tuple(
            n for n in ("open_loop", "capture") if n in self.__dict__)

    def summary(self):
        """The figures of ``lincoulomb check``: those of ``lincoulomb trio --json`` but the open loop and the capture
        search, unless a verdict computed them."""
        return {k: v for k, v in self.to_dict(lazy=False).items()
                if k not in ("passed", "failures", "requirements", "checks")}

    def metrics(self):
        """Every figure of the report."""
        return self.summary()

    def to_dict(self, lazy=True):
        t, d = self.design.tether, self.design
        out = {"passed": self.passed, "failures": [r.detail for r in self.failures], "design": d.name,
               "kind": "trio", "masses_kg": list(t.masses), "separations_m": list(t.separations), "chi": t.chi,
               "positions_m": t.positions, "orbit_rate_rad_s": t.orbit_rate, "orbit_radius_m": t.orbit_radius,
               "orbit_period_s": t.orbit_period, "coulomb_constant": t.coulomb_constant,
               "equilibrium": self.equilibrium.to_dict(),
               "linear": {"states": "s = r2 - r1, u = r3 - r2 in the Hill frame (radial, along-track, orbit normal) "
                                    "and their rates; lengths in r12, time in 1/Omega; inputs: the products over "
                                    f"{self.model.product_scale:.6g} C^2",
                          "finite_difference_check": self.fd_errors,
                          "in_plane": _stability_dict(self.open_in_plane),
                          "out_of_plane": _stability_dict(self.open_out_of_plane),
                          "two_craft_factors": self.factors,
                          "modes": [{**m, "eigenvalue": _c(m["eigenvalue"])} for m in self.modes]},
               "charge_bound_uC": self.q_max * 1e6}
        c = d.control
        ctl = {"law": None, "designed": self.law is not None, "error": self.error, "steps_per_orbit": c.steps,
               "control_period_s": t.orbit_period / c.steps,
               "weights": "given" if c.q_weights is not None else "Bryson",
               "max_separation_error_m": c.max_separation_error, "max_along_track_error_m": c.along_track_error,
               "charge_margin": c.charge_margin}
        if self.law is not None:
            law = self.law
            ctl.update({
                "law": "discrete LQR (python-control dlqr on the c2d zero-order-hold model) of the in-plane state",
                "units": "state z: (s_x, s_y, u_x, u_y and rates) minus the equilibrium, lengths in r12 "
                         f"({t.length:g} m), time in 1/Omega; input dp: products over {self.model.product_scale:.6g} "
                         "C^2; dp = -K z",
                "gain": law.gain, "continuous_gain": law.continuous_gain,
                "uncontrollable": [{"eigenvalue": _c(m["eigenvalue"]), "mode": m["mode"], "held_by": m["held_by"]}
                                   for m in self.modes if not m["pbh_controllable"]],
                "continuous_lqr": {"poles": [_c(v) for v in law.poles], "slowest_decay": float(-np.max(law.poles.real)),
                                   "routh": self.closed_loop, "sampled_spectral_radius_per_step":
                                       law.continuous_sampled_radius},
                "closed_loop_eigenvalues": [_c(v) for v in np.log(law.discrete_eigenvalues.astype(complex)) / law.dt],
                "closed_loop_eigenvalues_per_step": [_c(v) for v in law.discrete_eigenvalues],
                "floquet_multipliers": [_c(v) for v in law.multipliers],
                "max_abs_floquet_multiplier": law.max_abs_multiplier,
                "nonlinear": {"orbits": d.hold.orbits, "periods": d.hold.orbits, "last_orbits": LAST_ORBITS,
                              **self.worst, "completed": all(k.metrics["completed"] for k in self.cases),
                              "cases": [k.to_dict() for k in self.cases]},
                })
            if lazy or "open_loop" in self.__dict__:
                ctl["open_loop"] = {"case": "in-plane", "completed_orbits": float(self.open_loop.t_orbits[-1]),
                                    "error": self.open_loop.error}
            if lazy or "capture" in self.__dict__:
                ctl["capture"] = self.capture
        out["control"] = ctl
        out["requirements"] = [r.to_dict() for r in self.requirements]
        return out


def _capture_limit(tether, case):
    from .nonlinear import perturbation_size

    hi = math.inf
    for dr, r in zip((case.get("dr12", 0.0), case.get("dr23", 0.0)), tether.separations):
        if dr < 0:
            hi = min(hi, (1 - CAPTURE_SEPARATION_FRACTION) * r / -dr)
    hi = min(hi, tether.length / perturbation_size(tether, **case))
    for key in ("psi", "bend_in"):
        if case.get(key):
            hi = min(hi, 1.2 / abs(case[key]))
    return hi


def analyze_trio(design, capture=None):
    """Analyse a `TrioDesign` (module notes); ``capture`` overrides the design's ``[hold] capture``."""
    from .control import bryson_weights, check_charge_bound, lqr_law
    from .charges import equilibrium
    from .linear import IN_PLANE, OUT_OF_PLANE, finite_difference_model, hill_model, mode_table, stability, \
        two_craft_factors
    from .nonlinear import initial_state, trio_capture, metrics, nonlinear_model, perturbation_size, simulate

    t, c, h = design.tether, design.control, design.hold
    with timed("equilibrium"):
        eq = equilibrium(t)
    model = hill_model(t, eq.products)
    a, b = model.linearize()
    a_fd, b_fd = finite_difference_model(model)
    fd = {"A": float(np.max(np.abs(a - a_fd)) / np.max(np.abs(a))),
          "B": float(np.max(np.abs(b - b_fd)) / np.max(np.abs(b)))}
    open_in, open_out = stability(a, idx=IN_PLANE), stability(a, idx=OUT_OF_PLANE)
    modes = mode_table(a, b, t.chi)
    factors = two_craft_factors(a)
    q_max = design.max_abs_charge if design.max_abs_charge is not None else (1 + c.charge_margin) * eq.max_abs_charge
    requirements = []
    if design.max_abs_charge is not None:
        ok = eq.max_abs_charge <= design.max_abs_charge
        requirements.append(Requirement(
            "max_abs_charge_uC", eq.max_abs_charge * 1e6, design.max_abs_charge * 1e6, ok,
            "" if ok else f"the least largest equilibrium charge {eq.max_abs_charge * 1e6:.6g} μC exceeds the bound",
            "μC", "equilibrium"))
    try:
        check_charge_bound(eq, q_max)
    except ParameterError as exc:
        requirements.append(Requirement("hold_law", None, None, False, f"no hold law: {exc.message}",
                                        analysis="control"))
        return TrioResult(design, eq, model, fd, open_in, open_out, modes, factors, q_max, None, exc.message, None, (),
                          None, None, tuple(requirements))
    weights = (np.diag(c.q_weights), np.diag(c.r_weights)) if c.q_weights is not None else \
        bryson_weights(t, eq.charges, model.product_scale, c.max_separation_error, c.along_track_error,
                       c.charge_margin)
    with timed("control.law"):
        law = lqr_law(model, weights, c.steps, q_max)
    k_full = law.continuous_gain
    with timed("control.closed_loop"):
        closed = stability(a, b, k_full)
    closed = {key: closed[key] for key in ("characteristic_polynomial", "routh_verdict", "routh_rhp_roots",
                                           "max_real")}
    nl = nonlinear_model(t, model.product_scale)
    cases = h.cases()
    with timed("control.cases"):
        runs = simulate(nl, law, eq, np.column_stack([initial_state(t, **kw) for kw in cases.values()]), h.orbits)
    held = tuple(TrioCase(name, dict(kw), perturbation_size(t, **kw), run, metrics(t, run, LAST_ORBITS))
                 for (name, kw), run in zip(cases.items(), runs))
    @lru_cache(maxsize=1)
    def open_loop():
        with timed("control.open_loop"):
            return simulate(nl, law, eq, initial_state(t, **cases["in-plane"]), h.orbits, open_loop=True)[0]

    sep, pitch, bend = design.limits.resolved(t, c)

    @lru_cache(maxsize=1)
    @timed("control.capture")
    def search_capture():
        case = cases["in-plane"]
        hi = _capture_limit(t, case)

        def scaled(s):
            return {k: s * v for k, v in case.items()}

        search = trio_capture(nl, law, eq, lambda s: initial_state(t, **scaled(s)), 1.0, hi, h.capture_orbits,
                                  limits={"max_separation_error_m": sep, "max_pitch_rad": pitch,
                                          "max_bend_in_plane_m": bend})

        def size(s):
            return None if s is None else perturbation_size(t, **scaled(s))

        return {"direction": "in-plane case", "orbits": h.capture_orbits,
                "criterion": {"max_separation_error_m": sep, "max_pitch_rad": pitch, "max_bend_in_plane_m": bend},
                "largest_perturbation_m": size(search["captured"]), "smallest_failed_m": size(search["failed"]),
                "search_limit_m": size(hi), "limited_by_search": search["failed"] is None,
                "scale": search["captured"], "runs": len(search["runs"])}

    searched = h.capture if capture is None else capture
    parts = (design, eq, model, fd, open_in, open_out, modes, factors, q_max, law, None, closed, held, open_loop,
             search_capture if searched else None)
    requirements.extend(_hold_requirements(design, TrioResult(*parts), sep, pitch, bend))
    return TrioResult(*parts, tuple(requirements))


def _hold_requirements(design, result, sep, pitch, bend):
    from ..invariant.closedloop import floquet_requirement, proof_requirements

    limits, law = design.limits, result.law
    verdict = result.closed_loop["routh_verdict"]
    out = [floquet_requirement(law.max_abs_multiplier, limits.max_floquet_multiplier, "orbit"),
           Requirement("closed_loop_routh", verdict, "stable", verdict == "stable", "" if verdict == "stable"
                       else f"the continuous LQR closed loop is {verdict} by Routh-Hurwitz",
                       analysis="control.closed_loop")]
    specs = (("max_separation_error_m", "hold_max_separation_error_m", sep, " m", "separation error"),
             ("max_pitch_rad", "hold_max_pitch_rad", pitch, " rad", "pitch psi"),
             ("max_bend_in_plane_m", "hold_max_bend_m", bend, " m", "in-plane bend"))
    window = f"the last {LAST_ORBITS:g} of {design.hold.orbits:g} orbits"
    return out + proof_requirements(result.cases, result.worst, specs, window, "held tether", law.q_max,
                                    limits.max_saturated_fraction, limits.min_capture, lambda: result.capture)
