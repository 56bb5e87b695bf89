"""The report sections of a three-craft Coulomb tether at GEO.

Every number comes from the design's `lincoulomb.trio.analysis.TrioResult`.
"""

from ..core.document import Figure, Section, Table
from ..core.fmt import vector
from .plots import hold_charge_figure, hold_error_figure

__all__ = ["sections"]


def _cx(pair, spec=".4g"):
    re, im = (v + 0.0 for v in pair)
    return f"{re:{spec}}" if abs(im) < 1e-12 else f"{re:{spec}} ± {abs(im):{spec}}j"


def _poly(coeffs):
    terms = []
    n = len(coeffs) - 1
    for k, c in enumerate(coeffs):
        if c == 0:
            continue
        power = n - k
        mag = f"{abs(c):.6g}"
        body = (mag if power == 0 else ("" if mag == "1" else mag) + ("λ" if power == 1 else f"λ^{power}"))
        terms.append(("−" if c < 0 else "+") + " " + body)
    text = " ".join(terms)
    return text[2:] if text.startswith("+ ") else text


def _perturbation(p):
    names = {"dr12": ("δr12", 1.0, " m"), "dr23": ("δr23", 1.0, " m"), "psi": ("ψ", 1.0, " rad"),
             "bend_in": ("bend", 1.0, " rad"), "theta": ("θ", 1.0, " rad"), "bend_out": ("out-of-plane bend", 1.0,
                                                                                        " rad")}
    return ", ".join(f"{names[k][0]} {v * names[k][1]:.3g}{names[k][2]}" for k, v in p.items() if v)


