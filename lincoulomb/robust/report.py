"""The robustness section of a two-craft report: plasma, actuator gain, sampled control, Monte Carlo.

Every number comes from the design's `lincoulomb.robust.analysis.RobustAnalysis`.
"""

import sympy as sp

from ..core.document import Equation, Figure, Section, Table
from ..core.fmt import num
from .plots import failure_figure, histogram_figure, offset_figure, spectral_radius_figure

__all__ = ["section"]


def section(robust):
    """The robustness section of a design with an ``[uncertainty]`` section, from its `RobustAnalysis`."""
    design = robust.design
    d = robust.to_dict()
    p = d["parametric"]
    out = Section("Robustness: plasma, actuator gain, sampled control, Monte Carlo")
    forms = (("s(r) = 9 + 3r and f(r) = e^(−r) (the paper's shielding, Natarajan & Schaub Eq. 2: "
              "`debye_model = \"paper\"`)") if p["debye_model"] == "paper" else
             "s(r) = 9 + 3r²/(1 + r) and f(r) = (1 + r)e^(−r) (the force of a shielded charge: `debye_model = "
             "\"potential-gradient\"`)")
    out.add("A plasma of Debye length λ (r = L_ref/λ) and an actuator gain error k (the craft realise k·δQ) "
                "change the δL equation of the linear model: x″ = 2ψ′ + s(r) x + 3k f(r) u with stiffness "
                f"{forms}, derived about the shielded equilibrium Q_ref/f "
                "(`lincoulomb.robust.parametric`). Linearizing the nonlinear model by finite differences gives the "
                f"same matrices to {p['linearization_error']['finite-difference']['max_abs_dA']:.1e}. The "
                "Routh–Hurwitz conditions in " + ", ".join(p["symbols"]) + " reduce to:",
                Equation(r" \quad ".join(sp.latex(sp.sympify(c.replace(" > 0", ""))) + " > 0"
                                         for c in p["reduced_conditions"])))
    lam, why = robust.min_debye_length()
    k = p["actuator_gain_interval"]
    rows = [("smallest stable Debye length, Routh–Hurwitz (charge matched to the plasma)",
             num(p["min_stable_debye_length_m"], ".5g", " m")),
            ("smallest Debye length the law's own equilibrium charge holds", num(
                None if d["plasma_offset"] is None else d["plasma_offset"]["min_holding_debye_length_m"], ".5g", " m")),
            ("stable down to", f"{lam:.5g} m: {why}"),
            ("stable actuator gains k, the error on the feedback part only (the craft realise Q_eq + k·δQ)",
             "none" if k is None else f"{num(k[0], '.5g')} < k < {num(k[1], '.5g', none='∞')}")]
    if d["plasma_offset"] is not None:
        o = d["plasma_offset"]
        rows.append(("smallest actuator gain k on the whole command (the craft realise k·Q, as in the Monte Carlo)",
                     f"{o['min_command_gain']:.5g}" + ("" if o["offset_at_min_command_gain_m"] is None else
                                                       f": no equilibrium below it (a fold at δL = "
                                                       f"{o['offset_at_min_command_gain_m']:.4g} m)")))
    if p["boundary_check"] is not None:
        b = p["boundary_check"]
        rows.append(("largest real pole of the nonlinear model's finite-difference linearization at 1.001 and "
                     "0.999 λ_min", f"{b['max_real_pole_nd'][0]:+.3g} / {b['max_real_pole_nd'][1]:+.3g} Ω"))
    out.add(Table(("quantity", "value"), tuple(rows)))
    if robust.offset is not None:
        o = d["plasma_offset"]
        law = "vacuum" if o["law_debye_length_m"] is None else f"λ = {o['law_debye_length_m']:g} m"
        checks = "; ".join(f"at {c['debye_length_m']:.4g} m the nonlinear simulation holds {c['simulated_m']:.5g} m "
                           f"({c['difference_m']:+.1e} m from O1)" for c in o["nonlinear_checks"])
        checks = checks[:1].upper() + checks[1:]
        out.add(Figure("plasma_offset.png", offset_figure(robust.offset, f"{design.name}: law for {law}"),
                           f"The separation offset the law (equilibrium charge for {law}) holds in a plasma, from the "
                           f"nonlinear force balance (O1) and to first order (O2). Look at the short Debye lengths: "
                           f"the offset grows fast and ends in a fold. {checks}."))
    s = d["sampling"]
    if s is not None:
        out.add(Figure("spectral_radius.png", spectral_radius_figure(robust.sampling, f"{design.name}"),
                           "Spectral radius of the zero-order-hold loop against the control period, without and "
                           "with one sample of computational delay. Look where each curve crosses 1: "
                           f"T* = {s['max_stable_control_period_s']:.5g} s ({s['max_stable_control_period_orbits']:.4f} "
                           f"orbit) and {s['max_stable_control_period_delayed_s']:.5g} s "
                           f"({s['max_stable_control_period_delayed_orbits']:.4f} orbit)."))
        rows = tuple((str(c["delay_samples"]), f"{c['period_factor']:g} T*", f"{c['control_period_s']:.5g}",
                      f"{c['predicted_growth_per_orbit']:.3g}", num(c["measured_growth_per_orbit"], ".3g"),
                      num(c["final_orbit_max_abs_dL_m"], ".3g"), c["outcome"]) for c in s["nonlinear_checks"])
        out.add("Nonlinear simulations either side of each bound (CVODES, from δL(0) = "
                    f"{s['nonlinear_checks'][0]['initial_dL_m'] if s['nonlinear_checks'] else 0:g} m):",
                    Table(("delay [samples]", "period", "period [s]", "predicted growth/orbit", "measured growth/orbit",
                           "last-orbit max |δL| [m]", "outcome"), rows))
    mc = robust.montecarlo
    if mc is not None:
        m = d["montecarlo"]
        lo, hi = m["success_rate_ci95"]
        c = m["success_criteria"]
        out.add(f"Monte Carlo on the nonlinear model: {m['samples']} samples (seed {m['seed']}, {m['control']} "
                    f"control, {m['integration']}). A sample succeeds when the craft neither collide nor diverge, "
                    f"|δL| settles within {c['settling_band_dL_m']:g} m and |ψ| within {c['settling_band_psi_rad']:g} "
                    f"rad" + ("" if c["max_settling_orbits"] is None else f" by {c['max_settling_orbits']:g} orbits")
                    + ("" if c["max_abs_q_uC"] is None else f", and |q| stays within {c['max_abs_q_uC']:g} μC")
                    + f". Success rate **{m['success_rate']:.4g}**, Wilson 95 % interval [{lo:.4g}, {hi:.4g}]; "
                    "failures: " + (", ".join(f"{k} {v}" for k, v in m["failures"].items()) or "none") + ".")
        rows = tuple((name, d_["distribution"], ", ".join(f"{k} {v:.6g}" for k, v in d_.items() if k != "distribution"))
                     for name, d_ in m["distributions"].items())
        noise = ", ".join(f"{k} {v:g}" for k, v in m["measurement_noise_std"].items() if v)
        out.add(Table(("parameter", "distribution", "parameters"), rows
                          + ((("measurement noise (std)", "normal, per control sample", noise),) if noise else ())))
        q = m["quantiles"]
        out.add(Table(("quantile", "settling [orbits]", "peak |q| [μC]", "final-orbit max |δL| [m]"),
                          tuple((f"{level:.0%}", num(a, ".3g", none="not settled"), num(b, ".4g"), num(e, ".3g"))
                                for level, a, b, e in zip(q["levels"], q["settling_orbits"], q["peak_abs_q_uC"],
                                                          q["final_orbit_max_abs_dL_m"]))))
        sens = m["sensitivity"]
        rows = tuple((name, num(sens["failure"][name], "+.3f"), num(sens["settling_orbits"][name], "+.3f"),
                      num(sens["final_orbit_max_abs_dL_m"][name], "+.3f")) for name in sens["failure"])
        out.add("Which parameters drive failure: Spearman rank correlation of each uncertain parameter with "
                    "failure, settling time and final-orbit |δL|:",
                    Table(("parameter", "failure", "settling", "final |δL|"), rows))
        if "derived" in sens:
            out.add("The masses and the actuator act together: the law sizes the charge for the nominal reduced "
                        "mass μ_r0, so the loop sees the effective gain k μ_r0/μ_r on the whole charge product. Its "
                        f"rank correlation with {sens['ranked_by'].replace('_', ' ')} is "
                        f"{num(sens['derived']['effective_gain'], '+.3f')}, and that of its distance from 1 "
                        f"{num(sens['derived']['effective_gain_error'], '+.3f')}: any gain off 1 leaves a steady "
                        "offset of the separation (the static balance (1 + x)³ = k μ_r0/μ_r (1 + K_x x), Eq. O1), and "
                        "a gain too far below 1 leaves no equilibrium near nadir at all: the craft drift apart.")
        rows = tuple((str(w["index"]), w["status"], num(w["settling_orbits"], ".3g", none="—"),
                      num(w["final_orbit_max_abs_dL_m"], ".3g"),
                      ", ".join(f"{k} {v:.5g}" for k, v in w["parameters"].items())) for w in m["worst"])
        out.add("The worst samples (each reproducible alone from the seed and its index, "
                    "`lincoulomb.robust.sample_run`):",
                    Table(("sample", "outcome", "settling [orbits]", "final-orbit max |δL| [m]", "parameters"), rows))
        out.add(Figure("mc_histograms.png", histogram_figure(mc, f"{design.name}: Monte Carlo"),
                           "Settling time and peak charge of the samples, successes and failures stacked. Look at "
                           "the failures' tail: the samples that settle late also need the most charge."),
                    Figure("mc_failures.png", failure_figure(mc),
                           "Samples over the two parameters most correlated with failure. Look where the failures "
                           "(×) cluster: that corner of the uncertainty drives the success rate."))
    return out
