"""The design kind of the three-craft Coulomb tether."""

from ..core.kind import DesignKind
from .designfile import TEMPLATE, trio_from_dict
from .params import TrioDesign

__all__ = ["KIND"]


def _analyze(design, load):
    from .analysis import analyze_trio

    return analyze_trio(design)


def _sections(result, progress):
    from .report import sections

    return sections(result, progress)


#: A design file with a ``[trio]`` table.
KIND = DesignKind(name="trio", noun="three-craft Coulomb tether", detect=lambda data: "trio" in data, load=trio_from_dict,
                  design_type=TrioDesign, analyze=_analyze, sections=_sections, steps=lambda design: 1,
                  template=TEMPLATE, command="trio")
