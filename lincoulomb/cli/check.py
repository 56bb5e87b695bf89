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


def _fmt(value, spec=".4g"):
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return format(value, spec)
    return str(value)


def render_text(result):
    d = result.to_dict()
    lines = [f"design {d['design']}: {result.design.law.describe()}",
             f"  Q_ref = {d['reference_charge_product_C2'] * 1e12:.6g} uC^2, "
             f"q1 = {d['reference_charges_C'][0] * 1e6:.5g} uC, q2 = {d['reference_charges_C'][1] * 1e6:.5g} uC",
             "  characteristic polynomial (nd): "
             + " ".join(f"{c:+.6g}" for c in d["characteristic_polynomial_nd"]),
             f"  Routh-Hurwitz: {d['routh_hurwitz']['verdict']}; conditions "
             + ", ".join(d["routh_hurwitz"]["reduced_conditions"] or d["routh_hurwitz"]["conditions"]),
             "  poles (nd)                damping   wn (nd)   wn (rad/s)"]
    for m in d["modes"]:
        re, im = m["pole_nd"]
        lines.append(f"    {re:+9.5f} {im:+9.5f}j   {m['damping']:7.4f}   {m['natural_frequency_nd']:7.4f}"
                     f"   {m['natural_frequency_rad_s']:.4e}")
    for u in d["uncontrollable_modes"]:
        lines.append(f"    {u['pole_nd'][0]:+9.5f} {u['pole_nd'][1]:+9.5f}j   uncontrollable: theta, "
                     f"{u['frequency_rad_s']:.4e} rad/s")
    lines.append(f"  slowest decay {d['min_decay_rate_nd']:.4g} Omega; settling (2 %) dL "
                 f"{_fmt(d['settling_orbits_dL'])} orbits, psi {_fmt(d['settling_orbits_psi'])} orbits")
    lines.append(f"  gain margin {_fmt(d['gain_margin_db'])} dB, phase margin {_fmt(d['phase_margin_deg'])} deg")
    lines.append("  requirement                value        limit        result")
    for r in d["requirements"]:
        lines.append(f"    {r['name']:<24} {_fmt(r['value']):<12} {_fmt(r['limit']):<12} "
                     f"{'pass' if r['passed'] else 'FAIL'}")
    lines.append("PASSED" if result.passed else "FAILED: " + "; ".join(
        f"{r.name} ({r.detail or _fmt(r.value)})" for r in result.failures))
    return "\n".join(lines)


def run(args):
    from ..core.output import dumps
    from ..designs import load_tether_design
    from ..tether.check import check_design

    design = load_tether_design(args.design)
    result = check_design(design)
    print(dumps(result.to_dict()) if args.json else render_text(result))
    return 0 if result.passed else 1
