"""Figures of two-craft tether studies, as matplotlib `Figure` objects (object-oriented API).

* `response_figure`: δL, ψ, θ and q₁ against orbits (Fig. 5 of Natarajan & Schaub).
* `rootlocus_figure`: loci over n and over α, the decay-rate map, the slow and fast modes (Fig. 4 and more).
* `saturation_figure`: histories with bounded charges, commanded against achieved.
* `stability_region_figure`: the Routh–Hurwitz region in the (C̃1, C̃2) plane with the decay-rate contours.
* `bode_nyquist_figure`: Bode and Nyquist of the loop broken at the charge input, margins annotated.
* `pole_map_figure`: the closed-loop poles with damping-ratio and decay-rate lines.
* `residual_figure`: the nonlinear δL residual against θ(0) with the θ0² law.

The last four take a `lincoulomb.tether.analysis.TetherAnalysis` (``fig =
stability_region_figure(analysis)`` in a notebook). The renderers turn figures
into PNG bytes with `lincoulomb.core.figures.png_bytes`; in a notebook they
display themselves. Nothing here touches pyplot.
"""

import itertools

import numpy as np

from ..core.errors import ParameterError
from ..core.figures import literal, new_figure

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


def response_figure(responses, title=""):
    """Fig. 5 of Natarajan & Schaub: δL (a), ψ (b), θ (c) and the charge q₁ (d) against orbits.

    Parameters
    ----------
    responses : dict
        Label -> `lincoulomb.core.history.TimeHistory`; "linear" is drawn solid, others dashed.
    title : str
        Shown above the panels (user text, drawn as written).
    """
    fig = new_figure(figsize=(7.5, 9.0))
    axes = fig.subplots(4, 1, sharex=True)
    rows = (("dL", 1.0, "δL [m]", "separation error δL"), ("psi", 1.0, "ψ [rad]", "in-plane angle ψ"),
            ("theta", 1.0, "θ [rad]", "out-of-plane angle θ (uncontrollable)"),
            ("q1", 1.0, "q₁ [μC]", "control charge q₁ (q₂ = −q₁)"))
    colours = {"linear": LINEAR, "nonlinear": NONLINEAR}
    for k, (label, response) in enumerate(responses.items()):
        style = "-" if label == "linear" else "--"
        colour = colours.get(label, f"C{k + 2}")
        for ax, (name, scale, ylabel, _) in zip(axes, rows):
            ax.plot(response.t_orbits, getattr(response, name) * scale, style, color=colour,
                    label=literal(label), lw=1.2)
    for ax, letter, (_, _, ylabel, text) in zip(axes, "abcd", rows):
        ax.set_ylabel(ylabel)
        _panel(ax, letter, text)
        ax.grid(True, alpha=0.3)
    _plain(*axes)
    axes[0].legend(loc="upper right")
    if title:
        fig.suptitle(literal(title))
    axes[-1].set_xlabel("time [orbits]")
    fig.tight_layout()
    return fig


def _branches(poles):
    """Reorder each row of ``poles`` (steps, k) so that every column is one continuous branch.

    Each step takes the permutation nearest to the previous step's poles, so the loci
    can be drawn as lines (sorting by real part would swap branches where they cross).
    """
    poles = np.asarray(poles)
    k = poles.shape[1]
    perms = np.array(list(itertools.permutations(range(k))))
    out = np.empty_like(poles)
    out[0] = poles[0]
    for i in range(1, poles.shape[0]):
        candidates = poles[i][perms]
        out[i] = candidates[np.argmin(np.abs(candidates - out[i - 1]).sum(axis=1))]
    return out


def _mark_poles(ax, study):
    d, o = study.design, study.optimum
    ax.plot([p.real for p in d.poles_nd], [p.imag for p in d.poles_nd], **DESIGN,
            label=f"design: slowest {d.min_decay_rate_nd:.3f} Ω")
    ax.plot([p.real for p in o.poles_nd], [p.imag for p in o.poles_nd], **OPTIMUM,
            label=f"optimum: slowest {o.min_decay_rate_nd:.3f} Ω")


