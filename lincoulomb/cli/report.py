"""``lincoulomb report DESIGN.toml [...] [--out DIR] [--quiet]``: reviewable design reports."""

import contextlib
import os
import time
from pathlib import Path

from ..core.errors import ParameterError
from ..core.output import OutputDirectory
from ..core.progress import Progress
from ..core.text import one_line
from ..core.workers import Died, expected_seconds, remember_seconds, run_in_workers, worker_count
from .common import jobs_count

NAME = "report"

#: The files every report writes (its figures are known once it is made).
FILES = ("report.md", "report.html", "metrics.json")
#: The cache's note of each design's report seconds: ``report -j`` starts the longest first.
SECONDS_NOTE = "report-seconds"


def add_parser(sub):
    p = sub.add_parser(NAME, help="write a design report (Markdown, self-contained HTML, metrics.json)",
                       description="Run every analysis that applies to a design and write DIR/report.md (with "
                                   "its PNG figures), DIR/report.html (self-contained) and DIR/metrics.json; "
                                   "DIR defaults to reports/<design name>. The directory is replaced as a "
                                   "whole. The verdict is the one `lincoulomb check` gives. Exit 0 if the design "
                                   "passes, 1 if it fails, 2 on bad input.")
    p.add_argument("designs", nargs="+", help="design files (TOML); several write one report each")
    p.add_argument("--out", metavar="DIR", help="output directory (one design only; default reports/<design name>)")
    p.add_argument("--wait", action="store_true",
                   help="wait for another lincoulomb run writing the same directory instead of refusing")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("-j", "--jobs", type=jobs_count, default=1, metavar="N",
                   help="make the reports in N worker processes (0: one per core); each is written as it is "
                        "done, the lines are printed in the designs' order")
    p.set_defaults(run=run)


def _where(target):
    """The directory ``target`` names, as far as it can be resolved (a symbolic-link loop is refused later)."""
    try:
        return Path(target).resolve()
    except (OSError, RuntimeError):
        return Path(os.path.abspath(target))


def run(args):
    from ..design import read_design

    if args.out is not None and len(args.designs) > 1:
        raise ParameterError("--out", "give one design with --out (several designs go to reports/<name>)")
    loaded = [read_design(path) for path in args.designs]
    targets = [args.out if args.out is not None else Path("reports") / item.design.name for item in loaded]
    if len({_where(t) for t in targets}) < len(targets):
        raise ParameterError("designs", "two designs have the same name and would write the same report directory")
    failed = False
    with contextlib.ExitStack() as stack:
        folders = [stack.enter_context(OutputDirectory(target, NAME, [item.file], wait=args.wait, names=FILES,
                                                       complete=False, default=args.out is None))
                   for target, item in zip(targets, loaded)]       # every destination, before computing
        workers = min(worker_count(args.jobs), len(loaded))
        if workers > 1:
            return _in_workers(args, folders, loaded, workers)
        from ..design import evaluate
        from ..report.build import make_report, report_files, steps

        seconds = {}
        for folder, item in zip(folders, loaded):
            start = time.perf_counter()
            evaluation = evaluate(item.design, item.file)
            progress = Progress(steps(evaluation), enabled=None if not args.quiet else False)
            for reason in getattr(evaluation.analysis, "warnings", ()):
                progress.warn(reason)
            report = make_report(evaluation, progress)
            progress.step("writing")
            folder.publish(report_files(report))
            seconds[item.path] = time.perf_counter() - start
            progress.close()
            print(_written(evaluation.name, evaluation.passed, len(report.figures()), folder))
            failed = failed or not evaluation.passed
        remember_seconds(SECONDS_NOTE, seconds)
    return 1 if failed else 0


def _written(name, passed, figures, folder):
    return (f"{name}: {'passed' if passed else 'FAILED'}; wrote report.md, report.html, metrics.json and "
            f"{figures} figures to {one_line(folder.path)}")


def _in_workers(args, folders, loaded, workers):
    """``report -j N``: the reports made in worker processes, each published as soon as it is done; the lines
    in the designs' order."""
    import sys

    from ..report.build import build_report

    progress = Progress(len(loaded), enabled=None if not args.quiet else False, desc=NAME)
    lines: dict[int, str] = {}
    seconds: dict = {}
    shown = [0]
    status = [0]

    def done(k, built):
        if isinstance(built, Died):
            lines[k] = f"lincoulomb {NAME}: {one_line(loaded[k].design.name)}: {built.reason}"
            status[0] = max(status[0], 1)
        else:
            for reason in built.warnings:
                progress.warn(reason)
            folders[k].publish(built.files)
            seconds[loaded[k].path] = built.seconds
            lines[k] = _written(built.name, built.passed, built.figures, folders[k])
            status[0] = max(status[0], 0 if built.passed else 1)
        progress.step(loaded[k].design.name)
        while shown[0] in lines:               # in the designs' order, as soon as the earlier ones are out
            line = lines.pop(shown[0])
            print(line, file=sys.stderr if line.startswith("lincoulomb ") else sys.stdout, flush=True)
            shown[0] += 1

    # the reports that took longest last time go first
    run_in_workers(build_report, [item.file for item in loaded], workers, done,
                   cost=expected_seconds(SECONDS_NOTE, (item.path for item in loaded)))
    remember_seconds(SECONDS_NOTE, seconds)
    progress.close()
    return status[0]
