"""lincoulomb: control design for Coulomb (electrostatic) spacecraft formations.

The two-craft Coulomb tether of Natarajan & Schaub (2006):

>>> import lincoulomb as lc
>>> f = lc.TwoCraftFormation(150, 150, 25, 7.2915e-5)
>>> law = lc.PDLaw.from_n_alpha(12, 2.28)
>>> lc.routh_array(lc.pd_characteristic_polynomial(law.c1, law.c2)).verdict
'stable'
"""

from importlib.metadata import PackageNotFoundError, version as _version

from .check import check_design
from .design import InitialState, Requirements, SimulationSettings, TetherDesign
from .designfile import load_design, load_tether_design
from .errors import DesignFileError, LincoulombError, ParameterError, SimulationError
from .formation import TwoCraftFormation, equal_magnitude_charges, reference_charge_product
from .laws import PDLaw
from .linear import canonical_model, closed_loop, dimensional_model, nondimensionalize
from .response import linear_response
from .routh import routh_array
from .stability import stability_figures
from .symbolic import pd_characteristic_polynomial

try:
    __version__ = _version("lincoulomb")
except PackageNotFoundError:  # running from a source tree
    __version__ = "0.0.0+unknown"

__all__ = [
    "TwoCraftFormation", "reference_charge_product", "equal_magnitude_charges",
    "PDLaw", "InitialState", "SimulationSettings", "Requirements", "TetherDesign",
    "dimensional_model", "canonical_model", "nondimensionalize", "closed_loop",
    "pd_characteristic_polynomial", "routh_array", "stability_figures", "linear_response",
    "check_design", "load_design", "load_tether_design",
    "LincoulombError", "ParameterError", "DesignFileError", "SimulationError",
]