def _zoom_box(ax, points, fraction=0.06, factor_cap=40.0):
    """A (x0, x1, y0, y1) box around the ``points`` of ``ax`` that lie closer than ``fraction`` of the
    axes to one another (their markers would overlap), or None when none do."""
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    pts = np.array([p for p in points if p is not None], dtype=float)
    if len(pts) < 2:
        return None
    rel = (pts - [x0, y0]) / [x1 - x0, y1 - y0]
    close = [i for i in range(len(pts)) if any(np.hypot(*(rel[i] - rel[j])) < fraction
                                                    for j in range(len(pts)) if j != i)]
    if not close:
        return None
    cluster = pts[close]
    spread = np.ptp(cluster, axis=0)
    with np.errstate(divide="ignore"):
        zoom = np.min(np.where(spread > 0, [x1 - x0, y1 - y0] / (4.0 * spread), np.inf))
    zoom = min(zoom, factor_cap)
    centre = cluster.mean(axis=0)
    half = 0.5 * np.array([x1 - x0, y1 - y0]) / zoom
    return centre[0] - half[0], centre[0] + half[0], centre[1] - half[1], centre[1] + half[1]


def _inset(ax, box, bounds):
    inset = ax.inset_axes(bounds, xlim=box[:2], ylim=box[2:])
    inset.tick_params(labelsize=7)
    _plain(inset)
    ax.indicate_inset_zoom(inset, edgecolor="k", alpha=0.8)
    return inset


def rootlocus_figure(study):
    """Fig. 4 of Natarajan & Schaub and more, from a `lincoulomb.tether.rootlocus.RootLocusStudy`.

    (a) the loci as n sweeps for several α, (b) as α sweeps at the design's n
    (python-control), (c) the slowest decay rate over (n, α), with a zoom where
    the design and the optimum lie close, (d) the decay rates of the slow and
    the fast mode pair against n. The design's poles and the optimum's are
    marked on (a), (b) and (c), the design on (d); where the slow and fast curves of
    the optimum's α meet in (d) is the optimum.
    """
    from .rootlocus import decay_rate

    fig = new_figure(figsize=(11.0, 9.4))
    (ax_n, ax_a), (ax_map, ax_modes) = fig.subplots(2, 2)
    colours = {alpha: f"C{k}" for k, alpha in enumerate(study.alphas)}
    for alpha, poles in study.loci_n.items():
        branches = _branches(poles)
        for j in range(branches.shape[1]):
            ax_n.plot(branches[:, j].real, branches[:, j].imag, "-", color=colours[alpha], lw=1.3)
        ax_n.plot(branches[0].real, branches[0].imag, "x", color=colours[alpha], ms=6)
        ax_n.plot([], [], "-", color=colours[alpha], label=f"α = {alpha:g}")
    _mark_poles(ax_n, study)
    _panel(ax_n, "a", f"poles as n sweeps ({study.n_values[0]:.3g}, {study.n_values[-1]:g}] (× at the start)")
    ax_n.set_ylabel("Im λ [Ω]")
    ax_n.legend(loc="upper left", fontsize=8.5)
    branches = _branches(study.loci_alpha)
    for j in range(branches.shape[1]):
        ax_a.plot(branches[:, j].real, branches[:, j].imag, "-", color="0.35", lw=1.3,
                  label="loci over α" if j == 0 else None)
    ax_a.plot(branches[0].real, branches[0].imag, "x", color="0.35", ms=6, label="α = 0")
    _mark_poles(ax_a, study)
    _panel(ax_a, "b", f"poles as α sweeps [0, {study.alpha_values[-1]:g}] at n = {study.fixed_n:g} (python-control)")
    ax_a.set_ylabel("Im λ [Ω]")
    ax_a.legend(loc="upper left", fontsize=8.5)
    for ax in (ax_n, ax_a):
        ax.set_xlabel("Re λ [Ω]")
        ax.axvline(0, color="k", lw=0.6)
        ax.grid(True, alpha=0.3)

    levels = np.linspace(0.0, 1.0, 21)
    cs = ax_map.contourf(study.grid_n, study.grid_alpha, np.clip(study.grid_rate, 0, None), levels=levels,
                         cmap="viridis")
    fig.colorbar(cs, ax=ax_map, label="slowest decay rate [Ω]")
    ax_map.set_xlabel("n = C̃₁")
    ax_map.set_ylabel("α = C̃₂ / √(n − 9)")
    _panel(ax_map, "c", "slowest decay rate over (n, α)")
    points = [(study.design.n, study.design.alpha) if study.design.n is not None else None,
              (study.optimum.n, study.optimum.alpha)]
    box = _zoom_box(ax_map, points)
    targets = [ax_map]
    if box is not None:
        inset = _inset(ax_map, box, [0.5, 0.52, 0.46, 0.44])
        n = np.linspace(max(box[0], 9.0 + 1e-9), box[1], 161)
        alpha = np.linspace(box[2], box[3], 161)
        nn, aa = np.meshgrid(n, alpha)
        inset.contourf(nn, aa, np.clip(decay_rate(nn, aa * np.sqrt(nn - 9.0)), 0, None), levels=levels,
                       cmap="viridis")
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

    for alpha, poles in study.loci_n.items():
        rates = -poles.real
        ax_modes.plot(study.n_values, rates.min(axis=1), "-", color=colours[alpha], lw=1.4, label=f"α = {alpha:g}")
        ax_modes.plot(study.n_values, rates.max(axis=1), "--", color=colours[alpha], lw=1.1)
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
    fig.tight_layout()
    return fig


