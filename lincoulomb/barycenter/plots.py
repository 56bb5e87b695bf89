"""Plots of the barycenter studies (object-oriented matplotlib, each returning a `lincoulomb.core.plot.Plot`).

Figs. 1 and 2 of Schaub & Kim (2004) from a `Table2Result`, and a momentum/OEB figure from a
`ScalingResult`. Each takes an optional ``ax`` and computes nothing; the renderers turn them into
PNG bytes (`lincoulomb.core.figures.png_bytes`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..core.figures import literal
from ..core.plot import Plot, collect, mark, panels
from .elements import ELEMENT_NAMES

__all__ = ["fig1_deviations", "fig2_rate_against_position", "momentum_figure"]

_LABELS = {"a": "δa", "e": "δe", "i": "δi", "raan": "δΩ", "argp": "δω", "M": "δM"}
_MARKERS = "osv^Dx"


def fig1_deviations(result: Any, *, ax: Any = None, title: str = "") -> Plot:
    """Fig. 1: Delta R (solid, left axis) and Delta Rdot (dashed, right axis) along each element's sweep.

    The abscissa is the separation each step sizes (k D / steps), the common scale of the
    six element differences.

    Parameters
    ----------
    result : Table2Result
    ax : axes, optional
        The panel (its right axis is a twin made on it); a new figure by default.
    title : str
        Shown above the axes of a figure of its own.

    Returns
    -------
    Plot
        Lines by panel: ``deviations`` (ΔR, then ΔṘ on the twin).
    """
    fig, axes = panels(ax, 1, figsize=(7.5, 4.8))
    since = mark(axes)
    ax1 = axes[0]
    ax2 = ax1.twinx()
    for k, sweep in enumerate(result.sweeps):
        color = f"C{k}"
        ax1.plot(sweep.separations, sweep.dR, "-" + _MARKERS[k], color=color, ms=4, lw=1.3,
                 label=_LABELS[sweep.element])
        ax2.plot(sweep.separations, sweep.dR_dot * 1e6, "--" + _MARKERS[k], color=color, ms=4, lw=1.1, mfc="none")
    ax1.set_xlabel(f"craft-to-barycenter separation sizing δα_i [m] (sizing: {result.study.sizing})")
    ax1.set_ylabel("ΔR [m]  (solid)")
    ax2.set_ylabel("ΔṘ [μm/s]  (dashed)")
    ax1.grid(True, alpha=0.3)
    ax1.legend(title="varied element", loc="upper left", fontsize=8)
    ax1.set_title(f"CB-OEB deviations, {len(result.masses)} craft (Schaub & Kim 2004, Fig. 1)")
    if title and ax is None:
        fig.suptitle(literal(title))
    return collect(fig, axes, ["deviations"], since, twins={"deviations": [ax2]})


def fig2_rate_against_position(result: Any, *, ax: Any = None, title: str = "") -> Plot:
    """Fig. 2: Delta Rdot against Delta R for each element's sweep (equal steps in delta alpha_i).

    Parameters
    ----------
    result : Table2Result
    ax : axes, optional
        A new figure by default.
    title : str
        Shown above the axes of a figure of its own.

    Returns
    -------
    Plot
        Lines by panel: ``rate``.
    """
    fig, axes = panels(ax, 1, figsize=(6.5, 4.8))
    since = mark(axes)
    axis = axes[0]
    for k, sweep in enumerate(result.sweeps):
        axis.plot(sweep.dR, sweep.dR_dot * 1e6, "-" + _MARKERS[k], color=f"C{k}", ms=4, lw=1.2,
                  label=_LABELS[sweep.element])
    axis.set_xlabel("ΔR [m]")
    axis.set_ylabel("ΔṘ [μm/s]")
    axis.grid(True, alpha=0.3)
    axis.legend(title="varied element", fontsize=8)
    axis.set_title("ΔṘ against ΔR (Schaub & Kim 2004, Fig. 2)")
    if title and ax is None:
        fig.suptitle(literal(title))
    return collect(fig, axes, ["rate"], since)


def momentum_figure(scaling: Any, *, ax: Any = None, title: str = "") -> Plot:
    """Angular momentum and OEB sum of the charged-formation runs.

    (a) For the run nearest scale 1: the change of the total momentum, the gravity angular
    impulse, their difference, one craft's Coulomb angular impulse and the total Coulomb one
    (magnitudes of the run's vectors).
    (b) Max over time of |S_k| (solid) and of the element differences (dashed) against the
    separation scale, normalised to the smallest scale, with s and s^2 guides.

    Parameters
    ----------
    scaling : ScalingResult
    ax : sequence of 2 axes, optional
        The panels (a) and (b); a new figure (one row) by default.
    title : str
        Shown above the panels of a figure of its own.

    Returns
    -------
    Plot
        Lines by panel: ``momentum``, ``scaling``.
    """
    from matplotlib.ticker import FuncFormatter, NullFormatter

    fig, axes = panels(ax, (1, 2), figsize=(12.0, 4.6))
    axes = axes.reshape(-1)
    since = mark(axes)
    ax1, ax2 = axes
    scale, h = scaling.reference()
    t = h.t_orbits[1:]
    curves = (("|H(t) − H(0)|", np.linalg.norm(h.H - h.H[0], axis=-1), "-", "C0"),
              ("|∫τ_g dt| (gravity)", np.linalg.norm(h.gravity_impulse, axis=-1), "--", "C1"),
              ("|H(t) − H(0) − ∫τ_g dt|", np.linalg.norm(h.momentum_residual, axis=-1), "-", "C3"),
              ("max_i |∫R_i × F_i dt| (one craft, Coulomb)",
               np.max(np.linalg.norm(h.coulomb_craft_impulse, axis=-1), axis=-1), "-.", "C2"),
              ("|Σ_i ∫R_i × F_i dt| (all craft, Coulomb)", np.linalg.norm(h.coulomb_impulse, axis=-1), ":", "C4"))
    for label, y, style, color in curves:
        ax1.semilogy(t, np.maximum(y[1:], 1e-30), style, color=color, label=label, lw=1.3)
    ax1.set_xlabel("t [orbits]")
    ax1.set_ylabel("angular momentum [kg m²/s]")
    ax1.set_title(f"(a) total angular momentum, scale {scale:g}", fontsize=10)
    ax1.grid(True, alpha=0.3, which="both")
    ax1.legend(fontsize=7, loc="best")
    s = scaling.scales
    for j, name in enumerate(ELEMENT_NAMES):
        y = scaling.max_abs_oeb_sum[:, j]
        z = scaling.max_abs_element_difference[:, j]
        ax2.loglog(s, y / y[0], "-" + _MARKERS[j], color=f"C{j}", ms=4,
                   label=f"{_LABELS[name]}: Σ slope {scaling.exponents[j]:.3f}")
        ax2.loglog(s, z / z[0], "--" + _MARKERS[j], color=f"C{j}", ms=3, lw=0.9)
    ax2.loglog(s, (s / s[0])**2, "k:", lw=1.5, label="s²")
    ax2.loglog(s, s / s[0], "k-.", lw=1.0, label="s")
    ticks = FuncFormatter(lambda v, _: f"{v:g}")
    ax2.set_xticks(s)
    ax2.xaxis.set_major_formatter(ticks)
    ax2.xaxis.set_minor_formatter(NullFormatter())
    top = max(float(np.max(scaling.max_abs_oeb_sum / scaling.max_abs_oeb_sum[0])), float((s[-1] / s[0])**2))
    ax2.set_yticks([2.0**k for k in range(int(np.floor(np.log2(top))) + 1)])
    ax2.yaxis.set_major_formatter(ticks)
    ax2.yaxis.set_minor_formatter(NullFormatter())
    ax2.set_xlabel("separation scale s (charges × s^1.5)")
    ax2.set_ylabel("max over time, normalised to the smallest s")
    ax2.set_title("(b) (1/M) Σ m_i δα_i of the CB's elements (solid), δα_i (dashed)", fontsize=10)
    ax2.grid(True, alpha=0.3, which="both")
    ax2.legend(fontsize=7)
    if title and ax is None:
        fig.suptitle(literal(title))
    return collect(fig, axes, ["momentum", "scaling"], since)
