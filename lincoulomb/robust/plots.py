"""Plots of the robustness studies (object-oriented matplotlib, each returning a `lincoulomb.core.plot.Plot`).

Each takes a study's result and an optional ``ax``; they compute nothing.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..core.figures import literal
from ..core.plot import Plot, collect, mark, panels

__all__ = ["spectral_radius_figure", "offset_figure", "histogram_figure", "failure_figure"]


def spectral_radius_figure(sampling: Any, title: str = "", *, ax: Any = None) -> Plot:
    """Spectral radius of the sampled loop against the control period, without and with one sample of delay.

    Parameters
    ----------
    sampling : SamplingResult
        The sampled-control study (its ``curve``, bounds and periods).
    title : str
        The axes title ("Zero-order-hold charge control" by default).
    ax : axes, optional
        A new figure by default.

    Returns
    -------
    Plot
        Lines by panel: ``rho``.
    """
    fig, axes = panels(ax, 1, figsize=(7.5, 4.5))
    since = mark(axes)
    ax = axes[0]
    curve = sampling.curve
    bounds = ((curve["rho"], sampling.max_period, "-", "no delay"),
              (curve["rho_delayed"], sampling.max_period_delayed, "--", "one sample of delay"))
    for rho, bound, style, label in bounds:
        line, = ax.plot(curve["period_s"], rho, style, label=label)
        if math.isfinite(bound):
            ax.axvline(bound, color=line.get_color(), lw=0.8, ls=":")
            ax.annotate(f"T* = {bound:.0f} s ({bound / sampling.orbit_period:.4f} orbit)", (bound, 1.0),
                        xytext=(4, 8 + 14 * (style == "--")), textcoords="offset points", fontsize=8,
                        color=line.get_color())
    if sampling.design_period is not None:
        ax.axvline(sampling.design_period, color="0.4", lw=1.0, label="design's control period")
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_yscale("log")
    ax.set_xlabel("control period [s]")
    ax.set_ylabel("spectral radius ρ (stable below 1)")
    top = ax.secondary_xaxis("top", functions=(lambda s: s / sampling.orbit_period,
                                               lambda o: o * sampling.orbit_period))
    top.set_xlabel("control period [orbits]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title(literal(title) if title else "Zero-order-hold charge control")
    return collect(fig, axes, ["rho"], since)


def offset_figure(offset: Any, title: str = "", *, ax: Any = None) -> Plot:
    """The separation offset the design's law holds against the Debye length (Eq. O1 and first order).

    Parameters
    ----------
    offset : OffsetResult
        The plasma-offset study (its ``curve``, ``rows``, ``checks``, holding Debye length).
    title : str
        The axes title ("Separation held by the law in a plasma" by default).
    ax : axes, optional
        A new figure by default.

    Returns
    -------
    Plot
        Lines by panel: ``offset``.
    """
    fig, axes = panels(ax, 1, figsize=(7.0, 4.2))
    since = mark(axes)
    ax = axes[0]
    curve = offset.curve
    ax.plot(curve["debye_length_m"], curve["offset_m"], "-", label="force balance, Eq. (O1)")
    ax.plot(curve["debye_length_m"], curve["first_order_m"], "--", label="first order, Eq. (O2)")
    lam = np.array([r["debye_length_m"] for r in offset.rows])
    exact = np.array([np.nan if r["offset_m"] is None else r["offset_m"] for r in offset.rows])
    ax.plot(lam, exact, "o", color="C0")
    for check in offset.checks:
        ax.plot(check["debye_length_m"], check["simulated_m"], "s", mfc="none", ms=10, color="k")
    ax.plot([], [], "s", mfc="none", color="k", label="nonlinear simulation (5 orbits)")
    if 0 < offset.holding_debye_length < math.inf:
        ax.axvline(offset.holding_debye_length, color="C3", lw=0.8, ls=":",
                   label=f"no stable formation below {offset.holding_debye_length:.4g} m")
    ax.set_xscale("log")
    ax.set_xlabel("Debye length λ [m]")
    ax.set_ylabel("steady δL [m]")
    ax.grid(True, alpha=0.3, which="both")
    ax.legend(fontsize=8)
    ax.set_title(literal(title) if title else "Separation held by the law in a plasma")
    return collect(fig, axes, ["offset"], since)


def histogram_figure(mc: Any, title: str = "", *, ax: Any = None) -> Plot:
    """Histograms of the settling time and of the peak |q| of the Monte Carlo samples (successes and failures).

    Parameters
    ----------
    mc : MonteCarloResult
    title : str
        Shown above the panels of a figure of its own.
    ax : sequence of 2 axes, optional
        The settling-time and the peak-charge panels; a new figure (one row) by default.

    Returns
    -------
    Plot
        Panels ``settling``, ``peak`` (histograms draw patches, not lines: their lists are empty).
    """
    fig, axes = panels(ax, (1, 2), figsize=(10.0, 4.0))
    axes = axes.reshape(-1)
    since = mark(axes)
    ok = mc.data["success"].astype(bool)
    settle = mc.data["settling_orbits"].astype(float)
    peak = mc.data["peak_abs_q_uC"].astype(float)
    for axis, values, label, log in ((axes[0], settle, "settling time [orbits]", False),
                                     (axes[1], peak, "peak |q| [μC] (log scale)", True)):
        finite = np.isfinite(values) & (values > 0 if log else True)
        data = [values[finite & ok], values[finite & ~ok]]
        if finite.any():
            lo, hi = np.min(values[finite]), np.max(values[finite])
            hi = hi if hi > lo else lo * 1.01 + 1e-3
            bins = np.geomspace(lo, hi, 31) if log else np.linspace(lo, hi, 31)
            axis.hist(data, bins=bins, stacked=True, color=["C0", "C3"], label=["success", "failure"])
            if log:
                axis.set_xscale("log")
        axis.set_xlabel(label)
        axis.set_ylabel("samples")
        axis.grid(True, alpha=0.3)
    unsettled = int(np.count_nonzero(~np.isfinite(settle)))
    axes[0].set_title(f"settling ({unsettled} of {mc.samples} not settled, not shown)", fontsize=10)
    axes[1].set_title("peak charge needed", fontsize=10)
    axes[0].legend(fontsize=8)
    if title and ax is None:
        fig.suptitle(literal(title))
    return collect(fig, axes, ["settling", "peak"], since)


def failure_figure(mc: Any, title: str = "", *, ax: Any = None) -> Plot:
    """Samples over the two most influential parameters (`MonteCarloResult.sensitivity`), failures marked.

    Parameters
    ----------
    mc : MonteCarloResult
    title : str
        The axes title (the parameters' ranking by default).
    ax : axes, optional
        A new figure by default.

    Returns
    -------
    Plot
        Lines by panel: ``samples``.
    """
    fig, axes = panels(ax, 1, figsize=(6.5, 5.0))
    since = mark(axes)
    ax = axes[0]
    names = mc.sensitivity["most_influential"]
    ok = mc.data["success"].astype(bool)
    if len(names) == 2:
        x, y = mc.column(names[0]), mc.column(names[1])
        ax.plot(x[ok], y[ok], ".", color="0.6", ms=4, label=f"success ({int(ok.sum())})")
        ax.plot(x[~ok], y[~ok], "x", color="C3", ms=5, label=f"failure ({int((~ok).sum())})")
        rho = mc.sensitivity[mc.sensitivity["ranked_by"]]
        ax.set_xlabel(f"{names[0]} (ρ = {rho[names[0]]:+.2f})")
        ax.set_ylabel(f"{names[1]} (ρ = {rho[names[1]]:+.2f})")
        if names[1] == "debye_length_m":
            ax.set_yscale("log")
        if names[0] == "debye_length_m":
            ax.set_xscale("log")
        ax.legend(fontsize=8)
    else:
        ax.text(0.5, 0.5, "fewer than two uncertain parameters", ha="center", va="center", transform=ax.transAxes)
    ax.grid(True, alpha=0.3)
    ax.set_title(literal(title) if title else f"Failures against the two most influential parameters "
                 f"(Spearman ρ of {mc.sensitivity['ranked_by']})", fontsize=10)
    return collect(fig, axes, ["samples"], since)
