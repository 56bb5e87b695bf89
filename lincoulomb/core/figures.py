"""Figures: matplotlib `Figure` objects built with the object-oriented API, and their PNG bytes.

Nothing here (or anywhere in lincoulomb) selects a matplotlib backend: a
`Figure` made without pyplot renders to PNG through its own canvas, and in a
notebook it displays itself (`lincoulomb.core.mplfigure.Figure._repr_png_`).
"""

from __future__ import annotations

import io
from typing import Any

__all__ = ["new_figure", "figure_of", "png_bytes", "literal"]


def new_figure(**kwargs: Any) -> Any:
    """A `matplotlib.figure.Figure` not managed by pyplot (``kwargs`` as for `Figure`) that displays in Jupyter."""
    from .mplfigure import Figure

    return Figure(**kwargs)


def figure_of(fig: Any) -> Any:
    """The matplotlib `Figure` of ``fig``: a `Figure` itself, or the ``figure`` of a `lincoulomb.core.plot.Plot`."""
    return getattr(fig, "figure", fig)          # a Figure's own ``figure`` is itself


def png_bytes(fig: Any, dpi: int = 120) -> bytes:
    """PNG bytes of a figure, reproducible (no software or date metadata).

    ``fig`` is a matplotlib `Figure` or a `lincoulomb.core.plot.Plot` (its ``figure`` is drawn).
    """
    fig = figure_of(fig)
    buffer = io.BytesIO()
    # a figure with a layout engine (lincoulomb's: constrained layout) is laid out already: one drawing, not the
    # two a tight bounding box takes
    tight = None if fig.get_layout_engine() is not None else "tight"
    fig.savefig(buffer, format="png", dpi=dpi, bbox_inches=tight, metadata={"Software": None})
    return buffer.getvalue()


def literal(text: Any) -> str:
    """User text shown as written in a figure: ``$`` would otherwise start matplotlib mathtext.

    >>> literal("x$^$")
    'x\\\\$^\\\\$'
    """
    return str(text).replace("$", r"\$")
