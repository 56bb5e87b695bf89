"""Design reports: ``lincoulomb report`` turns a design file into report.md, report.html and metrics.json."""

from .build import make_report, software_versions, write_report
from .document import Equation, Figure, Report, Section, Table

__all__ = ["make_report", "write_report", "software_versions", "Report", "Section", "Figure", "Table", "Equation"]