def saturation_figure(study, title=""):
    """Histories with bounded charges: δL (a), ψ (b), the commanded against the achieved charge product (c).

    One colour per model in every panel (linear blue, nonlinear orange); in (c) thin
    lines are what the law commands and thick lines what the bounded charges achieve.
    """
    fig = new_figure(figsize=(7.5, 7.5))
    axes = fig.subplots(3, 1, sharex=True)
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
    for ax, letter, ylabel, text in zip(axes, "abc", ("δL [m]", "ψ [rad]", "Q = q₁q₂ [μC²]"),
                                        ("separation error δL", "in-plane angle ψ",
                                         "charge product: commanded (thin) and achieved (thick)")):
        ax.set_ylabel(ylabel)
        _panel(ax, letter, text)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7.5, loc="upper right")
    axes[2].set_xlabel("time [orbits]")
    _plain(*axes)
    if title:
        fig.suptitle(literal(title))
    fig.tight_layout()
    return fig


def _pd_gains(gain_nd, tol=1e-12):
    """(C̃1, C̃2) of a state-feedback gain with no ψ gains (a PD law), else None."""
    k = np.ravel(np.asarray(gain_nd, dtype=float))
    scale = max(1.0, float(np.abs(k).max()))
    if abs(k[0]) > tol * scale or abs(k[1]) > tol * scale:
        return None
    return 3.0 * float(k[2]), 3.0 * float(k[3])


def region_points(analysis, rows=None):
    """What `stability_region_figure` marks: (design, optimum, PD rows, other rows).

    design and optimum are (C̃1, C̃2) or None; PD rows a list of (name, (C̃1, C̃2))
    for the compared laws with no ψ gain other than the design and the optimum;
    other rows the names of compared laws that feed back ψ as well (LQR), which
    have no point in the plane.
    """
    rows = analysis.comparison if rows is None else rows
    design = _pd_gains(analysis.design.law.gain_nd)
    o = analysis.root_locus.optimum
    optimum = (o.c1, o.c2)
    marked = [p for p in (design, optimum) if p is not None]
    pd_rows, others = [], []
    for row in rows:
        point = _pd_gains(row.gain_nd)
        if point is None:
            others.append(row.name)
        elif not any(np.allclose(point, m, rtol=1e-9, atol=1e-9) for m in marked):
            pd_rows.append((row.name, point))
            marked.append(point)
    return design, optimum, pd_rows, others


def _decay_levels(requirement):
    levels = [0.1, 0.25, 0.5, 0.75, 0.9]
    if requirement is not None:
        levels = [v for v in levels if not np.isclose(v, requirement)]
    return levels


