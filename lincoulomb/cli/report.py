"""``lincoulomb report DESIGN.toml [...] [--out DIR] [--quiet]``: reviewable design reports."""

import contextlib
import os
from pathlib import Path

from ..core.errors import ParameterError
from ..core.output import OutputDirectory
from ..core.progress import Progress
from ..core.text import one_line

NAME = "report"

#: The files every report writes (its figures are known once it is made).
FILES = ("report.md", "report.html", "metrics.json")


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
        from ..design import evaluate
        from ..report.build import make_report, report_files, steps

        for folder, item in zip(folders, loaded):
            evaluation = evaluate(item.design, item.file)
            progress = Progress(steps(evaluation), enabled=None if not args.quiet else False)
            for reason in getattr(evaluation.analysis, "warnings", ()):
                progress.warn(reason)
            report = make_report(evaluation, progress)
            progress.step("writing")
            folder.publish(report_files(report))
            progress.close()
            verdict = "passed" if evaluation.passed else "FAILED"
            print(f"{evaluation.name}: {verdict}; wrote report.md, report.html, metrics.json and "
                  f"{len(report.figures())} figures to {one_line(folder.path)}")
            failed = failed or not evaluation.passed
    return 1 if failed else 0
