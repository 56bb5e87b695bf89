"""A CI gate over many designs: every design file's verdict, worst status first to the CI.

`run_gate` takes design files and folders, reads each file once, evaluates it
(`lincoulomb.design.evaluate`: the same verdict ``lincoulomb report`` writes) and
returns one `GateEntry` per file: its requirements, or the one-line reason it could
not be judged. The status of an entry is 0 (every requirement holds, or the entry
was skipped), 1 (a requirement fails, or a simulation fails) or 2 (bad input); the
gate's status is the worst of them.

A folder is searched for ``*.toml`` (`walk`, without recursion, so no tree is too
deep), and the gate never passes what it did not read:

* a symbolic link to a folder is followed, and every folder is walked once
  (identified by device and inode): a loop, or a second link to a folder, is a
  skipped entry that says where it leads;
* hidden folders (``.git``) and virtualenvs (a folder holding ``pyvenv.cfg``) are
  skipped entries;
* an entry that cannot be read as a design is an error entry (status 2): a folder
  that cannot be listed, a ``*.toml`` that is a dangling symbolic link, a link loop,
  a device, a pipe or a socket, anything whose type cannot be examined;
* a TOML file found in a folder whose top-level keys include none of those a
  design kind reads (`design_keys`: ``name``, ``formation``, ``shape``, ``chief``,
  ``trio``, ``control``, ...), such as a ``pyproject.toml``, is a skipped entry,
  not a verdict; a folder that holds no design at all is an error entry. A file
  named on the command line is always judged as a design.

With ``jobs`` above one, `judge` judges the design files in that many worker
processes (`judge_in_parallel`): the entries, their order and their verdicts are
those of a serial run; a worker that dies (a crash in a native library, a kill)
fails the design it was judging with the reason, and the others keep theirs.
"""

from __future__ import annotations

import errno
import os
import stat
import sys
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field, replace
from functools import cache
from pathlib import Path
from typing import Any

from ..core.designfile import read_design_file
from ..core.errors import ParameterError, SimulationError
from ..core import workers
from ..core.text import one_line
from ..core.verdict import Requirement
from .evaluation import Evaluation, evaluate
from .registry import KINDS, detect

