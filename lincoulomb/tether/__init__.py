"""The two-craft Coulomb tether of Natarajan & Schaub (2006), from parameters to validated designs.

Modules, in the order of the flow: `formation` (the physics parameters and
Eqs. 7, 21-22), `params` (the validated design: initial state, simulation
settings, requirements), `designfile` (the TOML kind), `linear` (python-control
models, Eqs. 17, 41-43), `laws` (PD of Eq. 18, LQR), `stability` (poles,
damping, margins), `response` (linear histories), `nonlinear` (Eq. 48 with
CasADi), `validation` (linear against nonlinear, Fig. 5), `rootlocus` (Fig. 4
and the optimal gains), `saturation` (charge bounds), `compare` (candidate
laws), `check` (the requirement verdicts), `analysis` (everything a report
shows, computed once) and `plots` (figures).
"""

from typing import TYPE_CHECKING

from ..core.lazy import lazy_exports

if TYPE_CHECKING:     # the names as type checkers see them; at run time each loads on first use
    from .check import check_design
    from .formation import TwoCraftFormation, equal_magnitude_charges, reference_charge_product
    from .laws.lqr import LQRLaw
    from .laws.pd import PDLaw
    from .linear import canonical_model, closed_loop, dimensional_model, nondimensionalize
    from .nonlinear.simulate import nonlinear_response
    from .params import InitialState, Requirements, SimulationSettings, TetherDesign
    from .response import linear_response
    from .stability import stability_figures
    from .validation import validate

__all__ = [
    "TwoCraftFormation", "reference_charge_product", "equal_magnitude_charges",
    "InitialState", "SimulationSettings", "Requirements", "TetherDesign",
    "PDLaw", "LQRLaw",
    "dimensional_model", "canonical_model", "nondimensionalize", "closed_loop",
    "linear_response", "stability_figures", "check_design", "nonlinear_response", "validate",
]

lazy_exports(__name__, globals(), {
    "TwoCraftFormation": "formation",
    "reference_charge_product": "formation",
    "equal_magnitude_charges": "formation",
    "InitialState": "params",
    "SimulationSettings": "params",
    "Requirements": "params",
    "TetherDesign": "params",
    "PDLaw": "laws",
    "LQRLaw": "laws",
    "dimensional_model": "linear",
    "canonical_model": "linear",
    "nondimensionalize": "linear",
    "closed_loop": "linear",
    "linear_response": "response",
    "stability_figures": "stability",
    "check_design": "check",
    "nonlinear_response": "nonlinear",
    "validate": "validation",
})
