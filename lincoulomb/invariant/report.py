"""The report sections of a three-craft collinear invariant shape (Hogan & Schaub 2010), held or not.

Every number comes from the design's `lincoulomb.invariant.analysis.InvariantResult`.
"""

from ..core.document import Figure, Section, Table
from ..core.fmt import vector
from .plots import (deviation_figure, gamma_figure, hold_charge_figure, hold_error_figure, separation_figure,
                    trajectory_figure)

__all__ = ["sections"]


def sections(result, progress):
    """The sections of an invariant-shape report, from its `InvariantResult`."""
    design = result.design
    d = result.to_dict()
    progress.step("figures")
    shape = design.shape
    out = []
    out.append(Section("Shape and orbit").add(Table(("quantity", "value"), (
        ("masses m1, m2, m3", f"{vector(d['masses_kg'])} kg"),
        ("shape ratio χ = r23/r12", f"{d['chi']:.6g}"),
        ("separations r12, r23 (apoapsis)", f"{vector(d['separations_m']['apoapsis'])} m"),
        ("separations r12, r23 (periapsis)", f"{vector(d['separations_m']['periapsis'])} m"),
        ("period", f"{d['period_s']:.6g} s (n = {d['mean_motion_rad_s']:.6g} rad/s), e = {d['eccentricity']:.4g}"),
        ("semi-major axes a1, a2, a3", f"{vector(d['semi_major_axes_m'])} m"),
        ("Debye length", "none" if d["debye_length_m"] is None else f"{d['debye_length_m']:g} m"),
    ))))
    gc = d["gamma_check"]
    out.append(Section("Charge design").add(
        Table(("quantity", "value"), (
            ("nominal products Q12, Q13, Q23 (Eq. 23)", f"{vector(d['charge_products_nominal_C2'], '.6e')} C²"),
            ("null vector (Eq. 24)", vector(d["null_vector"])),
            ("γ of least largest charge (Eq. 29)", f"{d['gamma']:.6e} C²"),
            ("γ by independent bracketing search", f"{gc['bracketing_gamma_C2']:.6e} C² (largest charge agrees to "
                                                   f"{abs(gc['relative_difference']):.1e})"),
            ("products Q12, Q13, Q23", f"{vector(d['charge_products_C2'], '.6e')} C²"),
            ("charges q1, q2, q3", f"{vector(d['charges_uC'])} μC"),
            ("largest |q|", f"{d['max_abs_charge_uC']:.6g} μC"),
        )),
        Figure("gamma.png", gamma_figure(result.charges, design.max_abs_charge, design.name),
               "The reality condition Q12 Q13 Q23 and the charge magnitudes with their L∞ norm against γ "
               "(Figs. 6, 7, 9). Look at the marked minimum of the L∞ norm inside the admissible intervals: it is "
               "the γ the design uses.")))
    if d["charge_bound"] is not None:
        out[-1].add(f"Charge bound: {d['charge_bound']['message']}")
    v = result.verification
    if v is not None:
        vd = d["verification"]
        s = vd["stability"]
        ok = all(r["passed"] for r in d["requirements"] if r["name"].startswith("max_"))
        out.append(Section("Nonlinear verification").add(
            f"CasADi CVODES integration of Eq. (4) over {vd['periods']:g} periods centred on the design state: "
            f"|r23/r12 − χ| ≤ {vd['max_ratio_error']:.3g}, collinearity error ≤ {vd['max_collinearity_error_m']:.3g} m, "
            f"separation error ≤ {vd['max_separation_error_m']:.3g} m, relative energy drift "
            f"{vd['max_energy_drift_rel']:.2g}. The shape is open-loop "
            f"{'unstable' if s['unstable'] else 'not unstable'}: Floquet multiplier {s['max_floquet_multiplier']:.4g} "
            f"per period (e-folding time {s['e_folding_time_periods']:.3g} periods): any departure, even round-off, "
            "grows at that rate, so the check integrates a window centred on the design state (forward and "
            "backward) and a mission needs feedback to hold the shape.",
            Figure("trajectories.png", trajectory_figure(shape, v.window, design.name),
                   "The craft orbits about the centre of mass with the line joining them at several instants "
                   "(Figs. 8 and 10). Look at the lines: "
                   + ("the three craft stay collinear." if ok else "the craft leave the line (the check fails).")),
            Figure("separations.png", separation_figure(shape, v.window, design.name),
                   "r12 and r23 against time, simulated against designed. Look at the ratio: "
                   + ("r23 follows r12 by χ." if ok else "it departs from χ (the check fails).")),
            Figure("deviations.png", deviation_figure(shape, v, design.name),
                   "Departures from the design against time with the growth the Floquet multiplier predicts. Look "
                   "at their slope: it is the open-loop instability, not an integration error.")))
    if result.control is not None:
        out.append(_control_section(design, result.control, d["control"]))
    return out


