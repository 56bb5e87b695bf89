"""Plot of `lincoulomb.actuator.basilisk.basilisk_comparison`: δL from both tools, and the difference
against the Basilisk step (a `lincoulomb.core.plot.Plot`; it computes nothing)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..core.figures import literal
from ..core.plot import Plot, collect, mark, panels

__all__ = ["basilisk_comparison_figure"]


def basilisk_comparison_figure(comparison: Any, title: str = "", *, ax: Any = None) -> Plot:
    """Three panels: δL of lincoulomb and of Basilisk at each step; δL_Basilisk - δL_lincoulomb over
    time; max |δL_Basilisk - δL_lincoulomb| against the step (log-log) with a first-order line.

    Parameters
    ----------
    comparison : BasiliskComparison
        `lincoulomb.actuator.basilisk.basilisk_comparison`'s result.
    title : str
        Shown above the panels of a figure of its own (the design and the tools by default).
    ax : sequence of 3 axes, optional
        The panels, left to right; a new figure (one row) by default.

    Returns
    -------
    Plot
        Lines by panel: ``dL``, ``difference``, ``step``.
    """
    fig, axes = panels(ax, (1, 3), figsize=(13.0, 4.0))
    axes = axes.reshape(-1)
    since = mark(axes)
    ax_dl, ax_diff, ax_step = axes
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
    for axis in (ax_dl, ax_diff):
        axis.grid(True, alpha=0.3)
    if ax is None:
        fig.suptitle(literal(title) if title else f"{literal(comparison.design)}: lincoulomb against Basilisk "
                                                  "(msmForceTorque)")
    return collect(fig, axes, ["dL", "difference", "step"], since)
