"""Figures of a three-craft tether design, as matplotlib `Figure` objects (object-oriented API).

* `hold_error_figure`: the held tether's separation error, pitch and in-plane bend of every case of the
  proof against the open loop, and the out-of-plane tilt and bend the charges cannot reach.
* `hold_charge_figure`: the charges against their bound.
"""

import numpy as np

from ..core.figures import literal, new_figure

__all__ = ["hold_error_figure", "hold_charge_figure", "FIGURES"]

_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:purple")


def _errors(tether, run):
    y = run.hill
    s, u = y[:, 0:3] * tether.length, y[:, 3:6] * tether.length
    sep = np.maximum(np.abs(np.linalg.norm(s, axis=1) - tether.separations[0]),
                     np.abs(np.linalg.norm(u, axis=1) - tether.separations[1]))
    line = s + u
    ell = line / np.linalg.norm(line, axis=1)[:, None]
    off = s - np.sum(s * ell, axis=1)[:, None] * ell
    return {"separation error [m]": sep, "pitch |psi| [rad]": np.abs(np.arctan2(line[:, 1], line[:, 0])),
            "in-plane bend [m]": np.abs(off[:, 1]), "tilt |theta| [rad]": np.abs(np.arcsin(ell[:, 2])),
            "out-of-plane bend [m]": np.abs(off[:, 2])}


def hold_error_figure(result, title=""):
    """Errors of every case of the nonlinear proof (solid) and of the open loop (dashed) against time."""
    t = result.design.tether
    fig = new_figure(figsize=(8.0, 9.0))
    axes = fig.subplots(5, 1, sharex=True)
    floor = 1e-16
    for k, case in enumerate(result.cases):
        time = case.run.t_orbits
        for ax, (label, err) in zip(axes, _errors(t, case.run).items()):
            ax.semilogy(time, np.maximum(err, floor), color=_COLOURS[k % 4], lw=1.0, label=f"closed loop, {case.name}")
            ax.set_ylabel(label, fontsize=8)
    ol = result.open_loop
    for ax, err in zip(axes, _errors(t, ol).values()):
        ax.semilogy(ol.t_orbits, np.maximum(err, floor), "k--", lw=1.2, label="open loop, in-plane")
        ax.set_ylim(floor, None)
        ax.grid(True, which="major", alpha=0.3)
    axes[-1].set_xlabel("time [orbits]")
    axes[0].set_title("held three-craft tether: errors over the proof" + (f" - {literal(title)}" if title else ""))
    axes[0].legend(loc="upper right", fontsize=6)
    fig.tight_layout()
    return fig


def hold_charge_figure(result, title=""):
    """Charges of the last case of the proof against the bound (dashed) and the equilibrium (dotted)."""
    case = result.cases[-1]
    run, law = case.run, result.law
    fig = new_figure(figsize=(8.0, 4.6))
    ax = fig.subplots()
    steps = run.t.size - 1
    time = run.t_orbits[:steps]
    saturated = run.saturated[:steps]
    colours = ("tab:blue", "tab:orange", "tab:green")
    for k in range(3):
        ax.step(time, run.q[:steps, k], where="post", color=colours[k], lw=1.0, label=f"$q_{k + 1}$")
        ax.axhline(result.equilibrium.charges[k] * 1e6, color=colours[k], ls=":", lw=0.8)
    for sign in (1, -1):
        ax.axhline(sign * law.q_max * 1e6, color="red", ls="--", lw=1.0,
                   label=f"bound {law.q_max * 1e6:.4g} uC" if sign > 0 else None)
    if saturated.any():
        ax.plot(time[saturated], np.full(int(saturated.sum()), law.q_max * 1e6), "rv", ms=3,
                label="saturated")
    ax.set_xlabel("time [orbits]")
    ax.set_ylabel("charge [uC]")
    ax.set_title(f"charges, {case.name} case (dotted: equilibrium)" + (f" - {literal(title)}" if title else ""))
    ax.legend(loc="center right", fontsize=8)
    fig.tight_layout()
    return fig


#: File name -> what it shows, as written by ``lincoulomb trio --out``.
FIGURES = {
    "hold_errors.png": "held tether: separation, pitch, bends and tilt of every case, closed loop against open loop",
    "hold_charges.png": "held tether: charges against their bound",
}
