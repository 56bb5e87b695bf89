"""The design kinds of the three-craft invariant shapes: the shape alone, and the shape held by feedback."""

from ..core.kind import DesignKind
from .designfile import HELD_TEMPLATE, TEMPLATE, invariant_from_dict
from .params import InvariantDesign

__all__ = ["INVARIANT", "HELD"]


def _analyze(design, load):
    from .analysis import analyze_invariant

    return analyze_invariant(design)


def _sections(result, progress):
    from .report import sections

    return sections(result, progress)


#: A collinear invariant shape, its charges and its verification (Hogan & Schaub 2010).
INVARIANT = DesignKind(name="invariant", noun="three-craft invariant shape", detect=lambda data: "shape" in data,
                       load=invariant_from_dict, design_type=InvariantDesign, analyze=_analyze, sections=_sections,
                       steps=lambda design: 1, template=TEMPLATE, command="invariant",
                       accepts=lambda design: design.control is None)

#: An invariant shape held by the sampled discrete LQR on the charge products, with its nonlinear proof.
HELD = DesignKind(name="held", noun="held three-craft shape",
                  detect=lambda data: "shape" in data and "control" in data, load=invariant_from_dict,
                  design_type=InvariantDesign, analyze=_analyze, sections=_sections, steps=lambda design: 1,
                  template=HELD_TEMPLATE, command="invariant", accepts=lambda design: design.control is not None)
