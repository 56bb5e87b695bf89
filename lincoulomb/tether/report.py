"""The report sections of a two-craft tether (Natarajan & Schaub 2006).

Every number comes from the design's `lincoulomb.tether.analysis.TetherAnalysis`;
this module only arranges the results into sections and says what each figure
shows, with captions that follow the numbers.
"""

import numpy as np
import sympy as sp

from ..core.document import Equation, Figure, Section, Table
from ..core.fmt import num, verdict
from ..lti.symbolic import to_sympy
from .laws.pd import PDLaw
from .libration_plots import libration_figure, libration_frontier_figure
from .mpc_plots import mpc_capture_figure
from .reconfigure_plots import reconfiguration_figure
from .plots import (bode_nyquist_figure, pole_map_figure, residual_figure, response_figure, rootlocus_figure,
                    saturation_figure, stability_region_figure)
from .polynomial import pd_characteristic_polynomial

__all__ = ["steps", "sections", "comparison_section"]


def steps(design):
    """Progress steps `sections` announces (the saturation step only with a charge bound)."""
    bounded = design.max_abs_charge is not None
    return 6 + bounded + (bounded and design.law.name == "mpc") + (design.libration is not None) + (design.manoeuvre is not None)


def _polynomial_latex(coefficients, variable=r"\lambda"):
    terms = []
    degree = len(coefficients) - 1
    for k, c in enumerate(coefficients):
        power = degree - k
        c = sp.factor(c)
        if c == 0:
            continue
        text = sp.latex(c)
        if isinstance(c, sp.Add):
            text = rf"\left({text}\right)"
        mono = "" if power == 0 else (variable if power == 1 else f"{variable}^{{{power}}}")
        if text == "1" and mono:
            text = ""
        terms.append(f"{text} {mono}".strip())
    return " + ".join(terms).replace("+ -", "- ")


def _parameters(design):
    f = design.formation
    q1, q2 = f.reference_charges
    rows = [
        ("masses m1, m2", f"{f.m1:g} kg, {f.m2:g} kg"),
        ("reference separation L_ref", f"{f.separation:g} m"),
        ("orbit rate Ω", f"{f.orbit_rate:.6g} rad/s (period {f.orbit_period / 3600:.4f} h)"),
        ("orbit radius r_c = (μ/Ω²)^(1/3)", f"{f.orbit_radius / 1e3:.6g} km"),
        ("Coulomb constant k_c", f"{f.coulomb_constant:.4g} N m²/C²"),
        ("Debye length", "none (vacuum)" if f.debye_length is None else f"{f.debye_length:g} m"),
        ("Debye shielding (debye_model)", "e^(−L/λ), the paper's Eq. (2)" if f.debye_model == "paper"
         else "(1 + L/λ) e^(−L/λ), the force of a shielded charge"),
        ("Q_ref, Eq. (7)", f"{f.reference_charge_product * 1e12:.6g} μC²"),
        ("reference charges q1, q2, Eqs. (21)-(22)", f"{q1 * 1e6:.5g} μC, {q2 * 1e6:.5g} μC"),
        ("charge law", design.law.describe()),
        ("initial state", f"δL = {design.initial.dL:g} m, ψ = {design.initial.psi:g} rad, θ = {design.initial.theta:g} "
                          f"rad, rates {design.initial.dL_dot:g} m/s, {design.initial.psi_dot:g} rad/s, "
                          f"{design.initial.theta_dot:g} rad/s"),
        ("charge bound", "none" if design.max_abs_charge is None else f"|q| ≤ {design.max_abs_charge * 1e6:g} μC"),
        ("simulation", f"{design.simulation.orbits:g} orbits, reference charge {design.simulation.reference_charge}, "
                       + ("continuous control" if design.simulation.control_period is None
                          else f"control held every {design.simulation.control_period:g} s")),
    ]
    return Section("Design and derived quantities").add(Table(("quantity", "value"), tuple(rows)))


