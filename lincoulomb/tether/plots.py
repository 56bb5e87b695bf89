"""Figures of two-craft tether studies, as matplotlib `Figure` objects (object-oriented API).

The renderers turn them into PNG bytes with `lincoulomb.core.figures.png_bytes`;
in a notebook they display themselves.
"""

import numpy as np

from ..core.figures import literal, new_figure

__all__ = ["response_figure", "rootlocus_figure", "saturation_figure"]


def response_figure(responses, title=""):
    """Fig. 5 of Natarajan & Schaub: dL, psi, theta (a) and the charge q1 (b) against orbits.

    Parameters
    ----------
    responses : dict
        Label -> `lincoulomb.response.Response`; "linear" is drawn solid, others dashed.
    """
    fig = new_figure(figsize=(7.5, 9.0))
    axes = fig.subplots(4, 1, sharex=True)
    rows = (("dL", 1.0, "δL [m]"), ("psi", 1.0, "ψ [rad]"), ("theta", 1.0, "θ [rad]"), ("q1", 1e6, "q₁ [μC]"))
    for label, response in responses.items():
        style = "-" if label == "linear" else "--"
        for ax, (name, scale, ylabel) in zip(axes, rows):
            ax.plot(response.t_orbits, getattr(response, name) * scale, style, label=label, lw=1.2)
            ax.set_ylabel(ylabel)
            ax.grid(True, alpha=0.3)
    axes[0].legend(loc="upper right")
    axes[0].set_title(literal(title) if title else "(a) Coulomb tether motion")
    axes[3].set_title("(b) control charge q₁ (q₂ = −q₁)", fontsize=10)
    axes[-1].set_xlabel("time [orbits]")
    fig.tight_layout()
    return fig


def rootlocus_figure(study):
    """Fig. 4 of Natarajan & Schaub and more: loci over n, loci over alpha, and the decay-rate map.

    The design's point and the optimum are marked on every panel.
    """
    fig = new_figure(figsize=(16, 5.2))
    axes = fig.subplots(1, 3)
    ax = axes[0]
    for alpha, poles in study.loci_n.items():
        line, = ax.plot(poles.real.ravel(), poles.imag.ravel(), ".", ms=1.5)
        ax.plot(poles[0].real, poles[0].imag, "x", color=line.get_color(), ms=5)
        ax.plot([], [], "-", color=line.get_color(), label=f"α = {alpha:g}")
    _mark(ax, study)
    ax.set_title(f"(a) poles as n sweeps ({study.n_values[0]:.3g}, {study.n_values[-1]:g}] (× at the start)")
    ax.set_xlabel("Re λ [Ω]")
    ax.set_ylabel("Im λ [Ω]")
    ax.legend(loc="upper left", fontsize=8)
    ax = axes[1]
    ax.plot(study.loci_alpha.real.ravel(), study.loci_alpha.imag.ravel(), ".", ms=1.5, color="0.3")
    _mark(ax, study)
    ax.set_title(f"(b) poles as α sweeps [0, {study.alpha_values[-1]:g}] at n = {study.fixed_n:g} (python-control)")
    ax.set_xlabel("Re λ [Ω]")
    ax = axes[2]
    levels = np.linspace(0.0, 1.0, 21)
    cs = ax.contourf(study.grid_n, study.grid_alpha, np.clip(study.grid_rate, 0, None), levels=levels, cmap="viridis")
    fig.colorbar(cs, ax=ax, label="slowest decay rate [Ω]")
    for point, marker, label in ((study.design, "o", "design"), (study.optimum, "*", "optimum")):
        if point.n is not None:
            ax.plot(point.n, point.alpha, marker, color="red" if label == "design" else "white", ms=9,
                    mec="k", label=f"{label} ({point.n:.4g}, {point.alpha:.4g}): {point.min_decay_rate_nd:.3f} Ω")
    ax.set_xlabel("n = C̃₁")
    ax.set_ylabel("α = C̃₂ / √(n − 9)")
    ax.set_title("(c) slowest decay rate over (n, α)")
    ax.legend(loc="upper right", fontsize=8)
    for a in axes[:2]:
        a.axvline(0, color="k", lw=0.6)
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig


def _mark(ax, study):
    d, o = study.design, study.optimum
    ax.plot([p.real for p in d.poles_nd], [p.imag for p in d.poles_nd], "o", mfc="none", mec="red", ms=8,
            label=f"design: slowest {d.min_decay_rate_nd:.3f} Ω")
    ax.plot([p.real for p in o.poles_nd], [p.imag for p in o.poles_nd], "*", color="k", ms=10,
            label=f"optimum: slowest {o.min_decay_rate_nd:.3f} Ω")


def saturation_figure(study, title=""):
    """Histories with bounded charges: dL, psi and the commanded against the achieved charge product."""
    fig = new_figure(figsize=(7.5, 7.5))
    axes = fig.subplots(3, 1, sharex=True)
    bound = study.max_abs_charge**2 * 1e12
    for label, response in (("linear", study.linear), ("nonlinear", study.nonlinear)):
        if response is None:
            continue
        style = "-" if label == "linear" else "--"
        axes[0].plot(response.t_orbits, response.dL, style, label=label)
        axes[1].plot(response.t_orbits, response.psi, style, label=label)
        axes[2].plot(response.t_orbits, response.commanded_charge_product * 1e12, style, lw=0.9,
                     label=f"{label}: commanded")
        axes[2].plot(response.t_orbits, response.charge_product * 1e12, style, lw=2.0, alpha=0.6,
                     label=f"{label}: achieved")
    axes[2].axhline(-bound, color="r", lw=0.8, ls=":", label=f"−q_max² ({study.max_abs_charge * 1e6:.3g} μC)")
    axes[0].set_ylabel("δL [m]")
    axes[1].set_ylabel("ψ [rad]")
    axes[2].set_ylabel("Q = q₁q₂ [μC²]")
    axes[2].set_xlabel("time [orbits]")
    axes[0].set_title(literal(title) if title else "bounded charges")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    return fig
