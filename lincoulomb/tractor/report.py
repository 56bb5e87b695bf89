"""The report sections of an electrostatic tractor.

Every number comes from the design's `lincoulomb.tractor.analysis.TractorAnalysis`.
"""

from ..core.document import Figure, Section, Table
from .plots import hover_region_figure, reorbit_figure

__all__ = ["sections"]


def _cx(z):
    re = 0.0 if abs(z.real) < 1e-9 * abs(z) else z.real       # round-off of a pole on the imaginary axis
    return f"{re:.4g}" if abs(z.imag) < 1e-9 * abs(z) else f"{re:.4g} ± {abs(z.imag):.4g}j"


def _poles(poles):
    seen, out = set(), []
    for z in sorted(poles, key=lambda z: (z.real, abs(z.imag))):
        key = (round(z.real, 12), round(abs(z.imag), 12))
        if key not in seen:
            seen.add(key)
            out.append(_cx(z))
    return ", ".join(out)


def sections(analysis, progress):
    """The sections of a tractor report, from its `TractorAnalysis`."""
    d = analysis.design
    r = analysis.reorbit
    progress.step("figures")
    q_t, q_d = (q * 1e6 for q in r.charges)
    i_t, i_d = (q * 1e6 for q in r.isolated_charges)
    shield = "vacuum (no Debye length)" if d.debye_length is None else f"Debye length {d.debye_length:g} m"
    out = [Section("Geometry, voltages and charges").add(
        "Each craft is one conducting sphere; the charges come from the two-sphere elastance matrix (each craft's "
        "potential includes its neighbour's k_c q/L), the force carries the Debye factor (1 + L/λ) e^(−L/λ).",
        Table(("quantity", "value"), (
            ("orbit", f"circular, radius {d.orbit_radius / 1e3:.6g} km, period {d.orbit_period / 3600:.5g} h"),
            ("servicer (tug)", f"{d.servicer_mass:g} kg, sphere radius {d.servicer_radius:g} m, "
                               f"{d.servicer_voltage / 1e3:+g} kV"),
            ("debris", f"{d.debris_mass:g} kg, sphere radius {d.debris_radius:g} m, {d.debris_voltage / 1e3:+g} kV"),
            ("hover", f"{d.separation:g} m centre to centre, servicer {d.position} "
                      f"({'raises' if d.direction > 0 else 'lowers'} the orbit)"),
            ("plasma", shield),
            ("charges q_T, q_D (two-sphere elastance)", f"{q_t:.5g} μC, {q_d:.5g} μC"),
            ("isolated-sphere charges V R / k_c, for comparison", f"{i_t:.5g} μC, {i_d:.5g} μC"),
            ("attraction F", f"{r.force * 1e3:.5g} mN ({r.vacuum_force * 1e3:.5g} mN unshielded)"),
            ("servicer thrust F (1 + m_T/m_D)", f"{r.thrust * 1e3:.5g} mN"),
        )))]
    nl = analysis.nonlinear
    prop = ("—" if r.propellant is None else
            f"{r.propellant:.4g} kg (Isp {d.servicer_isp:g} s; {r.constant_mass_propellant:.4g} kg at constant "
            "mass)")
    out.append(Section("Reorbit").add(
        "Gauss's equation for the semi-major axis on a circular orbit, da/dt = 2a²v a_t/μ, with the tangential "
        "acceleration a_t = ±F/m_D of the debris; with F constant a^(−1/2) changes linearly, which gives a(t) and "
        "the days to go in closed form. The check: both craft integrated in inertial space (point-mass gravity, "
        "the Coulomb force from the elastance at the current separation, the servicer's thrust from the law) for "
        f"{d.simulation.orbits:g} orbits; the slope of the debris's osculating semi-major axis against the Gauss "
        "rate.",
        Table(("quantity", "value"), (
            ("da/dt (Gauss)", f"{r.rate * 86400 / 1e3:.6g} km/day"),
            ("da/dt (nonlinear simulation, fitted)", f"{nl.measured_rate * 86400 / 1e3:.6g} km/day (Gauss at the "
                                                     f"run's mean a: {nl.gauss_rate * 86400 / 1e3:.6g} km/day, "
                                                     f"relative difference {nl.relative_difference:.2g})"),
            (f"days to move a by {d.direction * d.reorbit / 1e3:+g} km", f"{r.duration / 86400:.5g} days"),
            ("Δv given to the debris", f"{r.delta_v:.4g} m/s"),
            ("servicer propellant", prop),
        )),
        Figure("reorbit.png", reorbit_figure(analysis, d.name),
               "Top: the debris's semi-major axis over the whole reorbit (Gauss, closed form) against the target. "
               "Bottom: the osculating semi-major axis of the nonlinear simulation over its first orbits against "
               "the Gauss rate (dashed): look at how the two lie on each other.")))
    h = analysis.hover
    hv = analysis.hover_verdict
    run = analysis.hover_run
    routh = h.routh
    rows = [(axis, f"{m['phase_margin_deg']:.4g}°", f"{m['crossover_rad_s']:.4g} rad/s",
             "none" if m["gain_margin"] is None else
             (f"×{m['gain_margin']:.3g} (gain reduction)" if m["gain_margin"] < 1 else f"×{m['gain_margin']:.3g}"))
            for axis, m in h.margins.items()]
    out.append(Section("Hover stability").add(
        "Clohessy–Wiltshire relative motion of the debris in the servicer's Hill frame with the Coulomb force "
        "(its charges re-solved at every separation) and Hogan & Schaub's spherical feedback, linearised by CasADi "
        "Jacobians at the hover; a python-control state space with the servicer's thrust as input. Gains "
        f"K = diag({', '.join(f'{v:.4g}' for v in d.stiffness_gains)}) 1/s², "
        f"P = diag({', '.join(f'{v:.4g}' for v in d.damping_gains)}) 1/s.",
        Table(("quantity", "value"), (
            ("open-loop poles (hover thrust held)", _poles(h.open_poles) + " 1/s"),
            ("closed-loop poles", _poles(hv["poles"]) + " 1/s"),
            ("Routh–Hurwitz at the design's gains", hv["routh"]),
            ("symbolic Routh conditions, in plane (k_L, k_θ, p_L, p_θ)",
             "; ".join(routh["in_plane"].reduced_conditions())),
            ("symbolic Routh conditions, out of plane (k_φ, p_φ)",
             "; ".join(routh["out_of_plane"].reduced_conditions())),
            ("in-plane/out-of-plane coupling of the closed loop", f"{h.coupling:.1e}"),
        )),
        "The law cancels the Clohessy–Wiltshire terms and the measured Coulomb force, so each spherical "
        "coordinate closes as s² + p s + k: the symbolic conditions are equivalent to every gain positive. The "
        "open loop has the unstable pole of the attraction (a closer debris is pulled harder).",
        Table(("loop opened (thrust axis)", "phase margin", "crossover", "gain margin"), tuple(rows)),
        f"Nonlinear hover: the law flown sampled every {d.simulation.control_period:g} s (its thrust held between "
        "instants, through the shared sampled-data engine) on both craft in inertial space; from an offset of "
        f"{list(d.simulation.hover_offset)} m of the debris (Hill frame) it brings the debris back; it ends "
        f"{run.hover_error[-1]:.3g} m from its hover point after "
        f"{d.simulation.orbits:g} orbits (the separation {abs(run.separation[-1] - d.separation):.3g} m from "
        f"{d.separation:g} m). What remains is the sampling's own offset: the thrust is held fixed in inertial "
        "space over a period T while the Hill frame turns by nT, a sideways force T_h nT/2 on average that the "
        f"stiffness m_T k_θ balances at {analysis.sampling_offset:.3g} m.",
        Figure("hover_region.png", hover_region_figure(analysis, d.name),
               "The stability region of the gains, the same on every axis: shaded where the symbolic Routh "
               "conditions hold (the positive quadrant), with contours of the slowest decay rate and the design "
               "marked.")))
    comparison, absent = analysis.basilisk
    sec = Section("Basilisk comparison")
    if comparison is None:
        sec.add(f"*Basilisk comparison: not shown ({absent}).*")
    else:
        sec.add(f"lincoulomb's law against Basilisk's etSphericalControl, driven by messages, over "
                f"{comparison.count} random relative states (0.3 to 3 separations away, any direction, relative "
                "velocities up to 5 cm/s, forces up to 10 mN): the commanded inertial forces agree "
                f"to {comparison.max_relative_difference:.1e} relative (largest command "
                f"{comparison.max_thrust * 1e3:.4g} mN).")
    scenario, why = analysis.basilisk_reorbit
    if scenario is None:
        sec.add(f"*Exported scenario: not run ({why}).*")
    else:
        text = (f"The exported scenario (`lincoulomb export basilisk`: both craft in Basilisk, msmForceTorque "
                f"in vacuum, etSphericalControl every 60 s, RK4 at {scenario.step_s:g} s) flown for one orbit: the "
                f"debris's drift {scenario.measured_rate * 86400 / 1e3:.6g} km/day against the Gauss rate in vacuum "
                f"{scenario.gauss_rate * 86400 / 1e3:.6g} km/day (relative difference "
                f"{scenario.relative_difference:.2g}); the separation ends at {scenario.final_separation_m:.5g} m.")
        if d.direction < 0:
            text += (" The trailing hover (θ_r = π) is where Basilisk's unwrapped angle error bites: once the debris "
                     "drifts below the servicer it sees an error of 2π.")
        sec.add(text)
    out.append(sec)
    return out
