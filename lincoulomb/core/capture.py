"""The one capture-region search: how far an initial error may go before the closed loop no longer holds.

`capture_search` brackets, for each of several searches at once, the largest value between
``lo`` and ``hi`` (a size of initial error, in either direction) from which a predicate
``held`` still holds, assuming it holds below some value and fails beyond it. It first tries
both ends; then every round probes ``batch`` values inside each open bracket and keeps the
largest held and the smallest failed one, until the bracket is narrow enough or the rounds are
spent. Every round asks ``held`` once for all the probes of all the searches, so a caller runs
them together through the batch runner. With ``batch = 1`` it is bisection.

The capabilities say what "held" means (`lincoulomb.tether.saturation.capture_limits`: back to
the unsaturated steady state; `lincoulomb.actuator.closedloop.capture_dL`: the same with real
actuators; `lincoulomb.invariant.hold.hold_capture` and `lincoulomb.trio.nonlinear.trio_capture`:
the shape held within limits).

>>> capture_search(lambda probes: [v <= 0.3 for _, v in probes], [(0.0, 1.0)], rounds=10)[0].bracket
(0.2998046875, 0.30078125)
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["Capture", "capture_search"]


@dataclass(frozen=True)
class Capture:
    """The result of one search.

    Attributes
    ----------
    captured : float or None
        The largest value found to hold; None when not even ``lo`` holds.
    failed : float or None
        The smallest value found to fail; None when ``hi`` holds.
    rounds : int
        Probe rounds after the ends.
    """

    captured: float | None
    failed: float | None
    rounds: int

    @property
    def bracket(self) -> tuple[float, float] | None:
        """(captured, failed) when the search ended between them, else None."""
        if self.captured is None or self.failed is None:
            return None
        return self.captured, self.failed


def _probes(good: float, bad: float, batch: int, spacing: str) -> list[float]:
    if batch == 1 and spacing == "linear":
        return [0.5 * (good + bad)]
    if spacing == "auto" and good > 0 and bad / good > 4:
        return list(np.geomspace(good, bad, batch + 2)[1:-1])
    return list(np.linspace(good, bad, batch + 2)[1:-1])


def capture_search(held: Callable[[list[tuple[int, float]]], Sequence[bool]], searches: Sequence[tuple[float, float]],
                   batch: int = 1, rounds: int = 24, rel_tol: float = 0.0, abs_tol: float = 0.0,
                   spacing: str = "linear", progress: Callable[[str], None] | None = None) -> list[Capture]:
    """Bracket the largest value that holds, for every (lo, hi) of ``searches`` at once (module notes).

    Parameters
    ----------
    held : callable
        [(search index, value), ...] -> one bool per probe: whether the loop holds from it.
    searches : sequence of (lo, hi)
        Where each search runs; ``hi`` may be below ``lo`` (a search towards negative values).
    batch : int
        Probes per bracket and round.
    rounds : int
        Largest number of rounds after the ends.
    rel_tol, abs_tol : float
        A search stops when its bracket is at most ``rel_tol`` |captured| + ``abs_tol`` wide.
    spacing : {"linear", "auto"}
        "auto" spaces the probes geometrically while the bracket spans more than a factor 4
        (positive values only), evenly after.
    progress : callable, optional
        Called with a label before the ends' round and before each later round.
    """
    progress = progress or (lambda label: None)
    progress("capture search: the limits")
    ends = list(held([(k, lo) for k, (lo, _) in enumerate(searches)] + [(k, hi) for k, (_, hi) in enumerate(searches)]))
    count = len(searches)
    results: list[Capture | None] = [None] * count
    brackets: dict[int, tuple[float, float, int]] = {}
    for k, (lo, hi) in enumerate(searches):
        if not ends[k]:
            results[k] = Capture(None, float(lo), 0)
        elif ends[count + k]:
            results[k] = Capture(float(hi), None, 0)
        else:
            brackets[k] = (float(lo), float(hi), 0)

    def narrow(good: float, bad: float) -> bool:
        return abs(bad - good) <= rel_tol * abs(good) + abs_tol

    for round_ in range(rounds):
        progress(f"capture search {round_ + 1}/{rounds}")
        open_ = [k for k in sorted(brackets) if not narrow(brackets[k][0], brackets[k][1])]
        if not open_:
            continue
        probes = [(k, value) for k in open_ for value in _probes(brackets[k][0], brackets[k][1], batch, spacing)]
        flags = list(held(probes))
        for k in open_:
            good, bad, done = brackets[k]
            mine = [(v, f) for (j, v), f in zip(probes, flags) if j == k]
            outward = 1.0 if bad >= good else -1.0
            failing = [v for v, f in mine if not f]
            if failing:
                bad = min(failing, key=lambda v: outward * v)
            holding = [v for v, f in mine if f and outward * v < outward * bad]
            if holding:
                good = max([good] + holding, key=lambda v: outward * v)
            brackets[k] = (good, bad, done + 1)
    for k, (good, bad, done) in brackets.items():
        results[k] = Capture(good, bad, done)
    return [r for r in results if r is not None]
