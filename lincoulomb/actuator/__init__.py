"""Charge actuators: spheres that hold voltages, not charges (issue 15).

Modules: `params` (the validated ``[actuator]`` section), `elastance` (capacitance and mutual
elastance of spheres, charges from voltages and back, the multi-sphere forces of Basilisk's
``msmForceTorque``), `lag` (the linear loop with the charging lag and its Routh-Hurwitz bound),
`closedloop` (the nonlinear loop commanding voltages, with the current limit), `analysis` (what ``check``
reports) and `plots` (figures); `basilisk` meets Basilisk.
"""

from ..core.lazy import lazy_exports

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
