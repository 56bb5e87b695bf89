"""Nonlinear two-craft model (Natarajan & Schaub 2006, Eq. 48), integrated with CasADi."""

from .equations import TetherModel, tether_model
from .equilibrium import NadirEquilibrium, exact_equilibrium, linearized_equilibrium, reference_equilibrium
from .kinematics import initial_state
from .simulate import Simulator, integrate, nonlinear_response

__all__ = ["TetherModel", "tether_model", "NadirEquilibrium", "exact_equilibrium", "linearized_equilibrium",
           "reference_equilibrium", "initial_state", "Simulator", "integrate", "nonlinear_response"]
