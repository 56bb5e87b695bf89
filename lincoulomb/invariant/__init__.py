"""Three-craft collinear invariant shapes in deep space (Hogan & Schaub 2010).

Design the constant charges that keep three craft in a spinning collinear shape
(circular or elliptic orbits about their centre of mass), choose the null-space
parameter gamma that minimizes the largest charge, and verify the design by
integrating Eq. (4) with CasADi/CVODES.

>>> from lincoulomb.invariant import InvariantShape, design_charges
>>> d = design_charges(InvariantShape((100, 75, 50), (50, 25), 4 * 3600))
>>> (d.charges * 1e6).round(3).tolist()                 # Table 2, uC
[13.794, -13.794, 2.249]

Modules: `shape` (the physics, pure functions citing the paper's equations),
`linf` (the gamma choice and its independent check), `params` (validated
parameter objects), `charges` (the charge design and the bound check), `simulate` (the CasADi verification and
the open-loop stability), `analysis` (the result of ``lincoulomb invariant``),
`plots` (figures) and `designfile` (the ``[shape]`` design files).

Holding the (open-loop unstable) shape with charge feedback: `plant` (the same
equations with the charge products as inputs, the shape coordinates, the design
orbit), `linearize` (linear models, time-invariant or periodic), `control`
(controllability, the reduced in-plane model, LQR, the exact sampled model and the
periodic designs), `allocate` (charges from products), `hold` (the sampled law, the
batched nonlinear proof, the capture search) and `closedloop` (the feedback analysis of
a design with ``[control]``).
"""

from typing import TYPE_CHECKING

from ..core.lazy import lazy_exports

if TYPE_CHECKING:     # the names as type checkers see them; at run time each loads on first use
    from .analysis import InvariantResult, analyze_invariant
    from .charges import ChargeBound, ChargeDesign, charge_bound, charge_design, design_charges
    from .closedloop import ControlResult, analyze_control
    from .designfile import invariant_from_dict
    from .hold import design_hold_law, perturbed_state, simulate_hold
    from .linf import bracketing_minimum, candidate_minimum, eq29_gammas, random_study
    from .params import (ControlSettings, HoldLimits, HoldSettings, InvariantDesign, InvariantShape,
        VerificationSettings)
    from .plant import ShapePlant
    from .simulate import (Verification, floquet_multipliers, integrate, relative_equilibrium_eigenvalues,
        trajectory, verify_design)

__all__ = [
    "InvariantShape",
    "InvariantDesign",
    "VerificationSettings",
    "ChargeDesign",
    "ChargeBound",
    "charge_design",
    "design_charges",
    "charge_bound",
    "candidate_minimum",
    "bracketing_minimum",
    "eq29_gammas",
    "random_study",
    "trajectory",
    "Verification",
    "integrate",
    "verify_design",
    "floquet_multipliers",
    "relative_equilibrium_eigenvalues",
    "InvariantResult",
    "analyze_invariant",
    "invariant_from_dict",
    "ShapePlant",
    "ControlSettings",
    "HoldSettings",
    "HoldLimits",
    "design_hold_law",
    "simulate_hold",
    "perturbed_state",
    "ControlResult",
    "analyze_control",
]

lazy_exports(__name__, globals(), {
    "InvariantShape": "params",
    "InvariantDesign": "params",
    "VerificationSettings": "params",
    "ChargeDesign": "charges",
    "ChargeBound": "charges",
    "charge_design": "charges",
    "design_charges": "charges",
    "charge_bound": "charges",
    "candidate_minimum": "linf",
    "bracketing_minimum": "linf",
    "eq29_gammas": "linf",
    "random_study": "linf",
    "trajectory": "simulate",
    "Verification": "simulate",
    "integrate": "simulate",
    "verify_design": "simulate",
    "floquet_multipliers": "simulate",
    "relative_equilibrium_eigenvalues": "simulate",
    "InvariantResult": "analysis",
    "analyze_invariant": "analysis",
    "invariant_from_dict": "designfile",
    "ShapePlant": "plant",
    "ControlSettings": "params",
    "HoldSettings": "params",
    "HoldLimits": "params",
    "design_hold_law": "hold",
    "simulate_hold": "hold",
    "perturbed_state": "hold",
    "ControlResult": "closedloop",
    "analyze_control": "closedloop",
})
