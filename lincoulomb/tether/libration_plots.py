"""Plots of the libration damping by separation modulation (`lincoulomb.tether.libration`).

* `libration_figure`: theta with and without the modulation, the theta envelope per orbit against
  the averaged prediction, and dL of both flights.
* `libration_frontier_figure`: the theta amplitude left after the flight against the charge bound.

Each takes a result (`lincoulomb.tether.libration.LibrationDamping`, `LibrationFrontier`) and an
optional ``ax``, draws into the user's axes or a new constrained-layout figure, and returns a
`lincoulomb.core.plot.Plot`, in the manner of `lincoulomb.tether.plots`. They compute nothing.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..core.figures import literal
from ..core.plot import Plot, collect, mark, panels

__all__ = ["libration_figure", "libration_frontier_figure"]

#: One colour per meaning.
UNDAMPED, DAMPED, PREDICTED = "C0", "C1", "k"


def _panel(ax, letter, text):
    ax.set_title(f"({letter}) {text}", loc="left", fontsize=10)


def _suptitle(fig, ax, title):
    if title and ax is None:
        fig.suptitle(literal(title))


def libration_figure(result: Any, title: str = "", *, ax: Any = None) -> Plot:
    """θ with and without the modulation (a), its envelope per orbit against the averaged prediction (b), δL (c).

    Parameters
    ----------
    result : LibrationDamping
    title : str
        Shown above the panels of a figure of its own (user text, drawn as written).
    ax : sequence of 3 axes, optional
        The panels (a) to (c); a new figure by default.

    Returns
    -------
    Plot
        Lines by panel: ``theta``, ``envelope``, ``dL``.
    """
    fig, axes = panels(ax, 3, figsize=(7.5, 8.0), sharex=True)
    since = mark(axes)
    law = result.law
    a, b, c = axes
    a.plot(result.undamped.t_orbits, result.undamped.theta, color=UNDAMPED, lw=0.8, label="law alone")
    a.plot(result.damped.t_orbits, result.damped.theta, color=DAMPED, lw=0.8, label="with the modulation")
    a.set_ylabel("θ [rad]")
    _panel(a, "a", "out-of-plane libration")
    a.legend(loc="upper right", fontsize=8.5)
    k = result.orbits
    b.semilogy(k - 1.0, result.envelope_undamped, "o", color=UNDAMPED, ms=3.5, label="law alone (max |θ| per orbit)")
    b.semilogy(k - 1.0, result.envelope_damped, "o", color=DAMPED, ms=3.5, label="with the modulation")
    b.semilogy(k - 1.0, result.envelope_predicted, "-", color=PREDICTED, lw=1.1, label="averaged prediction")
    for level, text in ((law.on, "full gain above"), (law.off, "off below")):
        b.axhline(level, color="0.6", ls=":", lw=0.9)
        b.annotate(f"{text} {level:.3g} rad", (k[0] - 1.0, level), fontsize=7.5, color="0.4",
                   xytext=(2, 2), textcoords="offset points")
    b.set_ylabel("θ amplitude [rad]")
    _panel(b, "b", f"envelope (fitted {_rate(result.fitted_decay)}, predicted {_rate(result.predicted_decay)} per orbit)")
    b.legend(loc="upper right", fontsize=8.5)
    c.plot(result.undamped.t_orbits, result.undamped.dL * 100, color=UNDAMPED, lw=0.8, label="law alone")
    c.plot(result.damped.t_orbits, result.damped.dL * 100, color=DAMPED, lw=0.8, label="with the modulation")
    c.set_ylabel("δL [cm]")
    c.set_xlabel("time [orbits]")
    _panel(c, "c", f"separation (last-orbit residual {result.residual_dL_damped_m * 100:.3g} cm, "
                   f"law alone {result.residual_dL_undamped_m * 100:.3g} cm)")
    for axis in axes:
        axis.grid(True, alpha=0.3)
    _suptitle(fig, ax, title)
    return collect(fig, axes, ["theta", "envelope", "dL"], since)


def _rate(value):
    return "—" if value is None else f"{value:+.3g}".replace("-", "−")


def libration_frontier_figure(frontier: Any, title: str = "", *, ax: Any = None) -> Plot:
    """The θ amplitude after the flight against the charge bound |q| ≤ bound × q_ref, modulated and not.

    Parameters
    ----------
    frontier : LibrationFrontier
    title : str
        Shown above the axes of a figure of its own.
    ax : axes, optional
        A new figure by default.

    Returns
    -------
    Plot
        Lines by panel: ``frontier``. Bounds that lost the formation are left out (gaps).
    """
    fig, axes = panels(ax, 1, figsize=(7.0, 4.5))
    since = mark(axes)
    axis = axes[0]
    bounds = np.asarray(frontier.bounds)
    axis.plot(bounds, frontier.theta_undamped, "o-", color=UNDAMPED, ms=4, label="law alone")
    axis.plot(bounds, frontier.theta_damped, "s-", color=DAMPED, ms=4, label="with the modulation")
    lost = ~np.isfinite(np.asarray(frontier.theta_damped))
    if lost.any():
        axis.plot(bounds[lost], np.zeros(int(lost.sum())), "x", color="red", ms=7,
                  label="formation lost (modulated)")
    axis.set_xlabel("charge bound |q|max / q_ref")
    axis.set_ylabel(f"θ amplitude after {frontier.orbits:.3g} orbits [rad]")
    axis.set_ylim(bottom=0.0)
    axis.set_title("libration left against the charge bound", fontsize=10)
    axis.grid(True, alpha=0.3)
    axis.legend(loc="best", fontsize=8.5)
    _suptitle(fig, ax, title)
    return collect(fig, axes, ["frontier"], since)
