"""Plots in the manner of python-control's `ControlPlot`: results in, an object holding the figure, axes and lines out.

Every plot function of lincoulomb takes results (a `lincoulomb.core.history.TimeHistory`, a
study) and an optional ``ax``: it draws into the user's axes when given, or makes its own
figure (a matplotlib `Figure` with constrained layout, not managed by pyplot) when not; it
returns a `Plot` and computes nothing. A plot of several panels takes a sequence of axes
of the right length for ``ax``; given axes, a plot adds no figure title and leaves the
figure's layout alone.

A plot function is written as ``fig, axes = panels(ax, shape, figsize)``, ``since = mark(axes)``,
the drawing, and ``return collect(fig, axes, names, since)``.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from .errors import ParameterError
from .figures import literal, new_figure, png_bytes

if TYPE_CHECKING:
    from .history import TimeHistory

__all__ = ["Plot", "panels", "mark", "collect", "history_plot", "held_charge_plot"]

#: One colour per craft of a three-craft formation.
_CRAFT_COLOURS = ("tab:blue", "tab:orange", "tab:green")


@dataclass
class Plot:
    """A drawn plot: the figure, its axes (an array, one per panel) and the lines drawn, by panel.

    In a notebook it displays itself; `png` gives its PNG bytes.
    """

    figure: Any
    axes: np.ndarray
    lines: dict[str, list[Any]] = field(default_factory=dict)

    def png(self, dpi: int = 120) -> bytes:
        """PNG bytes of the figure (reproducible: no software or date metadata)."""
        return png_bytes(self.figure, dpi)

    def savefig(self, *args: Any, **kwargs: Any) -> None:
        """`matplotlib.figure.Figure.savefig` of the figure."""
        self.figure.savefig(*args, **kwargs)

    def _repr_png_(self) -> bytes:
        return self.png()

    def __repr__(self) -> str:
        return f"<Plot: {self.axes.size} axes, {sum(len(v) for v in self.lines.values())} lines>"


def panels(ax: Any, shape: int | tuple[int, int], figsize: tuple[float, float] | None = None,
           mosaic: Sequence[Sequence[str]] | None = None, **subplots: Any) -> tuple[Any, np.ndarray]:
    """(figure, axes array of ``shape``) for a plot of ``shape`` panels.

    Parameters
    ----------
    ax : matplotlib axes, sequence of axes, or None
        The user's axes: one, or as many as the plot has panels (any sequence or array, read in
        order). None makes a new constrained-layout figure (not managed by pyplot).
    shape : int or (int, int)
        The panels: a column of that many, or a grid.
    figsize : (float, float), optional
        Size of a new figure [in].
    mosaic : list of lists of str, optional
        A new figure's layout as for `matplotlib.figure.Figure.subplot_mosaic` (panels spanning
        cells); its axes come in the sorted order of their names (``[["a", "c"], ["b", "c"]]``:
        a, b, then c spanning both rows).
    **subplots
        Passed to ``subplots`` (or ``subplot_mosaic``) of a new figure (``sharex``, ``width_ratios``).

    Raises
    ------
    ParameterError
        If ``ax`` is not that many axes of one figure.
    """
    count = shape if isinstance(shape, int) else shape[0] * shape[1]
    layout = shape if isinstance(shape, tuple) else (count,)
    if ax is None:
        fig = new_figure(figsize=figsize, layout="constrained")
        if mosaic is not None:
            made = fig.subplot_mosaic(mosaic, **subplots)
            names = sorted({name for row in mosaic for name in row})
            return fig, np.array([made[name] for name in names], dtype=object).reshape(layout)
        grid = (shape, 1) if isinstance(shape, int) else shape
        axes = np.atleast_1d(fig.subplots(*grid, squeeze=False, **subplots))
        return fig, axes.reshape(layout)
    axes = np.atleast_1d(np.asarray(ax if isinstance(ax, (Sequence, np.ndarray)) else [ax], dtype=object))
    if axes.size != count:
        raise ParameterError("ax", f"must be {count} axes for this plot, got {axes.size}")
    if not all(hasattr(a, "plot") and hasattr(a, "figure") for a in axes.flat):
        raise ParameterError("ax", "must be matplotlib axes")
    fig = axes.flat[0].figure
    if any(a.figure is not fig for a in axes.flat):
        raise ParameterError("ax", "must be axes of one figure")
    return fig, axes.reshape(layout)


def mark(axes: np.ndarray) -> list[tuple[int, int]]:
    """What each of ``axes`` holds already (lines, inset axes): `collect` counts what a plot adds after it."""
    return [(len(a.lines), len(a.child_axes)) for a in axes.flat]


def collect(fig: Any, axes: np.ndarray, names: Sequence[str], since: Sequence[tuple[int, int]] | None = None,
            twins: dict[str, Sequence[Any]] | None = None) -> Plot:
    """The `Plot` of ``axes``, its lines by panel name: those each panel gained since `mark` (all without
    ``since``), those of the insets it gained, and all those of its ``twins`` (name -> axes made for it)."""
    lines: dict[str, list[Any]] = {}
    for k, (name, axis) in enumerate(zip(names, axes.flat)):
        first, children = (0, 0) if since is None else since[k]
        found = list(axis.lines[first:])
        for child in list(axis.child_axes[children:]) + list((twins or {}).get(name, ())):
            found += list(child.lines)
        lines[name] = found
    return Plot(fig, axes, lines)


def history_plot(history: TimeHistory, names: Iterable[str] | None = None, ax: Any = None,
                 **style: Any) -> Plot:
    """Each signal of ``history`` (``names``, or its states and inputs) against time, one panel each.

    Time is in orbits when the history has a period, else in seconds; held inputs are drawn as steps.
    """
    names = list(names) if names is not None else list(history.state_names + history.input_names) or list(history.names)
    fig, axes = panels(ax, len(names), figsize=(7.0, 1.9 * len(names) + 0.6), sharex=True)
    t = history.t_orbits if history.period is not None else history.t
    lines: dict[str, list[Any]] = {}
    for axis, name in zip(axes, names):
        value = history[name].reshape(history.t.size, -1)
        steps = {"drawstyle": "steps-post"} if history.hold and name in history.input_names else {}
        lines[name] = list(axis.plot(t, value, **{**steps, **style}))
        axis.set_ylabel(history.label(name))
        axis.grid(True, alpha=0.3)
    axes[-1].set_xlabel("t [orbits]" if history.period is not None else "t [s]")
    if history.title and ax is None:
        fig.suptitle(literal(history.title))
    return Plot(fig, axes, lines)


def held_charge_plot(run: Any, q_max: float, reference: Any, case: str, reference_name: str, time_unit: str,
                     title: str = "", *, ax: Any = None) -> Plot:
    """The charges a held run applied (steps) against the bound ``q_max`` [C] (dashed) and the ``reference``
    charges [C] (dotted), saturated steps marked: the charge figure of the held three-craft shapes and of
    the three-craft tether.

    Returns
    -------
    Plot
        Lines by panel: ``charges``.
    """
    fig, axes = panels(ax, 1, figsize=(8.0, 4.6))
    since = mark(axes)
    axis = axes[0]
    steps = run.t.size - 1
    t = run.t_orbits[:steps]
    saturated = run.saturated[:steps]
    for k in range(3):
        axis.step(t, run.q[:steps, k], where="post", color=_CRAFT_COLOURS[k], lw=1.0, label=f"$q_{k + 1}$")
        axis.axhline(reference[k] * 1e6, color=_CRAFT_COLOURS[k], ls=":", lw=0.8)
    for sign in (1, -1):
        axis.axhline(sign * q_max * 1e6, color="red", ls="--", lw=1.0,
                     label=f"bound {q_max * 1e6:.4g} uC" if sign > 0 else None)
    if saturated.any():
        axis.plot(t[saturated], np.full(int(saturated.sum()), q_max * 1e6), "rv", ms=3, label="saturated")
    axis.set_xlabel(f"time [{time_unit}]")
    axis.set_ylabel("charge [uC]")
    axis.set_title(f"charges, {case} case (dotted: {reference_name})" + (f" - {literal(title)}" if title else ""))
    axis.legend(loc="center right", fontsize=8)
    return collect(fig, axes, ["charges"], since)
