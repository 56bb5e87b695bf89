"""lincoulomb: control design for Coulomb (electrostatic) spacecraft formations.

The two-craft Coulomb tether of Natarajan & Schaub (2006):

>>> import lincoulomb as lc
>>> f = lc.TwoCraftFormation(150, 150, 25, 7.2915e-5)
>>> law = lc.PDLaw.from_n_alpha(12, 2.28)
>>> lc.routh_array(lc.pd_characteristic_polynomial(law.c1, law.c2)).verdict
'stable'

Importing the package loads nothing heavy: each name below loads its module
(and python-control, CasADi, SymPy or OSQP) on first use. The capabilities are
the subpackages `tether`, `actuator`, `robust`, `invariant`, `trio` and `barycenter`;
`core` holds what they share, `lti` the generic linear-control tools, `design` the
design layer (the registry of design kinds and the one evaluation of a design), and
`report` and `cli` the shells.
"""

from typing import TYPE_CHECKING

from .core.lazy import lazy_exports

if TYPE_CHECKING:     # the names as type checkers see them; at run time each loads on first use
    from .core.errors import DesignFileError, LincoulombError, ParameterError, SimulationError
    from .core.version import __version__
    from .design.evaluation import Evaluation, evaluate
    from .design.registry import KINDS, load_design, load_tether_design, read_design
    from .lti.routh import routh_array
    from .tether.check import check_design
    from .tether.formation import TwoCraftFormation, equal_magnitude_charges, reference_charge_product
    from .tether.laws.pd import PDLaw
    from .tether.linear import canonical_model, closed_loop, dimensional_model, nondimensionalize
    from .tether.params import InitialState, Requirements, SimulationSettings, TetherDesign
    from .tether.polynomial import pd_characteristic_polynomial
    from .tether.response import linear_response
    from .tether.stability import stability_figures

__all__ = [
    "__version__",
    "TwoCraftFormation", "reference_charge_product", "equal_magnitude_charges",
    "PDLaw", "InitialState", "SimulationSettings", "Requirements", "TetherDesign",
    "dimensional_model", "canonical_model", "nondimensionalize", "closed_loop",
    "pd_characteristic_polynomial", "routh_array", "stability_figures", "linear_response",
    "check_design", "load_design", "load_tether_design", "read_design", "evaluate", "Evaluation", "KINDS",
    "LincoulombError", "ParameterError", "DesignFileError", "SimulationError",
]

lazy_exports(__name__, globals(), {
    "__version__": "core.version",
    "TwoCraftFormation": "tether.formation",
    "reference_charge_product": "tether.formation",
    "equal_magnitude_charges": "tether.formation",
    "PDLaw": "tether.laws.pd",
    "InitialState": "tether.params",
    "SimulationSettings": "tether.params",
    "Requirements": "tether.params",
    "TetherDesign": "tether.params",
    "dimensional_model": "tether.linear",
    "canonical_model": "tether.linear",
    "nondimensionalize": "tether.linear",
    "closed_loop": "tether.linear",
    "pd_characteristic_polynomial": "tether.polynomial",
    "routh_array": "lti.routh",
    "stability_figures": "tether.stability",
    "linear_response": "tether.response",
    "check_design": "tether.check",
    "load_design": "design.registry",
    "read_design": "design.registry",
    "load_tether_design": "design.registry",
    "KINDS": "design.registry",
    "evaluate": "design.evaluation",
    "Evaluation": "design.evaluation",
    "LincoulombError": "core.errors",
    "ParameterError": "core.errors",
    "DesignFileError": "core.errors",
    "SimulationError": "core.errors",
})
