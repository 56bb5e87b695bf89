"""The verdict on one requirement, shared by every capability's check."""

from dataclasses import dataclass

__all__ = ["RequirementResult", "Verdict"]


@dataclass(frozen=True)
class RequirementResult:
    """One requirement: its measured value, its limit and whether it holds."""

    name: str
    value: object
    limit: object
    passed: bool
    detail: str = ""

    def to_dict(self):
        return {"name": self.name, "value": self.value, "limit": self.limit, "passed": self.passed,
                "detail": self.detail}


class Verdict:
    """Mixin for results with a ``requirements`` tuple of `RequirementResult`.

    It gives them ``passed`` and ``failures``, a short ``repr`` and, in Jupyter, a
    display of their tables (`tables`: the requirements by default; results add
    their own, the same as the report's).
    """

    @property
    def passed(self):
        return all(r.passed for r in self.requirements)

    @property
    def failures(self):
        return [r for r in self.requirements if not r.passed]

    @property
    def title(self):
        design = getattr(self, "design", None)
        return getattr(design, "name", type(self).__name__)

    def tables(self):
        """(caption, headers, rows) of what a notebook shows: the requirement verdicts."""
        from .fmt import requirement_rows

        return [("Requirements", ("requirement", "value", "limit", "result", "detail"),
                 requirement_rows(self.requirements))]

    def __repr__(self):
        held = sum(r.passed for r in self.requirements)
        return (f"<{type(self).__name__} {self.title!r}: {'PASSED' if self.passed else 'FAILED'}, "
                f"{held}/{len(self.requirements)} requirements hold>")

    def _repr_markdown_(self):
        from .fmt import markdown_table

        parts = [f"**{self.title}: {'PASSED' if self.passed else 'FAILED'}**"]
        for caption, headers, rows in self.tables():
            parts += [f"*{caption}*", markdown_table(headers, rows)]
        return "\n\n".join(parts)

    def _repr_html_(self):
        import html

        from .fmt import html_table

        parts = [f"<p><strong>{html.escape(self.title)}: {'PASSED' if self.passed else 'FAILED'}</strong></p>"]
        for caption, headers, rows in self.tables():
            parts += [f"<p><em>{html.escape(caption)}</em></p>", html_table(headers, rows)]
        return "".join(parts)
