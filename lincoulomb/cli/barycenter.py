"""``lincoulomb barycenter DESIGN.toml [--json] [--out DIR]``: CB-OEB deviations (Table 2, Figs. 1-2) and,
if the design has a ``[momentum]`` section, angular momentum and the OEB sum of a charged formation."""

from .common import add_output_options, output_directory
from ..core.figures import png_bytes
from ..core.fmt import num, symbols, verdict
from ..core.output import dumps

NAME = "barycenter"

FIGURES = {"fig1": "fig1_deviations.png", "fig2": "fig2_dRdot_vs_dR.png", "momentum": "momentum_oeb.png"}


def add_parser(sub):
    p = sub.add_parser(NAME, help="Cartesian vs orbit-element barycenter of a formation (Schaub & Kim 2004)",
                       description="CB-OEB deviations of a two-craft formation beside the paper's Table 2 "
                                   "(Figs. 1-2 with --out) and, with a [momentum] section, angular momentum "
                                   "and the OEB sum of a charged N-craft formation. Exit 0 if the physics "
                                   "checks hold, 1 if one fails, 2 on bad input.")
    p.add_argument("design", help="barycenter design file (TOML with a [chief] table)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    add_output_options(p, "the figures (PNG) and barycenter.json; nothing is written without it")
    p.set_defaults(run=run)


def render_text(design, result, momentum, checks):
    none = symbols()["none"]

    def _g(x, spec=".5g"):
        return num(x, spec, none=none)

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
        lines.append(f"  check {ch.name}: {verdict(ch.passed)}")
    return "\n".join(lines)


def run(args):
    from ..design import read_design

    loaded = read_design(args.design, "barycenter")
    design = loaded.design
    with output_directory(args, NAME, [loaded.file], names=(*FIGURES.values(), "barycenter.json")) as folder:
        from ..barycenter.analysis import analyze_barycenter

        analysis = analyze_barycenter(design)
        out = {**analysis.to_dict(), "figures": []}
        if folder is not None:
            files = {FIGURES[key]: png_bytes(fig) for key, fig in analysis.figures().items()}
            out["figures"] = [str(folder.path / name) for name in files]
            files["barycenter.json"] = (dumps(out) + "\n").encode()
            folder.publish(files)
    print(dumps(out) if args.json else render_text(design, analysis.table, analysis.momentum, analysis.requirements))
    return 0 if analysis.passed else 1
