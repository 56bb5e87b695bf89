"""Plots of two-craft tether studies (object-oriented matplotlib, in the manner of python-control's plots).

* `response_figure`: δL, ψ, θ and q₁ against orbits (Fig. 5 of Natarajan & Schaub).
* `rootlocus_figure`: loci over n and over α, the decay-rate map, the slow and fast modes (Fig. 4 and more).
* `saturation_figure`: histories with bounded charges, commanded against achieved.
* `stability_region_figure`: the Routh–Hurwitz region in the (C̃1, C̃2) plane with the decay-rate contours.
* `bode_nyquist_figure`: Bode and Nyquist of the loop broken at the charge input, margins annotated.
* `pole_map_figure`: the closed-loop poles with damping-ratio and decay-rate lines.
* `residual_figure`: the nonlinear δL residual against θ(0) with the θ0² law.

Each takes results (histories, a study, a `lincoulomb.tether.analysis.TetherAnalysis`, whose
cached results it reads) and an optional ``ax``, draws into the user's axes or a new
constrained-layout figure, and returns a `lincoulomb.core.plot.Plot` (``stability_region_figure(
analysis)`` in a notebook displays itself). They compute nothing: the loci's branches and the
zoomed decay-rate map are the `lincoulomb.tether.rootlocus.RootLocusStudy`'s, the stability
region is `lincoulomb.tether.region.stability_region`'s, the frequency response
`lincoulomb.tether.stability.loop_frequency_response`'s. Nothing here touches pyplot.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..core.errors import ParameterError
from ..core.figures import literal
from ..core.plot import Plot, collect, mark, panels

__all__ = ["response_figure", "rootlocus_figure", "saturation_figure", "stability_region_figure",
           "bode_nyquist_figure", "pole_map_figure", "residual_figure"]

#: One colour per meaning, in every figure of this module.
LINEAR, NONLINEAR = "C0", "C1"
DESIGN = {"marker": "o", "mfc": "none", "mec": "red", "mew": 1.6, "ms": 6.5, "ls": "none"}
OPTIMUM = {"marker": "*", "color": "k", "mec": "white", "mew": 0.6, "ms": 10, "ls": "none"}
BOUND = "red"


def _panel(ax, letter, text, **kwargs):
    ax.set_title(f"({letter}) {text}", loc="left", fontsize=10, **kwargs)


def _signed(value, spec):
    """A signed number with a typographic minus (−2.50, +1.0)."""
    return format(value, "+" + spec).replace("-", "−")


def _plain(*axes):
    """Tick labels without an offset (no ``+1.4`` or ``1e−30`` above the axis) on linear axes."""
    for ax in axes:
        for axis in (ax.xaxis, ax.yaxis):
            if axis.get_scale() == "linear":
                axis.get_major_formatter().set_useOffset(False)


def _suptitle(fig, ax, title):
    """The figure title of a plot on a figure of its own (never on the user's)."""
    if title and ax is None:
        fig.suptitle(literal(title))


def response_figure(responses: dict, title: str = "", *, ax: Any = None) -> Plot:
    """Fig. 5 of Natarajan & Schaub: δL (a), ψ (b), θ (c) and the charge q₁ (d) against orbits.

    Parameters
    ----------
    responses : dict
        Label -> `lincoulomb.core.history.TimeHistory`; "linear" is drawn solid, others dashed.
    title : str
        Shown above the panels of a figure of its own (user text, drawn as written).
    ax : sequence of 4 axes, optional
        The panels (a) to (d); a new figure by default.

    Returns
    -------
    Plot
        Lines by panel: ``dL``, ``psi``, ``theta``, ``q1``.
    """
    fig, axes = panels(ax, 4, figsize=(7.5, 9.0), sharex=True)
    since = mark(axes)
    rows = (("dL", "δL [m]", "separation error δL"), ("psi", "ψ [rad]", "in-plane angle ψ"),
            ("theta", "θ [rad]", "out-of-plane angle θ (uncontrollable)"),
            ("q1", "q₁ [μC]", "control charge q₁ (q₂ = −q₁)"))
    colours = {"linear": LINEAR, "nonlinear": NONLINEAR}
    for k, (label, response) in enumerate(responses.items()):
        style = "-" if label == "linear" else "--"
        colour = colours.get(label, f"C{k + 2}")
        for axis, (name, _, _) in zip(axes, rows):
            axis.plot(response.t_orbits, getattr(response, name), style, color=colour, label=literal(label), lw=1.2)
    for axis, letter, (_, ylabel, text) in zip(axes, "abcd", rows):
        axis.set_ylabel(ylabel)
        _panel(axis, letter, text)
        axis.grid(True, alpha=0.3)
    _plain(*axes)
    axes[0].legend(loc="upper right")
    _suptitle(fig, ax, title)
    axes[-1].set_xlabel("time [orbits]")
    return collect(fig, axes, [name for name, _, _ in rows], since)


def _mark_poles(ax, study):
    d, o = study.design, study.optimum
    ax.plot([p.real for p in d.poles_nd], [p.imag for p in d.poles_nd], **DESIGN,
            label=f"design: slowest {d.min_decay_rate_nd:.3f} Ω")
    ax.plot([p.real for p in o.poles_nd], [p.imag for p in o.poles_nd], **OPTIMUM,
            label=f"optimum: slowest {o.min_decay_rate_nd:.3f} Ω")


def _inset(ax, box, bounds):
    inset = ax.inset_axes(bounds, xlim=box[:2], ylim=box[2:])
    inset.tick_params(labelsize=7)
    _plain(inset)
    ax.indicate_inset_zoom(inset, edgecolor="k", alpha=0.8)
    return inset


def rootlocus_figure(study: Any, *, ax: Any = None, title: str = "") -> Plot:
    """Fig. 4 of Natarajan & Schaub and more, from a `lincoulomb.tether.rootlocus.RootLocusStudy`.

    (a) the loci as n sweeps for several α, (b) as α sweeps at the design's n
    (python-control), (c) the slowest decay rate over (n, α), with the study's zoom
    (`RootLocusStudy.zoom`) where the design and the optimum lie close, (d) the decay
    rates of the slow and the fast mode pair against n. The design's poles and the
    optimum's are marked on (a), (b) and (c), the design on (d); where the slow and fast
    curves of the optimum's α meet in (d) is the optimum.

    Parameters
    ----------
    study : RootLocusStudy
    ax : 2 x 2 axes, optional
        The panels [[a, b], [c, d]] (or a sequence of four in that order); a new figure by default.
        The map's colour bar takes room from (c).
    title : str
        Shown above the panels of a figure of its own.

    Returns
    -------
    Plot
        Lines by panel: ``n``, ``alpha``, ``map`` (its inset's too), ``modes``.
    """
    fig, axes = panels(ax, (2, 2), figsize=(11.0, 9.4))
    since = mark(axes)
    (ax_n, ax_a), (ax_map, ax_modes) = axes
    colours = {alpha: f"C{k}" for k, alpha in enumerate(study.alphas)}
    for alpha, branches in study.branches_n.items():
        for j in range(branches.shape[1]):
            ax_n.plot(branches[:, j].real, branches[:, j].imag, "-", color=colours[alpha], lw=1.3)
        ax_n.plot(branches[0].real, branches[0].imag, "x", color=colours[alpha], ms=6)
        ax_n.plot([], [], "-", color=colours[alpha], label=f"α = {alpha:g}")
    _mark_poles(ax_n, study)
    _panel(ax_n, "a", f"poles as n sweeps ({study.n_values[0]:.3g}, {study.n_values[-1]:g}] (× at the start)")
    ax_n.set_ylabel("Im λ [Ω]")
    ax_n.legend(loc="upper left", fontsize=8.5)
    branches = study.branches_alpha
    for j in range(branches.shape[1]):
        ax_a.plot(branches[:, j].real, branches[:, j].imag, "-", color="0.35", lw=1.3,
                  label="loci over α" if j == 0 else None)
    ax_a.plot(branches[0].real, branches[0].imag, "x", color="0.35", ms=6, label="α = 0")
    _mark_poles(ax_a, study)
    _panel(ax_a, "b", f"poles as α sweeps [0, {study.alpha_values[-1]:g}] at n = {study.fixed_n:g} (python-control)")
    ax_a.set_ylabel("Im λ [Ω]")
    ax_a.legend(loc="upper left", fontsize=8.5)
    for axis in (ax_n, ax_a):
        axis.set_xlabel("Re λ [Ω]")
        axis.axvline(0, color="k", lw=0.6)
        axis.grid(True, alpha=0.3)

    levels = np.linspace(0.0, 1.0, 21)
    cs = ax_map.contourf(study.grid_n, study.grid_alpha, np.clip(study.grid_rate, 0, None), levels=levels,
                         cmap="viridis")
    fig.colorbar(cs, ax=ax_map, label="slowest decay rate [Ω]")
    ax_map.set_xlabel("n = C̃₁")
    ax_map.set_ylabel("α = C̃₂ / √(n − 9)")
    _panel(ax_map, "c", "slowest decay rate over (n, α)")
    points = [(study.design.n, study.design.alpha) if study.design.n is not None else None,
              (study.optimum.n, study.optimum.alpha)]
    targets = [ax_map]
    zoom = study.zoom
    if zoom is not None:
        inset = _inset(ax_map, zoom.box, [0.5, 0.52, 0.46, 0.44])
        inset.contourf(zoom.x, zoom.y, np.clip(zoom.rate, 0, None), levels=levels, cmap="viridis")
        targets = [inset]
    labels = (f"design ({study.design.n:.4g}, {study.design.alpha:.4g}): {study.design.min_decay_rate_nd:.3f} Ω"
              if study.design.n is not None else None,
              f"optimum ({study.optimum.n:.4g}, {study.optimum.alpha:.4g}): {study.optimum.min_decay_rate_nd:.3f} Ω")
    for target in targets:
        for point, style, label in zip(points, (DESIGN, OPTIMUM), labels):
            if point is not None:
                target.plot(*point, **style, label=label if target is targets[0] else None)
    handles = [h for t in targets for h in t.get_legend_handles_labels()[0]]
    ax_map.legend(handles=handles, loc="lower right", fontsize=8.5)

    for alpha, rates in study.mode_rates.items():
        ax_modes.plot(study.n_values, rates[:, 0], "-", color=colours[alpha], lw=1.4, label=f"α = {alpha:g}")
        ax_modes.plot(study.n_values, rates[:, 1], "--", color=colours[alpha], lw=1.1)
    ax_modes.plot([], [], "k-", lw=1.2, label="slow pair")
    ax_modes.plot([], [], "k--", lw=1.0, label="fast pair")
    if study.design.n is not None:
        ax_modes.plot(study.design.n, study.design.min_decay_rate_nd, **DESIGN, label="design")
    ax_modes.set_xlabel("n = C̃₁")
    ax_modes.set_ylabel("decay rate −Re λ [Ω]")
    _panel(ax_modes, "d", "decay rates of the slow and the fast pole pair")
    ax_modes.grid(True, alpha=0.3)
    ax_modes.legend(loc="upper left", fontsize=8.5, ncol=2)
    _plain(ax_n, ax_a, ax_map, ax_modes)
    _suptitle(fig, ax, title)
    return collect(fig, axes, ["n", "alpha", "map", "modes"], since)


def saturation_figure(study: Any, title: str = "", *, ax: Any = None) -> Plot:
    """Histories with bounded charges: δL (a), ψ (b), the commanded against the achieved charge product (c).

    One colour per model in every panel (linear blue, nonlinear orange); in (c) thin
    lines are what the law commands and thick lines what the bounded charges achieve.

    Parameters
    ----------
    study : SaturationStudy
        `lincoulomb.tether.saturation.SaturationStudy` (its histories and charge bound).
    title : str
        Shown above the panels of a figure of its own.
    ax : sequence of 3 axes, optional
        The panels (a) to (c); a new figure by default.

    Returns
    -------
    Plot
        Lines by panel: ``dL``, ``psi``, ``Q``.
    """
    fig, axes = panels(ax, 3, figsize=(7.5, 7.5), sharex=True)
    since = mark(axes)
    bound = study.max_abs_charge**2 * 1e12
    for label, response, colour in (("linear", study.linear, LINEAR), ("nonlinear", study.nonlinear, NONLINEAR)):
        if response is None:
            continue
        style = "-" if label == "linear" else "--"
        axes[0].plot(response.t_orbits, response.dL, style, color=colour, label=label)
        axes[1].plot(response.t_orbits, response.psi, style, color=colour, label=label)
        axes[2].plot(response.t_orbits, response.Q_cmd, style, color=colour, lw=0.9,
                     label=f"{label}: commanded")
        axes[2].plot(response.t_orbits, response.Q, style, color=colour, lw=2.4, alpha=0.45,
                     label=f"{label}: achieved")
    axes[2].axhline(-bound, color=BOUND, lw=0.9, ls=":", label=f"−q_max² (q_max = {study.max_abs_charge * 1e6:.3g} μC)")
    for axis, letter, ylabel, text in zip(axes, "abc", ("δL [m]", "ψ [rad]", "Q = q₁q₂ [μC²]"),
                                          ("separation error δL", "in-plane angle ψ",
                                           "charge product: commanded (thin) and achieved (thick)")):
        axis.set_ylabel(ylabel)
        _panel(axis, letter, text)
        axis.grid(True, alpha=0.3)
        axis.legend(fontsize=7.5, loc="upper right")
    axes[2].set_xlabel("time [orbits]")
    _plain(*axes)
    _suptitle(fig, ax, title)
    return collect(fig, axes, ["dL", "psi", "Q"], since)


def _region(results):
    """The `StabilityRegion` given, or the one a `TetherAnalysis` holds."""
    return getattr(results, "stability_region", results)


def stability_region_figure(region: Any, *, ax: Any = None, title: str = "") -> Plot:
    """The Routh–Hurwitz stability region of the PD law in the (C̃1, C̃2) plane.

    The region is shaded where CasADi evaluates every condition of the symbolic
    Routh array of Eq. (44) positive, which is Eq. (45), C̃1 > 9 and C̃2 > 0.
    Contours give the slowest decay rate, the required one dashed red. The design
    (when it is a PD law), the root-locus optimum and every compared law without ψ
    gains are marked, in a zoomed inset where they lie close; compared laws that
    feed back ψ as well (LQR) have no point in this plane and are counted in a note.

    Parameters
    ----------
    region : StabilityRegion or TetherAnalysis
        `lincoulomb.tether.region.StabilityRegion` (``stability_region(analysis, rows)`` marks
        the laws ``rows``), or an analysis, whose ``stability_region`` marks its comparison.
    ax : axes, optional
        A new figure by default.
    title : str
        Shown above the axes of a figure of its own.

    Returns
    -------
    Plot
        Lines by panel: ``region`` (its inset's too).
    """
    region = _region(region)
    fig, axes = panels(ax, 1, figsize=(9.0, 6.4))
    since = mark(axes)
    axis = axes[0]
    box = region.map.box
    axis.set_xlim(*box[:2])
    axis.set_ylim(*box[2:])
    requirement = region.requirement

    def draw(target, decay, levels):
        c1, c2 = decay.x, decay.y
        target.contourf(c1, c2, decay.stable.astype(float), levels=[0.5, 1.5], colors=["#d4ecd4"])
        rate = np.where(decay.stable, decay.rate, np.nan)
        lines = target.contour(c1, c2, rate, levels=list(levels), colors="0.3", linewidths=0.9)
        target.clabel(lines, fmt=lambda v: f"{v:g} Ω", fontsize=7.5)
        if requirement is not None:
            target.contour(c1, c2, rate, levels=[requirement], colors=BOUND, linestyles="--", linewidths=1.3)

    draw(axis, region.map, region.levels)
    axis.axvline(9.0, color="k", lw=0.7)
    axis.axhline(0.0, color="k", lw=0.7)
    axis.fill_between([], [], color="#d4ecd4", label="Routh–Hurwitz stable (CasADi conditions of Eq. 44)")
    axis.plot([], [], "-", color="0.3", lw=0.9, label="slowest decay rate [Ω]")
    if requirement is not None:
        axis.plot([], [], "--", color=BOUND, lw=1.3, label=f"required decay {requirement:g} Ω")
    design, optimum = region.design, region.optimum
    marks = [(design, DESIGN, f"design ({design[0]:.4g}, {design[1]:.4g})" if design else None),
             (optimum, OPTIMUM, f"root-locus optimum ({optimum[0]:.4g}, {optimum[1]:.4g})")]
    markers = "s^vDP"
    marks += [(p, {"marker": markers[k % len(markers)], "color": f"C{k + 4}", "mec": "k", "mew": 0.6, "ms": 8,
                   "ls": "none"}, f"{literal(name)} ({p[0]:.4g}, {p[1]:.4g})")
              for k, (name, p) in enumerate(region.pd_rows)]
    zoom = region.zoom
    inset = axis
    if zoom is not None:
        inset = _inset(axis, zoom.box, [0.1, 0.52, 0.34, 0.44])
        inset.set_facecolor("white")
        draw(inset, zoom, region.zoom_levels)
    for point, style, label in marks:
        if point is None:
            continue
        inside = zoom is not None and zoom.box[0] <= point[0] <= zoom.box[1] and zoom.box[2] <= point[1] <= zoom.box[3]
        (inset if inside else axis).plot(*point, **style)
        axis.plot([], [], **style, label=label)
    axis.set_xlabel("C̃₁ (position gain)")
    axis.set_ylabel("C̃₂ (rate gain)")
    heading = "PD gains: stable for C̃₁ > 9 and C̃₂ > 0 (Eq. 45)"
    if design is None:
        heading += "; the design feeds back ψ too (no point here)"
    axis.set_title(heading, fontsize=10)
    others = region.others
    if others:
        axis.text(0.99, 0.01, f"not in this plane: {len(others)} compared law{'s' if len(others) > 1 else ''} "
                  "feeding back ψ as well (LQR)", transform=axis.transAxes, ha="right", va="bottom", fontsize=8,
                  color="0.3")
    axis.legend(loc="lower left", fontsize=8, framealpha=0.95)
    _plain(axis)
    _suptitle(fig, ax, title)
    return collect(fig, axes, ["region"], since)


def _margins_text(margins, stable):
    if not stable:
        return "margins undefined (the closed loop is not asymptotically stable)"
    gm = "no gain margin" if margins.gain_margin_db is None else f"GM {_signed(margins.gain_margin_db, '.2f')} dB"
    pm = ("no gain crossover" if not np.isfinite(margins.phase_margin_deg)
          else f"PM {margins.phase_margin_deg:.1f}°".replace("-", "−"))
    return f"{gm}, {pm}, stability margin {margins.stability_margin:.3f}"


def bode_nyquist_figure(analysis: Any, response: Any = None, *, ax: Any = None, title: str = "") -> Plot:
    """Bode (a, b) and Nyquist (c) of the loop K (sI − A)⁻¹ B broken at the charge input.

    The curves are drawn by python-control (`control.bode_plot`, `control.nyquist_plot`, on
    this plot's axes) from the analysis's responses; the margins annotated are the report's
    (`lincoulomb.tether.stability.Margins`: a gain margin below 0 dB is a gain
    reduction), and the Nyquist panel states the encirclement count N, the
    open-loop unstable poles P and Z = N + P (`analysis.nyquist`).

    Parameters
    ----------
    analysis : TetherAnalysis
    response : control.FrequencyResponseData, optional
        The Bode data, ``lincoulomb.tether.stability.loop_frequency_response(law, omega)``;
        ``analysis.loop_response`` (0.01 to 100 Ω) by default.
    ax : sequence of 3 axes, optional
        The panels: Bode magnitude (a), Bode phase (b), Nyquist (c); a new figure by default.
    title : str
        Shown above the panels of a figure of its own.

    Returns
    -------
    Plot
        Lines by panel: ``magnitude``, ``phase``, ``nyquist``.

    Raises
    ------
    ParameterError
        If ``response`` is not a frequency response (frequencies alone: the plot computes nothing).
    """
    import control as ct

    margins = analysis.check.figures.margins
    stable = analysis.check.routh.stable
    test = analysis.nyquist
    response = analysis.loop_response if response is None else response
    if not hasattr(response, "omega"):
        raise ParameterError("response", "must be a frequency response, from "
                                         "lincoulomb.tether.stability.loop_frequency_response(law, omega)")
    omega = np.asarray(response.omega)
    fig, axes = panels(ax, 3, figsize=(11.0, 6.0), mosaic=[["a", "c"], ["b", "c"]],
                       width_ratios=[1.1, 1.0])
    since = mark(axes)
    ax_mag, ax_phase, ax_nyq = axes
    ct.bode_plot(response, ax=np.array([[ax_mag], [ax_phase]]), dB=True, wrap_phase=-360.0, title=False,
                 color=LINEAR)
    ax_mag.axhline(0.0, color="k", lw=0.7)
    ax_phase.axhline(-180.0, color="k", lw=0.7)
    for axis in (ax_mag, ax_phase):
        axis.grid(True, which="major", alpha=0.4)
        axis.grid(True, which="minor", alpha=0.12)
    ax_mag.set_ylabel("|L(jω)| [dB]")
    ax_phase.set_ylabel("∠L(jω) [°]")
    ax_phase.set_xlabel("ω [Ω]")
    ax_phase.set_ylim(-365, 5)
    low, high = ax_mag.get_ylim()
    ax_mag.set_ylim(max(low, -50.0), min(high, 50.0))            # the imaginary-axis zeros and poles are ±inf dB
    ax_phase.set_yticks(np.arange(-360, 1, 90))
    if stable:
        wgc, wpc = margins.gain_crossover_nd, margins.phase_crossover_nd
        if np.isfinite(margins.phase_margin_deg) and omega[0] <= wgc <= omega[-1]:
            for axis in (ax_mag, ax_phase):
                axis.axvline(wgc, color="C2", ls=":", lw=1.2)
            ax_phase.annotate("", xy=(wgc, -180.0 + margins.phase_margin_deg), xytext=(wgc, -180.0),
                              arrowprops={"arrowstyle": "<->", "color": "C2", "lw": 1.5})
            label = f"PM {margins.phase_margin_deg:.1f}° at ω = {wgc:.3g} Ω".replace("-", "−")
            ax_phase.text(wgc * 1.15, -195.0, label, color="C2", fontsize=8.5, va="top",
                          bbox={"facecolor": "white", "alpha": 0.85, "lw": 0})
        if margins.gain_margin_db is not None:
            at = omega[0] * 2.0 if wpc < omega[0] else wpc
            level = -margins.gain_margin_db                       # |L| at the phase crossover [dB]
            ax_mag.annotate("", xy=(at, level), xytext=(at, 0.0),
                            arrowprops={"arrowstyle": "<->", "color": "C3", "lw": 1.5})
            where = "ω → 0" if wpc < omega[0] else f"ω = {wpc:.3g} Ω"
            ax_mag.text(at * 1.3, level + (3 if level > 0 else -9),
                        f"GM {_signed(margins.gain_margin_db, '.2f')} dB at {where}", color="C3", fontsize=8.5)
    _panel(ax_mag, "a", f"Bode magnitude: {_margins_text(margins, stable)}")
    _panel(ax_phase, "b", "Bode phase")

    ct.nyquist_plot(test.response, ax=ax_nyq, title=False, max_curve_magnitude=4.0, max_curve_offset=0.03,
                    color=LINEAR, label="ω > 0")
    if stable and np.isfinite(margins.stability_margin):
        angle = np.linspace(0.0, 2 * np.pi, 200)
        ax_nyq.plot(-1 + margins.stability_margin * np.cos(angle), margins.stability_margin * np.sin(angle), "-",
                    color="C4", lw=1.0, label=f"|1 + L| = {margins.stability_margin:.3f} (stability margin)")
    ax_nyq.plot([], [], "--", color=LINEAR, label="ω < 0")
    ax_nyq.plot([], [], ":", color=LINEAR, label="|L| > 4, drawn scaled")
    ax_nyq.plot([], [], "+", color="red", label="−1")
    ax_nyq.set_aspect("equal", adjustable="datalim")
    ax_nyq.set_xlabel("Re L(jω)")
    ax_nyq.set_ylabel("Im L(jω)")
    unstable = ", ".join(f"{p.real:+.4g}" + (f"{p.imag:+.3g}j" if p.imag else "") for p in test.open_loop_unstable)
    n, p, z = test.encirclements, len(test.open_loop_unstable), test.predicted_unstable
    turns = "none" if n == 0 else f"{abs(n)} {'counterclockwise' if n < 0 else 'clockwise'}"
    poles = f"P = {p}" + (f" ({unstable} Ω)" if p else "")
    if test.applies:
        text = (f"Nyquist: N = {_signed(n, 'd') if n else '0'} ({turns}), {poles},\n"
                f"Z = N + P = {z} closed-loop poles in the right half-plane")
    else:
        text = (f"Nyquist: {poles}; closed-loop poles on the imaginary axis,\n"
                "so the curve passes through −1 and N is undefined")
    _panel(ax_nyq, "c", text)
    ax_nyq.legend(loc="lower right", fontsize=8)
    _plain(ax_nyq)
    _suptitle(fig, ax, title)
    return collect(fig, axes, ["magnitude", "phase", "nyquist"], since)


def pole_map_figure(analysis: Any, damping: tuple = (0.2, 0.4, 0.6, 0.8), *, ax: Any = None,
                    title: str = "") -> Plot:
    """The closed-loop poles [Ω] with damping-ratio and decay-rate lines.

    The coupled ψ–δL poles are crosses, each pair with its damping ratio; the θ
    libration pair ±2j Ω, uncontrollable by charge (Eq. 41a), green diamonds.
    Dotted rays are constant damping ratios, the dotted vertical line the design's
    slowest decay and the dashed red one the required decay, with the half-plane
    that misses it shaded.

    Parameters
    ----------
    analysis : TetherAnalysis
        Its check's poles and modes are drawn.
    damping : sequence of float
        The damping ratios of the rays.
    ax : axes, optional
        A new figure by default.
    title : str
        Shown above the axes of a figure of its own.

    Returns
    -------
    Plot
        Lines by panel: ``poles``.
    """
    figures = analysis.check.figures
    poles, theta = figures.poles_nd, np.asarray(figures.uncontrollable_nd)
    requirement = analysis.design.requirements.min_decay_rate_nd
    everything = np.concatenate([poles, theta])
    x0 = min(float(everything.real.min()) * 1.5, -1.0)
    x1 = max(float(everything.real.max()) * 1.3, 0.15 * -x0)
    y1 = max(float(np.abs(everything.imag).max()) * 1.15, 1.0)
    fig, axes = panels(ax, 1, figsize=(10.0, 5.6))
    since = mark(axes)
    axis = axes[0]
    for zeta in damping:
        s = np.sqrt(1 - zeta**2)
        reach = min(y1 / s, -x0 / zeta)                   # where the ray leaves the axes
        for sign in (1, -1):
            axis.plot([0, -zeta * reach], [0, sign * s * reach], ":", color="0.5", lw=0.9)
        axis.text(-zeta * reach * 0.97, s * reach * 0.97, f"ζ = {zeta:g}", fontsize=8, color="0.35", ha="left",
                  va="top", bbox={"facecolor": "white", "alpha": 0.8, "lw": 0, "pad": 1})
    rate = figures.min_decay_rate_nd
    axis.axvline(-rate, color=LINEAR, ls=":", lw=1.3,
                 label=f"slowest decay {rate:.3f} Ω" if rate > 0 else f"fastest growth {-rate:.3f} Ω")
    if requirement is not None:
        axis.axvline(-requirement, color=BOUND, ls="--", lw=1.2, label=f"required decay {requirement:g} Ω")
        axis.axvspan(-requirement, x1, color=BOUND, alpha=0.06, lw=0)
    axis.axvline(0.0, color="k", lw=0.7)
    axis.axhline(0.0, color="k", lw=0.7)
    axis.plot(poles.real, poles.imag, "x", color=LINEAR, ms=10, mew=2.2, label="closed loop, coupled ψ–δL")
    axis.plot(theta.real, theta.imag, "D", mfc="none", mec="C2", ms=10, mew=2.0,
              label="θ libration " + ", ".join(_signed(p.imag, "g") + "j" for p in sorted(theta, key=lambda p: -p.imag))
              + " Ω\n(uncontrollable by charge, undamped)")
    for mode in figures.modes:
        if mode.pole.imag > 0:
            axis.annotate(f"ζ = {mode.damping:.3f}", (mode.pole.real, mode.pole.imag), textcoords="offset points",
                          xytext=(-9, 5), ha="right", fontsize=8.5, color=LINEAR,
                          bbox={"facecolor": "white", "alpha": 0.85, "lw": 0, "pad": 1})
    axis.set_xlim(x0, x1)
    axis.set_ylim(-y1, y1)
    axis.set_xlabel("Re λ [Ω]")
    axis.set_ylabel("Im λ [Ω]")
    axis.set_title(f"closed-loop poles of {literal(analysis.design.name)} "
                   f"(1 Ω = {analysis.design.formation.orbit_rate:.4g} rad/s)", fontsize=10)
    axis.grid(True, alpha=0.2)
    axis.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8.5, borderaxespad=0)
    _plain(axis)
    _suptitle(fig, ax, title)
    return collect(fig, axes, ["poles"], since)