def stability_region_figure(analysis, rows=None):
    """The Routh–Hurwitz stability region of the PD law in the (C̃1, C̃2) plane.

    The region is shaded where CasADi evaluates every condition of the symbolic
    Routh array of Eq. (44) positive (`lincoulomb.tether.polynomial.pd_routh_stable`,
    batched with ``map``), which is Eq. (45), C̃1 > 9 and C̃2 > 0. Contours give the
    slowest decay rate (`lincoulomb.tether.rootlocus.decay_rate`), the required one
    dashed red. The design (when it is a PD law), the root-locus optimum and every
    compared law without ψ gains are marked; compared laws that feed back ψ as
    well (LQR) have no point in this plane and are listed in the title.

    Parameters
    ----------
    analysis : TetherAnalysis
    rows : sequence of ComparisonRow, optional
        The compared laws to mark; ``analysis.comparison`` by default (which
        runs the comparison if it has not run yet).
    """
    from .polynomial import pd_routh_stable
    from .rootlocus import decay_rate

    design, optimum, pd_rows, others = region_points(analysis, rows)
    points = [p for p in [design, optimum] + [p for _, p in pd_rows] if p is not None]
    c1s, c2s = [p[0] for p in points], [p[1] for p in points]
    lo1, hi1 = min([0.0] + c1s), max([20.0] + c1s)
    lo2, hi2 = min([-1.5] + c2s), max([6.0] + c2s)
    pad1, pad2 = 0.06 * (hi1 - lo1), 0.08 * (hi2 - lo2)
    xlim, ylim = (lo1 - pad1, hi1 + pad1), (lo2 - pad2, hi2 + pad2)
    requirement = analysis.design.requirements.min_decay_rate_nd

    fig = new_figure(figsize=(9.0, 6.4))
    ax = fig.subplots()
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)

    def draw(target, x_range, y_range, size, levels):
        c1, c2 = np.meshgrid(np.linspace(*x_range, size), np.linspace(*y_range, size))
        stable = pd_routh_stable(c1, c2)
        target.contourf(c1, c2, stable.astype(float), levels=[0.5, 1.5], colors=["#d4ecd4"])
        rate = decay_rate(c1, c2)
        lines = target.contour(c1, c2, np.where(stable, rate, np.nan), levels=levels, colors="0.3",
                               linewidths=0.9)
        target.clabel(lines, fmt=lambda v: f"{v:g} Ω", fontsize=7.5)
        if requirement is not None:
            target.contour(c1, c2, np.where(stable, rate, np.nan), levels=[requirement], colors=BOUND,
                           linestyles="--", linewidths=1.3)

    draw(ax, xlim, ylim, 401, _decay_levels(requirement))
    ax.axvline(9.0, color="k", lw=0.7)
    ax.axhline(0.0, color="k", lw=0.7)
    ax.fill_between([], [], color="#d4ecd4", label="Routh–Hurwitz stable (CasADi conditions of Eq. 44)")
    ax.plot([], [], "-", color="0.3", lw=0.9, label="slowest decay rate [Ω]")
    if requirement is not None:
        ax.plot([], [], "--", color=BOUND, lw=1.3, label=f"required decay {requirement:g} Ω")
    marks = [(design, DESIGN, f"design ({design[0]:.4g}, {design[1]:.4g})" if design else None),
             (optimum, OPTIMUM, f"root-locus optimum ({optimum[0]:.4g}, {optimum[1]:.4g})")]
    markers = "s^vDP"
    marks += [(p, {"marker": markers[k % len(markers)], "color": f"C{k + 4}", "mec": "k", "mew": 0.6, "ms": 8,
                   "ls": "none"}, f"{literal(name)} ({p[0]:.4g}, {p[1]:.4g})") for k, (name, p) in enumerate(pd_rows)]
    box = _zoom_box(ax, [p for p, _, _ in marks])
    inset = None
    if box is not None:
        inset = _inset(ax, box, [0.1, 0.52, 0.34, 0.44])
        inset.set_facecolor("white")
        draw(inset, box[:2], box[2:], 161, [0.8, 0.85, 0.9, 0.95, 0.98])
    for point, style, label in marks:
        if point is None:
            continue
        inside = box is not None and box[0] <= point[0] <= box[1] and box[2] <= point[1] <= box[3]
        (inset if inside else ax).plot(*point, **style)
        ax.plot([], [], **style, label=label)
    ax.set_xlabel("C̃₁ (position gain)")
    ax.set_ylabel("C̃₂ (rate gain)")
    title = "PD gains: stable for C̃₁ > 9 and C̃₂ > 0 (Eq. 45)"
    if design is None:
        title += "; the design feeds back ψ too (no point here)"
    ax.set_title(title, fontsize=10)
    if others:
        ax.text(0.99, 0.01, f"not in this plane: {len(others)} compared law{'s' if len(others) > 1 else ''} "
                "feeding back ψ as well (LQR)", transform=ax.transAxes, ha="right", va="bottom", fontsize=8,
                color="0.3")
    ax.legend(loc="lower left", fontsize=8, framealpha=0.95)
    _plain(ax)
    fig.tight_layout()
    return fig


