"""The `Figure` every lincoulomb plot returns: matplotlib's, with a PNG view for notebooks.

A figure made without pyplot has no backend to show it: Jupyter would print
``<Figure size ... with 1 Axes>`` until pyplot (and with it the inline backend) is
imported. `Figure._repr_png_` gives IPython the PNG itself, so a figure displays
where it is the value of a cell, whatever the backend and with no magic.
"""

import io

from matplotlib.figure import Figure as _MatplotlibFigure

__all__ = ["Figure"]


class Figure(_MatplotlibFigure):
    """A `matplotlib.figure.Figure` that displays itself in Jupyter as the PNG the reports embed."""

    def _repr_png_(self):
        # the bytes of lincoulomb.core.figures.png_bytes (which imports this module, so it is not imported here)
        buffer = io.BytesIO()
        self.savefig(buffer, format="png", dpi=120, bbox_inches="tight", metadata={"Software": None})
        return buffer.getvalue()
