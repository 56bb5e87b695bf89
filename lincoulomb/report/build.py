"""Build a design report: analyses -> `Report` -> Markdown, HTML and metrics.json, written atomically."""

import hashlib
import platform
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import importlib

from ..core.output import OutputDirectory, dumps
from ..designs import load_design
from .document import Report
from ..core.progress import Progress
from .render import html_page, markdown

__all__ = ["PACKAGES", "software_versions", "steps", "make_report", "report_files", "write_report",
           "default_directory"]

PACKAGES = ("lincoulomb", "numpy", "scipy", "control", "casadi", "osqp", "sympy", "matplotlib")

#: The report module of each design kind (imported when a report of that kind is made).
_MODULES = {"tether": "tether", "invariant": "invariant", "barycenter": "barycenter", "trio": "trio"}


def _builder(design):
    return importlib.import_module(f".{_MODULES[_kind(design)]}", __package__)


def steps(design):
    """Number of progress steps of the report of ``design`` (one per analysis, plus writing)."""
    return _builder(design).STEPS + 1


def _kind(design):
    return {"TetherDesign": "tether", "InvariantDesign": "invariant", "BarycenterDesign": "barycenter",
            "TrioDesign": "trio"}[type(design).__name__]


def software_versions():
    """Versions of Python and of the packages every number depends on."""
    out = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            out[name] = version(name)
        except PackageNotFoundError:
            out[name] = None
    return out


def default_directory(design_name):
    """``reports/<design name>`` in the current directory."""
    return Path("reports") / design_name


def make_report(path, progress=None, design=None):
    """Run the analyses of a design file and return its `Report` (``design``: the file, already loaded)."""
    path = Path(path)
    design = load_design(path) if design is None else design
    builder = _builder(design)
    progress = progress or Progress(builder.STEPS + 1, enabled=False)
    sections, metrics = builder.sections(design, progress)
    digest = hashlib.sha256(path.read_bytes()).hexdigest()
    versions = software_versions()
    metrics = {"design": design.name, "design_file": path.name, "design_sha256": digest, "software": versions,
               **metrics}
    provenance = [f"design file `{path.name}`, SHA-256 `{digest}`",
                  "software: " + ", ".join(f"{k} {v}" for k, v in versions.items()),
                  f"regenerate with `lincoulomb report {path.as_posix()}`",
                  f"verdict: **{'PASSED' if metrics['passed'] else 'FAILED'}**"]
    return Report(title=f"Design report: {design.name}", provenance=provenance, sections=sections, metrics=metrics)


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
