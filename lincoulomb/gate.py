"""A CI gate over many designs: every design file's verdict, worst status first to the CI.

`run_gate` takes design files and folders (every ``*.toml`` below a folder),
loads each one, runs the check of its kind (`CHECKS`: `lincoulomb.tether.check.check_design`,
`lincoulomb.invariant.analyze_invariant`, `lincoulomb.barycenter.analysis.analyze_barycenter`,
`lincoulomb.trio.analysis.analyze_trio`) and returns one `GateEntry` per file: its requirements, or the one-line reason it
could not be judged. A two-craft design whose ``[requirements]`` set ``min_success_rate``,
``min_debye_length_m`` or ``min_control_period_s`` is also judged by `lincoulomb.robust.RobustAnalysis`
(its parametric bounds, sampled-control bounds and Monte Carlo: seconds, not milliseconds), so
that the gate never passes a design that ``lincoulomb robust`` fails. The status of an entry is 0 (every requirement holds), 1
(a requirement fails, or a simulation fails) or 2 (bad input); the gate's
status is the worst of them.
"""

from __future__ import annotations

import importlib
import os
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any
from pathlib import Path

from .core.errors import ParameterError, SimulationError
from .core.text import one_line

__all__ = ["CHECKS", "ROBUST_REQUIREMENTS", "GateEntry", "design_paths", "check_one", "robust_requirements",
           "run_gate", "gate_status"]

#: The [requirements] keys of a two-craft design that only `lincoulomb.robust` can judge.
ROBUST_REQUIREMENTS = ("min_success_rate", "min_debye_length_m", "min_control_period_s")

#: The check of each design kind (`lincoulomb.designs.KINDS`): (module, function of the design).
CHECKS = {"tether": (".tether.check", "check_design"),
          "invariant": (".invariant.analysis", "analyze_invariant"),
          "barycenter": (".barycenter.analysis", "analyze_barycenter"),
          "trio": (".trio.analysis", "analyze_trio")}


@dataclass(frozen=True)
class GateEntry:
    """The verdict on one design file.

    Attributes
    ----------
    path : str
        The design file as given (or found under a folder).
    name, kind : str or None
        The design's name and kind, when it could be read.
    result : object or None
        The check of its kind (with ``requirements``), when it ran.
    robust : tuple of RequirementResult
        The verdicts of `lincoulomb.robust.RobustAnalysis` beyond the check's (sampled stability and the
        `ROBUST_REQUIREMENTS` set), for a two-craft design that sets any of `ROBUST_REQUIREMENTS`.
    error : str or None
        Why the file is bad input (status 2).
    failure : str or None
        Why a simulation failed (status 1).
    """

    path: str
    name: str | None = None
    kind: str | None = None
    result: Any = None
    robust: tuple = ()
    error: str | None = None
    failure: str | None = None

    @property
    def requirements(self):
        return () if self.result is None else tuple(self.result.requirements) + self.robust

    @property
    def status(self):
        if self.error is not None:
            return 2
        if self.failure is not None or not all(r.passed for r in self.requirements):
            return 1
        return 0

    def to_dict(self):
        out = {"file": self.path, "design": self.name, "kind": self.kind, "status": self.status,
               "passed": self.status == 0, "error": self.error, "failure": self.failure,
               "requirements": [r.to_dict() for r in self.requirements]}
        if self.result is not None and self.kind == "tether":
            out["check"] = self.result.to_dict()
        return out


def design_paths(paths: Iterable[str | os.PathLike]) -> list[Path]:
    """The design files named by ``paths``: files as given, folders expanded to their ``*.toml`` (sorted).

    Raises
    ------
    ParameterError
        For a folder holding no design file.
    """
    out = []
    for path in paths:
        path = Path(path)
        if path.is_dir():
            found = sorted(p for p in path.rglob("*.toml") if p.is_file())
            if not found:
                raise ParameterError("designs", f"{one_line(path)} holds no *.toml design file")
            out.extend(found)
        else:
            out.append(path)
    return out


def check_one(path: str | os.PathLike) -> GateEntry:
    """The `GateEntry` of one design file."""
    from .designs import KINDS, load_design
    from .core.designfile import read_design_file

    try:
        kind = next(k.name for k in KINDS if k.detect(read_design_file(path)))
        design = load_design(path)
    except ParameterError as exc:
        return GateEntry(str(path), error=one_line(exc))
    module, function = CHECKS[kind]
    try:
        result = getattr(importlib.import_module(module, __package__), function)(design)
        robust = robust_requirements(design) if kind == "tether" else ()
    except SimulationError as exc:
        return GateEntry(str(path), design.name, kind, failure=one_line(exc))
    except ParameterError as exc:
        return GateEntry(str(path), design.name, kind, error=one_line(exc))
    return GateEntry(str(path), design.name, kind, result=result, robust=robust)


def robust_requirements(design) -> tuple:
    """The verdicts of `lincoulomb.robust.RobustAnalysis` on a tether design that sets any of
    `ROBUST_REQUIREMENTS` (without its nominal-stability row, which the check has); () otherwise."""
    if all(getattr(design.requirements, key) is None for key in ROBUST_REQUIREMENTS):
        return ()
    from .robust.analysis import RobustAnalysis

    return tuple(r for r in RobustAnalysis(design).requirements if r.name != "asymptotic_stability")


def run_gate(paths: Iterable[str | os.PathLike],
             progress: Callable[[Path], None] | None = None) -> list[GateEntry]:
    """`GateEntry` of every design file under ``paths`` (see `design_paths`), in order.

    ``progress``, if given, is called with each path before it is checked.
    """
    entries = []
    for path in design_paths(paths):
        if progress is not None:
            progress(path)
        entries.append(check_one(path))
    return entries


def gate_status(entries: Iterable[GateEntry]) -> int:
    """The worst status of the entries (0, 1 or 2)."""
    return max((e.status for e in entries), default=0)
