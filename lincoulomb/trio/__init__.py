"""The three-craft Coulomb tether at GEO: three craft on the orbit radial, at rest in the Hill frame.

Natarajan & Schaub's two-craft tether with a craft added, held by charge feedback.
Modules, in the order of the flow: `params` (the validated design), `designfile`
(the ``[trio]`` kind), `charges` (the one-parameter family of equilibrium
charge products and its member of least largest charge, the spinning invariant
shape at n = sqrt(3) Omega), `linear` (the Hill-frame model, its modes and their
Routh-Hurwitz stability), `control` (the Bryson LQR, flown sampled), `nonlinear`
(point-mass gravity, the sampled law with the allocation, the capture search),
`analysis` (everything ``lincoulomb trio`` reports, computed once) and `plots`.

>>> from lincoulomb.trio import TrioTether, equilibrium
>>> (equilibrium(TrioTether((150, 150, 150), (25, 25))).charges * 1e6).round(4).tolist()
[2.3546, -2.3546, 2.3546]
"""

from typing import TYPE_CHECKING

from ..core.lazy import lazy_exports

if TYPE_CHECKING:     # the names as type checkers see them; at run time each loads on first use
    from .analysis import TrioResult, analyze_trio
    from .charges import Equilibrium, equilibrium
    from .control import lqr_law
    from .linear import hill_model, mode_table, stability
    from .nonlinear import initial_state, nonlinear_model, simulate
    from .params import TrioControl, TrioDesign, TrioHold, TrioLimits, TrioTether

__all__ = ["TrioTether", "TrioControl", "TrioHold", "TrioLimits", "TrioDesign", "Equilibrium", "equilibrium",
           "hill_model", "stability", "mode_table", "lqr_law", "nonlinear_model", "initial_state", "simulate",
           "TrioResult", "analyze_trio"]

lazy_exports(__name__, globals(), {
    "TrioTether": "params",
    "TrioControl": "params",
    "TrioHold": "params",
    "TrioLimits": "params",
    "TrioDesign": "params",
    "Equilibrium": "charges",
    "equilibrium": "charges",
    "hill_model": "linear",
    "stability": "linear",
    "mode_table": "linear",
    "lqr_law": "control",
    "nonlinear_model": "nonlinear",
    "initial_state": "nonlinear",
    "simulate": "nonlinear",
    "TrioResult": "analysis",
    "analyze_trio": "analysis",
})
