"""The report of a three-craft collinear invariant shape (Hogan & Schaub 2010)."""

from ..invariant.analysis import analyze_invariant
from ..invariant.plots import deviation_figure, gamma_figure, separation_figure, trajectory_figure
from ..core.fmt import requirement_rows, vector
from .document import Figure, Section, Table

__all__ = ["STEPS", "sections", "invariant_sections"]

STEPS = 3


def invariant_sections(design, progress):
    """Sections and metrics of an invariant-shape report."""
    progress.step("charge design and verification")
    result = analyze_invariant(design)
    d = result.to_dict()
    progress.step("figures")
    shape = design.shape
    sections = []
    sections.append(Section("Shape and orbit").add(Table(("quantity", "value"), (
        ("masses m1, m2, m3", f"{vector(d['masses_kg'])} kg"),
        ("shape ratio χ = r23/r12", f"{d['chi']:.6g}"),
        ("separations r12, r23 (apoapsis)", f"{vector(d['separations_m']['apoapsis'])} m"),
        ("separations r12, r23 (periapsis)", f"{vector(d['separations_m']['periapsis'])} m"),
        ("period", f"{d['period_s']:.6g} s (n = {d['mean_motion_rad_s']:.6g} rad/s), e = {d['eccentricity']:.4g}"),
        ("semi-major axes a1, a2, a3", f"{vector(d['semi_major_axes_m'])} m"),
        ("Debye length", "none" if d["debye_length_m"] is None else f"{d['debye_length_m']:g} m"),
    ))))
    gc = d["gamma_check"]
    sections.append(Section("Charge design").add(
        Table(("quantity", "value"), (
            ("nominal products Q12, Q13, Q23 (Eq. 23)", f"{vector(d['charge_products_nominal_C2'], '.6e')} C²"),
            ("null vector (Eq. 24)", vector(d["null_vector"])),
            ("γ of least largest charge (Eq. 29)", f"{d['gamma']:.6e} C²"),
            ("γ by independent bracketing search", f"{gc['bracketing_gamma_C2']:.6e} C² (largest charge agrees to "
                                                   f"{abs(gc['relative_difference']):.1e})"),
            ("products Q12, Q13, Q23", f"{vector(d['charge_products_C2'], '.6e')} C²"),
            ("charges q1, q2, q3", f"{vector(d['charges_uC'])} μC"),
            ("largest |q|", f"{d['max_abs_charge_uC']:.6g} μC"),
        )),
        Figure("gamma.png", gamma_figure(result.charges, design.max_abs_charge, design.name),
               "The reality condition Q12 Q13 Q23 and the charge magnitudes with their L∞ norm against γ "
               "(Figs. 6, 7, 9). Look at the marked minimum of the L∞ norm inside the admissible intervals: it is "
               "the γ the design uses.")))
    if d["charge_bound"] is not None:
        sections[-1].add(f"Charge bound: {d['charge_bound']['message']}")
    v = result.verification
    if v is not None:
        vd = d["verification"]
        s = vd["stability"]
        ok = all(r["passed"] for r in d["requirements"] if r["name"].startswith("max_"))
        sections.append(Section("Nonlinear verification").add(
            f"CasADi CVODES integration of Eq. (4) over {vd['periods']:g} periods centred on the design state: "
            f"|r23/r12 − χ| ≤ {vd['max_ratio_error']:.3g}, collinearity error ≤ {vd['max_collinearity_error_m']:.3g} m, "
            f"separation error ≤ {vd['max_separation_error_m']:.3g} m, relative energy drift "
            f"{vd['max_energy_drift_rel']:.2g}. The shape is open-loop "
            f"{'unstable' if s['unstable'] else 'not unstable'}: Floquet multiplier {s['max_floquet_multiplier']:.4g} "
            f"per period (e-folding time {s['e_folding_time_periods']:.3g} periods): any departure, even round-off, "
            "grows at that rate, so the check integrates a window centred on the design state (forward and "
            "backward) and a mission needs feedback to hold the shape.",
            Figure("trajectories.png", trajectory_figure(shape, v.window, design.name),
                   "The craft orbits about the centre of mass with the line joining them at several instants "
                   "(Figs. 8 and 10). Look at the lines: "
                   + ("the three craft stay collinear." if ok else "the craft leave the line (the check fails).")),
            Figure("separations.png", separation_figure(shape, v.window, design.name),
                   "r12 and r23 against time, simulated against designed. Look at the ratio: "
                   + ("r23 follows r12 by χ." if ok else "it departs from χ (the check fails).")),
            Figure("deviations.png", deviation_figure(shape, v, design.name),
                   "Departures from the design against time with the growth the Floquet multiplier predicts. Look "
                   "at their slope: it is the open-loop instability, not an integration error.")))
    rows = requirement_rows(result.requirements)
    sections.append(Section("Requirements").add(Table(("requirement", "value", "limit", "result", "detail"), rows),
                                                f"**{'All requirements hold.' if result.passed else 'The design fails.'}**"))
    return sections, {"kind": "invariant", **d}


#: The builder `lincoulomb.report.build` calls.
sections = invariant_sections
