"""Plots in the manner of python-control's `ControlPlot`: results in, an object holding the figure, axes and lines out.

Every plot function of lincoulomb takes results (a `lincoulomb.core.history.TimeHistory`, a
study) and an optional ``ax``: it draws into the user's axes when given, or makes its own
figure (a matplotlib `Figure` with constrained layout, not managed by pyplot) when not; it
returns a `Plot` and computes nothing. A plot of several panels takes a sequence of axes
of the right length for ``ax``.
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

__all__ = ["Plot", "panels", "history_plot"]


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
           **subplots: Any) -> tuple[Any, np.ndarray]:
    """(figure, axes array of ``shape``): the user's axes ``ax`` (one, or a sequence of the right length), or a
    new constrained-layout figure with ``shape`` panels when ``ax`` is None."""
    count = shape if isinstance(shape, int) else shape[0] * shape[1]
    if ax is None:
        fig = new_figure(figsize=figsize, layout="constrained")
        grid = (shape, 1) if isinstance(shape, int) else shape
        axes = np.atleast_1d(fig.subplots(*grid, squeeze=False, **subplots))
        return fig, axes.reshape(shape if isinstance(shape, tuple) else (count,))
    axes = np.atleast_1d(np.asarray(ax if isinstance(ax, (Sequence, np.ndarray)) else [ax], dtype=object))
    if axes.size != count:
        raise ParameterError("ax", f"must be {count} axes for this plot, got {axes.size}")
    return axes.flat[0].figure, axes.reshape(shape if isinstance(shape, tuple) else (count,))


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
