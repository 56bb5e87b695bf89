"""The verdict on one requirement, shared by every capability's analysis and by the design layer."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any
from .fmt import requirement_rows, markdown_table, html_table

__all__ = ["Requirement", "Verdict"]


@dataclass(frozen=True)
class Requirement:
    """One requirement: its measured value, its limit, its unit, whether it holds and where it came from.

    Attributes
    ----------
    name : str
        The ``[requirements]`` key (or the name of a built-in check, such as ``asymptotic_stability``).
    value, limit : object
        Measured value and limit (numbers, text, or None where no value exists).
    passed : bool
    detail : str
        One line on what was measured or why it fails.
    unit : str
        Unit of ``value`` and ``limit`` ("" for a ratio or a verdict word).
    analysis : str
        The analysis the value comes from (an attribute of the design's analysis, ``"nonlinear"``,
        ``"robust.sampling"``, ...).
    """

    name: str
    value: Any
    limit: Any
    passed: bool
    detail: str = ""
    unit: str = ""
    analysis: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "passed", bool(self.passed))

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "value": self.value, "limit": self.limit, "unit": self.unit,
                "passed": self.passed, "detail": self.detail, "analysis": self.analysis}


class Verdict:
    """Mixin for results with a ``requirements`` tuple of `Requirement`.

    It gives them ``passed`` and ``failures``, a short ``repr`` and, in Jupyter, a
    display of their tables (`tables`: the requirements by default; results add
    their own, the same as the report's).
    """

    if TYPE_CHECKING:
        @property
        def requirements(self) -> tuple[Requirement, ...]: ...

    @property
    def passed(self) -> bool:
        return all(r.passed for r in self.requirements)

    @property
    def failures(self) -> list[Requirement]:
        return [r for r in self.requirements if not r.passed]

    @property
    def title(self) -> str:
        design = getattr(self, "design", None)
        return str(getattr(design, "name", type(self).__name__))

    def tables(self) -> list[tuple[str, tuple[str, ...], Any]]:
        """(caption, headers, rows) of what a notebook shows: the requirement verdicts."""
        return [("Requirements", ("requirement", "value", "limit", "unit", "result", "detail"),
                 requirement_rows(self.requirements))]

    def __repr__(self) -> str:
        held = sum(r.passed for r in self.requirements)
        return (f"<{type(self).__name__} {self.title!r}: {'PASSED' if self.passed else 'FAILED'}, "
                f"{held}/{len(self.requirements)} requirements hold>")

    def _repr_markdown_(self) -> str:
        parts = [f"**{self.title}: {'PASSED' if self.passed else 'FAILED'}**"]
        for caption, headers, rows in self.tables():
            parts += [f"*{caption}*", markdown_table(headers, rows)]
        return "\n\n".join(parts)

    def _repr_html_(self) -> str:
        import html

        parts = [f"<p><strong>{html.escape(self.title)}: {'PASSED' if self.passed else 'FAILED'}</strong></p>"]
        for caption, headers, rows in self.tables():
            parts += [f"<p><em>{html.escape(caption)}</em></p>", html_table(headers, rows)]
        return "".join(parts)