def _stability(design, check):
    section = Section("Characteristic polynomial and Routh–Hurwitz conditions")
    law = design.law
    d = check.to_dict()
    if isinstance(law, PDLaw):
        symbolic = [to_sympy(c) for c in pd_characteristic_polynomial()]
        section.add("The closed loop of the coupled ψ–δL motion under the PD law, derived in CasADi as "
                    "det(λI − A_cl) in the nondimensional gains C1 = C̃1, C2 = C̃2 (Eq. 44):",
                    Equation(_polynomial_latex(symbolic) + " = 0"))
        routh = check.symbolic_routh
        rows = []
        degree = len(routh.first_column) - 1
        for k, (entry, value) in enumerate(zip(routh.first_column, check.routh.first_column)):
            rows.append((f"s^{degree - k}", str(sp.factor(sp.cancel(to_sympy(entry)))), f"{value:.6g}"))
        section.add("First column of the Routh array, symbolic and at the design's gains:",
                    Table(("row", "first-column entry", "value"), tuple(rows)))
        section.add("All entries positive is equivalent to (Eq. 45):",
                    Equation(r" \quad ".join(sp.latex(r) for r in routh.reduced)))
        margin1, margin2 = law.c1 - 9.0, law.c2
        section.add(f"The design's gains C̃1 = {law.c1:.6g} and C̃2 = {law.c2:.6g} stand {margin1:+.4g} and "
                    f"{margin2:+.4g} from the boundaries C̃1 = 9 and C̃2 = 0: "
                    f"**{d['routh_hurwitz']['verdict']}** ({'; '.join(d['routh_hurwitz']['reasons'])}).")
    else:
        section.add("Characteristic polynomial of the closed loop, highest power first: "
                    + ", ".join(f"{c:.6g}" for c in check.polynomial) + ".")
        section.add(Table(("Routh condition", "value"),
                          tuple((c, f"{v:.6g}") for c, v in zip(check.symbolic_conditions(), check.routh.conditions))))
        section.add(f"Verdict: **{d['routh_hurwitz']['verdict']}**.")
    return section


def _margin_sentence(check):
    m = check.figures.margins
    d = check.to_dict()
    if not np.isfinite(m.gain_margin_lower):
        return ("The closed loop is not asymptotically stable, so the crossings below are no margins: gain "
                f"{num(m.gain_margin_db, '.2f')} dB, phase {num(d['phase_margin_deg'], '.1f')}° at the crossovers.")
    parts = []
    if m.gain_margin_lower > 0:
        parts.append(f"reducing the loop gain by the factor {m.gain_margin_lower:.4g} destabilizes (the open loop "
                     "is unstable)")
    if np.isfinite(m.gain_margin_upper):
        parts.append(f"increasing it by the factor {m.gain_margin_upper:.4g} destabilizes")
    if not parts:
        parts.append("no change of the loop gain destabilizes")
    return (f"Loop broken at the charge input: gain margin {num(m.gain_margin_db, '.2f')} dB ("
            + "; ".join(parts) + f"), phase margin {num(d['phase_margin_deg'], '.1f')}°, stability margin "
            f"{num(d['stability_margin'], '.3f')}.")


def _poles(design, check):
    d = check.to_dict()
    rows = tuple((f"{mode['pole_nd'][0]:+.5f} {mode['pole_nd'][1]:+.5f}j", f"{mode['damping']:.4f}",
                  f"{mode['natural_frequency_nd']:.4f}", f"{mode['natural_frequency_rad_s']:.4e}")
                 for mode in d["modes"])
    section = Section("Closed-loop poles, damping and margins").add(
        Table(("pole [Ω]", "damping", "ω_n [Ω]", "ω_n [rad/s]"), rows),
        f"Slowest decay rate {d['min_decay_rate_nd']:.4f} Ω; 2 % settling of the linear response: δL "
        f"{num(d['settling_orbits_dL'], '.3f')} orbits, ψ {num(d['settling_orbits_psi'], '.3f')} orbits.",
        _margin_sentence(check),
        "The out-of-plane libration θ (poles ±2j Ω, 2Ω = "
        f"{2 * design.formation.orbit_rate:.4e} rad/s) is uncontrollable by charge (Eq. 41a): the linear loop "
        "leaves it undamped (on the nonlinear model only its second-order coupling to δL and ψ reaches it).")
    return section


def _rootlocus_caption(study):
    d, o = study.design, study.optimum
    text = (f"Loci of the four coupled poles as n sweeps ({study.n_values[0]:.3g}, {study.n_values[-1]:g}] for "
            f"α = {', '.join(f'{a:g}' for a in study.alphas)} (a), as α sweeps [0, {study.alpha_values[-1]:g}] at "
            f"n = {study.fixed_n:g} (b, python-control), the slowest decay rate over (n, α) (c), zoomed where the "
            "design and the optimum lie close, and the decay rates of the slow (solid) and the fast (dashed) pole "
            "pair against n (d). Look at where the design's poles (circles) sit against the optimum (stars): at the "
            "optimum both pairs meet with equal real parts, the decay rate peaks sharply")
    if d.n is not None:
        text += f", and the design's slowest decay is {d.min_decay_rate_nd:.3f} Ω against {o.min_decay_rate_nd:.3f} Ω"
    else:
        text += f" at {o.min_decay_rate_nd:.3f} Ω (the design is not a PD law with C̃1 > 9, so it has no (n, α))"
    return text + ". Beyond the optimum's n one pair speeds up while the other slows (d)."