def _margins_text(margins, stable):
    if not stable:
        return "margins undefined (the closed loop is not asymptotically stable)"
    gm = "no gain margin" if margins.gain_margin_db is None else f"GM {_signed(margins.gain_margin_db, '.2f')} dB"
    pm = ("no gain crossover" if not np.isfinite(margins.phase_margin_deg)
          else f"PM {margins.phase_margin_deg:.1f}°".replace("-", "−"))
    return f"{gm}, {pm}, stability margin {margins.stability_margin:.3f}"


def bode_nyquist_figure(analysis, omega=None):
    """Bode (a, b) and Nyquist (c) of the loop K (sI − A)⁻¹ B broken at the charge input.

    The curves are python-control's (`control.bode_plot`, `control.nyquist_plot`, on
    this figure's axes); the margins annotated are the report's
    (`lincoulomb.tether.stability.Margins`: a gain margin below 0 dB is a gain
    reduction), and the Nyquist panel states the encirclement count N, the
    open-loop unstable poles P and Z = N + P (`analysis.nyquist`).

    Parameters
    ----------
    analysis : TetherAnalysis
    omega : array, optional
        Frequencies [Ω] of the Bode plot; 4000 points from 0.01 to 100 by default.
    """
    import control as ct

    from .stability import loop_transfer

    law = analysis.design.law
    margins = analysis.check.figures.margins
    stable = analysis.check.routh.stable
    test = analysis.nyquist
    omega = np.logspace(-2, 2, 4000) if omega is None else np.asarray(omega, dtype=float)
    loop = loop_transfer(law)
    fig = new_figure(figsize=(11.0, 6.0))
    axes = fig.subplot_mosaic([["mag", "nyquist"], ["phase", "nyquist"]], width_ratios=[1.1, 1.0])
    ax_mag, ax_phase, ax_nyq = axes["mag"], axes["phase"], axes["nyquist"]
    ct.bode_plot(ct.frequency_response(loop, omega), ax=np.array([[ax_mag], [ax_phase]]), dB=True,
                 wrap_phase=-360.0, title=False, color=LINEAR)
    ax_mag.axhline(0.0, color="k", lw=0.7)
    ax_phase.axhline(-180.0, color="k", lw=0.7)
    for ax in (ax_mag, ax_phase):
        ax.grid(True, which="major", alpha=0.4)
        ax.grid(True, which="minor", alpha=0.12)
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
            for ax in (ax_mag, ax_phase):
                ax.axvline(wgc, color="C2", ls=":", lw=1.2)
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
    fig.tight_layout()
    return fig


