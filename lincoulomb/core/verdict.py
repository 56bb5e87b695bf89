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
    """Mixin for results with a ``requirements`` tuple of `RequirementResult`."""

    @property
    def passed(self):
        return all(r.passed for r in self.requirements)

    @property
    def failures(self):
        return [r for r in self.requirements if not r.passed]
