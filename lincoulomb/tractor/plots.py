"""Plots of an electrostatic tractor (object-oriented matplotlib, each returning a `lincoulomb.core.plot.Plot`).

* `reorbit_figure`: the debris's semi-major axis over the mission (Gauss, closed form) and, over the first
  orbits, the osculating semi-major axis of the nonlinear simulation against the Gauss line.
* `hover_region_figure`: the gains' stability region (symbolic Routh–Hurwitz) with the slowest decay rate.

Each takes a `lincoulomb.tractor.analysis.TractorAnalysis` and an optional ``ax``; they compute nothing
(the curves are the analysis's ``mission``, ``nonlinear`` and ``region``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..core.figures import literal
from ..core.plot import Plot, collect, mark, panels

__all__ = ["reorbit_figure", "hover_region_figure", "FIGURES"]


def reorbit_figure(analysis: Any, title: str = "", *, ax: Any = None) -> Plot:
    """The reorbit: a(t) - a0 over the mission, and the nonlinear drift against the Gauss rate.

    Parameters
    ----------
    analysis : TractorAnalysis
    title : str
        Added to the title of the upper panel.
    ax : sequence of 2 axes, optional
        Top: the mission [km against days]; bottom: the nonlinear run [m against hours].

    Returns
    -------
    Plot
        Lines by panel: ``mission``, ``nonlinear``.
    """
    fig, axes = panels(ax, 2, figsize=(8.0, 6.4))
    since = mark(axes)
    d = analysis.design
    days, a_km = analysis.mission
    top, bottom = axes
    top.plot(days, a_km - d.orbit_radius / 1e3, color="tab:blue", lw=1.5, label="Gauss, closed form")
    top.axhline(d.direction * d.reorbit / 1e3, color="k", ls="--", lw=0.9, label="target")
    top.set_xlabel("time [days]")
    top.set_ylabel("a - a0 [km]")
    top.grid(True, alpha=0.3)
    top.legend(loc="best", fontsize=8)
    top.set_title("debris semi-major axis over the reorbit" + (f" - {literal(title)}" if title else ""))
    run = analysis.nonlinear
    hours = run.t / 3600.0
    bottom.plot(hours, run.debris_a - run.debris_a[0], color="tab:orange", lw=1.2,
                label="nonlinear, osculating (vis-viva)")
    bottom.plot(hours, run.gauss_rate * run.t, "k--", lw=0.9, label="Gauss rate")
    bottom.set_xlabel("time [h]")
    bottom.set_ylabel("a - a0 [m]")
    bottom.grid(True, alpha=0.3)
    bottom.legend(loc="best", fontsize=8)
    return collect(fig, axes, ["mission", "nonlinear"], since)


def hover_region_figure(analysis: Any, title: str = "", *, ax: Any = None) -> Plot:
    """The closed loop's stability region in (k, p), the same gains on the three axes.

    Shaded where the symbolic Routh–Hurwitz conditions hold; contours of the slowest decay rate; the
    design's mean gains marked.

    Parameters
    ----------
    analysis : TractorAnalysis
    title : str
    ax : axes, optional

    Returns
    -------
    Plot
        Lines by panel: ``region``.
    """
    fig, axes = panels(ax, 1, figsize=(7.0, 5.2))
    since = mark(axes)
    axis = axes[0]
    r = analysis.region
    k, p = r["k"] * 1e6, r["p"] * 1e3
    axis.contourf(k, p, r["stable"].astype(float), levels=[0.5, 1.5], colors=["#d4ecd4"])
    rate = np.where(r["stable"], r["decay"] * 1e3, np.nan)
    if np.any(np.isfinite(rate)):
        lines = axis.contour(k, p, rate, levels=6, colors="0.3", linewidths=0.8)
        axis.clabel(lines, fmt=lambda v: f"{v:.2g}", fontsize=7)
    k0, p0 = r["design"]
    axis.plot([k0 * 1e6], [p0 * 1e3], "r*", ms=11, label="design")
    axis.axhline(0.0, color="k", lw=0.6)
    axis.axvline(0.0, color="k", lw=0.6)
    axis.set_xlabel("stiffness gain k [1e-6 / s^2]")
    axis.set_ylabel("damping gain p [1e-3 / s]")
    axis.legend(loc="upper left", fontsize=8)
    axis.set_title("hover stability region (shaded), slowest decay [1e-3 / s]"
                   + (f" - {literal(title)}" if title else ""))
    return collect(fig, axes, ["region"], since)


#: File name -> what it shows, as written by ``lincoulomb report``.
FIGURES = {
    "reorbit.png": "tractor: the debris's semi-major axis over the mission and the nonlinear drift",
    "hover_region.png": "tractor: the gains' stability region of the hover",
}
