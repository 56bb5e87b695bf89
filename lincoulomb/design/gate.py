"""A CI gate over many designs: every design file's verdict, worst status first to the CI.

`run_gate` takes design files and folders (every ``*.toml`` below a folder),
reads each file once, evaluates it (`lincoulomb.design.evaluate`: the same verdict
``lincoulomb report`` writes) and returns one `GateEntry` per file: its
requirements, or the one-line reason it could not be judged. The status of an
entry is 0 (every requirement holds), 1 (a requirement fails, or a simulation
fails) or 2 (bad input); the gate's status is the worst of them.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..core.errors import ParameterError, SimulationError
from ..core.text import one_line
from ..core.verdict import Requirement
from .evaluation import Evaluation, evaluate
from .registry import read_design

__all__ = ["GateEntry", "design_paths", "check_one", "run_gate", "gate_status"]


@dataclass(frozen=True)
class GateEntry:
    """The verdict on one design file.

    Attributes
    ----------
    path : str
        The design file as given (or found under a folder).
    name, kind : str or None
        The design's name and kind, when it could be read.
    evaluation : Evaluation or None
        Its verdict, when it could be judged.
    error : str or None
        Why the file is bad input (status 2).
    failure : str or None
        Why a simulation failed (status 1).
    """

    path: str
    name: str | None = None
    kind: str | None = None
    evaluation: Evaluation | None = None
    error: str | None = None
    failure: str | None = None

    @property
    def requirements(self) -> tuple[Requirement, ...]:
        return () if self.evaluation is None else self.evaluation.requirements

    @property
    def status(self) -> int:
        if self.error is not None:
            return 2
        if self.failure is not None or not all(r.passed for r in self.requirements):
            return 1
        return 0

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"file": self.path, "design": self.name, "kind": self.kind, "status": self.status,
               "passed": self.status == 0, "error": self.error, "failure": self.failure,
               "requirements": [r.to_dict() for r in self.requirements]}
        if self.evaluation is not None:
            out["check"] = self.evaluation.to_dict()
        return out


def design_paths(paths: Iterable[str | os.PathLike[str]]) -> list[Path]:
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


def check_one(path: str | os.PathLike[str]) -> GateEntry:
    """The `GateEntry` of one design file."""
    try:
        loaded = read_design(path)
    except ParameterError as exc:
        return GateEntry(str(path), error=one_line(exc))
    design, kind = loaded.design, loaded.kind.name
    try:
        evaluation = evaluate(design, loaded.file)
    except SimulationError as exc:
        return GateEntry(str(path), design.name, kind, failure=one_line(exc))
    except ParameterError as exc:
        return GateEntry(str(path), design.name, kind, error=one_line(exc))
    return GateEntry(str(path), design.name, kind, evaluation=evaluation)


def run_gate(paths: Iterable[str | os.PathLike[str]],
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
