"""``lincoulomb check DESIGN.toml [--json]``: stability and requirements of a tether design."""

NAME = "check"


def add_parser(sub):
    p = sub.add_parser(NAME, help="check a two-craft design's stability against its requirements",
                       description="Routh-Hurwitz conditions, closed-loop poles, damping, margins and "
                                   "settling of a two-craft design, checked against [requirements]. "
                                   "Exit 0 if all hold, 1 if any fails, 2 on bad input.")
    p.add_argument("design", help="design file (TOML)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    p.set_defaults(run=run)


def render_text(result, stream=None):
    """The terminal summary of a `CheckResult` (Unicode symbols where the stream can show them)."""
    from ..core.fmt import num, symbols, verdict

    sym = symbols(stream)
    none = sym["none"]
    d = result.to_dict()
    q1, q2 = d["reference_charges_C"]
    lines = [f"design {d['design']}: {result.design.law.describe()}",
             f"  Q_ref = {d['reference_charge_product_C2'] * 1e12:.6g} {sym['uC2']}, "
             f"q1 = {q1 * 1e6:.5g} {sym['uC']}, q2 = {q2 * 1e6:.5g} {sym['uC']}",
             "  characteristic polynomial (nd): " + " ".join(f"{c:+.6g}" for c in d["characteristic_polynomial_nd"]),
             f"  Routh-Hurwitz: {d['routh_hurwitz']['verdict']}; conditions "
             + ", ".join(d["routh_hurwitz"]["reduced_conditions"] or d["routh_hurwitz"]["conditions"]),
             "  poles (nd)                damping   wn (nd)   wn (rad/s)"]
    for m in d["modes"]:
        re, im = m["pole_nd"]
        lines.append(f"    {re:+9.5f} {im:+9.5f}j   {m['damping']:7.4f}   {m['natural_frequency_nd']:7.4f}"
                     f"   {m['natural_frequency_rad_s']:.4e}")
    for u in d["uncontrollable_modes"]:
        lines.append(f"    {u['pole_nd'][0]:+9.5f} {u['pole_nd'][1]:+9.5f}j   uncontrollable: {sym['theta']}, "
                     f"{u['frequency_rad_s']:.4e} rad/s")
    lines.append(f"  slowest decay {d['min_decay_rate_nd']:.4g} {sym['Omega']}; settling (2 %) {sym['dL']} "
                 f"{num(d['settling_orbits_dL'], none=none)} orbits, {sym['psi']} "
                 f"{num(d['settling_orbits_psi'], none=none)} orbits")
    lines.append(f"  gain margin {num(d['gain_margin_db'], none=none)} dB, phase margin "
                 f"{num(d['phase_margin_deg'], none=none)}{sym['deg']}")
    lines.append("  requirement                value        limit        result")
    for r in result.requirements:
        lines.append(f"    {r.name:<24} {num(r.value, none=none):<12} {num(r.limit, none=none):<12} {verdict(r.passed)}")
    lines.append("PASSED" if result.passed else "FAILED: " + "; ".join(
        f"{r.name} ({r.detail or num(r.value, none=none)})" for r in result.failures))
    return "\n".join(lines)


def run(args):
    from ..core.output import dumps
    from ..designs import load_tether_design
    from ..tether.check import check_design

    design = load_tether_design(args.design)
    result = check_design(design)
    print(dumps(result.to_dict()) if args.json else render_text(result))
    return 0 if result.passed else 1
