"""``lincoulomb invariant DESIGN.toml [--json] [--out DIR]``: charges of a three-craft collinear invariant shape."""

import sys

from .common import add_output_options, output_directory
from ..core.figures import png_bytes
from ..core.fmt import in_symbols, vector, symbols
from ..core.output import dumps

NAME = "invariant"

#: Every file invariant may write.
FILES = ("result.json", "gamma.png", "trajectories.png", "separations.png", "deviations.png", "hold_errors.png",
         "hold_charges.png")


def add_parser(sub):
    p = sub.add_parser(NAME, help="charges that hold a three-craft collinear invariant shape (Hogan & Schaub 2010)",
                       description="Charge products, the null-space parameter gamma of least largest charge "
                                   "(checked by an independent search), the charges, and a CasADi/CVODES "
                                   "verification of the shape; with a [control] section also the feedback "
                                   "that holds it (discrete LQR, allocation) and its nonlinear proof. Exit 0 "
                                   "if every requirement holds, 1 if a requirement (charge bound, "
                                   "verification, held shape) fails or the simulation fails, 2 on bad input.")
    p.add_argument("design", help="design file (TOML) with a [shape] table")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a summary")
    add_output_options(p, "result.json and the PNG figures; nothing is written without it")
    p.set_defaults(run=run)


def _vec(values, spec=".5g"):
    return "[" + vector(values, spec) + "]"


def render_text(result, sym=None):
    """The summary of an invariant-shape result, in the names ``sym`` of `lincoulomb.core.fmt.symbols` (those of
    stdout by default)."""
    sym = symbols() if sym is None else sym
    d = result.to_dict()
    chi, c2, le = sym["chi"], sym["C^2"], sym["le"]
    lines = [f"design {d['design']}: {d['orbit']} collinear shape, {chi} = {d['chi']:.6g}, "
             f"masses {_vec(d['masses_kg'])} kg, period {d['period_s']:.6g} s (n = {d['mean_motion_rad_s']:.6g} rad/s)",
             f"  separations r12, r23: apoapsis {_vec(d['separations_m']['apoapsis'])} m, "
             f"periapsis {_vec(d['separations_m']['periapsis'])} m, e = {d['eccentricity']:.4g}",
             f"  semi-major axes a1, a2, a3 = {_vec(d['semi_major_axes_m'])} m",
             f"  nominal products Q^12, Q^13, Q^23 = {_vec(d['charge_products_nominal_C2'])} {c2} (Eq. 23)",
             f"  {sym['gamma']} = {d['gamma']:.6g} {c2} (Eq. 29; search {d['gamma_check']['bracketing_gamma_C2']:.6g}, "
             f"largest charge agrees to {abs(d['gamma_check']['relative_difference']):.1e})",
             f"  products Q12, Q13, Q23 = {_vec(d['charge_products_C2'])} {c2}",
             f"  charges q1, q2, q3 = {_vec(d['charges_uC'], '.6g')} {sym['uC']} (largest {d['max_abs_charge_uC']:.6g} {sym['uC']})"]
    if d["debye_length_m"] is not None:
        lines.append(f"  Debye length {d['debye_length_m']:.6g} m: "
                     + ("compensated in the charges" if d["shielding_compensated"]
                        else "not compensated (an elliptic shape is not invariant under shielding)"))
    if d["charge_bound"] is not None:
        lines.append(f"  charge bound: {in_symbols(d['charge_bound']['message'], sym)}")
    v = d["verification"]
    if v is not None:
        s = v["stability"]
        lines.append(f"  verification (CVODES, {v['periods']:g} periods centred on the design state): "
                     f"|r23/r12 {sym['minus']} {chi}| {le} {v['max_ratio_error']:.3g}, collinearity {le} "
                     f"{v['max_collinearity_error_m']:.3g} m, separation error {le} {v['max_separation_error_m']:.3g} m")
        (a12, b12), (a23, b23) = v["separation_range_m"]["r12"], v["separation_range_m"]["r23"]
        lines.append(f"    r12 in [{a12:.6g}, {b12:.6g}] m, r23 in [{a23:.6g}, {b23:.6g}] m; "
                     f"energy drift {v['max_energy_drift_rel']:.2g}")
        lines.append(f"    forward run, largest |r23/r12 {sym['minus']} {chi}| per period: "
                     + ", ".join(f"{p['max_ratio_error']:.2g}" for p in v["forward"]["per_period"])
                     + ("" if v["forward"]["completed"] else f" (stopped: {in_symbols(v['forward']['error'], sym)})"))
        lines.append(f"    open loop {'unstable' if s['unstable'] else 'not unstable'}: Floquet multiplier "
                     f"{s['max_floquet_multiplier']:.4g} per period, e-folding time "
                     f"{s['e_folding_time_periods']:.3g} periods")
    if "control" in d:
        lines.extend(_control_lines(d["control"], sym))
    lines.append("PASSED" if result.passed else "FAILED: " + "; ".join(in_symbols(r.detail, sym) for r in result.failures))
    return "\n".join(lines)


