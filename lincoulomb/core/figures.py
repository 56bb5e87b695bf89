"""Figures: matplotlib `Figure` objects built with the object-oriented API, and their PNG bytes.

Nothing here (or anywhere in lincoulomb) selects a matplotlib backend: a
`Figure` made without pyplot renders to PNG through its own canvas, and in a
notebook it displays itself (`lincoulomb.core.mplfigure.Figure._repr_png_`).
"""

import io

__all__ = ["new_figure", "figure_of", "png_bytes", "literal"]


def new_figure(**kwargs):
    """A `matplotlib.figure.Figure` not managed by pyplot (``kwargs`` as for `Figure`) that displays in Jupyter."""
    from .mplfigure import Figure

    return Figure(**kwargs)


def figure_of(fig):
    """The matplotlib `Figure` of ``fig``: a `Figure` itself, or the ``figure`` of a `lincoulomb.core.plot.Plot`."""
    return getattr(fig, "figure", fig)          # a Figure's own ``figure`` is itself


def png_bytes(fig, dpi=120):
    """PNG bytes of a figure, reproducible (no software or date metadata).

    ``fig`` is a matplotlib `Figure` or a `lincoulomb.core.plot.Plot` (its ``figure`` is drawn).
    """
    fig = figure_of(fig)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi, bbox_inches="tight", metadata={"Software": None})
    return buffer.getvalue()


def literal(text):
    """User text shown as written in a figure: ``$`` would otherwise start matplotlib mathtext.

    >>> literal("x$^$")
    'x\\\\$^\\\\$'
    """
    return str(text).replace("$", r"\$")
