"""Nonlinear two-craft model (Natarajan & Schaub 2006, Eq. 48), integrated with CasADi."""

from ...core.lazy import lazy_exports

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
