"""The design kind of the orbit-element barycenter."""

from ..core.kind import DesignKind
from .designfile import TEMPLATE, barycenter_from_dict
from .params import BarycenterDesign
from .report import sections

__all__ = ["KIND"]


def _analyze(design, load):
    from .analysis import analyze_barycenter

    return analyze_barycenter(design)


def _sections(result, progress):
    return sections(result, progress)


#: A design file with a ``[chief]`` table.
KIND = DesignKind(name="barycenter", noun="orbit-element barycenter", detect=lambda data: "chief" in data, load=barycenter_from_dict,
                  design_type=BarycenterDesign, analyze=_analyze, sections=_sections, steps=lambda design: 1,
                  template=TEMPLATE, command="barycenter")
