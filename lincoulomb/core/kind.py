"""What a kind of design is: how a file is recognised and loaded, how it is analysed and reported.

Every capability declares one `DesignKind` per kind of design file it serves (the
two-craft tether, the invariant and the held three-craft shapes, the three-craft
tether, the barycenter study); the design layer (`lincoulomb.design`) lists them
in its registry, and ``check``, ``report``, ``init``, the gate and the tests
enumerate that registry and nothing else.

The analysis object a kind makes (`DesignKind.analyze`) computes each of its
analyses lazily and once, and offers

* ``requirements``: a tuple of `lincoulomb.core.verdict.Requirement`, every verdict
  of the design, computing only the analyses those verdicts read;
* ``summary()``: the figures of the check (the JSON of ``lincoulomb check``), cheap
  once ``requirements`` is known;
* ``metrics()``: everything the report states, for ``metrics.json``;
* ``computed``: the names of the analyses computed so far.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from .verdict import Requirement

__all__ = ["Analysis", "DesignKind"]


class Analysis(Protocol):
    """The analysis object of one design (see the module notes)."""

    design: Any

    @property
    def requirements(self) -> tuple[Requirement, ...]: ...

    @property
    def computed(self) -> tuple[str, ...]: ...

    def summary(self) -> dict[str, Any]: ...

    def metrics(self) -> dict[str, Any]: ...


@dataclass(frozen=True)
class DesignKind:
    """One kind of design file.

    Attributes
    ----------
    name : str
        ``"tether"``, ``"invariant"``, ... (the ``kind`` of JSON outputs).
    noun : str
        What a user calls it (``"two-craft tether"``).
    detect : callable
        Parsed TOML dict -> bool: the file is of this kind. The registry asks the kinds in order.
    load : callable
        (parsed dict, path) -> the design object, every error naming the key.
    design_type : type
        The class of the design objects ``load`` returns.
    analyze : callable
        (design, load) -> its `Analysis`; ``load(path, kind)`` reads another design file (a tether
        report compares the alternatives its file names).
    sections : callable
        (analysis, progress) -> the report's sections (`lincoulomb.core.document.Section`), computing
        through the analysis only.
    steps : callable
        Design -> the number of progress steps ``sections`` announces.
    template : str
        The commented design file ``lincoulomb init`` writes, with ``{name}`` and ``{file}`` fields.
    command : str
        The command that studies this kind alone (``lincoulomb check`` for a tether, ...).
    accepts : callable, optional
        Design -> bool, for kinds that share a design type (a held shape is an invariant shape with
        a ``control``): which of its objects are of this kind. None: all of them.
    """

    name: str
    noun: str
    detect: Callable[[dict], bool]
    load: Callable[[dict, Path], Any]
    design_type: type
    analyze: Callable[[Any, Callable[[str, str], Any]], Any]
    sections: Callable[[Any, Any], list]
    steps: Callable[[Any], int]
    template: str
    command: str
    accepts: Callable[[Any], bool] | None = None

    @property
    def article(self) -> str:
        """``a`` or ``an`` before the noun."""
        return "an" if self.noun[0] in "aeiou" else "a"