def _root_locus(study):
    d, o = study.design, study.optimum
    section = Section("Root-locus study")
    section.add(Figure("rootlocus.png", rootlocus_figure(study),
                       _rootlocus_caption(study)))
    rows = [("design", num(d.n, ".6g"), num(d.alpha, ".6g"), num(d.c1, ".6g"), num(d.c2, ".6g"),
             f"{d.min_decay_rate_nd:.6f}", ", ".join(f"{p.real:.4f}{p.imag:+.4f}j" for p in d.poles_nd[::2])),
            ("optimum (CasADi NLP)", f"{o.n:.6g}", f"{o.alpha:.6g}", f"{o.c1:.6g}", f"{o.c2:.6g}",
             f"{o.min_decay_rate_nd:.6f}", ", ".join(f"{p.real:.4f}{p.imag:+.4f}j" for p in o.poles_nd[::2]))]
    section.add(Table(("point", "n", "α", "C̃1", "C̃2", "slowest decay [Ω]", "poles (one of each pair)"), tuple(rows)))
    section.add("The optimum is n = 12, α = 4/√3: the polynomial becomes (λ² + 2λ + 3)², a double pair at "
                "−1 ± j√2. The slowest decay cannot exceed C̃2/4 (the mean real part of the poles), and equality "
                "needs all four poles on one vertical line, which fixes C̃1 = 12 and C̃2 = 4.")
    trend = study.to_dict()["mode_decay_rates"]
    headers = ("α",) + tuple(f"n = {r['n']:g}" for r in next(iter(trend.values())))
    rows = tuple((alpha,) + tuple(f"{r['slow_decay_rate_nd']:.3f} / {r['fast_decay_rate_nd']:.3f}" for r in rs)
                 for alpha, rs in trend.items())
    section.add("Slow / fast mode decay rates [Ω]: beyond n = 12 one mode speeds up while the other slows "
                "(Natarajan & Schaub, Sec. IV).", Table(headers, rows))
    return section


def _response_caption(lin, nl, theta_amplitude):
    text = ("δL (a), ψ (b), θ (c) and the charge q1 (d), as Fig. 5 of the paper: solid blue the linear model, dashed "
            "orange the nonlinear inertial model (CasADi CVODES). ")
    if nl is None:
        return text + "The nonlinear simulation failed, so only the linear model is drawn."
    settles = lin["settling_orbits_dL"]
    if settles is None:
        return text + "Look at δL: the linear model does not settle within the run."
    when = "after one orbit" if settles <= 1.5 else f"after {settles:.2g} orbits"
    if nl["settling_orbits_dL"] is None and theta_amplitude > 0:
        return text + (f"Look at δL {when}: the linear one settles to zero, the nonlinear one keeps a small "
                       "oscillation at 4Ω, driven by θ.")
    if nl["settling_orbits_dL"] is None:
        return text + f"Look at δL {when}: the linear one settles to zero, the nonlinear one does not."
    return text + f"Look at δL {when}: both models settle."


