"""Figure of `lincoulomb.actuator.basilisk.basilisk_comparison`: δL from both tools, and the difference
against the Basilisk step."""

import numpy as np

from ..core.figures import literal, new_figure

__all__ = ["basilisk_comparison_figure"]


def basilisk_comparison_figure(comparison, title=""):
    """Three panels: δL of lincoulomb and of Basilisk at each step; δL_Basilisk - δL_lincoulomb over
    time; max |δL_Basilisk - δL_lincoulomb| against the step (log-log) with a first-order line."""
    fig = new_figure(figsize=(13.0, 4.0))
    ax_dl, ax_diff, ax_step = fig.subplots(1, 3)
    period = 2.0 * np.pi / comparison.orbit_rate
    ax_dl.plot(comparison.t / period, comparison.dL, "k-", lw=2.2, label="lincoulomb (CasADi, sampled)")
    for k, run in enumerate(comparison.runs):
        h = run.history
        ax_dl.plot(h.t / period, h.dL, "--", color=f"C{k}", lw=1.1, label=f"Basilisk, step {run.step_s:g} s")
        n = min(h.t.size, comparison.t.size)
        ax_diff.plot(h.t[:n] / period, (h.dL[:n] - comparison.dL[:n]) * 1e3, color=f"C{k}", lw=1.0,
                     label=f"step {run.step_s:g} s")
    ax_dl.set_xlabel("t [orbits]")
    ax_dl.set_ylabel("δL [m]")
    ax_dl.legend(fontsize=8)
    ax_dl.set_title(f"δL, control period {comparison.control_period_s:g} s", fontsize=10)
    ax_diff.set_xlabel("t [orbits]")
    ax_diff.set_ylabel("δL Basilisk − δL lincoulomb [mm]")
    ax_diff.legend(fontsize=8)
    ax_diff.set_title("difference", fontsize=10)
    steps = np.array([r.step_s for r in comparison.runs])
    errs = np.array([r.max_abs_diff_dL_m for r in comparison.runs])
    ax_step.loglog(steps, errs * 1e3, "o-", color="C3", label="max |difference|")
    if steps.size:
        ref = errs[np.argmin(steps)] * steps / steps.min()
        ax_step.loglog(steps, ref * 1e3, "k:", lw=1.0, label="first order (∝ step)")
    order = "" if comparison.order is None else f", slope {comparison.order:.3f}"
    ax_step.set_xlabel("Basilisk step [s]")
    ax_step.set_ylabel("max |δL Basilisk − δL lincoulomb| [mm]")
    ax_step.set_title(f"against the step{order}", fontsize=10)
    ax_step.grid(True, which="both", alpha=0.3)
    ax_step.legend(fontsize=8)
    for ax in (ax_dl, ax_diff):
        ax.grid(True, alpha=0.3)
    fig.suptitle(literal(title) if title else f"{literal(comparison.design)}: lincoulomb against Basilisk "
                                              "(msmForceTorque)")
    fig.tight_layout()
    return fig
