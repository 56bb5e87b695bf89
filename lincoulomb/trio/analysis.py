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
from dataclasses import dataclass

import numpy as np

from ..core.errors import ParameterError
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


@dataclass(frozen=True)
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
    open_loop: object
    capture: dict | None
    requirements: tuple

    @property
    def worst(self):
        """Worst value of each proof metric over the cases (None when a case did not complete)."""
        keys = ("max_separation_error_m", "max_ratio_error", "max_pitch_rad", "max_tilt_rad", "max_collinearity_error_m",
                "max_bend_in_plane_m", "max_bend_out_of_plane_m", "max_abs_charge_uC", "saturated_fraction")
        ok = all(c.metrics["completed"] for c in self.cases)
        return {k: (max(c.metrics[k] for c in self.cases) if ok and self.cases else None) for k in keys}

    @property
    def computed(self):
        """The analyses computed (all of them, when the result is made)."""
        return ("equilibrium", "linear") + (("control",) if self.law is not None else ()) + (
            ("capture",) if self.capture is not None else ())

    def summary(self):
        """The figures of ``lincoulomb check`` (those of the kind's own command with ``--json``)."""
        return {k: v for k, v in self.to_dict().items() if k not in ("passed", "failures", "requirements", "checks")}

    def metrics(self):
        """Every figure of the report."""
        return self.summary()

    def to_dict(self):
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
                "open_loop": {"case": "in-plane", "completed_orbits": float(self.open_loop.t_orbits[-1]),
                              "error": self.open_loop.error},
                "capture": self.capture})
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
    from .nonlinear import initial_state, largest_captured, metrics, nonlinear_model, perturbation_size, simulate

    t, c, h = design.tether, design.control, design.hold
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
    law = lqr_law(model, weights, c.steps, q_max)
    k_full = law.continuous_gain
    closed = stability(a, b, k_full)
    closed = {key: closed[key] for key in ("characteristic_polynomial", "routh_verdict", "routh_rhp_roots",
                                           "max_real")}
    nl = nonlinear_model(t, model.product_scale)
    cases = h.cases()
    runs = simulate(nl, law, eq, np.column_stack([initial_state(t, **kw) for kw in cases.values()]), h.orbits)
    held = tuple(TrioCase(name, dict(kw), perturbation_size(t, **kw), run, metrics(t, run, LAST_ORBITS))
                 for (name, kw), run in zip(cases.items(), runs))
    open_loop = simulate(nl, law, eq, initial_state(t, **cases["in-plane"]), h.orbits, open_loop=True)[0]
    sep, pitch, bend = design.limits.resolved(t, c)
    found = None
    if h.capture if capture is None else capture:
        case = cases["in-plane"]
        hi = _capture_limit(t, case)

        def scaled(s):
            return {k: s * v for k, v in case.items()}

        search = largest_captured(nl, law, eq, lambda s: initial_state(t, **scaled(s)), 1.0, hi, h.capture_orbits,
                                  limits={"max_separation_error_m": sep, "max_pitch_rad": pitch,
                                          "max_bend_in_plane_m": bend})

        def size(s):
            return None if s is None else perturbation_size(t, **scaled(s))

        found = {"direction": "in-plane case", "orbits": h.capture_orbits,
                 "criterion": {"max_separation_error_m": sep, "max_pitch_rad": pitch, "max_bend_in_plane_m": bend},
                 "largest_perturbation_m": size(search["captured"]), "smallest_failed_m": size(search["failed"]),
                 "search_limit_m": size(hi), "limited_by_search": search["failed"] is None,
                 "scale": search["captured"], "runs": len(search["runs"])}
    result = TrioResult(design, eq, model, fd, open_in, open_out, modes, factors, q_max, law, None, closed, held,
                        open_loop, found, ())
    requirements.extend(_hold_requirements(design, result, sep, pitch, bend))
    return TrioResult(design, eq, model, fd, open_in, open_out, modes, factors, q_max, law, None, closed, held,
                      open_loop, found, tuple(requirements))


def _hold_requirements(design, result, sep, pitch, bend):
    limits, law = design.limits, result.law
    out = []
    mu_limit = 1.0 if limits.max_floquet_multiplier is None else limits.max_floquet_multiplier
    mu = law.max_abs_multiplier
    ok = mu < mu_limit if limits.max_floquet_multiplier is None else mu <= mu_limit
    out.append(Requirement("max_floquet_multiplier", mu, mu_limit, ok, "" if ok else
                                 f"the sampled closed loop {'is unstable' if mu >= 1 else 'decays too slowly'}: "
                                 f"largest |Floquet multiplier| {mu:.4g} per orbit, limit {mu_limit:.4g}",
                                 analysis="control.law"))
    verdict = result.closed_loop["routh_verdict"]
    out.append(Requirement("closed_loop_routh", verdict, "stable", verdict == "stable", "" if verdict == "stable"
                                 else f"the continuous LQR closed loop is {verdict} by Routh-Hurwitz",
                                 analysis="control.closed_loop"))
    failed = [k for k in result.cases if not k.metrics["completed"]]
    worst = result.worst
    for key, name, limit, unit in (("max_separation_error_m", "hold_max_separation_error_m", sep, " m"),
                                   ("max_pitch_rad", "hold_max_pitch_rad", pitch, " rad"),
                                   ("max_bend_in_plane_m", "hold_max_bend_m", bend, " m")):
        if failed:
            out.append(Requirement(name, None, limit, False, f"the {failed[0].name} case did not complete: "
                                                             f"{failed[0].metrics['error']}", unit.strip(),
                                   "control.cases"))
            continue
        value = worst[key]
        case = max(result.cases, key=lambda k: k.metrics[key])
        ok = value <= limit
        what = {"max_separation_error_m": "separation error", "max_pitch_rad": "pitch psi",
                "max_bend_in_plane_m": "in-plane bend"}[key]
        out.append(Requirement(name, value, limit, ok, "" if ok else (
            f"the held tether's {what} reaches {value:.3g}{unit} over the last {LAST_ORBITS:g} of "
            f"{design.hold.orbits:g} orbits ({case.name} case), limit {limit:.3g}{unit}"), unit.strip(), "control.cases"))
    peak = worst["max_abs_charge_uC"]
    if peak is not None:
        ok = peak <= law.q_max * 1e6 * (1 + 1e-9)
        out.append(Requirement("hold_max_abs_charge_uC", peak, law.q_max * 1e6, ok, "" if ok else
                               f"a charge reaches {peak:.6g} μC, above the bound {law.q_max * 1e6:.6g} μC", "μC",
                               "control.cases"))
    if limits.max_saturated_fraction is not None:
        value = worst["saturated_fraction"]
        ok = value is not None and value <= limits.max_saturated_fraction
        out.append(Requirement("hold_max_saturated_fraction", value, limits.max_saturated_fraction, ok,
                               "" if ok else f"the allocation saturates in {value:.3g} of the control steps, "
                                             f"limit {limits.max_saturated_fraction:.3g}", analysis="control.cases"))
    if limits.min_capture is not None:
        cap = result.capture
        value = None if cap is None else cap["largest_perturbation_m"]
        ok = value is not None and value >= limits.min_capture
        detail = "" if ok else ("the capture search is off ([hold] capture = false)" if cap is None else
                                f"the loop captures the in-plane case up to {value or 0:.4g} m of initial "
                                f"displacement, below {limits.min_capture:.4g} m")
        out.append(Requirement("min_capture_m", value, limits.min_capture, ok, detail, "m", "control.capture"))
    return out
