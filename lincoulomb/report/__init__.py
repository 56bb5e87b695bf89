"""Design reports: ``lincoulomb report`` turns a design file into report.md, report.html and metrics.json."""

from ..core.lazy import lazy_exports

__all__ = [
    "make_report",
    "write_report",
    "software_versions",
    "Report",
    "Section",
    "Figure",
    "Table",
    "Equation",
]

lazy_exports(__name__, globals(), {
    "make_report": "build",
    "write_report": "build",
    "software_versions": "build",
    "Report": "document",
    "Section": "document",
    "Figure": "document",
    "Table": "document",
    "Equation": "document",
})