def _validation(analysis):
    design, result, study = analysis.design, analysis.validation, analysis.residual
    m = result.metrics
    lin, nl = m.get("linear"), m.get("nonlinear")
    section = Section("Linear against nonlinear")
    responses = {k: getattr(result, k) for k in ("linear", "nonlinear") if getattr(result, k) is not None}
    section.add(Figure("response.png", response_figure(responses, f"{design.name}: linear (—) and nonlinear (--)"),
                       _response_caption(lin, nl, m["libration_residual"]["theta_amplitude_rad"])))
    if nl is None:
        section.add(f"**The nonlinear simulation failed:** {analysis.nonlinear_error}.")
    rows = []
    for key, label, spec in (("settling_orbits_dL", "2 % settling δL [orbits]", ".3f"),
                             ("settling_orbits_psi", "2 % settling ψ [orbits]", ".3f"),
                             ("final_orbit_ptp_dL_m", "last-orbit peak-to-peak δL [m]", ".3g"),
                             ("final_orbit_mean_dL_m", "last-orbit mean δL [m]", ".3g"),
                             ("max_abs_q_C", "peak |q| [μC]", ".5g"),
                             ("theta_frequency_rad_s", "θ frequency [rad/s]", ".6g")):
        scale = 1e6 if key == "max_abs_q_C" else 1.0
        rows.append((label, num(None if lin is None or lin[key] is None else lin[key] * scale, spec),
                     num(None if nl is None or nl[key] is None else nl[key] * scale, spec)))
    section.add(Table(("figure", "linear", "nonlinear"), tuple(rows)))
    if "max_abs_diff_dL_m" in m:
        section.add(f"Largest difference between the models: δL {m['max_abs_diff_dL_m']:.3g} m, ψ "
                    f"{m['max_abs_diff_psi_rad']:.3g} rad, θ {m['max_abs_diff_theta_rad']:.3g} rad.")
    if study is None:
        return section
    section.add("**Why the nonlinear δL does not settle.** The paper attributes the residual to Q_ref being only "
                "the linearized equilibrium. The exact nadir equilibrium differs from Q_ref by "
                f"{m['exact_equilibrium']['relative_difference_from_Q_ref']:.3g} (relative); the residual comes "
                "instead from the uncontrollable θ libration, which forces x″ by −4θ₀² cos 4τ and ψ″ by "
                "−2θ₀² sin 4τ at second order. The table varies θ(0) and the reference charge:")
    rows = tuple((f"{run.theta:g}", run.reference_charge, f"{run.measured_ptp_dL:.4g}", num(run.predicted_ptp_dL))
                 for run in study.runs)
    section.add(Table(("θ(0) [rad]", "reference charge", "measured last-orbit ptp δL [m]",
                       "second-order prediction [m]"), rows))
    if max(run.theta for run in study.runs) > 0:
        section.add(Figure("residual.png", residual_figure(analysis), _residual_caption(study)))
    ex = m["exact_equilibrium"]
    section.add(f"Exact equilibrium: Q = {ex['charge_product_C2'] * 1e12:.12g} μC², "
                f"{ex['relative_difference_from_Q_ref']:+.3g} relative to Q_ref, formation rate "
                f"{ex['relative_rate_difference']:+.3g} relative to Ω. Running the loop about it gives a "
                f"last-orbit ptp δL of {study.exact_reference['final_orbit_ptp_dL_m']:.6g} m against "
                f"{nl['final_orbit_ptp_dL_m']:.6g} m with Q_ref. (With θ(0) = 0 what remains after "
                f"{design.simulation.orbits:g} orbits is the decaying transient.)")
    return section


def _pole_list(poles):
    """Poles as text, a conjugate pair as one ±: ``−2.508, +2.508, ±2.072j``."""
    out = []
    for p in sorted(poles, key=lambda p: (p.real, abs(p.imag))):
        if p.imag < 0:
            continue
        real = f"{p.real:+.4g}" if abs(p.real) > 1e-9 * max(1.0, abs(p)) else ""
        imag = f"{p.imag:.4g}j" if p.imag > 0 else ""
        out.append(real + (f" ± {imag}" if real and imag else (f"±{imag}" if imag else "")))
    return ", ".join(out).replace("-", "−")


def _slowest_mode(rate):
    """What the slowest mode does, from its decay rate [Ω] (negative: it grows)."""
    if abs(rate) <= 1e-9:
        return "the slowest mode sits on the imaginary axis (marginal: it neither decays nor grows)"
    return f"the slowest mode {'decays' if rate > 0 else 'grows'} at {abs(rate):.3f} Ω"


def _residual_caption(study):
    top = max(run.theta for run in study.runs)
    at = {(run.theta, run.reference_charge): run for run in study.runs}
    full, half, zero = at[(top, "linearized")], at.get((top / 2, "linearized")), at.get((0.0, "linearized"))
    text = ("Last-orbit peak-to-peak of the nonlinear δL against θ(0): circles about the linearized equilibrium "
            "(Eq. 7), crosses about the exact one")
    if full.predicted_ptp_dL is None:
        return text + ". The loop is unstable, so there is no steady forced response to draw over them."
    k = full.predicted_ptp_dL / top**2
    text += (f", and the line the second-order law {k:.4g} m/rad² × θ0². Look at how the points sit on the "
             f"parabola whatever the reference charge: at θ(0) = {top:g} rad the measured "
             f"{full.measured_ptp_dL * 100:.3g} cm against the predicted {full.predicted_ptp_dL * 100:.3g} cm")
    if half is not None:
        text += (f"; at half the angle about a quarter of it ({half.measured_ptp_dL * 100:.3g} cm against "
                 f"{half.predicted_ptp_dL * 100:.3g} cm)")
    if zero is not None:
        text += f"; with θ(0) = 0 only the decaying transient is left ({zero.measured_ptp_dL * 100:.2g} cm)"
    return text + "."


