"""``lincoulomb trio DESIGN.toml [--json] [--out DIR]``: the three-craft Coulomb tether at GEO and its feedback."""

import sys

from .common import add_output_options, output_directory
from ..core.figures import png_bytes
from ..core.fmt import in_symbols, num, symbols, vector
from ..core.output import dumps

NAME = "trio"

#: Every file trio may write.
FILES = ("result.json", "hold_errors.png", "hold_charges.png")


def add_parser(sub):
    p = sub.add_parser(NAME, help="three craft on the orbit radial held by charge feedback (three-craft tether)",
                       description="Equilibrium charge family and its least largest charge, Hill-frame linear model "
                                   "with Routh-Hurwitz stability and the modes the gravity gradient holds, the LQR "
                                   "flown sampled, its nonlinear proof with point-mass gravity and the capture "
                                   "limit. Exit 0 if every requirement holds, 1 if one fails or a simulation "
                                   "fails, 2 on bad input.")
    p.add_argument("design", help="design file (TOML) with a [trio] table")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a summary")
    add_output_options(p, "result.json and the PNG figures; nothing is written without it")
    p.set_defaults(run=run)


def _poly(coeffs):
    return "[" + ", ".join(num(float(c), ".6g") for c in coeffs) + "]"


def render_text(result, sym=None):
    """The summary of a trio result, in the names ``sym`` of `lincoulomb.core.fmt.symbols` (those of stdout by
    default)."""
    sym = symbols() if sym is None else sym
    d = result.to_dict()
    e = d["equilibrium"]
    lin = d["linear"]
    om, c2, lam = sym["Omega"], sym["C^2"], sym["lambda"]
    root3 = "√3" if sym["sqrt"] == "√" else "sqrt(3)"
    lines = [f"design {d['design']}: three craft on the orbit radial, masses [{vector(d['masses_kg'], '.5g')}] kg, "
             f"separations [{vector(d['separations_m'], '.5g')}] m, {om} = {d['orbit_rate_rad_s']:.6g} rad/s",
             f"  equilibrium products Q12, Q13, Q23 = [{vector(e['charge_products_C2'])}] {c2} ({sym['gamma']} = "
             f"{e['gamma_C2']:.6g} {c2}, least largest charge; invariant shape at n = {root3} {om} agrees to "
             f"{e['invariant_shape_relative_difference']:.1e})",
             f"  charges q1, q2, q3 = [{vector(e['charges_uC'])}] {sym['uC']}; force balance residual "
             f"{e['force_balance_residual']:.1e}; bound {d['charge_bound_uC']:.6g} {sym['uC']}",
             f"  linear model (CasADi; finite differences agree to {max(lin['finite_difference_check'].values()):.1e})",
             f"    in-plane det({lam}I {sym['minus']} A) = {_poly(lin['in_plane']['characteristic_polynomial'])}: "
             f"{lin['in_plane']['routh_verdict']} (Routh: {lin['in_plane']['routh_rhp_roots']} right-half-plane roots)",
             f"    out-of-plane det({lam}I {sym['minus']} A) = {_poly(lin['out_of_plane']['characteristic_polynomial'])}: "
             f"{lin['out_of_plane']['routh_verdict']}",
             f"    modes [{om}]:"]
    seen = set()
    for m in lin["modes"]:
        re, im = m["eigenvalue"]
        key = (round(re, 6), round(abs(im), 6))
        if key in seen or (re < -1e-9 and (round(-re, 6), round(abs(im), 6)) in seen):
            continue
        seen.add(key)
        pair = "" if abs(im) < 1e-12 else f" {sym['pm']} {abs(im):.4g}j"
        lines.append(f"      {re:+.4g}{pair}: {in_symbols(m['mode'], sym)}; {m['held_by']}")
    c = d["control"]
    if not c["designed"]:
        lines.append(f"  control: no hold law ({in_symbols(c['error'], sym)})")
    else:
        cl = c["continuous_lqr"]
        lines.append(f"  control: {c['law']}, every {c['control_period_s']:.6g} s ({c['steps_per_orbit']} per orbit); "
                     f"continuous LQR slowest decay {cl['slowest_decay']:.4g} {om}, Routh {cl['routh']['routh_verdict']}; "
                     f"largest |Floquet multiplier| {c['max_abs_floquet_multiplier']:.4g} per orbit")
        nl = c["nonlinear"]
        lines.append(f"    nonlinear proof (point-mass gravity), {nl['orbits']:g} orbits, errors over the last "
                     f"{nl['last_orbits']:g}:")
        for k in nl["cases"]:
            if not k["completed"]:
                lines.append(f"      {k['name']}: stopped: {in_symbols(k['error'], sym)}")
                continue
            lines.append(f"      {k['name']}: separation {k['max_separation_error_m']:.3g} m, pitch "
                         f"{k['max_pitch_rad']:.3g} rad, in-plane bend {k['max_bend_in_plane_m']:.3g} m, tilt "
                         f"{k['max_tilt_rad']:.3g} rad, out-of-plane bend {k['max_bend_out_of_plane_m']:.3g} m, peak |q| "
                         f"{k['max_abs_charge_uC']:.5g} {sym['uC']}, saturated {100 * k['saturated_fraction']:.3g} %")
        ol = c["open_loop"]
        lines.append("    open loop from the in-plane case: "
                     + (f"stopped after {ol['completed_orbits']:.3g} orbits ({in_symbols(ol['error'], sym)})" if ol["error"]
                        else "completed"))
        cap = c["capture"]
        if cap is not None:
            lines.append("    capture: " + ("not even the in-plane case" if cap["largest_perturbation_m"] is None else
                                            f"up to {cap['largest_perturbation_m']:.4g} m of initial displacement "
                                            "along the in-plane case"
                                            + (" (the search limit)" if cap["limited_by_search"]
                                               else f", fails at {cap['smallest_failed_m']:.4g} m")))
    lines.append("PASSED" if result.passed else "FAILED: " + "; ".join(in_symbols(r.detail, sym) for r in result.failures))
    return "\n".join(lines)


def output_files(result):
    """result.json and the figures as {file name: bytes}, and the JSON data written."""
    from ..trio.plots import FIGURES, hold_charge_figure, hold_error_figure

    files = {}
    if result.law is not None:
        title = result.design.name
        files["hold_errors.png"] = png_bytes(hold_error_figure(result, title))
        files["hold_charges.png"] = png_bytes(hold_charge_figure(result, title))
    data = result.to_dict()
    data["files"] = {name: FIGURES[name] for name in files}
    data["files"]["result.json"] = "this result"
    files["result.json"] = (dumps(data) + "\n").encode()
    return files, data


def run(args):
    from ..design import read_design

    loaded = read_design(args.design, "trio")
    design = loaded.design
    with output_directory(args, NAME, [loaded.file], names=FILES) as out:
        from ..trio.analysis import analyze_trio

        result = analyze_trio(design)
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
