"""The electrostatic tractor: a servicer tugs GEO debris into the graveyard orbit by Coulomb attraction.

Hogan & Schaub (2013) hover the servicer a few craft radii from the debris, charged opposite to it, and hold
the hover with thrusters; the attraction pulls the debris along its track. Modules, in the order of the
flow: `params` (the validated design), `designfile` (the ``[tractor]`` kind), `physics` (charges from the
two-sphere elastance, the Debye-shielded force, the servicer's thrust, the Gauss rate of the semi-major
axis, the days to reorbit, the propellant), `law` (Hogan & Schaub's spherical feedback as Basilisk's
``etSphericalControl`` computes it), `nonlinear` (both craft in inertial space), `linear` (the hover
linearised, its symbolic Routh–Hurwitz conditions, margins), `basilisk` (the law against Basilisk's
module), `analysis` (everything ``check`` and ``report`` say, computed once) and `plots`.

>>> from lincoulomb.tractor import TractorDesign, physics
>>> d = TractorDesign("t", 42164e3, 500, 1000, 1.5, 2.0, 15.0, 20e3, -20e3, debye_length=180.0)
>>> round(physics.reorbit_time(d) / 86400, 2)
166.3
"""

from typing import TYPE_CHECKING

from ..core.lazy import lazy_exports

if TYPE_CHECKING:     # the names as type checkers see them; at run time each loads on first use
    from . import physics
    from .analysis import TractorAnalysis, analyze_tractor
    from .law import hogan_schaub_function, thrust_command
    from .linear import hover_model
    from .nonlinear import simulate
    from .params import TractorDesign, TractorLimits, TractorSimulation

__all__ = ["TractorDesign", "TractorLimits", "TractorSimulation", "physics", "hogan_schaub_function",
           "thrust_command", "simulate", "hover_model", "TractorAnalysis", "analyze_tractor"]

lazy_exports(__name__, globals(), {
    "TractorDesign": "params",
    "TractorLimits": "params",
    "TractorSimulation": "params",
    "hogan_schaub_function": "law",
    "thrust_command": "law",
    "simulate": "nonlinear",
    "hover_model": "linear",
    "TractorAnalysis": "analysis",
    "analyze_tractor": "analysis",
})