def _region_caption(analysis):
    region = analysis.stability_region
    design, optimum, pd_rows, others = region.design, region.optimum, region.pd_rows, region.others
    law = analysis.design.law
    rates = {row.name: row.min_decay_rate_nd for row in analysis.comparison}
    requirement = analysis.design.requirements.min_decay_rate_nd
    text = ("The PD gains (C̃1, C̃2), shaded where CasADi evaluates every condition of the symbolic Routh array of "
            "Eq. (44) positive, the quadrant C̃1 > 9, C̃2 > 0 of Eq. (45); the lines are the slowest decay rate"
            + (f", dashed red the required {requirement:g} Ω" if requirement is not None else "") + ". ")
    rate = analysis.check.figures.min_decay_rate_nd
    if design is not None:
        text += f"Look at the design (circle, C̃1 = {design[0]:.4g}, C̃2 = {design[1]:.4g})"
        if rate <= 1e-9:
            text += (", on the edge of the shaded region: " if abs(rate) <= 1e-9
                     else ", outside the shaded region: ") + _slowest_mode(rate)
        else:
            text += f", decaying at {rate:.3f} Ω"
            if requirement is not None:
                text += " inside the requirement contour" if rate >= requirement else " outside the requirement contour"
        text += (f", against the optimum's {analysis.root_locus.optimum.min_decay_rate_nd:.3f} Ω (star, "
                 f"{optimum[0]:.4g}, {optimum[1]:.4g}). ")
    else:
        text += (f"The design ({law.name.upper()}) feeds back ψ and ψ′ as well, so it has no point in this plane. "
                 f"Look at the star, the root-locus optimum ({optimum[0]:.4g}, {optimum[1]:.4g}), decaying at "
                 f"{analysis.root_locus.optimum.min_decay_rate_nd:.3f} Ω, and where the PD laws compared sit "
                 "against the contours. ")
    if pd_rows:
        text += "Also marked: " + "; ".join(f"{name} ({p[0]:.4g}, {p[1]:.4g}), {rates[name]:.3f} Ω"
                                            for name, p in pd_rows) + ". "
    if others:
        text += ("Not in this plane, since they feed back ψ and ψ′ as well: " + "; ".join(others) + ".")
    return text.strip()


def _pole_caption(analysis):
    figures = analysis.check.figures
    design = analysis.design
    requirement = design.requirements.min_decay_rate_nd
    damping = [num(z, ".3f") for z in sorted({round(m.damping, 3) + 0.0 for m in figures.modes})]
    rate = figures.min_decay_rate_nd
    text = (f"Closed-loop poles in units of Ω (1 Ω = {design.formation.orbit_rate:.4g} rad/s): the four coupled ψ–δL "
            f"poles (crosses), with damping ratio{'s' if len(damping) > 1 else ''} "
            + (", ".join(damping[:-1]) + " and " if len(damping) > 1 else "") + damping[-1]
            + (f" and slowest decay {rate:.3f} Ω" if rate > 1e-9 else "; " + _slowest_mode(rate)))
    if requirement is not None:
        ok = figures.min_decay_rate_nd >= requirement
        text += (f", {'left of' if ok else 'right of'} the required {requirement:g} Ω (dashed; the shaded half-plane "
                 "misses it)")
    text += ("; the θ libration pair " + _pole_list(figures.uncontrollable_nd) + " Ω (diamonds) is uncontrollable "
             "by charge and stays on the imaginary axis whatever the gains. "
             "Look at the pair nearest the imaginary axis: it sets the settling of the response.")
    return text


