"""A report as plain data: sections of paragraphs, tables, equations and figures.

Each design kind's report sections (`lincoulomb.tether.report`, `lincoulomb.invariant.report`,
`lincoulomb.trio.report`, `lincoulomb.barycenter.report`), assembled by `lincoulomb.report.build`, fill a
`Report`; the renderers (`lincoulomb.report.render`) turn it into Markdown and
self-contained HTML. Paragraph text may use `code` spans and **bold**, nothing more.
"""

from dataclasses import dataclass, field
from functools import cached_property
from ..core.figures import figure_of, png_bytes

__all__ = ["Figure", "Table", "Equation", "Section", "Report"]


@dataclass(frozen=True)
class Figure:
    """A figure: file name, matplotlib `Figure`, and a caption that says what to look at.

    ``figure`` may be given as a `lincoulomb.core.plot.Plot`; its matplotlib `Figure` is kept.
    """

    name: str
    figure: object
    caption: str

    def __post_init__(self):
        object.__setattr__(self, "figure", figure_of(self.figure))

    @cached_property
    def png(self):
        """The PNG bytes, rendered once for every renderer."""
        return png_bytes(self.figure)


@dataclass(frozen=True)
class Table:
    """A table: header cells and rows of cells (already formatted text)."""

    headers: tuple
    rows: tuple


@dataclass(frozen=True)
class Equation:
    """A displayed equation in LaTeX (the subset matplotlib's mathtext renders)."""

    latex: str


@dataclass
class Section:
    """A titled section: a list of paragraphs (str), tables, equations and figures."""

    title: str
    blocks: list = field(default_factory=list)

    def add(self, *blocks):
        self.blocks.extend(blocks)
        return self


@dataclass
class Report:
    """A design report: title, provenance lines, sections and the metrics written beside it."""

    title: str
    provenance: list
    sections: list
    metrics: dict

    def figures(self):
        return [b for s in self.sections for b in s.blocks if isinstance(b, Figure)]
