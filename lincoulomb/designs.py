"""Load any design file: each capability lists its `DesignKind` here.

The kind of a file follows from its sections: ``[shape]`` is a three-craft
invariant shape, ``[chief]`` an orbit-element barycenter study, ``[trio]`` a
three-craft Coulomb tether, anything else a two-craft tether. The first kind whose ``detect`` accepts the file wins, so the
tether, the default, comes last.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .barycenter.designfile import KIND as BARYCENTER
from .core.designfile import read_design_file
from .core.errors import DesignFileError
from .invariant.designfile import KIND as INVARIANT
from .tether.designfile import KIND as TETHER
from .trio.designfile import KIND as TRIO

if TYPE_CHECKING:
    from .tether.params import TetherDesign

__all__ = ["KINDS", "design_kind", "load_design", "load_tether_design", "load_alternatives"]

#: Every design kind, in detection order.
KINDS = (INVARIANT, BARYCENTER, TRIO, TETHER)


def design_kind(data: dict) -> str:
    """Name of the kind of a parsed design file (``"tether"``, ``"invariant"``, ``"barycenter"``, ``"trio"``)."""
    return next(kind.name for kind in KINDS if kind.detect(data))


def _article(noun):
    return f"{'an' if noun[0] in 'aeiou' else 'a'} {noun}"


def load_design(path: str | os.PathLike, kind: str | None = None) -> Any:
    """Load a design file and return the parameter object of its kind.

    Parameters
    ----------
    path : path-like
    kind : str, optional
        The kind the caller needs (a name in `KINDS`); a file of another kind is a
        `DesignFileError`.

    Raises
    ------
    DesignFileError
        Naming the file or the key that is wrong.
    """
    data = read_design_file(path)
    found = next(k for k in KINDS if k.detect(data))
    if kind is not None and found.name != kind:
        wanted = next(k for k in KINDS if k.name == kind)
        raise DesignFileError(str(path), f"is {_article(found.noun)} design, not {_article(wanted.noun)} design")
    return found.load(data, Path(path))


def load_tether_design(path: str | os.PathLike) -> TetherDesign:
    """Load a two-craft tether design file into a `lincoulomb.tether.TetherDesign`."""
    return load_design(path, "tether")


def load_alternatives(design: TetherDesign) -> tuple[list[tuple[str, TetherDesign]], list[str]]:
    """The ``[report] alternatives`` of a tether design: (loaded, missing).

    ``loaded`` is a list of (file name, TetherDesign); ``missing`` lists one line
    per alternative that cannot be loaded (absent, unreadable, invalid), which a
    report states instead of failing: a design copied elsewhere keeps working.
    """
    loaded, missing = [], []
    for path in design.alternatives:
        try:
            loaded.append((Path(path).name, load_tether_design(path)))   # the name keeps metrics path-free
        except DesignFileError as exc:
            missing.append(f"{Path(path).name}: {exc.message}")
    return loaded, missing
