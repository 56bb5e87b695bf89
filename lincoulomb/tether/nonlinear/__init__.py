"""Nonlinear two-craft model (Natarajan & Schaub 2006, Eq. 48), integrated with CasADi."""

from typing import TYPE_CHECKING

from ...core.lazy import lazy_exports

if TYPE_CHECKING:     # the names as type checkers see them; at run time each loads on first use
    from .equations import TetherModel, tether_model
    from .equilibrium import NadirEquilibrium, exact_equilibrium, linearized_equilibrium, reference_equilibrium
    from .kinematics import initial_state
    from .simulate import Simulator, integrate, nonlinear_response, nonlinear_responses

__all__ = [
    "TetherModel",
    "tether_model",
    "NadirEquilibrium",
    "exact_equilibrium",
    "linearized_equilibrium",
    "reference_equilibrium",
    "initial_state",
    "Simulator",
    "integrate",
    "nonlinear_response",
    "nonlinear_responses",
]

lazy_exports(__name__, globals(), {
    "TetherModel": "equations",
    "tether_model": "equations",
    "NadirEquilibrium": "equilibrium",
    "exact_equilibrium": "equilibrium",
    "linearized_equilibrium": "equilibrium",
    "reference_equilibrium": "equilibrium",
    "initial_state": "kinematics",
    "Simulator": "simulate",
    "integrate": "simulate",
    "nonlinear_response": "simulate",
    "nonlinear_responses": "simulate",
})