def sections(result, progress):
    """The sections of a three-craft tether report, from its `TrioResult`."""
    design = result.design
    d = result.to_dict()
    progress.step("figures")
    e, lin, c = d["equilibrium"], d["linear"], d["control"]
    out = [Section("Tether and orbit").add(Table(("quantity", "value"), (
        ("masses m1, m2, m3 (craft 1 lowest)", f"{vector(d['masses_kg'])} kg"),
        ("separations r12, r23", f"{vector(d['separations_m'])} m"),
        ("radial positions from the centre of mass", f"{vector(d['positions_m'])} m"),
        ("orbit", f"Ω = {d['orbit_rate_rad_s']:.6g} rad/s, radius {d['orbit_radius_m'] / 1e3:.6g} km, period "
                  f"{d['orbit_period_s']:.6g} s"),
    )))]
    out.append(Section("Equilibrium charges").add(
        "At rest in the Hill frame the Clohessy–Wiltshire equations leave −3Ω²xᵢ = aᵢ for every craft. Craft 1 "
        "and 3 give two independent linear equations in the three products (craft 2 follows from momentum), so "
        "the equilibria form a line Q̂ + γN with Hogan & Schaub's null vector N, along which the forces vanish: "
        "the conditions of a spinning invariant shape with n = √3 Ω. The design takes the member of least largest "
        "charge.",
        Table(("quantity", "value"), (
            ("minimum-norm products Q̂12, Q̂13, Q̂23", f"{vector(e['nominal_products_C2'], '.6e')} C²"),
            ("null vector N (Eq. 24)", vector(e["null_vector"])),
            ("γ of least largest charge", f"{e['gamma_C2']:.6e} C²"),
            ("products Q12, Q13, Q23", f"{vector(e['charge_products_C2'], '.6e')} C²"),
            ("charges q1, q2, q3", f"{vector(e['charges_uC'])} μC"),
            ("least largest charge, independent bracketing search", f"{e['bracketing_max_abs_charge_uC']:.6g} μC"),
            ("invariant shape at n = √3 Ω (Hogan & Schaub), relative difference",
             f"{e['invariant_shape_relative_difference']:.1e}"),
            ("force-balance residual (independent Coulomb accelerations)", f"{e['force_balance_residual']:.1e}"),
            ("charge bound", f"{d['charge_bound_uC']:.6g} μC"),
        ))))
    fi = lin["in_plane"]
    fo = lin["out_of_plane"]
    tf = lin["two_craft_factors"]
    rows = []
    seen = set()
    for m in lin["modes"]:
        re, im = m["eigenvalue"]
        key = (round(abs(re), 6), round(abs(im), 6))
        if key in seen:
            continue
        seen.add(key)
        rows.append((_cx([abs(re), abs(im)]) if re >= 0 else _cx(m["eigenvalue"]), m["mode"],
                     "yes" if m["pbh_controllable"] else "no", f"{m['radial']:.2f} / {m['along_track']:.2f} / "
                                                              f"{m['out_of_plane']:.2f}", m["held_by"]))
    out.append(Section("Open-loop stability").add(
        f"Hill-frame linear model (CasADi Jacobians; central differences of an independent right-hand side agree "
        f"to {max(lin['finite_difference_check'].values()):.1e}), in units of r12 and 1/Ω. In plane "
        f"det(λI − A) = {_poly(fi['characteristic_polynomial'])}: {fi['routh_verdict']}, "
        f"{fi['routh_rhp_roots']} right-half-plane roots by Routh–Hurwitz ({fi['rhp_eigenvalues']} by the "
        f"eigenvalues). Out of plane det(λI − A) = {_poly(fo['characteristic_polynomial'])}: "
        f"{fo['routh_verdict']}. The two-craft tether is inside: λ⁴ − 2λ² − 27 divides the in-plane polynomial "
        f"(remainder {tf['in_plane_remainder']:.1e}) and λ² + 4 the out-of-plane one "
        f"({tf['out_of_plane_remainder']:.1e}) — the homothetic stretch with the rigid pitch ψ, and the rigid tilt "
        "θ, obey Natarajan & Schaub's canonical model.",
        Table(("eigenvalue [Ω]", "mode", "controllable", "radial / along-track / out-of-plane", "what holds it"),
              tuple(rows)),
        "The gravity gradient (with the line tension) restores the tilt θ and the out-of-plane bend, and nothing "
        "damps them: at a collinear shape every Coulomb force lies along the line, so no charge reaches them at "
        "first order, as for the two-craft θ. The stretch and the ratio r23/r12 are unstable and need the charges; "
        "the in-plane oscillations are controllable and the charges damp them."))
    sec = Section("Charge feedback")
    if not c["designed"]:
        sec.add(f"No hold law can be designed: {c['error']}.")
    else:
        cl = c["continuous_lqr"]
        nl = c["nonlinear"]
        sec.add(Table(("quantity", "value"), (
            ("law", c["law"]),
            ("control period", f"{c['control_period_s']:.6g} s ({c['steps_per_orbit']} steps per orbit)"),
            ("weights", f"Bryson: {c['max_separation_error_m']:g} m radial, {c['max_along_track_error_m']:g} m "
                        f"along-track, charge margin {c['charge_margin']:g}" if c["weights"] == "Bryson"
                        else "given (q_diag, r_diag)"),
            ("continuous LQR poles (python-control lqr)", ", ".join(_cx(p) for p in cl["poles"] if p[1] >= 0) + " Ω"),
            ("continuous closed loop by Routh–Hurwitz", cl["routh"]["routh_verdict"]),
            ("sampled closed loop, continuous equivalents", ", ".join(_cx(p) for p in c["closed_loop_eigenvalues"]
                                                                       if p[1] >= 0) + " Ω"),
            ("largest |Floquet multiplier| of the sampled loop", f"{c['max_abs_floquet_multiplier']:.4g} per orbit"),
        )))
        sec.add(f"Nonlinear proof: the three craft integrated with CasADi CVODES under point-mass gravity (the "
                f"differential gravity free of cancellation) and the sampled law for {nl['orbits']:g} orbits; "
                f"errors over the last {nl['last_orbits']:g} orbits, measured in the Hill frame of the actual centre "
                "of mass; charges over the whole run.",
                Table(("case", "initial perturbation", "separation [m]", "ψ [rad]", "in-plane bend [m]", "θ [rad]",
                       "out-of-plane bend [m]", "peak |q| [μC]", "saturated"),
                      tuple((k["name"], _perturbation(k["perturbation"]),
                             *(("stopped",) * 5 if not k["completed"] else
                               (f"{k['max_separation_error_m']:.3g}", f"{k['max_pitch_rad']:.3g}",
                                f"{k['max_bend_in_plane_m']:.3g}", f"{k['max_tilt_rad']:.3g}",
                                f"{k['max_bend_out_of_plane_m']:.3g}")),
                             f"{k['max_abs_charge_uC']:.5g}", f"{100 * k['saturated_fraction']:.3g} %")
                            for k in nl["cases"])))
        ol, cap = c["open_loop"], c["capture"]
        text = ("Open loop from the in-plane case " + (f"the craft collide after {ol['completed_orbits']:.3g} orbits."
                                                        if ol["error"] else "the run completes."))
        if cap is not None:
            text += (" Scaled up, the in-plane case is " + (
                "not captured." if cap["largest_perturbation_m"] is None else
                f"captured up to {cap['largest_perturbation_m']:.4g} m of initial displacement"
                + (" (the search limit)." if cap["limited_by_search"] else
                   f"; it fails at {cap['smallest_failed_m']:.4g} m.")))
        sec.add(text,
                Figure("hold_errors.png", hold_error_figure(result, design.name),
                       "Separation error, pitch ψ, in-plane bend, tilt θ and out-of-plane bend of every case (solid) "
                       "against the open loop (dashed). Look at the in-plane errors: they fall to the point-mass "
                       "floor within a few orbits, while θ and the out-of-plane bend keep their amplitude (no charge "
                       "reaches them) and θ forces the separations at second order."),
                Figure("hold_charges.png", hold_charge_figure(result, design.name),
                       "The charges of the last case against the bound (dashed) and the equilibrium (dotted). Look "
                       "at the first orbit: " + ("the charges touch the bound and the allocation saturates at the "
                                                 "marked steps." if nl["cases"][-1]["saturated_fraction"] else
                                                 "the charges stay inside the bound.")))
    out.append(sec)
    return out
