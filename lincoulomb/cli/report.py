"""``lincoulomb report DESIGN.toml [...] [--out DIR] [--quiet]``: reviewable design reports."""

from pathlib import Path

from ..report.build import _BUILDERS, default_directory, make_report, write_report
from ..report.progress import Progress
from ..core.designfile import read_design_file
from ..designs import design_kind

NAME = "report"


def add_parser(sub):
    p = sub.add_parser(NAME, help="write a design report (Markdown, self-contained HTML, metrics.json)",
                       description="Run every analysis that applies to a design and write DIR/report.md (with "
                                   "its PNG figures), DIR/report.html (self-contained) and DIR/metrics.json; "
                                   "DIR defaults to reports/<design name>. The directory is replaced as a "
                                   "whole. Exit 0 if the design passes, 1 if it fails, 2 on bad input.")
    p.add_argument("designs", nargs="+", help="design files (TOML); several write one report each")
    p.add_argument("--out", type=Path, help="output directory (one design only)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(run=run)


def run(args):
    if args.out is not None and len(args.designs) > 1:
        from ..core.errors import ParameterError
        raise ParameterError("--out", "give one design with --out (several designs go to reports/<name>)")
    failed = False
    for path in args.designs:
        kind = design_kind(read_design_file(path))
        progress = Progress(_BUILDERS[kind][0] + 1, enabled=None if not args.quiet else False)
        report = make_report(path, progress)
        progress.step("writing")
        out = args.out if args.out is not None else default_directory(report.metrics["design"])
        write_report(report, out)
        progress.close()
        verdict = "passed" if report.metrics["passed"] else "FAILED"
        print(f"{report.metrics['design']}: {verdict}; wrote report.md, report.html, metrics.json and "
              f"{len(report.figures())} figures to {out}")
        failed = failed or not report.metrics["passed"]
    return 1 if failed else 0
