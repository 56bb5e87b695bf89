"""The report sections of an orbit-element barycenter study (Schaub & Kim 2004).

Every number comes from the design's `lincoulomb.barycenter.analysis.BarycenterResult`.
"""

from ..core.document import Figure, Section, Table
from ..core.fmt import num

__all__ = ["sections"]

NAMES = {"a": "a", "e": "e", "i": "i", "raan": "Ω", "argp": "ω", "M": "M"}


def sections(result, progress):
    """The sections of a barycenter report, from its `BarycenterResult`."""
    d = result.to_dict()
    progress.step("figures")
    figures = result.figures()
    c = d["chief"]
    conv = d["conventions"]
    out = [Section("Chief orbit and conventions").add(
        Table(("quantity", "value"), (
            ("chief (OEB) elements", f"a = {c['a_m'] / 1e3:.6g} km, e = {c['e']:.4g}, i = {c['i_deg']:.6g}°, "
                                     f"Ω = {c['raan_deg']:.6g}°, ω = {c['argp_deg']:.6g}°, M = {c['M_deg']:.6g}°"),
            ("masses", ", ".join(f"{m:g}" for m in conv["masses_kg"]) + " kg"),
            ("sizing of the differences", f"{conv['sizing']} to {conv['max_separation_m']:g} m"),
            ("evaluation", f"M = {conv['eval_M_deg']:.6g}°"),
        )))]
    rows = tuple((NAMES.get(r["element"], r["element"]), f"{r['dR_dot_m_s']:.6g}", f"{r['paper_dR_dot_m_s']:.6g}",
                  num(r["eps_dR_dot_pct"], ".3e"), f"{r['paper_eps_dR_dot_pct']:.4g}", f"{r['dR_m']:.6g}",
                  f"{r['paper_dR_m']:.6g}", num(r["eps_dR_pct"], ".3e"), f"{r['paper_eps_dR_pct']:.4g}")
                 for r in d["rows"])
    out.append(Section("Table 2: CB–OEB deviations").add(
        "Each element difference on its own, sized to the largest craft-to-barycenter separation; the exact "
        "deviation ΔX = X* − X̃ (Eq. 45) beside the paper, and the relative error ε of the second-order "
        "approximation with the Appendix constants (Eqs. 52–63).",
        Table(("δ", "ΔṘ [m/s]", "paper", "ε(ΔṘ) %", "paper", "ΔR [m]", "paper", "ε(ΔR) %", "paper"), rows),
        Figure("fig1_deviations.png", figures["fig1"],
               "ΔR (solid) and ΔṘ (dashed) against the size of each element difference (Fig. 1). Look at the "
               "quadratic growth: the CB and the OEB differ at second order only."),
        Figure("fig2_dRdot_vs_dR.png", figures["fig2"],
               "ΔṘ against ΔR for each element (Fig. 2). Look at the slopes: each element has its own ratio.")))
    if d["momentum"] is not None:
        s = d["momentum"]["reference_run"]
        sc = d["momentum"]["scaling"]
        out.append(Section("Momentum and the OEB under charging").add(
            f"Charged formation integrated with CasADi: |H0| = {s['H0_kg_m2_s']:.6e} kg m²/s; largest "
            f"|H − H0 − ∫τ_g| = {s['max_momentum_residual_kg_m2_s']:.3e} against a single craft's Coulomb angular "
            f"impulse of {s['max_craft_coulomb_impulse_kg_m2_s']:.3e}"
            + (": the Coulomb forces are internal." if result.requirements and result.requirements[0].passed
               else ": the momentum check fails."),
            Table(("element", "OEB-sum growth exponent", "element-difference exponent"),
                  tuple((NAMES.get(k, k), f"{sc['oeb_sum_exponents'][k]:.3f}",
                         f"{sc['element_difference_exponents'][k]:.3f}") for k in sc["oeb_sum_exponents"])),
            Figure("momentum_oeb.png", figures["momentum"],
                   "Angular momentum against the gravity impulse, and the mass-weighted element sum against the "
                   "separation scale. Look at the exponent: "
                   + ("2, so the OEB sum vanishes to first order." if result.passed
                      else "it departs from 2 here, see the checks below."))))
    if d["momentum"] is None:
        out.append(Section("Physics checks").add("No physics checks (the design has no [momentum] section)."))
    return out
