"""``lincoulomb barycenter DESIGN.toml [--json] [--out DIR]``: CB-OEB deviations (Table 2, Figs. 1-2) and,
if the design has a ``[momentum]`` section, angular momentum and the OEB sum of a charged formation."""

import math
from pathlib import Path

from ..barycenter.momentum import oeb_scaling
from ..barycenter.plots import fig1_deviations, fig2_rate_against_position, momentum_figure
from ..barycenter.table2 import table2
from ..designfile import load_design
from ..output import dumps, write_bytes_atomic, write_text_atomic

NAME = "barycenter"

#: The total momentum may change by at most this fraction of one craft's Coulomb angular impulse.
MOMENTUM_TOLERANCE = 1e-3
#: Accepted range of the fitted growth exponent of the OEB sum (2 expected).
EXPONENT_RANGE = (1.8, 2.2)

FIGURES = {"fig1": "fig1_deviations.png", "fig2": "fig2_dRdot_vs_dR.png", "momentum": "momentum_oeb.png"}


def add_parser(sub):
    p = sub.add_parser(NAME, help="Cartesian vs orbit-element barycenter of a formation (Schaub & Kim 2004)",
                       description="CB-OEB deviations of a two-craft formation beside the paper's Table 2 "
                                   "(Figs. 1-2 with --out) and, with a [momentum] section, angular momentum "
                                   "and the OEB sum of a charged N-craft formation. Exit 0 if the physics "
                                   "checks hold, 1 if one fails, 2 on bad input.")
    p.add_argument("design", help="barycenter design file (TOML with a [chief] table)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    p.add_argument("--out", metavar="DIR", help="write the figures (PNG) and barycenter.json into DIR")
    p.set_defaults(run=run)


def _momentum_dict(scaling):
    runs = {f"{h.scale:g}": h.summary() for h in scaling.histories}
    base = min(scaling.histories, key=lambda h: abs(math.log(h.scale)))
    summary = base.summary()
    ratio = summary["max_momentum_residual_kg_m2_s"] / summary["max_craft_coulomb_impulse_kg_m2_s"]
    return {"reference_scale": base.scale, "reference_run": summary, "runs": runs,
            "momentum_residual_over_craft_coulomb_impulse": ratio, "scaling": scaling.to_dict()}


def _checks(momentum):
    if momentum is None:
        return []
    ratio = momentum["momentum_residual_over_craft_coulomb_impulse"]
    exps = momentum["scaling"]["oeb_sum_exponents"]
    lo, hi = EXPONENT_RANGE
    return [
        {"name": "momentum_changes_only_by_gravity_torque", "value": ratio, "limit": MOMENTUM_TOLERANCE,
         "passed": bool(ratio <= MOMENTUM_TOLERANCE)},
        {"name": "oeb_sum_second_order", "value": [exps[k] for k in exps], "limit": list(EXPONENT_RANGE),
         "passed": bool(all(lo <= v <= hi for v in exps.values()))},
    ]


def _g(x, spec=".5g"):
    return "-" if x is None else format(x, spec)


def render_text(design, result, momentum, checks):
    c = design.chief_dict()
    conv = result.conventions()
    lines = [f"design {design.name}: chief a = {c['a_m'] / 1e3:.6g} km, e = {c['e']:.4g}, i = {c['i_deg']:.6g} deg, "
             f"raan = {c['raan_deg']:.6g} deg, argp = {c['argp_deg']:.6g} deg, M = {c['M_deg']:.6g} deg",
             f"  {len(result.masses)} craft, masses {[float(x) for x in result.masses]} kg, differences "
             f"{[round(float(x), 6) for x in conv['difference_pattern']]} x delta; sizing '{conv['sizing']}' to "
             f"{conv['max_separation_m']:g} m; evaluated at M = {conv['eval_M_deg']:.6g} deg "
             f"(f = {conv['eval_true_anomaly_deg']:.6g} deg)",
             "  elem  delta          dRdot [m/s]  paper        eps %      paper      dR [m]       paper        "
             "eps %      paper"]
    for r in result.rows:
        d = r.to_dict()
        lines.append(f"  {r.element:<5} {r.delta:.6e} {r.delta_unit:<3} {r.dR_dot:.5e}  {d['paper_dR_dot_m_s']:.5e}  "
                     f"{_g(r.eps_dR_dot_pct, '+.3e')} {d['paper_eps_dR_dot_pct']:.4e} {r.dR:.5e}  "
                     f"{d['paper_dR_m']:.5e}  {_g(r.eps_dR_pct, '+.3e')} {d['paper_eps_dR_pct']:.4e}")
    if momentum is not None:
        s = momentum["reference_run"]
        sc = momentum["scaling"]
        lines += [
            f"  momentum ({len(design.momentum.masses)} craft, {design.momentum.orbits:g} orbit(s), "
            f"J2 {'on' if design.momentum.j2 else 'off'}, scale {momentum['reference_scale']:g}): "
            f"|H0| = {s['H0_kg_m2_s']:.6e} kg m^2/s",
            f"    max |H - H0 - int tau_g| = {s['max_momentum_residual_kg_m2_s']:.3e}; max |int tau_g| = "
            f"{s['max_gravity_impulse_kg_m2_s']:.3e}; one craft's Coulomb angular impulse up to "
            f"{s['max_craft_coulomb_impulse_kg_m2_s']:.3e}; total Coulomb {s['max_coulomb_impulse_kg_m2_s']:.1e}",
            "    OEB sum (1/M) sum m_i delta alpha_i of the CB's osculating elements, growth exponent with scale: "
            + ", ".join(f"{k} {v:.3f}" for k, v in sc["oeb_sum_exponents"].items()),
            "    element differences, exponent: "
            + ", ".join(f"{k} {v:.3f}" for k, v in sc["element_difference_exponents"].items())
            + f"; H - H_cb exponent {sc['H_minus_H_cb_exponent']:.3f}",
        ]
    for ch in checks:
        lines.append(f"  check {ch['name']}: {'pass' if ch['passed'] else 'FAIL'}")
    return "\n".join(lines)


def run(args):
    design = load_design(args.design, "barycenter")
    result = table2(design.chief_elements, design.masses, design.study, design.mu)
    scaling = None if design.momentum is None else oeb_scaling(design.chief_elements, design.momentum, design.mu)
    momentum = None if scaling is None else _momentum_dict(scaling)
    checks = _checks(momentum)
    passed = all(ch["passed"] for ch in checks)
    out = {"design": design.name, "passed": passed, "chief": design.chief_dict(), "mu_m3_s2": design.mu,
           **result.to_dict(), "momentum": momentum, "checks": checks, "figures": []}
    if args.out:
        folder = Path(args.out)
        figures = {"fig1": fig1_deviations(result), "fig2": fig2_rate_against_position(result)}
        if scaling is not None:
            figures["momentum"] = momentum_figure(scaling)
        for key, png in figures.items():
            write_bytes_atomic(folder / FIGURES[key], png)
            out["figures"].append(str(folder / FIGURES[key]))
        write_text_atomic(folder / "barycenter.json", dumps(out) + "\n")
    print(dumps(out) if args.json else render_text(design, result, momentum, checks))
    return 0 if passed else 1
