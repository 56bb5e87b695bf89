"""The actuator section of a two-craft report: voltages, the charging lag, the current limit, Basilisk.

Every number comes from the design's `lincoulomb.actuator.analysis.ActuatorAnalysis`.
"""

from ..core.document import Equation, Figure, Section, Table
from ..core.fmt import num
from .analysis import actuator_rows
from .plots import lag_figure, voltage_figure

__all__ = ["section"]


def section(analysis):
    """The actuator section of a design with ``[actuator]`` (its `ActuatorAnalysis`): voltages and charges, the lag
    margin, the capture and current-limit searches, the comparison with Basilisk."""
    design = analysis.design
    a = analysis.check
    act = design.actuator
    out = Section("Actuators: voltages, charging lag, current limit")
    radii = ", ".join("/".join(f"{r:g}" for r in craft) for craft in act.sphere_radii_m)
    out.add(f"Each craft holds a potential, not a charge: spheres of radii {radii} m, "
                + (f"|V| ≤ {act.max_abs_voltage_kV:g} kV, " if act.max_abs_voltage_kV is not None else "")
                + (f"charging time constant {act.charging_time_constant_s:g} s, "
                   if act.charging_time_constant_s is not None else "")
                + (f"emitter current ≤ {act.max_abs_current_uA:g} μA. " if act.max_abs_current_uA is not None
                   else ". ")
                + "The potentials follow from the charges through the elastance matrix, for two single spheres "
                  "V_i = k_c (q_i/R_i + q_j/L): with the paper's q₁ = −q₂ = q (Eqs. 21–22) and equal radii "
                  "V = ±k_c q (1/R − 1/L).")
    out.add(Table(("figure", "value"), tuple(actuator_rows(a))))
    out.add(Equation(r"\tilde\tau^* = \frac{\tilde C_2}{\tilde C_1}, \qquad "
                         r"\tau_c^* = \frac{\tilde C_2}{\tilde C_1\,\Omega}"),
                "The charging lag the PD law tolerates: the Routh–Hurwitz array of the lag-augmented "
                "loop reduces to C̃1 > 9, τ̃ > 0 and C̃2 > C̃1 τ̃ (lincoulomb.actuator.lag); other "
                "laws: bisection on the CasADi Routh conditions. At the bound the lag cancels the "
                "law's damping and both coupled pairs reach the imaginary axis.")
    if analysis.lag_sweep is not None:
        out.add(Figure("lag.png", lag_figure(analysis.lag_sweep, a.lag.tau_s, a.charging_time_constant_s,
                                                 f"{design.name}: lag margin"),
                           "The largest real part of the poles of the loop with the charging lag, from the "
                           "eigenvalues of the augmented model, against the time constant. Look where it crosses "
                           "zero: at the Routh–Hurwitz bound (dashed), which the eigenvalues confirm; the "
                           "design's time constant (dot) sits far to the left when the lag margin is large."))
    if a.nonlinear is not None:
        out.add(Figure("voltages.png", voltage_figure(a.nonlinear, a.max_abs_voltage_V, a.max_abs_current_A,
                                                    f"{design.name}: nonlinear loop with the actuator"),
                           "The nonlinear closed loop commanding voltages: the held potentials against what the "
                           "law's charges would need (a), the realised charges (b), the emitter currents (c) and "
                           "the response (d). Look at the start of (a): the largest potential is asked for at "
                           "the initial error, and (c) shows how little current the loop needs."))
    capture = analysis.capture
    if capture is not None:
        c = capture.to_dict()
        out.add(f"Capture search (nonlinear, with the voltage clip, the lag and the current limit): the "
                    f"loop converges from δL(0) up to {num(c['largest_captured_dL_m'], '.4g', ' m')} "
                    f"(bracket {num(c['bracket_m'], '.5g')} m, searched up to {c['searched_up_to_m']:g} m, "
                    f"{c['orbits']:g} orbits per run, converged: back to the libration residual band on the last "
                    "orbit). The static limit, where the largest potentials balance the gravity gradient "
                    "(q_max(L)² = |Q_ref| (L/L_ref)³ with q_max(L) = V_max/(k_c (1/R − 1/L))), is "
                    f"δL = {num(c['static_capture_dL_m'], '.4g', ' m')}: the swing of the capture overshoots it.")
    elif a.nonlinear_error is not None:
        out.add(f"Nonlinear loop with the actuator: failed: {a.nonlinear_error}.")
    elif a.nonlinear_skipped is not None:
        out.add(f"Nonlinear loop with the actuator: not simulated ({a.nonlinear_skipped}).")
    study = analysis.current_limit
    if study is not None:
        s = study.to_dict()
        out.add(f"The emitter current limit as a rate saturation |dq/dt| ≤ I_max: without a limit the loop's "
                    f"largest |dq/dt| from the design's initial state is {s['unlimited_peak_current_uA']:.4g} μA; "
                    "below it the limit saturates on the design's own manoeuvre, and larger initial errors need "
                    "more current. The capture search at each limit (the voltage clip and the lag kept):")
        out.add(Table(("I_max [μA]", "I_max / unlimited peak", "design's manoeuvre converges",
                           "largest captured δL(0) [m]"),
                          tuple((f"{r['max_abs_current_uA']:.4g}",
                                 f"{r['max_abs_current_uA'] / s['unlimited_peak_current_uA']:.3g}",
                                 "yes" if r["design_converges"] else "no",
                                 num(r["largest_captured_dL_m"], ".4g")) for r in s["rows"])))
        out.add("— : not even δL(0) = 0 converges (the design's ψ(0), θ(0) kept).")
    out.add(*_basilisk_hook(design, analysis))
    return out


def _basilisk_hook(design, analysis):
    """The Basilisk comparison figure of the actuator section (`ActuatorAnalysis.basilisk`), or why it is absent."""
    comparison, absent = analysis.basilisk
    if comparison is None:
        return (f"*Basilisk comparison: not shown ({absent}).*",)
    from .basilisk_plots import basilisk_comparison_figure

    return (Figure("basilisk.png", basilisk_comparison_figure(comparison, f"{design.name}: lincoulomb against "
                                                                          "Basilisk msmForceTorque"),
                   "δL from lincoulomb's nonlinear sampled loop and from the exported Basilisk scenario "
                   "(msmForceTorque with the design's spheres) at several Basilisk steps, their difference, and "
                   "its largest value against the step: Basilisk holds the force over each step, so the "
                   "difference is first order in the step."),)
