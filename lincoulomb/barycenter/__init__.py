"""Orbit-element barycenter of Coulomb formations (Schaub & Kim, AIAA 2004-5213).

* `elements`: classical elements <-> inertial states (Eqs. 40-43), Kepler's equation,
  cancellation-free state offsets.
* `deviation`: Cartesian barycenter (Eqs. 2-3), orbit-element barycenter (Eq. 30), their
  deviation exactly (Eq. 45) and to second order (Eqs. 46-48, Appendix Eqs. 52-63).
* `table2_study`: Table 2 and Figs. 1-2.
* `momentum`: CasADi integration of an N-craft charged formation; angular momentum and the
  OEB sum of the CB's osculating elements.

>>> import numpy as np
>>> from lincoulomb.barycenter import table2
>>> chief = [6739.6e3, 9e-4, *np.radians([51.7, 14.6, -33.0, -19.0])]
>>> round(table2(chief).row("argp").dR, 5)
0.07413
"""

from typing import TYPE_CHECKING

from ..core.lazy import lazy_exports

if TYPE_CHECKING:     # the names as type checkers see them; at run time each loads on first use
    from .designfile import BarycenterDesign, barycenter_from_dict
    from .deviation import (approximate_deviation, barycenter_deviation, cartesian_barycenter, deviation_constants,
        element_barycenter_residual, orbit_element_barycenter, second_order_deviation, state_hessian)
    from .elements import (ELEMENT_NAMES, element_differences, elements_to_state, kepler_eccentric_anomaly,
        mean_anomaly, rotation_matrix, state_offset, state_to_elements, true_anomaly)
    from .momentum import ChargedFormation, ScalingResult, formation_summary, oeb_scaling, simulate_formation
    from .table2_study import DeviationStudy, PAPER_TABLE2, Table2Result, difference_for_separation, table2

__all__ = [
    "ELEMENT_NAMES",
    "kepler_eccentric_anomaly",
    "true_anomaly",
    "mean_anomaly",
    "rotation_matrix",
    "elements_to_state",
    "state_to_elements",
    "state_offset",
    "element_differences",
    "cartesian_barycenter",
    "orbit_element_barycenter",
    "element_barycenter_residual",
    "barycenter_deviation",
    "state_hessian",
    "second_order_deviation",
    "deviation_constants",
    "approximate_deviation",
    "PAPER_TABLE2",
    "DeviationStudy",
    "Table2Result",
    "difference_for_separation",
    "table2",
    "ChargedFormation",
    "formation_summary",
    "ScalingResult",
    "simulate_formation",
    "oeb_scaling",
    "BarycenterDesign",
    "barycenter_from_dict",
]

lazy_exports(__name__, globals(), {
    "ELEMENT_NAMES": "elements",
    "kepler_eccentric_anomaly": "elements",
    "true_anomaly": "elements",
    "mean_anomaly": "elements",
    "rotation_matrix": "elements",
    "elements_to_state": "elements",
    "state_to_elements": "elements",
    "state_offset": "elements",
    "element_differences": "elements",
    "cartesian_barycenter": "deviation",
    "orbit_element_barycenter": "deviation",
    "element_barycenter_residual": "deviation",
    "barycenter_deviation": "deviation",
    "state_hessian": "deviation",
    "second_order_deviation": "deviation",
    "deviation_constants": "deviation",
    "approximate_deviation": "deviation",
    "PAPER_TABLE2": "table2_study",
    "DeviationStudy": "table2_study",
    "Table2Result": "table2_study",
    "difference_for_separation": "table2_study",
    "table2": "table2_study",
    "ChargedFormation": "momentum",
    "formation_summary": "momentum",
    "ScalingResult": "momentum",
    "simulate_formation": "momentum",
    "oeb_scaling": "momentum",
    "BarycenterDesign": "designfile",
    "barycenter_from_dict": "designfile",
})
