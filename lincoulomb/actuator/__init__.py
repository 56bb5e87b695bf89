"""Charge actuators: spheres that hold voltages, not charges.

Modules: `params` (the validated ``[actuator]`` section), `elastance` (capacitance and mutual
elastance of spheres, charges from voltages and back, the multi-sphere forces of Basilisk's
``msmForceTorque``), `lag` (the linear loop with the charging lag and its Routh-Hurwitz bound),
`closedloop` (the nonlinear loop commanding voltages, with the current limit), `analysis` (what ``check``
reports) and `plots` (figures); `basilisk` meets Basilisk.
"""

from typing import TYPE_CHECKING

from ..core.lazy import lazy_exports

if TYPE_CHECKING:     # the names as type checkers see them; at run time each loads on first use
    from .analysis import actuator_check
    from .closedloop import actuator_response, capture_dL, current_limit_study, reference_voltages
    from .elastance import (K_C, charges_from_voltages, craft_charges_from_voltages, craft_elastance,
        elastance_matrix, msm_forces, two_sphere_charges, two_sphere_voltages, voltages_from_charges)
    from .lag import lag_routh_array, max_lag_nd, pd_max_lag_nd
    from .params import ActuatorParams

__all__ = ["ActuatorParams", "K_C", "elastance_matrix", "charges_from_voltages", "voltages_from_charges",
           "craft_charges_from_voltages", "craft_elastance", "msm_forces", "two_sphere_voltages",
           "two_sphere_charges", "pd_max_lag_nd", "max_lag_nd", "lag_routh_array", "actuator_response",
           "capture_dL", "current_limit_study", "reference_voltages", "actuator_check"]

lazy_exports(__name__, globals(), {
    "ActuatorParams": "params",
    "K_C": "elastance",
    "elastance_matrix": "elastance",
    "charges_from_voltages": "elastance",
    "voltages_from_charges": "elastance",
    "craft_charges_from_voltages": "elastance",
    "craft_elastance": "elastance",
    "msm_forces": "elastance",
    "two_sphere_voltages": "elastance",
    "two_sphere_charges": "elastance",
    "pd_max_lag_nd": "lag",
    "max_lag_nd": "lag",
    "lag_routh_array": "lag",
    "actuator_response": "closedloop",
    "capture_dL": "closedloop",
    "current_limit_study": "closedloop",
    "reference_voltages": "closedloop",
    "actuator_check": "analysis",
})
