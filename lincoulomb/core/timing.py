"""Where the time of an evaluation goes: the seconds of each analysis, measured as it is computed.

`ledger` opens a record for a scope (`lincoulomb.design.evaluate` opens one per
design); inside it, every `timed` block and every `timed_property` computed adds
its own seconds under its name, exclusive of the timed blocks it runs inside it,
so the seconds of a scope add up to at most its wall time. Outside a ledger the
timers cost one ``perf_counter`` call and record nothing. The JUnit file of the
gate gives each requirement the seconds of the analysis it came from.

>>> with ledger() as seconds:
...     with timed("outer"):
...         with timed("inner"):
...             pass
>>> sorted(seconds), all(s >= 0 for s in seconds.values())
(['inner', 'outer'], True)
"""

from __future__ import annotations

import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from functools import cached_property
from typing import Any

__all__ = ["ledger", "timed", "timed_property"]

_LOCAL = threading.local()


def _frames() -> list[list[float]]:
    frames = getattr(_LOCAL, "frames", None)
    if frames is None:
        frames = _LOCAL.frames = []
    return frames


@contextmanager
def ledger() -> Iterator[dict[str, float]]:
    """A record of the seconds of the timed blocks run inside it (name -> seconds, exclusive)."""
    books = getattr(_LOCAL, "books", None)
    if books is None:
        books = _LOCAL.books = []
    book: dict[str, float] = {}
    books.append(book)
    try:
        yield book
    finally:
        books.pop()


@contextmanager
def timed(name: str) -> Iterator[None]:
    """Add the seconds of the block, less those of the timed blocks inside it, to the open ledger under
    ``name``."""
    books = getattr(_LOCAL, "books", None)
    if not books:
        yield
        return
    frames = _frames()
    frame = [0.0]                       # seconds of the timed blocks nested inside
    frames.append(frame)
    start = time.perf_counter()
    try:
        yield
    finally:
        total = time.perf_counter() - start
        frames.pop()
        if frames:
            frames[-1][0] += total
        book = books[-1]
        book[name] = book.get(name, 0.0) + max(total - frame[0], 0.0)


class timed_property(cached_property):
    """A `functools.cached_property` whose first computation is `timed` under the class's ``timing_prefix``
    and the attribute's name (``robust.sampling``, ``check``)."""

    def __get__(self, instance: Any, owner: type | None = None) -> Any:
        if instance is None or self.attrname in instance.__dict__:
            return super().__get__(instance, owner)
        with timed(getattr(instance, "timing_prefix", "") + str(self.attrname).lstrip("_")):
            return super().__get__(instance, owner)
