"""Build a design report: evaluation -> `Report` -> Markdown, HTML and metrics.json, written atomically.

The verdict is the design's `lincoulomb.design.Evaluation`, the same one ``lincoulomb check``
prints; the kind's report sections (`lincoulomb.core.kind.DesignKind.sections`) read the rest of
the analyses from the evaluation's analysis, so nothing is computed twice and nothing here
judges a requirement.
"""

import platform
from dataclasses import dataclass
from importlib.metadata import PackageNotFoundError, version

from ..core.document import Report, Section, Table
from ..core.fmt import requirement_rows
from ..core.output import OutputDirectory, dumps
from ..core.progress import Progress
from ..core.text import one_line
from .render import html_page, markdown

__all__ = ["PACKAGES", "software_versions", "steps", "make_report", "report_files", "write_report",
           "requirements_section", "BuiltReport", "build_report"]

PACKAGES = ("lincoulomb", "numpy", "scipy", "control", "casadi", "osqp", "sympy", "matplotlib")


def steps(evaluation):
    """Number of progress steps of the report of an `Evaluation` (its sections, plus writing)."""
    return evaluation.kind.steps(evaluation.design) + 1


def software_versions():
    """Versions of Python and of the packages every number depends on."""
    out = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            out[name] = version(name)
        except PackageNotFoundError:
            out[name] = None
    return out


def requirements_section(evaluation):
    """The requirements table of a report: the evaluation's verdicts, as ``lincoulomb check`` prints them."""
    rows = requirement_rows(evaluation.requirements)
    return Section("Requirements").add(
        Table(("requirement", "value", "limit", "unit", "result", "detail"), rows),
        f"**{'All requirements hold.' if evaluation.passed else 'The design fails.'}**")


def make_report(evaluation, progress=None):
    """The `Report` of an `Evaluation` (of a design read with `lincoulomb.design.read_design`)."""
    progress = progress or Progress(steps(evaluation), enabled=False)
    sections = evaluation.kind.sections(evaluation.analysis, progress) + [requirements_section(evaluation)]
    file = evaluation.file
    versions = software_versions()
    metrics = {"design": evaluation.name, "design_file": None if file is None else file.path.name,
               "design_sha256": None if file is None else file.sha256, "software": versions,
               "kind": evaluation.kind.name, "passed": evaluation.passed,
               "requirements": [r.to_dict() for r in evaluation.requirements],
               "analyses": list(evaluation.analyses), **evaluation.analysis.metrics()}
    provenance = ([] if file is None else [f"design file `{one_line(file.path.name)}`, SHA-256 `{file.sha256}`"])
    provenance += ["software: " + ", ".join(f"{k} {v}" for k, v in versions.items())]
    if file is not None:
        provenance.append(f"regenerate with `lincoulomb report {one_line(file.path.as_posix())}`")
    provenance.append(f"verdict: **{'PASSED' if evaluation.passed else 'FAILED'}**")
    return Report(title=f"Design report: {evaluation.name}", provenance=provenance, sections=sections,
                  metrics=metrics)


def report_files(report):
    """The files of a report as {name: bytes}: report.md, report.html, metrics.json and the figures."""
    files = {figure.name: figure.png for figure in report.figures()}
    files["report.md"] = markdown(report).encode("utf-8")
    files["report.html"] = html_page(report).encode("utf-8")
    files["metrics.json"] = (dumps(report.metrics) + "\n").encode("utf-8")
    return files


def write_report(report, out, design_path=None):
    """Write a report into directory ``out`` as a whole (`lincoulomb.core.output.OutputDirectory`).

    ``out`` must be empty, absent or an earlier lincoulomb output; an
    interrupted run leaves the previous report untouched.
    """
    with OutputDirectory(out, "report", [] if design_path is None else [design_path]) as folder:
        return folder.publish(report_files(report))


@dataclass(frozen=True)
class BuiltReport:
    """The files of one design's report, made away from where they are written (``report -j``).

    Attributes
    ----------
    name : str
        The design's name.
    passed : bool
        Its verdict.
    files : dict
        {name: bytes} (`report_files`).
    figures : int
        How many of them are figures.
    warnings : tuple of str
        What the report says before it starts (an alternative that cannot be compared).
    seconds : float
        How long it took to make.
    """

    name: str
    passed: bool
    files: dict
    figures: int
    warnings: tuple = ()
    seconds: float = 0.0


def build_report(file):
    """The `BuiltReport` of a design file already read (`lincoulomb.core.designfile.DesignFile`): load,
    evaluate, make the report and its files, as ``lincoulomb report`` does for one design."""
    import time

    from ..design import evaluate
    from ..design.registry import detect

    start = time.perf_counter()
    design = detect(file.data).load(file.data, file.path)
    evaluation = evaluate(design, file)
    warnings = tuple(getattr(evaluation.analysis, "warnings", ()))
    report = make_report(evaluation)
    files = report_files(report)
    return BuiltReport(evaluation.name, evaluation.passed, files, len(report.figures()), warnings,
                       time.perf_counter() - start)
