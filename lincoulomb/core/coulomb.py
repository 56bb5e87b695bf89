r"""The Coulomb force between point charges, with optional Debye shielding.

Debye-Hückel potential of a point charge in a plasma (Hogan & Schaub 2010, Eq. 2):

.. math:: \phi(r) = k_c \frac{q}{r} e^{-r/\lambda_d}

Its field, :math:`E = -\nabla\phi`, gives the force between charges q_i, q_j at distance r

.. math:: F = k_c \frac{q_i q_j}{r^2} \left(1 + \frac{r}{\lambda_d}\right) e^{-r/\lambda_d}

Corrections to the printed equations: Hogan & Schaub's Eq. (4) prints the exponential
as :math:`e^{+r/\lambda_d}`, a sign misprint (the shielding weakens the force); Natarajan
& Schaub (2006), Eq. (2), keep only :math:`e^{-r/\lambda_d}` and drop the
:math:`(1 + r/\lambda_d)` term that the gradient of the potential produces. The two differ at
first order in r/lambda_d. lincoulomb uses the derived form by default (``"potential-gradient"``)
and offers the paper's (``"paper"``, `DEBYE_MODELS`): a two-craft design chooses with
``[formation] debye_model``.

With :math:`\rho = r/\lambda_d` the two factors and their logarithmic slopes
:math:`\sigma(\rho) = -\rho f'(\rho)/f(\rho)` (what a shielded force adds to the stiffness of a
separation) are

.. math:: f(\rho) = (1 + \rho) e^{-\rho},\ \sigma = \frac{\rho^2}{1 + \rho} \quad\text{(potential-gradient)};
          \qquad f(\rho) = e^{-\rho},\ \sigma = \rho \quad\text{(paper)}
"""

import numpy as np

from .errors import ParameterError

__all__ = ["DEBYE_MODELS", "DEFAULT_DEBYE_MODEL", "check_debye_model", "debye_factor", "shielding",
           "shielding_slope"]

#: The Debye shielding models: the force of a shielded charge (the gradient of the Debye-Hückel potential)
#: and Natarajan & Schaub's Eq. (2), the exponential alone.
DEBYE_MODELS = ("potential-gradient", "paper")
DEFAULT_DEBYE_MODEL = "potential-gradient"


def check_debye_model(model, field="debye_model"):
    """``model`` if it is one of `DEBYE_MODELS`, else a `ParameterError` naming ``field``."""
    if model not in DEBYE_MODELS:
        raise ParameterError(field, f"must be one of {', '.join(repr(m) for m in DEBYE_MODELS)}, got {model!r}")
    return model


def _exp(ratio):
    if type(ratio).__module__.startswith("casadi"):
        import casadi as ca

        return ca.exp(-ratio)
    return np.exp(-ratio)


def shielding(ratio, model=DEFAULT_DEBYE_MODEL):
    r"""Shielding factor of the Coulomb force at :math:`\rho = r/\lambda_d`: :math:`(1 + \rho) e^{-\rho}`
    (``"potential-gradient"``) or :math:`e^{-\rho}` (``"paper"``, Natarajan & Schaub's Eq. 2).

    Works on floats, NumPy arrays and CasADi expressions (a symbolic ratio when the Debye length
    is a parameter).

    >>> round(float(shielding(0.25)), 6), round(float(shielding(0.25, "paper")), 6)
    (0.973501, 0.778801)
    """
    if model == "paper":
        return _exp(ratio)
    if model != "potential-gradient":
        check_debye_model(model)
    return (1 + ratio) * _exp(ratio)


def shielding_slope(ratio, model=DEFAULT_DEBYE_MODEL):
    r"""Logarithmic slope :math:`\sigma(\rho) = -\rho f'(\rho)/f(\rho)` of the shielding factor:
    :math:`\rho^2/(1 + \rho)` (``"potential-gradient"``) or :math:`\rho` (``"paper"``).

    >>> shielding_slope(1.0), shielding_slope(1.0, "paper")
    (0.5, 1.0)
    """
    if model == "paper":
        return ratio
    if model != "potential-gradient":
        check_debye_model(model)
    return ratio**2 / (1 + ratio)


def debye_factor(distance, debye_length=None, model=DEFAULT_DEBYE_MODEL):
    r"""Shielding factor `shielding` of the Coulomb force at ``distance`` (1 without shielding).

    Works on floats, NumPy arrays (an array of ones without shielding) and
    CasADi expressions.

    >>> round(float(debye_factor(25.0, 100.0)), 6)
    0.973501
    >>> debye_factor(25.0)
    1.0
    """
    symbolic = type(distance).__module__.startswith("casadi")
    if debye_length is None:
        if symbolic or np.ndim(distance) == 0:
            return 1.0
        return np.ones_like(np.asarray(distance, dtype=float))
    return shielding(distance / debye_length, model)
