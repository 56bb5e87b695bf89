"""Figures of an invariant-shape design, as matplotlib `Figure` objects (object-oriented API).

* `gamma_figure`: the reality cubic Q12 Q13 Q23 and the charge magnitudes with
  their L-infinity norm against gamma (Hogan & Schaub 2010, Figs. 5-7 and 9).
* `trajectory_figure`: the craft orbits with the line joining them at several
  instants (Figs. 8 and 10).
* `separation_figure`: r12 and r23 against time, simulated and designed (Fig. 11).
* `deviation_figure`: the departures from the design against time, forward run
  and centred window, with the growth the Floquet multiplier predicts.
* `hold_error_figure`: a held shape's separation and collinearity errors over the
  proof's periods, every closed-loop case against the open loop.
* `hold_charge_figure`: the charges of the held shape against their bound.
"""

import numpy as np

from ..core.figures import literal, new_figure
from .linf import max_abs_charge
from .shape import charge_magnitudes, products_on_line
from .simulate import design_separations, separations

__all__ = ["gamma_figure", "trajectory_figure", "separation_figure", "deviation_figure", "hold_error_figure",
           "hold_charge_figure", "FIGURES"]

_COLOURS = ("tab:blue", "tab:orange", "tab:green")


def _gamma_range(design):
    roots = -design.nominal / design.null
    points = np.concatenate([roots, [design.gamma, 0.0]])
    lo, hi = points.min(), points.max()
    pad = 0.35 * (hi - lo if hi > lo else abs(hi) or 1e-12)
    return lo - pad, hi + pad


def gamma_figure(design, bound=None, title=""):
    """Reality cubic (a) and charge magnitudes (b) against gamma (``design``: a `ChargeDesign`; ``bound`` in C).

    gamma and the cubic are drawn in μC² (the cubic as its signed cube root, whose
    sign is the reality condition), so no axis needs an exponent.
    """
    lo, hi = _gamma_range(design)
    g = np.linspace(lo, hi, 4001)
    q = products_on_line(design.nominal, design.null, g)
    cubic = q[0] * q[1] * q[2]
    ok = cubic > 0
    mags = np.where(ok, charge_magnitudes(q), np.nan) * 1e6
    linf = np.where(ok, max_abs_charge(design.nominal, design.null, g), np.nan) * 1e6
    scale = design.max_abs_charge * 1e6
    x = g * 1e12
    fig = new_figure(figsize=(7.5, 7.0))
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    ax1.plot(x, np.cbrt(cubic) * 1e12, color="k")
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
    for ax in (ax1, ax2):
        for axis in (ax.xaxis, ax.yaxis):
            axis.get_major_formatter().set_useOffset(False)
    fig.tight_layout()
    return fig


def trajectory_figure(shape, trajectory, title="", lines=12):
    """Orbits of the three craft over one period of ``trajectory``, joined at ``lines`` instants."""
    sel = np.flatnonzero((trajectory.t >= 0) & (trajectory.t <= shape.period * (1 + 1e-9)))
    pos = trajectory.r[sel]
    fig = new_figure(figsize=(6.5, 6.5))
    ax = fig.subplots()
    for k in range(3):
        ax.plot(pos[:, k, 0], pos[:, k, 1], color=_COLOURS[k], label=f"craft {k + 1} ({shape.masses[k]:g} kg)")
    for i in np.linspace(0, sel.size - 1, lines, endpoint=False).astype(int):
        ax.plot(pos[i, :, 0], pos[i, :, 1], "k-", lw=1.0)
        ax.plot(pos[i, :, 0], pos[i, :, 1], "k.", ms=4)
    ax.plot([0], [0], "k+", ms=10, label="centre of mass")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    kind = "elliptic" if shape.elliptic else "circular"
    ax.set_title(f"{kind} invariant shape, one period" + (f" - {literal(title)}" if title else ""))
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    return fig


def separation_figure(shape, trajectory, title=""):
    """Simulated and designed separations r12 and r23 against time (in periods)."""
    t = trajectory.t / shape.period
    seps = separations(trajectory)
    design = design_separations(shape, trajectory.t)
    fig = new_figure(figsize=(7.5, 4.5))
    ax = fig.subplots()
    for k, name in enumerate(("r12", "r23")):
        ax.plot(t, seps[:, k], color=_COLOURS[k], label=f"{name} simulated")
        ax.plot(t, design[:, k], "k--", lw=0.8, label=f"{name} design" if k == 0 else None)
    ax.set_xlabel("time [periods]")
    ax.set_ylabel("separation [m]")
    ax.set_title("separations, centred verification window" + (f" - {literal(title)}" if title else ""))
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    return fig


def _errors(shape, traj):
    seps = separations(traj)
    design = design_separations(shape, traj.t)
    return (np.abs(seps[:, 1] / seps[:, 0] - shape.chi), traj.collinearity / shape.separations[0],
            np.max(np.abs(seps - design), axis=1) / shape.separations[0])


