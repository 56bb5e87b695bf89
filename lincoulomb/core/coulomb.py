r"""The Coulomb force between point charges, with optional Debye shielding.

Debye-Hückel potential of a point charge in a plasma (Hogan & Schaub 2010, Eq. 2):

.. math:: \phi(r) = k_c \frac{q}{r} e^{-r/\lambda_d}

Its field, :math:`E = -\nabla\phi`, gives the force between charges q_i, q_j at distance r

.. math:: F = k_c \frac{q_i q_j}{r^2} \left(1 + \frac{r}{\lambda_d}\right) e^{-r/\lambda_d}

Corrections to the printed equations: Hogan & Schaub's Eq. (4) prints the exponential
as :math:`e^{+r/\lambda_d}`, a sign misprint (the shielding weakens the force); Natarajan
& Schaub (2006), Eq. (2), keep only :math:`e^{-r/\lambda_d}` and drop the
:math:`(1 + r/\lambda_d)` term that the gradient of the potential produces. lincoulomb
uses the derived form throughout; the two differ at first order in r/lambda_d.
"""

import numpy as np

__all__ = ["debye_factor", "shielding"]


def shielding(ratio):
    r"""Shielding factor :math:`(1 + \rho) e^{-\rho}` of the Coulomb force at :math:`\rho = r/\lambda_d`.

    Works on floats, NumPy arrays and CasADi expressions (a symbolic ratio when the Debye length
    is a parameter).
    """
    if type(ratio).__module__.startswith("casadi"):
        import casadi as ca

        return (1 + ratio) * ca.exp(-ratio)
    return (1 + ratio) * np.exp(-ratio)


def debye_factor(distance, debye_length=None):
    r"""Shielding factor :math:`(1 + r/\lambda_d) e^{-r/\lambda_d}` of the Coulomb force (1 without shielding).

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
    return shielding(distance / debye_length)