def _loop_caption(analysis):
    test = analysis.nyquist
    margins, stable = analysis.check.figures.margins, analysis.check.routh.stable
    poles = _pole_list(test.open_loop_poles)
    p, n, z = len(test.open_loop_unstable), test.encirclements, test.predicted_unstable
    text = ("Bode (a, b) and Nyquist (c) of the loop broken at the charge input, L(s) = K(sI − A)⁻¹B, drawn by "
            f"python-control. The open loop at Q_ref has the poles {poles} Ω: P = {p} in the right half-plane; "
            "poles on the imaginary axis lie outside the Nyquist contour, which passes to their right (their "
            "infinite arcs are drawn scaled, dotted). ")
    turns = "no encirclement" if n == 0 else (f"{abs(n)} {'counterclockwise' if n < 0 else 'clockwise'} "
                                              f"encirclement{'s' if abs(n) > 1 else ''}")
    if not test.applies:
        text += (f"Look at −1 in (c): {test.closed_loop_on_axis} closed-loop poles lie on the imaginary axis, so the "
                 "curve passes through −1 and the encirclement count is undefined. ")
    else:
        text += (f"Look at −1 in (c): {turns}, N = {n:d}".replace("-", "−")
                 + f", so Z = N + P = {z} closed-loop poles in the right half-plane")
        if test.consistent:
            text += (", as the eigenvalues and the Routh–Hurwitz test say. " if z == 0 else
                     ", as the eigenvalues say. ")
        else:
            text += (f", but the eigenvalues give {test.closed_loop_unstable}: the curve's frequency grid misses a "
                     "crossing near −1; trust the eigenvalues. ")
    if not stable:
        return text + "The closed loop is not asymptotically stable, so the margins are undefined."
    if margins.gain_margin_db is not None:
        at = "ω → 0" if margins.phase_crossover_nd == 0 else f"{margins.phase_crossover_nd:.3g} Ω"
        text += f"Gain margin {num(margins.gain_margin_db, '.2f')} dB at {at}"
        if margins.gain_margin_lower > 0:
            text += f" (reducing the loop gain by the factor {margins.gain_margin_lower:.4g} destabilizes)"
        text += ", "
    if np.isfinite(margins.phase_margin_deg):
        text += f"phase margin {margins.phase_margin_deg:.1f}° at {margins.gain_crossover_nd:.3g} Ω, "
    return text + (f"and the curve comes no closer to −1 than the stability margin {margins.stability_margin:.3f} "
                   "(the circle).")


def _saturation(design, study):
    s = study.to_dict()
    section = Section("Charge bound and allocation")
    section.add(Figure("saturation.png", saturation_figure(study, f"{design.name}: |q| ≤ "
                                                                  f"{design.max_abs_charge * 1e6:g} μC"),
                       "δL (a), ψ (b) and the charge product (c) with bounded charges, blue linear and orange "
                       "nonlinear: in (c) thin lines what the law commands, thick lines what the bounded charges "
                       "achieve. Look at the start and at the dotted bound −q_max²: "
                       "where the command asks for more attraction, the achieved product sits on the bound, and "
                       "the saturated fraction of the run is in the table below."))
    rows = (("time saturated (linear / nonlinear)", f"{s['saturated_fraction_linear']:.2%} / "
             f"{num(s['saturated_fraction_nonlinear'], '.2%')}"),
            ("design's manoeuvre converges (nonlinear)", "yes" if s["design_converges"] else "no"),
            ("static capture limit L_max − L_ref", f"{s['capture_dL_m']:.4g} m"),
            ("largest converging δL(0)", num(s["largest_converging_dL_m"], ".4g", " m")),
            ("smallest converging δL(0)", num(s["smallest_converging_dL_m"], ".4g", " m")),
            ("largest converging ψ(0)", num(s["largest_converging_psi_rad"], ".4g", " rad")))
    section.add(Table(("figure", "value"), rows))
    section.add("— means the loop does not converge even from a zero error: the bound cannot hold the "
                "equilibrium or the law is unstable.")
    section.add("Limits by bisection over nonlinear simulations of "
                f"{s['bisection_orbits']:g} orbits (converged: back to the unsaturated steady state on the last "
                "orbit). Continuous control applies the two-craft allocation in closed form (q1 = −q2 = "
                "min(√|Q|, q_max)), which the OSQP allocator reproduces; sampled control calls the OSQP "
                "allocator at every step.")
    return section


