"""One design, one verdict: the evaluation that ``check``, ``report``, notebooks and the API all read.

`evaluate` analyses a design once (its kind's `lincoulomb.core.kind.Analysis`) and
fixes its verdict: every requirement with its value, limit, unit, result and the
analysis it came from. ``lincoulomb check`` prints an `Evaluation`, ``lincoulomb
report`` writes the same one with the rest of the analyses around it; no command
or renderer computes, adds or amends a verdict.

>>> import lincoulomb as lc
>>> e = lc.evaluate(lc.TetherDesign("paper", lc.TwoCraftFormation(150, 150, 25, 7.2915e-5),
...                                 lc.PDLaw.from_n_alpha(12, 2.28), lc.InitialState(dL=0.5, psi=0.1, theta=0.1)))
>>> e.passed, [r.name for r in e.requirements]
(True, ['asymptotic_stability', 'nonlinear_simulation'])
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

from ..core.designfile import DesignFile
from ..core.kind import DesignKind
from ..core.timing import ledger
from ..core.verdict import Requirement, Verdict
from .registry import kind_of, load_design

__all__ = ["Evaluation", "evaluate"]


@dataclass(frozen=True, repr=False)
class Evaluation(Verdict):
    """The verdict on one design.

    Attributes
    ----------
    design : object
        The design (a `lincoulomb.TetherDesign`, ...).
    kind : DesignKind
    analysis : object
        The kind's analysis of the design (`lincoulomb.design.twocraft.TwoCraftAnalysis`, ...): the report
        reads the rest of its results from it.
    requirements : tuple of Requirement
        Every verdict on the design.
    analyses : tuple of str
        The analyses the verdicts needed (computed by `evaluate`).
    file : DesignFile, optional
        The file the design was read from (its bytes and SHA-256).
    seconds : float
        Wall time of the evaluation.
    timings : dict
        Seconds of each timed analysis the evaluation ran, exclusive (`lincoulomb.core.timing`): ``check``,
        ``nonlinear``, ``robust.montecarlo``, ``control.cases``, ...
    """

    design: Any
    kind: DesignKind
    analysis: Any
    requirements: tuple[Requirement, ...]
    analyses: tuple[str, ...]
    file: DesignFile | None = None
    seconds: float = field(default=0.0, compare=False)
    timings: dict[str, float] = field(default_factory=dict, compare=False)

    @property
    def name(self) -> str:
        return str(self.design.name)

    @property
    def status(self) -> int:
        """The exit status of the verdict: 0 every requirement holds, 1 one fails."""
        return 0 if self.passed else 1

    def __repr__(self) -> str:
        held = sum(r.passed for r in self.requirements)
        return (f"<Evaluation {self.name!r} ({self.kind.name}): {'PASSED' if self.passed else 'FAILED'}, "
                f"{held}/{len(self.requirements)} requirements hold>")

    def tables(self) -> list[tuple[str, tuple[str, ...], Any]]:
        tables = getattr(self.analysis, "tables", None)
        return tables() if tables is not None else Verdict.tables(self)

    def to_dict(self) -> dict[str, Any]:
        """The JSON of ``lincoulomb check --json``: the figures of the check, then the verdict."""
        return {**self.analysis.summary(), "design": self.name, "kind": self.kind.name, "passed": self.passed,
                "requirements": [r.to_dict() for r in self.requirements], "analyses": list(self.analyses)}


def evaluate(design: Any, file: DesignFile | None = None) -> Evaluation:
    """Analyse a design as far as its verdicts need, and fix them.

    Parameters
    ----------
    design : object
        A design of any kind in `lincoulomb.design.KINDS`.
    file : DesignFile, optional
        The file it was read from (`lincoulomb.design.read_design`).

    Raises
    ------
    SimulationError
        When an analysis a verdict needs cannot run (a diverging verification, say).
    """
    kind = kind_of(design)
    start = time.perf_counter()
    with ledger() as timings:
        analysis = kind.analyze(design, load_design)
        requirements = tuple(analysis.requirements)
    return Evaluation(design, kind, analysis, requirements, tuple(analysis.computed), file,
                      time.perf_counter() - start, dict(timings))