__all__ = ["GateEntry", "Found", "walk", "design_keys", "design_paths", "check_one", "judge", "judge_in_parallel",
           "run_gate", "gate_status", "worker_count", "expected_seconds", "remember_seconds"]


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
        Its verdict, when it was judged in this process (an entry from a worker process carries its
        requirements and summary only).
    error : str or None
        Why the file is bad input (status 2).
    failure : str or None
        Why a simulation failed (status 1).
    skipped : str or None
        Why the entry was not judged (status 0, no verdict): a TOML file that is no design, a hidden folder,
        a virtualenv, a folder walked already.
    requirements : tuple of Requirement
        The verdicts, when it was judged.
    summary : dict or None
        The figures of the check (`Evaluation.to_dict`), for an entry from a worker process.
    seconds : float
        Wall time of reading and judging the file.
    started : float or None
        When its judging started (seconds since the epoch).
    timings : dict
        Seconds of each analysis (`Evaluation.timings`).
    """

    path: str
    name: str | None = None
    kind: str | None = None
    evaluation: Evaluation | None = field(default=None, repr=False, compare=False)
    error: str | None = None
    failure: str | None = None
    skipped: str | None = None
    requirements: tuple[Requirement, ...] = ()
    summary: dict[str, Any] | None = field(default=None, repr=False)
    seconds: float = field(default=0.0, compare=False)
    started: float | None = field(default=None, compare=False)
    timings: dict[str, float] = field(default_factory=dict, repr=False, compare=False)

    def detached(self) -> GateEntry:
        """The entry without its `Evaluation` (which holds compiled functions), its summary kept: what a
        worker process sends back."""
        if self.evaluation is None:
            return self
        return replace(self, evaluation=None, summary=self.evaluation.to_dict())

    @property
    def status(self) -> int:
        if self.error is not None:
            return 2
        if self.failure is not None or not all(r.passed for r in self.requirements):
            return 1
        return 0

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"file": self.path, "design": self.name, "kind": self.kind, "status": self.status,
                               "passed": self.status == 0 and self.skipped is None, "error": self.error,
                               "failure": self.failure, "skipped": self.skipped,
                               "requirements": [r.to_dict() for r in self.requirements]}
        summary = self.evaluation.to_dict() if self.evaluation is not None else self.summary
        if summary is not None:
            out["check"] = summary
        return out


@dataclass(frozen=True)
class Found:
    """One entry of a walk: a file to judge, or why it cannot be (``error``) or is not (``note``) judged.

    Attributes
    ----------
    path : Path
    error : str or None
        It cannot be read as a design (an error entry, status 2).
    note : str or None
        It is skipped (a hidden folder, a virtualenv, a folder walked already).
    named : bool
        Named on the command line, not found in a folder: judged as a design whatever it holds.
    """

    path: Path
    error: str | None = None
    note: str | None = None
    named: bool = False


def _reason(exc: OSError) -> str:
    return one_line(exc.strerror or exc)


def _entry(path: Path) -> tuple[Found | None, bool]:
    """What one directory entry is: (a `Found` for a ``*.toml`` or an entry that cannot be examined, or None;
    whether it is a folder to walk)."""
    toml = path.name.endswith(".toml")
    try:
        info = os.stat(path)
    except OSError as exc:
        if exc.errno in (errno.ENOENT, errno.ELOOP) and not toml:
            return None, False              # a broken link that names no design file
        if exc.errno == errno.ENOENT:
            return Found(path, error=f"is a dangling symbolic link (to {one_line(os.readlink(path))})"
                         if path.is_symlink() else "vanished while the folder was read"), False
        if exc.errno == errno.ELOOP:
            return Found(path, error="is a symbolic link loop"), False
        return Found(path, error=f"cannot be examined ({_reason(exc)})"), False
    if stat.S_ISDIR(info.st_mode):
        if path.name.startswith("."):
            return Found(path, note="a hidden folder"), False
        return None, True
    if not toml:
        return None, False
    if not stat.S_ISREG(info.st_mode):
        return Found(path, error="is not a regular file (a pipe, socket or device)"), False
    return Found(path), False


def _walk_folder(root: Path) -> list[Found]:
    """Every entry below ``root`` worth a line (see the module notes), sorted by path."""
    found: list[Found] = []
    walked: dict[tuple[int, int], Path] = {}
    stack: list[Path] = [root]
    links: list[Path] = []          # links to folders last: the folder itself is walked, the link skipped
    while stack or links:
        folder = stack.pop() if stack else links.pop(0)
        try:
            info = os.stat(folder)
            with os.scandir(folder) as listing:
                names = sorted(entry.name for entry in listing)
        except OSError as exc:
            found.append(Found(folder, error=f"is a folder that cannot be read ({_reason(exc)})"))
            continue
        key = (info.st_dev, info.st_ino)
        if key in walked:
            found.append(Found(folder, note=f"leads to {one_line(walked[key])}, walked already"))
            continue
        walked[key] = folder
        if folder != root and "pyvenv.cfg" in names:
            found.append(Found(folder, note="a virtualenv (it holds pyvenv.cfg)"))
            continue
        subfolders: list[Path] = []
        for name in names:
            item, descend = _entry(folder / name)
            if item is not None:
                found.append(item)
            if descend:
                (links if (folder / name).is_symlink() else subfolders).append(folder / name)
        stack.extend(reversed(subfolders))
    return sorted(found, key=lambda f: f.path.parts)


def walk(paths: Iterable[str | os.PathLike[str]]) -> list[tuple[Path, list[Found]]]:
    """Each of ``paths`` with what it names: a file itself (judged whatever it holds), a folder every entry
    below it worth a line (see the module notes; a folder holding no ``*.toml`` is an error entry)."""
    out = []
    for given in paths:
        root = Path(given)
        if not root.is_dir():
            out.append((root, [Found(root, named=True)]))
            continue
        found = _walk_folder(root)
        if not any(f.error is None and f.note is None for f in found) and not any(f.error for f in found):
            found.append(Found(root, error="holds no *.toml design file"))
        out.append((root, found))
    return out


def design_paths(paths: Iterable[str | os.PathLike[str]]) -> list[Path]:
    """The design files named by ``paths``: files as given, folders expanded to their ``*.toml`` (`walk`).

    Raises
    ------
    ParameterError
        For the first entry that cannot be read as a design (naming it), or a folder holding no design file.
    """
    out = []
    for _, found in walk(paths):
        for item in found:
            if item.error is not None:
                raise ParameterError("designs", f"{one_line(item.path)} {item.error}")
            if item.note is None:
                out.append(item.path)
    return out


@cache
def design_keys() -> tuple[str, ...]:
    """Every top-level key a design kind reads (the ``TOP_KEYS`` of each kind's loader module), sorted."""
    keys: set[str] = set()
    for kind in KINDS:
        keys.update(getattr(sys.modules[kind.load.__module__], "TOP_KEYS"))
    return tuple(sorted(keys))


def _not_a_design(data: dict) -> str | None:
    """Why a TOML file found in a folder is no design file, or None if it may be one."""
    if any(key in data for key in design_keys()):
        return None
    return ("not a design: none of its top-level keys is one a design kind reads (" + ", ".join(design_keys())
            + ")")


def check_one(path: str | os.PathLike[str], found_in_folder: bool = False) -> GateEntry:
    """The `GateEntry` of one design file, read once. ``found_in_folder``: a TOML file that is no design is
    skipped (`GateEntry.skipped`) instead of judged."""
    started, start = time.time(), time.perf_counter()
    entry = _check_one(path, found_in_folder)
    timings = entry.evaluation.timings if entry.evaluation is not None else {}
    return replace(entry, seconds=time.perf_counter() - start, started=started, timings=timings)


def _check_one(path: str | os.PathLike[str], found_in_folder: bool) -> GateEntry:
    try:
        file = read_design_file(path)
    except ParameterError as exc:
        return GateEntry(str(path), error=one_line(exc))
    reason = _not_a_design(file.data) if found_in_folder else None
    if reason is not None:
        return GateEntry(str(path), skipped=reason)
    try:
        kind = detect(file.data)
        design = kind.load(file.data, Path(path))
    except ParameterError as exc:
        return GateEntry(str(path), error=one_line(exc))
    try:
        evaluation = evaluate(design, file)
    except SimulationError as exc:
        return GateEntry(str(path), design.name, kind.name, failure=one_line(exc))
    except ParameterError as exc:
        return GateEntry(str(path), design.name, kind.name, error=one_line(exc))
    return GateEntry(str(path), design.name, kind.name, evaluation=evaluation, requirements=evaluation.requirements)


def _judge(found: Found, progress: Callable[[Path], None] | None) -> GateEntry:
    if found.error is not None:
        return GateEntry(str(found.path), error=found.error, started=time.time())
    if found.note is not None:
        return GateEntry(str(found.path), skipped=found.note, started=time.time())
    if progress is not None:
        progress(found.path)
    return check_one(found.path, found_in_folder=not found.named)


def run_gate(paths: Iterable[str | os.PathLike[str]], progress: Callable[[Path], None] | None = None,
             jobs: int = 1) -> list[GateEntry]:
    """`GateEntry` of every entry under ``paths`` (see `walk`), in order; a folder whose TOML files are all
    skipped adds an error entry (it holds no design).

    ``progress``, if given, is called with each path once it is judged (serially: before). ``jobs``: worker
    processes (`judge_in_parallel`; 0: one per core).
    """
    return judge(walk(paths), progress, jobs)


def judge(walked: list[tuple[Path, list[Found]]], progress: Callable[[Path], None] | None = None,
          jobs: int = 1) -> list[GateEntry]:
    """`GateEntry` of every entry of a `walk` (see `run_gate`)."""
    items = [item for _, found in walked for item in found]
    count = min(worker_count(jobs), sum(f.error is None and f.note is None for f in items))
    if count > 1:
        flat = iter(judge_in_parallel(items, count, progress, cost=expected_seconds([f.path for f in items])))
    else:
        flat = (_judge(item, progress) for item in items)
    entries = []
    for root, found in walked:
        judged = [next(flat) for _ in found]
        if root.is_dir() and not any(e.skipped is None for e in judged):
            skipped = sum(e.skipped is not None for e in judged)
            judged.append(GateEntry(str(root), error=f"holds no design file ({skipped} entr"
                                                     f"{'y' if skipped == 1 else 'ies'} skipped)",
                                    started=time.time()))
        entries.extend(judged)
    remember_seconds(entries)
    return entries


#: The note of the seconds each design file took to judge (`lincoulomb.core.workers.expected_seconds`).
SECONDS_NOTE = "gate-seconds"


def expected_seconds(paths: Iterable[str | os.PathLike[str]]) -> list[float]:
    """The seconds the last check took to judge each design file; infinite for one no check has judged, so
    that a parallel run starts it among the first (`lincoulomb.core.workers.expected_seconds`)."""
    return workers.expected_seconds(SECONDS_NOTE, paths)


def remember_seconds(entries: Iterable[GateEntry]) -> None:
    """Note the seconds of every judged design, for the next parallel run's order."""
    workers.remember_seconds(SECONDS_NOTE, {e.path: e.seconds for e in entries
                                            if e.seconds > 0 and e.error is None and e.skipped is None})


def worker_count(jobs: int) -> int:
    """The worker processes ``jobs`` asks for (`lincoulomb.core.workers.worker_count`; 0: one per core)."""
    if jobs < 0:
        raise ParameterError("-j", f"is {jobs}; give a number of worker processes (0: one per core)")
    return workers.worker_count(jobs)


def _judge_detached(found: Found) -> GateEntry:
    """`_judge` in a worker process: the entry without what cannot be sent back."""
    return _judge(found, None).detached()


def judge_in_parallel(items: list[Found], count: int, progress: Callable[[Path], None] | None = None,
                      work: Callable[[Found], GateEntry] = _judge_detached,
                      cost: list[float] | None = None) -> list[GateEntry]:
    """`GateEntry` of each of ``items``, in order, the design files judged by ``work`` in ``count``
    processes (`lincoulomb.core.workers.run_in_workers`), the longest by ``cost`` (expected seconds per
    item) first. A design whose worker dies, alone as well as with the others, fails with the reason
    (status 1); the others keep their verdicts."""
    out: list[GateEntry | None] = [None] * len(items)
    todo = []
    for k, item in enumerate(items):
        if item.error is not None or item.note is not None:
            out[k] = _judge(item, None)
        else:
            todo.append(k)

    def finished(index: int, entry: object) -> None:
        if progress is not None:
            progress(items[todo[index]].path)

    costs = None if cost is None else [cost[k] for k in todo]
    for k, result in zip(todo, workers.run_in_workers(work, [items[k] for k in todo], count, finished, costs)):
        died = isinstance(result, workers.Died)
        out[k] = GateEntry(str(items[k].path), failure=result.reason) if died else result
    return [entry for entry in out if entry is not None]


def gate_status(entries: Iterable[GateEntry]) -> int:
    """The worst status of the entries (0, 1 or 2)."""
    return max((e.status for e in entries), default=0)