def _mpc(design, study):
    s = study.to_dict()
    solve = s["solve"]
    labels = {"mpc": "MPC", "lqr_clipped": "discrete LQR, clipped", "pd_clipped": "paper's PD, clipped"}
    rows = tuple((labels[name], *(f"{num(lo, '.3g')} … {num(hi, '.3g')}" for lo, hi in pairs))
                 for name, pairs in s["capture_dL_m"].items())
    section = Section("Model predictive control")
    section.add(f"The law solves a QP over {design.law.horizon} control steps of {study.control_period_s:g} s "
                "at every step (OSQP, warm-started), with the charge bound as a hard constraint; without an "
                "active bound it is the discrete LQR it is compared with. Converging δL(0) [m] on the "
                f"nonlinear plant, ψ(0) and θ(0) at the design's values, each law at the design's control period:")
    section.add(Table(("law", *(f"q_max = {b:.4g} μC" for b in s["bounds_uC"])), rows))
    section.add(Figure("mpc_capture.png", mpc_capture_figure(study, f"{design.name}: capture against the bound",
                                                             initial_dL=design.initial.dL),
                       "The δL(0) interval from which each law brings the nonlinear loop back (bars), against the "
                       "charge bound. The searches span −0.8 L_ref to +L_ref: a bar that reaches an end of it "
                       "captures at least that far."))
    med, top = solve["median_solve_s"], solve["max_solve_s"]
    section.add(Table(("solve of the design's run", "value"), (
        ("control steps", str(solve["steps"])),
        ("steps with an active bound (QP solved)", str(solve["qp_solves"])),
        ("QP solves short of tolerance / fallbacks", f"{solve['not_converged']} / {solve['fallbacks']}"),
        ("QP solve time, median / max", f"{num(None if med is None else med * 1e3, '.3g')} / "
                                        f"{num(None if top is None else top * 1e3, '.3g')} ms "
                                        f"(the control period: {study.control_period_s:g} s)"))))
    return section


def _libration(design, study, edge):
    s, law = study.to_dict(), design.libration
    cm = 100.0
    section = Section("Libration damping by separation modulation")
    section.add("θ cannot be reached by the charges in the linear model, but on the nonlinear plant the separation "
                "enters the libration through 2(L′/L)θ′: the law modulates the δL reference at 4Ω, in phase with "
                f"θθ′ (peak x_ref = {law.amplitude:.4g}, i.e. {law.amplitude * design.formation.separation:.3g} m, "
                f"above a libration of {law.on:.4g} rad, ramped ({law.ramp}) to exactly zero at {law.off:.4g} rad), "
                "with the charge feedforward that makes δL follow it. The averaged equations give "
                f"d ln A/dτ = −k_mod ε(A) − k_nat A² with k_mod = {s['modulation_coefficient']:.4g} and "
                f"k_nat = {s['natural_coefficient']:.4g} (the law's own drain).")
    section.add(Figure("libration.png", libration_figure(study, f"{design.name}: θ with and without the modulation"),
                       "θ (a), its amplitude per orbit against the averaged prediction (b), δL (c): the law alone "
                       "and with the modulation, from the design's initial state on the nonlinear plant."))
    rows = (("θ amplitude after 20 orbits", f"{num(s['theta_20_damped_rad'], '.4g')} rad",
             f"{num(s['theta_20_undamped_rad'], '.4g')} rad"),
            ("δL residual over the last orbit (half peak-to-peak)", f"{s['residual_dL_damped_m'] * cm:.3g} cm",
             f"{s['residual_dL_undamped_m'] * cm:.3g} cm"),
            ("peak |δL|", f"{s['peak_dL_damped_m']:.4g} m", f"{s['peak_dL_undamped_m']:.4g} m"),
            ("largest |q|/q_ref", f"{s['max_charge_ratio']:.4g}", f"{s['max_charge_ratio_undamped']:.4g}"),
            ("decay of ln A per orbit at full gain (flown / predicted)",
             f"{num(s['fitted_decay_per_orbit'], '.4g')} / {num(s['predicted_decay_per_orbit'], '.4g')}", "—"))
    section.add(Table(("over " + f"{len(s['orbits'])} orbits", "with the modulation", "law alone"), rows))
    section.add(Figure("libration_frontier.png", libration_frontier_figure(edge, f"{design.name}: the frontier"),
                       "θ after 20 orbits against the charge bound |q| ≤ bound × q_ref, with the modulation and "
                       "without; a bound that loses the formation is left out."))
    return section


