"""Exceptions raised by lincoulomb.

Every error caused by user input names the offending field, so the CLI can
print a one-line message (``formation.masses_kg: must be positive``) and exit 2.
"""

__all__ = ["LincoulombError", "ParameterError", "DesignFileError", "SimulationError"]


class LincoulombError(Exception):
    """Base class of all lincoulomb errors."""


class ParameterError(LincoulombError, ValueError):
    """A parameter is invalid.

    Parameters
    ----------
    field : str
        Name of the offending parameter or design-file key (``"formation.masses_kg"``).
    message : str
        What is wrong with it.
    """

    def __init__(self, field, message):
        self.field = field
        self.message = message
        super().__init__(f"{field}: {message}")


class DesignFileError(ParameterError):
    """A design file cannot be read, or one of its keys is missing, unknown or invalid."""


class SimulationError(LincoulombError, RuntimeError):
    """A computation on valid input failed: a simulation (integrator failure, collision, non-finite state) or
    a numerical search (an optimum or root that the solver does not find)."""