def residual_figure(analysis: Any, *, ax: Any = None, title: str = "") -> Plot:
    """The nonlinear δL residual (last-orbit peak-to-peak) against θ(0), with the θ0² law over it.

    Points are the nonlinear runs of the residual study about the linearized (Eq. 7)
    and the exact equilibrium; the curve is the closed loop's steady response to the
    second-order θ forcing (`lincoulomb.tether.nonlinear.residual`), exactly
    proportional to θ0² (`ResidualStudy.law_coefficient`).

    Parameters
    ----------
    analysis : TetherAnalysis
        Its ``residual`` study is drawn.
    ax : axes, optional
        A new figure by default.
    title : str
        Shown above the axes of a figure of its own.

    Returns
    -------
    Plot
        Lines by panel: ``residual``.

    Raises
    ------
    ParameterError
        If the analysis has no residual study (its nonlinear simulation failed).
    """
    study = analysis.residual
    if study is None:
        raise ParameterError("analysis", "has no residual study: its nonlinear simulation failed")
    fig, axes = panels(ax, 1, figsize=(7.5, 4.8))
    since = mark(axes)
    axis = axes[0]
    for reference, marker, size in (("linearized", "o", 8), ("exact", "x", 9)):
        runs = [r for r in study.runs if r.reference_charge == reference]
        axis.plot([r.theta for r in runs], [r.measured_ptp_dL * 100 for r in runs], marker, color=NONLINEAR, ms=size,
                  mew=1.8, mfc="none" if marker == "o" else None,
                  label=f"nonlinear, about the {reference} equilibrium")
    top = max(r.theta for r in study.runs)
    k = study.law_coefficient
    if k is not None:
        theta = np.linspace(0.0, 1.15 * top, 200)
        axis.plot(theta, k * theta**2 * 100, "k-", lw=1.2, label=f"second-order law {k:.4g} m/rad² × θ0²")
    axis.set_xlim(-0.03 * top if top > 0 else -0.03, 1.15 * top if top > 0 else 1.0)
    axis.set_ylim(bottom=-0.03 * axis.get_ylim()[1])
    axis.set_xlabel("θ(0) [rad]")
    axis.set_ylabel("last-orbit peak-to-peak δL [cm]")
    axis.set_title(f"why the nonlinear δL does not settle: {literal(analysis.design.name)}", fontsize=10)
    axis.grid(True, alpha=0.3)
    axis.legend(loc="upper left", fontsize=8.5)
    _plain(axis)
    _suptitle(fig, ax, title)
    return collect(fig, axes, ["residual"], since)