def _control_lines(c, sym):
    """The controller and its nonlinear proof, for `render_text`."""
    if not c["designed"]:
        return [f"  control: no hold law ({in_symbols(c['error'], sym)})"]
    lines = [f"  control: {c['law']}, every {c['control_period_s']:.6g} s ({c['steps_per_period']} steps per period), "
             f"{c['weights']} weights (separation error {c['max_separation_error_m']:.3g} m, charge margin "
             f"{c['charge_margin']:.3g}), charges within {c['charge_bound_uC']:.6g} {sym['uC']}",
             f"    reachable {c['reachability_rank']} of 12 states, in-plane shape {c['reduced_rank']} of 6; "
             "uncontrollable: " + ", ".join(sorted({m["direction"] for m in c["uncontrollable"]}))]
    if "continuous_lqr" in c:
        cl = c["continuous_lqr"]
        lines.append(f"    continuous LQR slowest decay {cl['slowest_decay']:.4g} n; flown every control period it "
                     f"{'holds' if cl['stable_when_sampled'] else 'diverges'} (spectral radius "
                     f"{cl['sampled_spectral_radius_per_step']:.4g} per step), hence the discrete LQR")
        lines.append("    closed-loop eigenvalues [n]: " + ", ".join(f"{re:.4g}{im:+.4g}j" for re, im in
                                                                     c["closed_loop_eigenvalues"] if im >= 0))
        off = c["momentum_offset_m_per_1e-3"]
        lines.append(f"    angular-momentum mismatch 1e-3 without feed-forward: shape held {off['r12'] * 1e3:.4g} mm "
                     f"(r12) and {off['r23'] * 1e3:.4g} mm (r23) off")
    lines.append(f"    largest |Floquet multiplier| of the sampled closed loop {c['max_abs_floquet_multiplier']:.4g} "
                 "per period")
    nl = c["nonlinear"]
    lines.append(f"    nonlinear proof, {nl['periods']:g} periods, errors over the last {nl['last_periods']:g}:")
    for case in nl["cases"]:
        if not case["completed"]:
            lines.append(f"      {case['name']}: stopped: {in_symbols(case['error'], sym)}")
            continue
        lines.append(f"      {case['name']}: separation {case['max_separation_error_m']:.3g} m, line distance "
                     f"{case['max_collinearity_error_m']:.3g} m (in plane {case['max_collinearity_in_plane_m']:.3g}),"
                     f" |r23/r12 {sym['minus']} {sym['chi']}| {case['max_ratio_error']:.3g}, peak |q| {case['max_abs_charge_uC']:.6g} "
                     f"{sym['uC']}, saturated {100 * case['saturated_fraction']:.3g} %")
    ol = c["open_loop"]
    lines.append(f"    open loop from the in-plane case: separation error {ol['max_separation_error_m']:.3g} m"
                 + (f", stopped after {ol['completed_periods']:.3g} periods ({in_symbols(ol['error'], sym)})" if ol["error"]
                    else ""))
    cap = c["capture"]
    if cap is not None:
        if cap["largest_perturbation_m"] is None:
            lines.append("    capture: not even the in-plane case is captured")
        else:
            lines.append(f"    capture ({cap['periods']:g}-period runs): up to {cap['largest_perturbation_m']:.4g} m of "
                         "initial craft displacement along the in-plane case"
                         + (" (the search limit)" if cap["limited_by_search"]
                            else f", fails at {cap['smallest_failed_m']:.4g} m"))
    return lines


def output_files(result):
    """result.json and the figures as {file name: bytes}, and the JSON data written."""
    from ..invariant.plots import FIGURES, deviation_figure, gamma_figure, separation_figure, trajectory_figure

    design, shape = result.charges, result.design.shape
    title = result.design.name
    figures = {"gamma.png": lambda: gamma_figure(design, result.design.max_abs_charge, title)}
    if result.verification is not None:
        v = result.verification
        figures["trajectories.png"] = lambda: trajectory_figure(shape, v.window, title)
        figures["separations.png"] = lambda: separation_figure(shape, v.window, title)
        figures["deviations.png"] = lambda: deviation_figure(shape, v, title)
    control = result.control
    if control is not None and control.law is not None:
        from ..invariant.plots import hold_charge_figure, hold_error_figure

        figures["hold_errors.png"] = lambda: hold_error_figure(control, title)
        figures["hold_charges.png"] = lambda: hold_charge_figure(control, title)
    files = {name: png_bytes(make()) for name, make in figures.items()}
    data = result.to_dict()
    data["files"] = {name: FIGURES[name] for name in files}
    data["files"]["result.json"] = "this result"
    files["result.json"] = (dumps(data) + "\n").encode()
    return files, data


def run(args):
    from ..design import read_design

    loaded = read_design(args.design, ("invariant", "held"))
    design = loaded.design
    with output_directory(args, NAME, [loaded.file], names=FILES) as out:
        from ..invariant.analysis import analyze_invariant

        result = analyze_invariant(design)
        data = result.to_dict()
        if out is not None:
            files, data = output_files(result)
            out.publish(files)
    print(dumps(data) if args.json else render_text(result))
    if not result.passed:
        for r in result.failures:
            print(f"lincoulomb {NAME}: FAILED: {in_symbols(r.detail, symbols(sys.stderr))}", file=sys.stderr)
        return 1
    return 0