def _cx(pair, spec=".4g"):
    re, im = (v + 0.0 for v in pair)     # no "-0"
    re = 0.0 if abs(re) < 1e-12 else re
    return f"{re:{spec}}" if abs(im) < 1e-12 else f"{re:{spec}} {'+' if im >= 0 else '−'} {abs(im):{spec}}j"


def _perturbation(p):
    names = {"dr12": ("δr12", 1.0, " m"), "dr23": ("δr23", 1.0, " m"), "bend_in": ("bend", 1e3, " mrad"),
             "bend_out": ("out-of-plane bend", 1e3, " mrad"), "dh": ("ΔH/H0", 1.0, "")}
    return ", ".join(f"{names[k][0]} {v * names[k][1]:.3g}{names[k][2]}" for k, v in p.items() if v)


def _control_section(design, control, c):
    """The held shape: what charges can control, the law, its stability, the nonlinear proof and the capture."""
    section = Section("Charge feedback: holding the shape")
    if not c["designed"]:
        return section.add(f"No hold law can be designed: {c['error']}.")
    shape = design.shape
    kind = "circular" if not shape.elliptic else "elliptic"
    names = sorted({m["direction"] for m in c["uncontrollable"]})
    section.add(
        "Internal (Coulomb) forces cannot change the total angular momentum, and at a collinear shape every Coulomb "
        "force lies along the line, so the charges cannot act out of the spin plane at first order. The linear model "
        "(CasADi Jacobian of the same equations the verification integrates, with the three charge products as "
        f"inputs) reaches {c['reachability_rank']} of its 12 states; uncontrollable: {', '.join(names)}. The spin "
        "phase is a symmetry, not an uncontrollable mode: no shape coordinate depends on it, so the law ignores it. "
        f"The in-plane shape (r12, r23, the in-plane bend and their rates) is controllable (rank {c['reduced_rank']} "
        "of 6) and is what the law holds.")
    rows = [(m["direction"], _cx(m["eigenvalue"]) + " n" if "eigenvalue" in m else _cx(m["floquet_multiplier"]),
             ", ".join(f"{k} {_cx(v, '.3g')}" for k, v in m["left_vector"].items()))
            for m in c["uncontrollable"]]
    section.add(Table(("uncontrollable direction", "eigenvalue" if kind == "circular" else "Floquet multiplier",
                       "left eigenvector (shape coordinates)"), tuple(rows)))
    law_rows = [("law", c["law"]),
                ("control period", f"{c['control_period_s']:.6g} s ({c['steps_per_period']} steps per period)"),
                ("weights", f"{c['weights']}: separation error {c['max_separation_error_m']:.3g} m, charge margin "
                            f"{c['charge_margin']:.3g}" if c["weights"] == "Bryson" else "given (q_diag, r_diag)"),
                ("charge bound", f"{c['charge_bound_uC']:.6g} μC"),
                ("angular-momentum feed-forward", "on" if c["momentum_feedforward"] else "off"),
                ("out-of-plane bending damper", f"{c['bending_damper']:.3g} of the charge margin, predicted amplitude "
                                                f"ratio {c['bending']['predicted_amplitude_ratio_per_period']:.4g} "
                                                "per period" if c["bending_damper"] else "off"),
                ("largest |Floquet multiplier|, sampled closed loop", f"{c['max_abs_floquet_multiplier']:.4g} per "
                                                                       "period")]
    if kind == "circular":
        cl = c["continuous_lqr"]
        law_rows += [("continuous LQR poles (python-control lqr)",
                      ", ".join(_cx(p) for p in cl["poles"] if p[1] >= 0) + " n"),
                     ("continuous gain flown every control period",
                      f"spectral radius {cl['sampled_spectral_radius_per_step']:.4g} per step: "
                      + ("stable" if cl["stable_when_sampled"] else "unstable, hence the discrete LQR")),
                     ("discrete closed-loop eigenvalues (continuous equivalents)",
                      ", ".join(_cx(p) for p in c["closed_loop_eigenvalues"] if p[1] >= 0) + " n"),
                     ("shape offset per 1e-3 angular-momentum mismatch, without feed-forward",
                      f"{c['momentum_offset_m_per_1e-3']['r12'] * 1e3:.4g} mm (r12), "
                      f"{c['momentum_offset_m_per_1e-3']['r23'] * 1e3:.4g} mm (r23)")]
    else:
        law_rows.append(("design", "a DARE per phase on the exact one-step maps (python-control dlqr); stability "
                                   "from the multipliers of the periodic closed loop" if c["method"] == "frozen" else
                                   "exact periodic LQR (dlqr on the cyclic reformulation)"))
    section.add(Table(("quantity", "value"), tuple(law_rows)))
    nl = c["nonlinear"]
    section.add(
        f"Nonlinear proof: the three craft integrated with CasADi CVODES under the sampled law for {nl['periods']:g} "
        f"periods from each perturbed state; errors over the last {nl['last_periods']:g} periods, charges over the "
        "whole run.",
        Table(("case", "initial perturbation", "separation [m]", "line distance [m]", "in plane [m]", "|r23/r12 − χ|",
               "peak |q| [μC]", "saturated"),
              tuple((k["name"], _perturbation(k["perturbation"]), "stopped" if not k["completed"] else
                     f"{k['max_separation_error_m']:.3g}", f"{k['max_collinearity_error_m']:.3g}",
                     f"{k['max_collinearity_in_plane_m']:.3g}", f"{k['max_ratio_error']:.3g}",
                     f"{k['max_abs_charge_uC']:.6g}", f"{100 * k['saturated_fraction']:.3g} %")
                    for k in nl["cases"])))
    ol = c["open_loop"]
    cap = c["capture"]
    if cap is None:
        capture = "The capture search is off."
    elif cap["largest_perturbation_m"] is None:
        capture = "Not even the in-plane case is captured."
    else:
        capture = (f"Scaled up, the in-plane case is captured (errors within {cap['criterion_m']:g} m over the last "
                   f"of {cap['periods']:g} periods) up to {cap['largest_perturbation_m']:.4g} m of initial craft "
                   "displacement"
                   + (" (the search limit)." if cap["limited_by_search"]
                      else f"; it fails at {cap['smallest_failed_m']:.4g} m."))
    section.add(
        "Open loop from the in-plane case the errors grow by the Floquet multiplier every period"
        + (f" until {ol['error']}." if ol["error"] else ".") + " " + capture,
        Figure("hold_errors.png", hold_error_figure(control, design.name),
               "Separation error and craft 2's distance from the line 1-3 of every case, closed loop (solid) against "
               "the open loop from the in-plane case (dashed). Look at the closed loop: the in-plane errors fall to "
               "round-off within a few periods, while the out-of-plane bend, which no charge controls at first order, "
               + ("decays only slowly under the bending damper." if c["bending_damper"] else "keeps its amplitude.")),
        Figure("hold_charges.png", hold_charge_figure(control, design.name),
               "The three charges of the last case against the bound (dashed) and the design charges (dotted). Look "
               "at the margin: "
               + ("the charges stay inside the bound." if nl["cases"][-1]["saturated_fraction"] == 0 else
                  "the allocation saturates at the marked steps (OSQP realizes the nearest products).")))
    return section

