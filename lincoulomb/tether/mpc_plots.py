"""The figure of the model predictive law: capture interval against the charge bound, MPC against clipped laws."""

from __future__ import annotations

from typing import Any

from ..core.plot import Plot, collect, mark, panels

__all__ = ["mpc_capture_figure"]

#: Colour and label of each law of `lincoulomb.tether.constrained.LAWS`.
STYLES = {"mpc": ("#1f77b4", "MPC (bound inside the law)"),
          "lqr_clipped": ("#ff7f0e", "discrete LQR, clipped (MPC unconstrained)"),
          "pd_clipped": ("#2ca02c", "paper's PD, clipped")}


def mpc_capture_figure(study: Any, title: str = "", *, initial_dL: float | None = None, ax: Any = None) -> Plot:
    """The δL(0) capture interval of each law against the charge bound: a bar per law and bound.

    Parameters
    ----------
    study : MPCStudy
        `lincoulomb.tether.constrained.MPCStudy`.
    title : str
        Above the axes of a figure of its own.
    initial_dL : float, optional
        The design's δL(0) [m], drawn as a dashed line.
    ax : axes, optional
        Where to draw; a new figure by default.

    Returns
    -------
    Plot
        Lines by panel: ``capture`` (one vertical bar per law and bound, ``None`` intervals left out).
    """
    fig, axes = panels(ax, 1, figsize=(7.5, 4.2))
    since = mark(axes)
    axis = axes[0]
    bounds = list(study.bounds_uC)
    step = (bounds[-1] - bounds[0]) / max(1, len(bounds) - 1) if len(bounds) > 1 else 0.1 * bounds[0]
    width = 0.05 * step
    for k, (name, pairs) in enumerate(study.capture.items()):
        colour, label = STYLES.get(name, ("#7f7f7f", name))
        for j, (bound, (lo, hi)) in enumerate(zip(bounds, pairs)):
            if lo is None or hi is None:
                continue
            x = bound + (k - 1) * width * 1.6
            axis.plot([x, x], [lo, hi], "-", color=colour, lw=5, solid_capstyle="butt",
                      label=label if j == 0 else None)
    axis.axhline(0.0, color="#444444", lw=0.6)
    if initial_dL is not None:
        axis.axhline(initial_dL, color="#444444", lw=0.9, ls="--", label=f"the design's δL(0) = {initial_dL:g} m")
    axis.set_xticks(bounds)
    axis.set_xlabel("charge bound q_max [μC]")
    axis.set_ylabel("converging δL(0) [m]")
    axis.grid(True, alpha=0.3)
    axis.legend(fontsize=7.5, loc="best")
    if title and ax is None:
        fig.suptitle(title)
    return collect(fig, axes, ["capture"], since)
