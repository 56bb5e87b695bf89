"""Plots of a three-craft tether design (object-oriented matplotlib, each returning a `lincoulomb.core.plot.Plot`).

* `hold_error_figure`: the held tether's separation error, pitch and in-plane bend of every case of the
  proof against the open loop, and the out-of-plane tilt and bend the charges cannot reach.
* `hold_charge_figure`: the charges against their bound.

Each takes a `lincoulomb.trio.analysis.TrioResult` and an optional ``ax``; they compute nothing (the errors
are the result's ``case_errors`` and ``open_loop_errors``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..core.figures import literal
from ..core.plot import Plot, collect, held_charge_plot, mark, panels

__all__ = ["hold_error_figure", "hold_charge_figure", "FIGURES"]

_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:purple")
#: The errors of `lincoulomb.trio.nonlinear.hold_errors`, one panel each, and their axis labels.
_ERRORS = {"separation_m": "separation error [m]", "pitch_rad": "pitch |psi| [rad]",
           "bend_in_plane_m": "in-plane bend [m]", "tilt_rad": "tilt |theta| [rad]",
           "bend_out_of_plane_m": "out-of-plane bend [m]"}


def hold_error_figure(result: Any, title: str = "", *, ax: Any = None) -> Plot:
    """Errors of every case of the nonlinear proof (solid) and of the open loop (dashed) against time.

    Parameters
    ----------
    result : TrioResult
        With a law (its proof's cases and open loop).
    title : str
        Added to the title of the upper panel.
    ax : sequence of 5 axes, optional
        The panels, top to bottom: separation error, pitch, in-plane bend, tilt, out-of-plane bend;
        a new figure by default.

    Returns
    -------
    Plot
        Lines by panel: ``separation_m``, ``pitch_rad``, ``bend_in_plane_m``, ``tilt_rad``,
        ``bend_out_of_plane_m``.
    """
    fig, axes = panels(ax, 5, figsize=(8.0, 9.0), sharex=True)
    since = mark(axes)
    floor = 1e-16
    for k, (case, errors) in enumerate(zip(result.cases, result.case_errors)):
        time = case.run.t_orbits
        for axis, (name, label) in zip(axes, _ERRORS.items()):
            axis.semilogy(time, np.maximum(errors[name], floor), color=_COLOURS[k % 4], lw=1.0,
                          label=f"closed loop, {case.name}")
            axis.set_ylabel(label, fontsize=8)
    ol = result.open_loop
    for axis, name in zip(axes, _ERRORS):
        axis.semilogy(ol.t_orbits, np.maximum(result.open_loop_errors[name], floor), "k--", lw=1.2,
                      label="open loop, in-plane")
        axis.set_ylim(floor, None)
        axis.grid(True, which="major", alpha=0.3)
    axes[-1].set_xlabel("time [orbits]")
    axes[0].set_title("held three-craft tether: errors over the proof" + (f" - {literal(title)}" if title else ""))
    axes[0].legend(loc="upper right", fontsize=6)
    return collect(fig, axes, list(_ERRORS), since)


def hold_charge_figure(result: Any, title: str = "", *, ax: Any = None) -> Plot:
    """Charges of the last case of the proof against the bound (dashed) and the equilibrium (dotted).

    Parameters
    ----------
    result : TrioResult
        With a law.
    title : str
        Added to the axes title.
    ax : axes, optional
        A new figure by default.

    Returns
    -------
    Plot
        Lines by panel: ``charges``.
    """
    case = result.cases[-1]
    return held_charge_plot(case.run, result.law.q_max, result.equilibrium.charges, case.name, "equilibrium",
                            "orbits", title, ax=ax)


#: File name -> what it shows, as written by ``lincoulomb trio --out``.
FIGURES = {
    "hold_errors.png": "held tether: separation, pitch, bends and tilt of every case, closed loop against open loop",
    "hold_charges.png": "held tether: charges against their bound",
}
