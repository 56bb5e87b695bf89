"""Plots of the actuator: voltages and charges of the nonlinear loop, the lag margin.

Each takes results and an optional ``ax``, and returns a `lincoulomb.core.plot.Plot`
(`lincoulomb.core.plot`); they compute nothing.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..core.figures import literal
from ..core.plot import Plot, collect, mark, panels

__all__ = ["voltage_figure", "lag_figure"]


def _panel(ax, letter, text):
    ax.set_title(f"({letter}) {text}", loc="left", fontsize=9.5)


def voltage_figure(response: Any, max_abs_voltage_V: float | None = None, max_abs_current_A: float | None = None,
                   title: str = "", *, ax: Any = None) -> Plot:
    """The nonlinear loop with the actuator: potentials (a), charges (b), emitter currents (c), δL and ψ (d).

    ``response`` is the loop's `lincoulomb.core.history.TimeHistory` (`lincoulomb.actuator.closedloop.
    actuator_response`).  In (a) thick lines are the held (clipped) potentials, thin dashed ones what the
    law's charges would need, dotted the limit [V]; the current limit [A] is drawn in (c) when the
    currents come within a fifth of it.

    Parameters
    ----------
    response : TimeHistory
    max_abs_voltage_V, max_abs_current_A : float, optional
        The limits to draw.
    title : str
        Shown above the panels of a figure of its own.
    ax : sequence of 4 axes, optional
        The panels (a) to (d); a new figure by default.

    Returns
    -------
    Plot
        Lines by panel: ``V``, ``q``, ``I``, ``motion``.
    """
    fig, axes = panels(ax, 4, figsize=(7.5, 9.0), sharex=True)
    since = mark(axes)
    r = response
    t = r.t_orbits
    for k, colour in ((1, "C0"), (2, "C3")):
        axes[0].plot(t, r[f"V{k}"], color=colour, lw=2.0, label=f"V{k} held")
        axes[0].plot(t, r[f"V{k}_cmd"], "--", color=colour, lw=0.8, label=f"V{k} commanded")
        axes[2].plot(t, r[f"I{k}"], color=colour, lw=1.2, label=f"dq{k}/dt")
    if max_abs_voltage_V is not None:
        for sign in (1, -1):
            axes[0].axhline(sign * max_abs_voltage_V / 1e3, color="k", ls=":", lw=0.9,
                            label="±V_max" if sign > 0 else None)
    peak_current = float(max(np.max(np.abs(r.I1)), np.max(np.abs(r.I2)))) * 1e-6
    if max_abs_current_A is not None and peak_current > 0.2 * max_abs_current_A:
        for sign in (1, -1):
            axes[2].axhline(sign * max_abs_current_A * 1e6, color="k", ls=":", lw=0.9,
                            label="±I_max" if sign > 0 else None)
    axes[1].plot(t, r.q1, color="C0", label="q1")
    axes[1].plot(t, r.q2, color="C3", label="q2")
    axes[3].plot(t, r.dL, color="C2", label="δL [m]")
    axes[3].plot(t, r.psi, color="C1", label="ψ [rad]")
    texts = ("craft potentials [kV]: held (thick) and commanded (dashed)", "realised charges [μC]",
             "emitter currents dq/dt [μA]", "δL [m] and ψ [rad]")
    for axis, letter, text in zip(axes, "abcd", texts):
        _panel(axis, letter, text)
        axis.grid(True, alpha=0.3)
        axis.legend(fontsize=7.5, loc="upper right", ncol=2)
    axes[-1].set_xlabel("time [orbits]")
    if title and ax is None:
        fig.suptitle(literal(title))
    return collect(fig, axes, ["V", "q", "I", "motion"], since)


def lag_figure(sweep: Any, bound_s: float | None, actual_s: float | None = None, title: str = "", *,
               ax: Any = None) -> Plot:
    """Largest real part of the lag-augmented loop's poles against the charging time constant (log axis).

    Parameters
    ----------
    sweep : (ndarray, ndarray)
        (τ_c [s], max Re(pole) [Ω]), `lincoulomb.actuator.lag.lag_sweep`.
    bound_s : float or None
        The Routh-Hurwitz bound τ_c* [s], a vertical line (none when None or infinite).
    actual_s : float, optional
        The design's τ_c [s], a marker on the curve.
    title : str
        The axes title.
    ax : axes, optional
        A new figure by default.

    Returns
    -------
    Plot
        Lines by panel: ``lag``.
    """
    fig, axes = panels(ax, 1, figsize=(7.0, 3.8))
    since = mark(axes)
    ax = axes[0]
    taus, real = sweep
    ax.semilogx(taus, real, color="C0", lw=1.6, label="max Re(pole), eigenvalues")
    ax.axhline(0.0, color="k", lw=0.8)
    if bound_s is not None and np.isfinite(bound_s):
        ax.axvline(bound_s, color="C3", ls="--", lw=1.2, label=f"Routh–Hurwitz bound τ_c* = {bound_s:.5g} s")
    if actual_s is not None:
        lo = taus[0]
        x = max(actual_s, lo)
        ax.plot([x], [np.interp(np.log(x), np.log(taus), real)], "o", color="C2",
                label=f"design τ_c = {actual_s:g} s" + (" (left of the axis)" if actual_s < lo else ""))
    ax.set_xlabel("charging time constant τ_c [s]")
    ax.set_ylabel("max Re(pole) [Ω]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    if title:
        ax.set_title(literal(title), fontsize=10)
    return collect(fig, axes, ["lag"], since)
