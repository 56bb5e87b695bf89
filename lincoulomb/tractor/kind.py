"""The design kind of the electrostatic tractor."""

from ..core.kind import DesignKind
from .designfile import TEMPLATE, tractor_from_dict
from .params import TractorDesign

__all__ = ["KIND"]


def _analyze(design, load):
    from .analysis import analyze_tractor

    return analyze_tractor(design)


def _sections(result, progress):
    from .report import sections

    return sections(result, progress)


#: A design file with a ``[tractor]`` table.
KIND = DesignKind(name="tractor", noun="electrostatic tractor", detect=lambda data: "tractor" in data,
                  load=tractor_from_dict, design_type=TractorDesign, analyze=_analyze, sections=_sections,
                  steps=lambda design: 1, template=TEMPLATE, command="check")
