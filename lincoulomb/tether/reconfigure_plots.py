"""The figure of a reconfiguration (`lincoulomb.tether.reconfigure`): the NMPC against the PD tracker.

`reconfiguration_figure` takes a `lincoulomb.tether.reconfigure.Reconfiguration` and an optional
``ax`` (two axes), draws into the user's axes or a new constrained-layout figure, and returns a
`lincoulomb.core.plot.Plot`. It computes nothing; nothing here touches pyplot.
"""

from __future__ import annotations

from typing import Any

from ..core.figures import literal
from ..core.plot import Plot, collect, mark, panels

__all__ = ["reconfiguration_figure"]

#: One colour per controller.
NMPC, PD, TARGET = "C0", "C1", "k"


def reconfiguration_figure(result: Any, title: str = "", *, ax: Any = None) -> Plot:
    """Separation (a) and charge q₁ (b) of the NMPC and the PD tracker against time in orbits.

    Panel (a) draws the reference (dotted) and the target separation (dashed); panel (b) the held
    charges as steps and the bound ±q_max (dashed).

    Parameters
    ----------
    result : Reconfiguration
    title : str
        Shown above the panels of a figure of its own (user text, drawn as written).
    ax : sequence of 2 axes, optional
        The panels (a) and (b); a new figure by default.

    Returns
    -------
    Plot
        Lines by panel: ``separation``, ``charge``.
    """
    fig, axes = panels(ax, 2, figsize=(7.5, 6.0), sharex=True)
    since = mark(axes)
    top, bottom = axes
    target = result.manoeuvre.target_separation_m
    pd, nmpc = result.pd, result.nmpc
    top.plot(pd.t_orbits, pd.L_reference, ":", color="0.4", lw=1.0, label="reference")
    top.axhline(target, color=TARGET, ls="--", lw=0.8, label=f"target {target:g} m")
    for history, colour, label in ((nmpc, NMPC, "NMPC"), (pd, PD, "PD tracker")):
        top.plot(history.t_orbits, history.L, "-", color=colour, lw=1.2, label=label)
        bottom.step(history.t_orbits, history.q1, where="post", color=colour, lw=1.0, label=label)
    q_max = result.max_abs_charge * 1e6
    for sign in (1, -1):
        bottom.axhline(sign * q_max, color="red", ls="--", lw=0.8,
                       label=f"bound {q_max:.4g} μC" if sign > 0 else None)
    top.set_ylabel("L [m]")
    top.set_title("(a) separation", loc="left", fontsize=10)
    bottom.set_ylabel("q₁ [μC]")
    bottom.set_title("(b) control charge q₁ (q₂ = −q₁)", loc="left", fontsize=10)
    bottom.set_xlabel("time [orbits]")
    for axis in axes:
        axis.grid(True, alpha=0.3)
        axis.legend(loc="best", fontsize=8)
    if title and ax is None:
        fig.suptitle(literal(title))
    return collect(fig, axes, ["separation", "charge"], since)