def pole_map_figure(analysis, damping=(0.2, 0.4, 0.6, 0.8)):
    """The closed-loop poles [Ω] with damping-ratio and decay-rate lines.

    The coupled ψ–δL poles are crosses, each pair with its damping ratio; the θ
    libration pair ±2j Ω, uncontrollable by charge (Eq. 41a), green diamonds.
    Dotted rays are constant damping ratios, the dotted vertical line the design's
    slowest decay and the dashed red one the required decay, with the half-plane
    that misses it shaded.
    """
    figures = analysis.check.figures
    poles, theta = figures.poles_nd, np.asarray(figures.uncontrollable_nd)
    requirement = analysis.design.requirements.min_decay_rate_nd
    everything = np.concatenate([poles, theta])
    x0 = min(float(everything.real.min()) * 1.5, -1.0)
    x1 = max(float(everything.real.max()) * 1.3, 0.15 * -x0)
    y1 = max(float(np.abs(everything.imag).max()) * 1.15, 1.0)
    fig = new_figure(figsize=(10.0, 5.6))
    ax = fig.subplots()
    for zeta in damping:
        s = np.sqrt(1 - zeta**2)
        reach = min(y1 / s, -x0 / zeta)                   # where the ray leaves the axes
        for sign in (1, -1):
            ax.plot([0, -zeta * reach], [0, sign * s * reach], ":", color="0.5", lw=0.9)
        ax.text(-zeta * reach * 0.97, s * reach * 0.97, f"ζ = {zeta:g}", fontsize=8, color="0.35", ha="left",
                va="top", bbox={"facecolor": "white", "alpha": 0.8, "lw": 0, "pad": 1})
    rate = figures.min_decay_rate_nd
    ax.axvline(-rate, color=LINEAR, ls=":", lw=1.3,
               label=f"slowest decay {rate:.3f} Ω" if rate > 0 else f"fastest growth {-rate:.3f} Ω")
    if requirement is not None:
        ax.axvline(-requirement, color=BOUND, ls="--", lw=1.2, label=f"required decay {requirement:g} Ω")
        ax.axvspan(-requirement, x1, color=BOUND, alpha=0.06, lw=0)
    ax.axvline(0.0, color="k", lw=0.7)
    ax.axhline(0.0, color="k", lw=0.7)
    ax.plot(poles.real, poles.imag, "x", color=LINEAR, ms=10, mew=2.2, label="closed loop, coupled ψ–δL")
    ax.plot(theta.real, theta.imag, "D", mfc="none", mec="C2", ms=10, mew=2.0,
            label="θ libration " + ", ".join(_signed(p.imag, "g") + "j" for p in sorted(theta, key=lambda p: -p.imag))
            + " Ω\n(uncontrollable by charge, undamped)")
    for mode in figures.modes:
        if mode.pole.imag > 0:
            ax.annotate(f"ζ = {mode.damping:.3f}", (mode.pole.real, mode.pole.imag), textcoords="offset points",
                        xytext=(-9, 5), ha="right", fontsize=8.5, color=LINEAR,
                        bbox={"facecolor": "white", "alpha": 0.85, "lw": 0, "pad": 1})
    ax.set_xlim(x0, x1)
    ax.set_ylim(-y1, y1)
    ax.set_xlabel("Re λ [Ω]")
    ax.set_ylabel("Im λ [Ω]")
    ax.set_title(f"closed-loop poles of {literal(analysis.design.name)} "
                 f"(1 Ω = {analysis.design.formation.orbit_rate:.4g} rad/s)", fontsize=10)
    ax.grid(True, alpha=0.2)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8.5, borderaxespad=0)
    _plain(ax)
    fig.tight_layout()
    return fig


def residual_figure(analysis):
    """The nonlinear δL residual (last-orbit peak-to-peak) against θ(0), with the θ0² law over it.

    Points are the nonlinear runs of the residual study about the linearized (Eq. 7)
    and the exact equilibrium; the curve is the closed loop's steady response to the
    second-order θ forcing (`lincoulomb.tether.nonlinear.residual`), exactly
    proportional to θ0².

    Raises
    ------
    ParameterError
        If the analysis has no residual study (its nonlinear simulation failed).
    """
    study = analysis.residual
    if study is None:
        raise ParameterError("analysis", "has no residual study: its nonlinear simulation failed")
    fig = new_figure(figsize=(7.5, 4.8))
    ax = fig.subplots()
    for reference, marker, size in (("linearized", "o", 8), ("exact", "x", 9)):
        runs = [r for r in study.runs if r.reference_charge == reference]
        ax.plot([r.theta for r in runs], [r.measured_ptp_dL * 100 for r in runs], marker, color=NONLINEAR, ms=size,
                mew=1.8, mfc="none" if marker == "o" else None,
                label=f"nonlinear, about the {reference} equilibrium")
    predicted = [r for r in study.runs if r.predicted_ptp_dL is not None and r.theta > 0]
    top = max(r.theta for r in study.runs)
    if predicted:
        anchor = max(predicted, key=lambda r: r.theta)
        k = anchor.predicted_ptp_dL / anchor.theta**2
        theta = np.linspace(0.0, 1.15 * top, 200)
        ax.plot(theta, k * theta**2 * 100, "k-", lw=1.2, label=f"second-order law {k:.4g} m/rad² × θ0²")
    ax.set_xlim(-0.03 * top if top > 0 else -0.03, 1.15 * top if top > 0 else 1.0)
    ax.set_ylim(bottom=-0.03 * ax.get_ylim()[1])
    ax.set_xlabel("θ(0) [rad]")
    ax.set_ylabel("last-orbit peak-to-peak δL [cm]")
    ax.set_title(f"why the nonlinear δL does not settle: {literal(analysis.design.name)}", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", fontsize=8.5)
    _plain(ax)
    fig.tight_layout()
    return fig
