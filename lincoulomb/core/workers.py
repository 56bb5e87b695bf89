"""Independent jobs in worker processes: ``check -j N`` and ``report -j N`` over many designs.

`run_in_workers` calls a function on each of a list of arguments in N fresh
processes (``spawn``: no state, threads or open solvers shared with the parent)
and returns the results in the arguments' order. A worker that dies (a crash in
a native library, the kernel's out-of-memory killer) takes the pool down with
the jobs it held; those are run again, each in a process of its own, and a job
whose process dies again comes back as `Died` while the others keep their
results. An exception a job raises is raised here, as a serial run raises it.

Workers ignore Ctrl-C and SIGHUP: the parent holds the signal handlers
(`lincoulomb.core.interrupt`), says which results stand, and terminates the
workers. Like every ``multiprocessing`` program, a script that calls this must
guard its entry point with ``if __name__ == "__main__":``; the ``lincoulomb``
command does.

For studies of many samples of one design (Monte Carlo), Dask is the engine
(`lincoulomb.robust.montecarlo`): it batches samples and runs on a cluster.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from . import cache, interrupt

__all__ = ["Died", "run_in_workers", "worker_count", "expected_seconds", "remember_seconds"]

#: Files a note of seconds remembers at most (the most recently timed).
SECONDS_REMEMBERED = 2000


@dataclass(frozen=True)
class Died:
    """A job whose worker process died twice, once with the others and once alone."""

    reason: str = ("the worker process running it died (a crash in a native library, or killed); "
                   "run it alone to see why")


def worker_count(jobs: int) -> int:
    """The worker processes ``jobs`` asks for: itself, or one per core the process may run on for 0."""
    if jobs < 0:
        raise ValueError(f"{jobs} worker processes")
    if jobs == 0:
        return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    return jobs


def _note_key(path: str | os.PathLike[str]) -> str:
    try:
        return str(Path(path).resolve())
    except (OSError, RuntimeError, ValueError):
        return str(path)


def expected_seconds(note: str, paths: Iterable[str | os.PathLike[str]]) -> list[float]:
    """The seconds each file's job took when it was last timed (`remember_seconds` under ``note``), as
    ``cost`` for `run_in_workers`; infinite for a file never timed, so that it starts among the first.
    Read from the cache directory (`lincoulomb.core.cache.read_note`): a hint for the order, never a result."""
    seconds = cache.read_note(note)
    out = []
    for path in paths:
        value = seconds.get(_note_key(path))
        out.append(float(value) if isinstance(value, (int, float)) and math.isfinite(value) else math.inf)
    return out


def remember_seconds(note: str, seconds: Mapping[str, float]) -> None:
    """Keep the seconds of each file's job (path -> seconds) in the cache's ``note``, the most recent
    `SECONDS_REMEMBERED` files; nothing when the cache is off or cannot be written."""
    if not seconds:
        return
    timed = {_note_key(path): round(float(value), 3) for path, value in seconds.items()}
    kept = {k: v for k, v in cache.read_note(note).items() if k not in timed}
    kept.update(timed)
    cache.write_note(note, dict(list(kept.items())[-SECONDS_REMEMBERED:]))


def _quiet_worker() -> None:
    """A worker ignores Ctrl-C and SIGHUP: the parent says what stands and stops it."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if hasattr(signal, "SIGHUP"):
        signal.signal(signal.SIGHUP, signal.SIG_IGN)


def run_in_workers(function: Callable[[Any], Any], arguments: Sequence[Any], workers: int,
                   done: Callable[[int, Any], None] | None = None,
                   cost: Sequence[float] | None = None) -> list[Any]:
    """``[function(a) for a in arguments]``, computed in ``workers`` processes (module notes).

    Parameters
    ----------
    function : callable
        A module-level function (it is sent to the workers by name); its argument and result are pickled.
    arguments : sequence
    workers : int
    done : callable, optional
        Called in the parent as ``done(index, result)`` as each job finishes, in the order they finish.
    cost : sequence of float, optional
        The expected seconds of each job: the workers take the longest first, so that a long job started
        last does not keep the others waiting (the results keep the arguments' order).
    """
    import multiprocessing

    context = multiprocessing.get_context("spawn")
    results: list[Any] = [None] * len(arguments)
    order = range(len(arguments)) if cost is None else sorted(range(len(arguments)), key=lambda k: -cost[k])
    lost = _pool_run(function, arguments, order, results, workers, context, done)
    for k in lost:                         # alone, so that a crash names its own job
        if _pool_run(function, arguments, [k], results, 1, context, done):
            results[k] = Died()
            if done is not None:
                done(k, results[k])
    return results


def _pool_run(function, arguments, todo, results, workers, context, done) -> list[int]:
    """Run ``function(arguments[k])`` for k in ``todo`` into ``results``; the indices a dead worker lost."""
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
    from concurrent.futures.process import BrokenProcessPool

    pool = ProcessPoolExecutor(max_workers=max(1, min(workers, len(todo))), mp_context=context,
                               initializer=_quiet_worker)
    lost: list[int] = []
    finished_all = False
    try:
        futures = {pool.submit(function, arguments[k]): k for k in todo}
        pending = set(futures)
        while pending:
            finished, pending = wait(pending, timeout=0.2, return_when=FIRST_COMPLETED)
            interrupt.check()               # a signal the parent holds ends the run here
            for future in finished:
                k = futures[future]
                try:
                    results[k] = future.result()
                except BrokenProcessPool:
                    lost.append(k)
                    continue
                if done is not None:
                    done(k, results[k])
        finished_all = True
        return sorted(lost)
    finally:
        if finished_all and not lost:
            _finish(pool)
        else:
            _stop(pool)


#: Seconds an idle worker is given to exit after the last job before it is terminated.
EXIT_SECONDS = 30.0


def _finish(pool: Any) -> None:
    """Shut the pool down when every job is done: the idle workers exit as processes do, releasing what
    their jobs held (a terminated one leaks its semaphores); one that has not exited after `EXIT_SECONDS`,
    or a signal meanwhile, terminates them."""
    processes = list((getattr(pool, "_processes", None) or {}).values())
    deadline = time.monotonic() + EXIT_SECONDS
    try:
        pool.shutdown(wait=False)
        for process in processes:
            process.join(timeout=max(0.0, deadline - time.monotonic()))
            interrupt.check()
    finally:
        if any(process.is_alive() for process in processes):
            _stop(pool, processes)


def _stop(pool: Any, processes: list | None = None) -> None:
    """Shut the pool down at once (a signal, an exception, a dead worker): queued jobs are cancelled and
    running workers (``processes``, by default the pool's) terminated."""
    if processes is None:
        processes = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        if process.is_alive():
            process.terminate()
    for process in processes:
        process.join(timeout=5)