def deviation_figure(shape, verification, title=""):
    """Departures from the design (log scale) against time, with the Floquet growth line."""
    fig = new_figure(figsize=(7.5, 4.8))
    ax = fig.subplots()
    names = ("|r23/r12 - chi|", "collinearity / r12", "separation error / r12")
    floor = 1e-17
    for traj, style, label in ((verification.window, "-", "centred window"),
                               (verification.forward, ":", "forward run")):
        if traj is None:
            continue
        for k, err in enumerate(_errors(shape, traj)):
            ax.semilogy(traj.t / shape.period, np.maximum(err, floor), style, color=_COLOURS[k],
                        label=f"{names[k]}, {label}")
    mult = verification.stability.largest
    if verification.forward is not None and mult > 1:
        t = np.linspace(0, verification.periods, 50)
        ref = _errors(shape, verification.forward)[0]
        anchor = np.flatnonzero(verification.forward.t >= 0.5 * shape.period)
        if anchor.size and ref[anchor[0]] > 0:
            t0 = verification.forward.t[anchor[0]] / shape.period
            ax.semilogy(t, ref[anchor[0]] * mult ** (t - t0), "k--", lw=0.8,
                        label=f"Floquet growth x{mult:.3g} per period")
    ax.set_ylim(floor, 10.0)
    ax.set_xlabel("time [periods]")
    ax.set_ylabel("relative departure")
    ax.set_title("departures from the design" + (f" - {literal(title)}" if title else ""))
    ax.legend(loc="lower right", fontsize=7)
    fig.tight_layout()
    return fig


def _run_errors(plant, run):
    """Separation error (largest of r12, r23) and craft 2's distance from the line 1-3 [m] at each state."""
    length = plant.length
    s, u = run.x[:, 0:3] * length, run.x[:, 3:6] * length
    design = plant.design_state(run.t / plant.time)
    sep = np.maximum(np.abs(np.linalg.norm(s, axis=1) - np.linalg.norm(design[0:3], axis=0) * length),
                     np.abs(np.linalg.norm(u, axis=1) - np.linalg.norm(design[3:6], axis=0) * length))
    line = (s + u) / np.linalg.norm(s + u, axis=1)[:, None]
    off = s - np.sum(s * line, axis=1)[:, None] * line
    return sep, np.linalg.norm(off, axis=1)


def hold_error_figure(control, title=""):
    """Separation and collinearity errors of every case of the nonlinear proof, closed loop against open loop
    (``control``: a `lincoulomb.invariant.closedloop.ControlResult` with a law)."""
    plant = control.plant
    fig = new_figure(figsize=(8.0, 6.4))
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    floor = 1e-16
    colours = ("tab:blue", "tab:orange", "tab:green", "tab:purple")
    for k, case in enumerate(control.cases):
        sep, col = _run_errors(plant, case.run)
        t = case.run.t_orbits
        ax1.semilogy(t, np.maximum(sep, floor), color=colours[k % 4], lw=1.0, label=f"closed loop, {case.name}")
        ax2.semilogy(t, np.maximum(col, floor), color=colours[k % 4], lw=1.0, label=f"closed loop, {case.name}")
    sep, col = _run_errors(plant, control.open_loop)
    t = control.open_loop.t_orbits
    end = " (collision)" if control.open_loop.error and "collide" in control.open_loop.error else ""
    ax1.semilogy(t, np.maximum(sep, floor), "k--", lw=1.2, label=f"open loop, in-plane{end}")
    ax2.semilogy(t, np.maximum(col, floor), "k--", lw=1.2, label=f"open loop, in-plane{end}")
    allowed = control.settings.allowed_error(plant.shape)
    for ax in (ax1, ax2):
        ax.axhline(allowed, color="red", ls=":", lw=1.0, label=f"allowed {allowed:g} m")
        ax.set_ylim(floor, 10 * plant.length)
        ax.grid(True, which="major", alpha=0.3)
    ax1.set_ylabel("separation error [m]")
    ax2.set_ylabel("distance of craft 2\nfrom the line 1-3 [m]")
    ax2.set_xlabel("time [periods]")
    ax1.set_title("held shape: errors over the proof" + (f" - {literal(title)}" if title else ""))
    ax1.legend(loc="upper right", fontsize=7)
    fig.tight_layout()
    return fig


def hold_charge_figure(control, title=""):
    """Charges of the combined (or in-plane) case of the proof against the charge bound, saturated steps marked."""
    case = control.cases[-1]
    run, law = case.run, control.law
    fig = new_figure(figsize=(8.0, 4.6))
    ax = fig.subplots()
    steps = run.t.size - 1
    t = run.t_orbits[:steps]
    saturated = run.saturated[:steps]
    for k in range(3):
        ax.step(t, run.q[:steps, k], where="post", color=_COLOURS[k], lw=1.0, label=f"$q_{k + 1}$")
        ax.axhline(control.plant.charges[k] * 1e6, color=_COLOURS[k], ls=":", lw=0.8)
    for sign in (1, -1):
        ax.axhline(sign * law.q_max * 1e6, color="red", ls="--", lw=1.0,
                   label=f"bound {law.q_max * 1e6:.4g} uC" if sign > 0 else None)
    if saturated.any():
        ax.plot(t[saturated], np.full(int(saturated.sum()), law.q_max * 1e6), "rv", ms=3, label="saturated")
    ax.set_xlabel("time [periods]")
    ax.set_ylabel("charge [uC]")
    ax.set_title(f"charges, {case.name} case (dotted: design)" + (f" - {literal(title)}" if title else ""))
    ax.legend(loc="center right", fontsize=8)
    fig.tight_layout()
    return fig


#: File name -> what it shows, as written by ``lincoulomb invariant --out``.
FIGURES = {
    "gamma.png": "reality cubic, charge magnitudes and L-infinity norm against gamma (Figs. 6, 7, 9)",
    "trajectories.png": "orbits of the craft and the line joining them (Figs. 8, 10)",
    "separations.png": "r12 and r23 against time, simulated and designed (Fig. 11)",
    "deviations.png": "departures from the design against time, with the Floquet growth",
    "hold_errors.png": "held shape: separation and collinearity errors, closed loop against open loop",
    "hold_charges.png": "held shape: charges against their bound",
}