def _reconfiguration(design, result):
    m = result.manoeuvre
    section = Section("Reconfiguration: nonlinear MPC against the law tracking a reference")
    section.add(f"From L_ref = {design.formation.separation:g} m to {m.target_separation_m:g} m in "
                f"{m.duration_orbits:g} orbits (then {m.settle_orbits:g} more), every charge bounded by "
                f"{result.max_abs_charge * 1e6:.4g} μC and held for {m.control_period_s:g} s. The NMPC solves, at "
                f"every step, an optimal control problem on the nonlinear model over {m.horizon_orbits:g} orbit "
                "(CasADi, multiple shooting, IPOPT, warm-started) with a discrete-LQR terminal cost; the design's "
                f"law tracks a {m.reference} reference with the charge feedforward Q_eq(L) = Q_ref (L/L_ref)³ and "
                "its gains at the reference separation. Both fly the nonlinear plant from rest at L_ref; the cost "
                "is the same quadratic cost for both.")
    section.add(Figure("reconfiguration.png", reconfiguration_figure(result, f"{design.name}: to "
                                                                            f"{m.target_separation_m:g} m"),
                       "Separation (a) and charge q₁ (b) of the NMPC and of the tracking law against time, with the "
                       "reference (dotted), the target (dashed) and the charge bound."))
    rows = []
    for label, c in (("NMPC", result.nmpc_metrics), (design.law.name.upper() + " tracking", result.pd_metrics)):
        rows.append((label, f"{c.final_error_m * 100:.3g} cm", f"{c.final_psi_rad:.3g} rad",
                     f"{c.peak_abs_charge * 1e6:.4g} μC", f"{c.cost:.4g}",
                     f"{c.solve_time_median_s * 1e3:.3g} / {c.solve_time_max_s * 1e3:.3g} ms"))
    section.add(Table(("controller", "final L − L_target", "final ψ", "peak |q|", "cost", "per-step time median / max"),
                      tuple(rows)))
    section.add(f"{result.failed_steps} of the NMPC's {result.steps} solves did not converge (each held the "
                "previous plan's next charge). Per-step times are wall times on the machine that wrote this report.")
    return section


def comparison_section(design, rows, missing):
    """The comparison with the alternatives and the built-in candidates (`lincoulomb.tether.compare`)."""
    rows = [r.to_dict() for r in rows]
    headers = ("candidate", "slowest decay [Ω]", "min damping", "GM [dB]", "PM [°]", "settle δL lin", "settle ψ nl",
               "nl residual δL [m]", "peak |q| [μC]", "LQ cost", "requirements")
    table = tuple((r["name"], num(r["min_decay_rate_nd"], ".4f"), num(r["min_damping"], ".3f"),
                   num(r["gain_margin_db"], ".2f"), num(r["phase_margin_deg"], ".1f"),
                   num(r["settling_orbits_linear_dL"], ".3f"), num(r["settling_orbits_nonlinear_psi"], ".3f"),
                   num(r["nonlinear_final_ptp_dL_m"], ".3g"), num(r["peak_abs_q_uC"], ".4f"), num(r["lq_cost"], ".4g"),
                   verdict(True) if r["passed"] else verdict(False) + ": " + ", ".join(r["failed"])) for r in rows)
    return Section("Comparison with the alternatives").add(
        "The design, the alternatives its file names, and the built-in candidates (the paper's PD law, the "
        "root-locus optimum, LQR by Bryson's rule, the PD law best under the first LQR's cost; these on the "
        "design's formation and initial state). Every row is simulated over the design's "
        f"{design.simulation.orbits:g} orbits and judged against the design's requirements. Settling in orbits, — "
        "where a history does not settle within the run; the LQ cost uses the first LQR's weights.",
        Table(headers, table),
        *(f"**Alternative not compared:** {reason}." for reason in missing))


def sections(analysis, progress):
    """The tether's sections of a two-craft report, from its `TetherAnalysis` (the comparison comes last, after
    the sections the design layer adds: `comparison_section`)."""
    design = analysis.design
    progress.step("stability check")
    check = analysis.check
    progress.step("linear and nonlinear simulation")
    analysis.validation
    progress.step("residual study")
    analysis.residual
    progress.step("root-locus study")
    study = analysis.root_locus
    progress.step("comparison with the alternatives")
    analysis.comparison
    if design.max_abs_charge is not None:
        progress.step("saturation study")
    saturation = analysis.saturation
    if analysis.mpc is not None:
        progress.step("model predictive control")
    mpc = analysis.mpc
    if design.libration is not None:
        progress.step("libration damping")
    libration, edge = analysis.libration, analysis.libration_frontier
    if design.manoeuvre is not None:
        progress.step("reconfiguration")
    reconfiguration = analysis.reconfiguration
    progress.step("figures")
    stability = _stability(design, check).add(
        Figure("stability_region.png", stability_region_figure(analysis.stability_region), _region_caption(analysis)))
    poles = _poles(design, check).add(
        Figure("poles.png", pole_map_figure(analysis), _pole_caption(analysis)),
        Figure("loop.png", bode_nyquist_figure(analysis, analysis.loop_response), _loop_caption(analysis)))
    out = [_parameters(design), stability, poles, _root_locus(study), _validation(analysis)]
    if saturation is not None:
        out.append(_saturation(design, saturation))
    if mpc is not None:
        out.append(_mpc(design, mpc))
    if libration is not None:
        out.append(_libration(design, libration, edge))
    if reconfiguration is not None:
        out.append(_reconfiguration(design, reconfiguration))
    return out
