"""Build a design report: analyses -> `Report` -> Markdown, HTML and metrics.json, written atomically."""

import hashlib
import platform
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

from ..core.designfile import read_design_file
from ..designs import design_kind, load_design
from ..core.output import atomic_directory, dumps, write_bytes_atomic
from .barycenter import STEPS as BARYCENTER_STEPS, barycenter_sections
from .document import Report
from .invariant import STEPS as INVARIANT_STEPS, invariant_sections
from .progress import Progress
from .render import html_page, markdown
from .tether import STEPS as TETHER_STEPS, tether_sections

__all__ = ["PACKAGES", "software_versions", "make_report", "write_report", "default_directory"]

PACKAGES = ("lincoulomb", "numpy", "scipy", "control", "casadi", "osqp", "sympy", "matplotlib")

_BUILDERS = {"tether": (TETHER_STEPS, tether_sections), "invariant": (INVARIANT_STEPS, invariant_sections),
             "barycenter": (BARYCENTER_STEPS, barycenter_sections)}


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


def make_report(path, progress=None):
    """Run the analyses of a design file and return its `Report`."""
    path = Path(path)
    data = read_design_file(path)
    kind = design_kind(data)
    design = load_design(path, kind)
    steps, builder = _BUILDERS[kind]
    progress = progress or Progress(steps + 1, enabled=False)
    sections, metrics = builder(design, progress)
    digest = hashlib.sha256(path.read_bytes()).hexdigest()
    versions = software_versions()
    metrics = {"design": design.name, "design_file": path.name, "design_sha256": digest, "software": versions,
               **metrics}
    provenance = [f"design file `{path.name}`, SHA-256 `{digest}`",
                  "software: " + ", ".join(f"{k} {v}" for k, v in versions.items()),
                  f"regenerate with `lincoulomb report {path.as_posix()}`",
                  f"verdict: **{'PASSED' if metrics['passed'] else 'FAILED'}**"]
    return Report(title=f"Design report: {design.name}", provenance=provenance, sections=sections, metrics=metrics)


def write_report(report, out):
    """Write report.md, the figures, report.html and metrics.json into ``out``, as a whole or not at all.

    The directory is built beside ``out`` and moved into place at the end: an
    interrupted run leaves the previous report untouched.
    """
    out = Path(out)
    page = html_page(report)
    text = markdown(report)
    with atomic_directory(out) as tmp:
        for figure in report.figures():
            write_bytes_atomic(tmp / figure.name, figure.png)
        write_bytes_atomic(tmp / "report.md", text.encode("utf-8"))
        write_bytes_atomic(tmp / "report.html", page.encode("utf-8"))
        write_bytes_atomic(tmp / "metrics.json", (dumps(report.metrics) + "\n").encode("utf-8"))
    return out
