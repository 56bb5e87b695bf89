"""Design reports: ``lincoulomb report`` turns a design's evaluation into report.md, report.html and metrics.json.

The report's data types (`Report`, `Section`, `Figure`, `Table`, `Equation`) are in
`lincoulomb.core.document`.
"""

from typing import TYPE_CHECKING

from ..core.lazy import lazy_exports

if TYPE_CHECKING:     # the names as type checkers see them; at run time each loads on first use
    from .build import make_report, report_files, software_versions, write_report

__all__ = ["make_report", "write_report", "report_files", "software_versions"]

lazy_exports(__name__, globals(), {
    "make_report": "build",
    "write_report": "build",
    "report_files": "build",
    "software_versions": "build",
})
