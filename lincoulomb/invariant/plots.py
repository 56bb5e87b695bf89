"""Plots of an invariant-shape design (object-oriented matplotlib, each returning a `lincoulomb.core.plot.Plot`).

* `gamma_figure`: the reality cubic Q12 Q13 Q23 and the charge magnitudes with
  their L-infinity norm against gamma (Hogan & Schaub 2010, Figs. 5-7 and 9).
* `trajectory_figure`: the craft orbits with the line joining them at several
  instants (Figs. 8 and 10).
* `separation_figure`: r12 and r23 against time, simulated and designed (Fig. 11).
* `deviation_figure`: the departures from the design against time, forward run
  and centred window, with the growth the Floquet multiplier predicts.
* `hold_error_figure`: a held shape's separation and collinearity errors over the
  proof's periods, every closed-loop case against the open loop.
* `hold_charge_figure`: the charges of the held shape against their bound (drawn by
  `lincoulomb.core.plot.held_charge_plot`, as the three-craft tether's).

Each takes results and an optional ``ax`` and computes nothing: the curves over gamma are the
`ChargeDesign.gamma_sweep`, the design's separations are outputs of the verification's
trajectories (`lincoulomb.invariant.simulate.trajectory`), the held shape's errors the
`ControlResult.case_errors`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..core.errors import ParameterError
from ..core.figures import literal
from ..core.plot import Plot, collect, held_charge_plot, mark, panels

__all__ = ["gamma_figure", "trajectory_figure", "separation_figure", "deviation_figure", "hold_error_figure",
           "hold_charge_figure", "FIGURES"]

_COLOURS = ("tab:blue", "tab:orange", "tab:green")


def _plain(*axes):
    for ax in axes:
        for axis in (ax.xaxis, ax.yaxis):
            axis.get_major_formatter().set_useOffset(False)


def gamma_figure(design: Any, bound: float | None = None, title: str = "", *, ax: Any = None) -> Plot:
    """Reality cubic (a) and charge magnitudes (b) against gamma.

    gamma and the cubic are drawn in μC² (the cubic as its signed cube root, whose
    sign is the reality condition), so no axis needs an exponent.

    Parameters
    ----------
    design : ChargeDesign
        `lincoulomb.invariant.charges.ChargeDesign`; its ``gamma_sweep`` is drawn.
    bound : float, optional
        A charge bound [C], a dashed line in (b).
    title : str
        Added to the title of (a).
    ax : sequence of 2 axes, optional
        The panels (a) and (b); a new figure by default.

    Returns
    -------
    Plot
        Lines by panel: ``cubic``, ``charges``.
    """
    sweep = design.gamma_sweep
    ok = sweep.real
    mags, linf = sweep.magnitudes * 1e6, sweep.linf * 1e6
    lo, hi = sweep.gamma[0], sweep.gamma[-1]
    scale = design.max_abs_charge * 1e6
    x = sweep.gamma * 1e12
    fig, axes = panels(ax, 2, figsize=(7.5, 7.0), sharex=True)
    since = mark(axes)
    ax1, ax2 = axes
    ax1.plot(x, np.cbrt(sweep.cubic) * 1e12, color="k")
    ax1.axhline(0.0, color="0.5", lw=0.8)
    ax1.fill_between(x, 0, 1, where=~ok, transform=ax1.get_xaxis_transform(), color="0.85", hatch="//",
                     edgecolor="0.6", lw=0, label="imaginary charges")
    ax1.axvline(0.0, color="0.5", ls=":", lw=0.8)
    ax1.set_ylabel(r"$\sqrt[3]{Q_{12}Q_{13}Q_{23}}$ [μC²]")
    ax1.set_title("(a) reality condition, Eq. (26)" + (f" - {literal(title)}" if title else ""), loc="left",
                  fontsize=10)
    ax1.legend(loc="best", fontsize=8)
    for k in range(3):
        ax2.plot(x, mags[k], color=_COLOURS[k], lw=1.2, label=f"$|q_{k + 1}|$")
    ax2.plot(x, linf, color="k", lw=2.0, alpha=0.5, label=r"$L_\infty$")
    cands = [c for c in design.eq29.candidates if c.admissible and lo <= c.gamma <= hi]
    if cands:
        ax2.plot([c.gamma * 1e12 for c in cands], [c.max_abs_charge * 1e6 for c in cands], "o", mfc="none",
                 color="k", label="Eq. (29) candidates")
    ax2.plot([design.gamma * 1e12], [scale], "*", color="red", ms=12,
             label=fr"optimum $\gamma$ = {design.gamma * 1e12:.4g} μC²")
    if bound is not None:
        ax2.axhline(bound * 1e6, color="red", ls="--", lw=1.0, label=f"bound {bound * 1e6:.4g} μC")
    ax2.fill_between(x, 0, 1, where=~ok, transform=ax2.get_xaxis_transform(), color="0.85", lw=0)
    ax2.set_ylim(0.0, 4.0 * max(scale, 0 if bound is None else bound * 1e6))
    ax2.set_xlabel(r"$\gamma$ [μC²]")
    ax2.set_ylabel("charge magnitude [μC]")
    ax2.set_title(r"(b) charges and $L_\infty$ norm, Eqs. (25), (27)", loc="left", fontsize=10)
    ax2.legend(loc="upper right", fontsize=8)
    _plain(ax1, ax2)
    return collect(fig, axes, ["cubic", "charges"], since)


def trajectory_figure(shape: Any, trajectory: Any, title: str = "", lines: int = 12, *, ax: Any = None) -> Plot:
    """Orbits of the three craft over one period of ``trajectory``, joined at ``lines`` instants.

    Parameters
    ----------
    shape : InvariantShape
    trajectory : TimeHistory
        The three craft's motion (`lincoulomb.invariant.simulate.trajectory`).
    title : str
        Added to the axes title.
    lines : int
        How many instants the line joining the craft is drawn at.
    ax : axes, optional
        A new figure by default.

    Returns
    -------
    Plot
        Lines by panel: ``orbits``.
    """
    sel = np.flatnonzero((trajectory.t >= 0) & (trajectory.t <= shape.period * (1 + 1e-9)))
    pos = trajectory.r[sel]
    fig, axes = panels(ax, 1, figsize=(6.5, 6.5))
    since = mark(axes)
    axis = axes[0]
    for k in range(3):
        axis.plot(pos[:, k, 0], pos[:, k, 1], color=_COLOURS[k], label=f"craft {k + 1} ({shape.masses[k]:g} kg)")
    for i in np.linspace(0, sel.size - 1, lines, endpoint=False).astype(int):
        axis.plot(pos[i, :, 0], pos[i, :, 1], "k-", lw=1.0)
        axis.plot(pos[i, :, 0], pos[i, :, 1], "k.", ms=4)
    axis.plot([0], [0], "k+", ms=10, label="centre of mass")
    axis.set_aspect("equal")
    axis.set_xlabel("x [m]")
    axis.set_ylabel("y [m]")
    kind = "elliptic" if shape.elliptic else "circular"
    axis.set_title(f"{kind} invariant shape, one period" + (f" - {literal(title)}" if title else ""))
    axis.legend(loc="upper right", fontsize=8)
    return collect(fig, axes, ["orbits"], since)


def _designed(trajectory):
    if "r12_design" not in trajectory:
        raise ParameterError("trajectory", "has no design separations: made without the shape "
                                           "(lincoulomb.invariant.simulate.trajectory(..., shape))")
    return trajectory


def separation_figure(shape: Any, trajectory: Any, title: str = "", *, ax: Any = None) -> Plot:
    """Simulated and designed separations r12 and r23 against time (in periods).

    Parameters
    ----------
    shape : InvariantShape
    trajectory : TimeHistory
        A verification trajectory, with the design's separations (``r12_design``, ``r23_design``).
    title : str
        Added to the axes title.
    ax : axes, optional
        A new figure by default.

    Returns
    -------
    Plot
        Lines by panel: ``separations``.
    """
    _designed(trajectory)
    t = trajectory.t / shape.period
    fig, axes = panels(ax, 1, figsize=(7.5, 4.5))
    since = mark(axes)
    axis = axes[0]
    for k, name in enumerate(("r12", "r23")):
        axis.plot(t, trajectory[name], color=_COLOURS[k], label=f"{name} simulated")
        axis.plot(t, trajectory[f"{name}_design"], "k--", lw=0.8, label=f"{name} design" if k == 0 else None)
    axis.set_xlabel("time [periods]")
    axis.set_ylabel("separation [m]")
    axis.set_title("separations, centred verification window" + (f" - {literal(title)}" if title else ""))
    axis.legend(loc="best", fontsize=8)
    return collect(fig, axes, ["separations"], since)


def _departures(shape, traj):
    """|r23/r12 - chi|, collinearity / r12 and the separation error / r12 of a trajectory (its signals)."""
    _designed(traj)
    apo = shape.separations[0]
    error = np.maximum(np.abs(traj.r12 - traj.r12_design), np.abs(traj.r23 - traj.r23_design))
    return np.abs(traj.r23 / traj.r12 - shape.chi), traj.collinearity / apo, error / apo


def deviation_figure(shape: Any, verification: Any, title: str = "", *, ax: Any = None) -> Plot:
    """Departures from the design (log scale) against time, with the Floquet growth line.

    Parameters
    ----------
    shape : InvariantShape
    verification : Verification
        `lincoulomb.invariant.simulate.verify_design`'s result: the centred window, the forward run
        (with the design's separations) and the Floquet multipliers.
    title : str
        Added to the axes title.
    ax : axes, optional
        A new figure by default.

    Returns
    -------
    Plot
        Lines by panel: ``departures``.
    """
    fig, axes = panels(ax, 1, figsize=(7.5, 4.8))
    since = mark(axes)
    axis = axes[0]
    names = ("|r23/r12 - chi|", "collinearity / r12", "separation error / r12")
    floor = 1e-17
    for traj, style, label in ((verification.window, "-", "centred window"),
                               (verification.forward, ":", "forward run")):
        if traj is None:
            continue
        for k, err in enumerate(_departures(shape, traj)):
            axis.semilogy(traj.t / shape.period, np.maximum(err, floor), style, color=_COLOURS[k],
                          label=f"{names[k]}, {label}")
    mult = verification.stability.largest
    if verification.forward is not None and mult > 1:
        t = np.linspace(0, verification.periods, 50)
        ref = _departures(shape, verification.forward)[0]
        anchor = np.flatnonzero(verification.forward.t >= 0.5 * shape.period)
        if anchor.size and ref[anchor[0]] > 0:
            t0 = verification.forward.t[anchor[0]] / shape.period
            axis.semilogy(t, ref[anchor[0]] * mult ** (t - t0), "k--", lw=0.8,
                          label=f"Floquet growth x{mult:.3g} per period")
    axis.set_ylim(floor, 10.0)
    axis.set_xlabel("time [periods]")
    axis.set_ylabel("relative departure")
    axis.set_title("departures from the design" + (f" - {literal(title)}" if title else ""))
    axis.legend(loc="lower right", fontsize=7)
    return collect(fig, axes, ["departures"], since)


def hold_error_figure(control: Any, title: str = "", *, ax: Any = None) -> Plot:
    """Separation and collinearity errors of every case of the nonlinear proof, closed loop against open loop.

    Parameters
    ----------
    control : ControlResult
        `lincoulomb.invariant.closedloop.ControlResult` with a law; its ``case_errors`` and
        ``open_loop_errors`` are drawn.
    title : str
        Added to the title of the upper panel.
    ax : sequence of 2 axes, optional
        The separation-error and the collinearity panels; a new figure by default.

    Returns
    -------
    Plot
        Lines by panel: ``separation``, ``collinearity``.
    """
    plant = control.plant
    fig, axes = panels(ax, 2, figsize=(8.0, 6.4), sharex=True)
    since = mark(axes)
    ax1, ax2 = axes
    floor = 1e-16
    colours = ("tab:blue", "tab:orange", "tab:green", "tab:purple")
    for k, (case, (sep, col)) in enumerate(zip(control.cases, control.case_errors)):
        t = case.run.t_orbits
        ax1.semilogy(t, np.maximum(sep, floor), color=colours[k % 4], lw=1.0, label=f"closed loop, {case.name}")
        ax2.semilogy(t, np.maximum(col, floor), color=colours[k % 4], lw=1.0, label=f"closed loop, {case.name}")
    sep, col = control.open_loop_errors
    t = control.open_loop.t_orbits
    end = " (collision)" if control.open_loop.error and "collide" in control.open_loop.error else ""
    ax1.semilogy(t, np.maximum(sep, floor), "k--", lw=1.2, label=f"open loop, in-plane{end}")
    ax2.semilogy(t, np.maximum(col, floor), "k--", lw=1.2, label=f"open loop, in-plane{end}")
    allowed = control.settings.allowed_error(plant.shape)
    for axis in (ax1, ax2):
        axis.axhline(allowed, color="red", ls=":", lw=1.0, label=f"allowed {allowed:g} m")
        axis.set_ylim(floor, 10 * plant.length)
        axis.grid(True, which="major", alpha=0.3)
    ax1.set_ylabel("separation error [m]")
    ax2.set_ylabel("distance of craft 2\nfrom the line 1-3 [m]")
    ax2.set_xlabel("time [periods]")
    ax1.set_title("held shape: errors over the proof" + (f" - {literal(title)}" if title else ""))
    ax1.legend(loc="upper right", fontsize=7)
    return collect(fig, axes, ["separation", "collinearity"], since)


def hold_charge_figure(control: Any, title: str = "", *, ax: Any = None) -> Plot:
    """Charges of the combined (or in-plane) case of the proof against the charge bound, saturated steps marked.

    Parameters
    ----------
    control : ControlResult
        `lincoulomb.invariant.closedloop.ControlResult` with a law; its last case is drawn.
    title : str
        Added to the axes title.
    ax : axes, optional
        A new figure by default.

    Returns
    -------
    Plot
        Lines by panel: ``charges``.
    """
    case = control.cases[-1]
    return held_charge_plot(case.run, control.law.q_max, control.plant.charges, case.name, "design", "periods",
                            title, ax=ax)


#: File name -> what it shows, as written by ``lincoulomb invariant --out``.
FIGURES = {
    "gamma.png": "reality cubic, charge magnitudes and L-infinity norm against gamma (Figs. 6, 7, 9)",
    "trajectories.png": "orbits of the craft and the line joining them (Figs. 8, 10)",
    "separations.png": "r12 and r23 against time, simulated and designed (Fig. 11)",
    "deviations.png": "departures from the design against time, with the Floquet growth",
    "hold_errors.png": "held shape: separation and collinearity errors, closed loop against open loop",
    "hold_charges.png": "held shape: charges against their bound",
}
