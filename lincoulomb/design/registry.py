"""The registry of design kinds: the one place that lists them, and the loading of any design file.

Each capability declares its `lincoulomb.core.kind.DesignKind`; this tuple lists
them in detection order (a file is of the first kind whose ``detect`` accepts it,
so the two-craft tether, the default, comes last). ``check``, ``report``,
``init``, the gate and the tests enumerate `KINDS` and nothing else: adding a kind
of design is its capability folder and one line here.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..barycenter.kind import KIND as BARYCENTER
from ..core.designfile import DesignFile, read_design_file
from ..core.errors import DesignFileError, ParameterError
from ..core.kind import DesignKind
from ..invariant.kind import HELD, INVARIANT
from ..tether.params import TetherDesign
from ..tractor.kind import KIND as TRACTOR
from ..trio.kind import KIND as TRIO
from .twocraft import KIND as TWO_CRAFT

__all__ = ["KINDS", "LoadedDesign", "kind_named", "kind_of", "detect", "read_design", "load_design",
           "load_tether_design"]

#: Every design kind, in detection order.
KINDS: tuple[DesignKind, ...] = (
    HELD,
    INVARIANT,
    BARYCENTER,
    TRIO,
    TRACTOR,
    TWO_CRAFT,
)


def kind_named(name: str) -> DesignKind:
    """The kind called ``name`` (``"tether"``, ``"invariant"``, ...)."""
    for kind in KINDS:
        if kind.name == name:
            return kind
    raise ParameterError("kind", f"must be one of {', '.join(k.name for k in KINDS)}, got {name!r}")


def detect(data: dict) -> DesignKind:
    """The kind of a parsed design file."""
    return next(kind for kind in KINDS if kind.detect(data))


def kind_of(design: Any) -> DesignKind:
    """The kind of a design object (a `lincoulomb.TetherDesign`, ...)."""
    for kind in KINDS:
        if isinstance(design, kind.design_type) and (kind.accepts is None or kind.accepts(design)):
            return kind
    raise ParameterError("design", f"is not a design lincoulomb knows ({type(design).__name__})")


@dataclass(frozen=True)
class LoadedDesign:
    """A design file read once: its bytes and table (`lincoulomb.core.designfile.DesignFile`), its kind and design."""

    file: DesignFile
    kind: DesignKind
    design: Any

    @property
    def path(self) -> Path:
        return self.file.path


def _article(noun: str) -> str:
    return f"{'an' if noun[0] in 'aeiou' else 'a'} {noun}"


def read_design(path: str | os.PathLike[str], kind: str | Iterable[str] | None = None) -> LoadedDesign:
    """Read, recognise and load a design file.

    Parameters
    ----------
    path : path-like
    kind : str or iterable of str, optional
        The kinds the caller accepts (names in `KINDS`); a file of another kind is a
        `DesignFileError`.

    Raises
    ------
    DesignFileError
        Naming the file or the key that is wrong.
    """
    file = read_design_file(path)
    found = detect(file.data)
    if kind is not None:
        wanted = (kind,) if isinstance(kind, str) else tuple(kind)
        if found.name not in wanted:
            nouns = " or ".join(_article(kind_named(k).noun) for k in wanted)
            raise DesignFileError(str(path), f"is {_article(found.noun)} design, not {nouns} design")
    return LoadedDesign(file, found, found.load(file.data, Path(path)))


def load_design(path: str | os.PathLike[str], kind: str | Iterable[str] | None = None) -> Any:
    """Load a design file and return its design object (see `read_design`)."""
    return read_design(path, kind).design


def load_tether_design(path: str | os.PathLike[str]) -> TetherDesign:
    """Load a two-craft design file into a `lincoulomb.TetherDesign` (with its actuator and uncertainty)."""
    design: TetherDesign = load_design(path, "tether")
    return design
