r"""Kepler's equation :math:`M = E - e\sin E` for elliptic orbits, vectorized.

Solved with SciPy's vectorized Newton solver (Halley steps, Danby's starter, a
convergence flag per element and a residual check): the derivative
:math:`1 - e\cos E \ge 1 - e > 0` keeps the iteration well defined for every
elliptic orbit, and an unconverged element raises `SimulationError`. Shared by
the barycenter study and the elliptic invariant shapes.
"""

import warnings

import numpy as np
from scipy.optimize import newton

from .errors import SimulationError

__all__ = ["EPS", "wrap_angle", "solve_scalar_equations", "kepler_eccentric_anomaly"]

#: Machine epsilon of float64.
EPS = np.finfo(float).eps


def wrap_angle(angle):
    """Angle(s) wrapped to (-pi, pi]."""
    angle = np.asarray(angle, dtype=float)
    return np.pi - np.mod(np.pi - angle, 2.0 * np.pi)


def solve_scalar_equations(func, fprime, fprime2, x0, args, tol, what):
    """SciPy Newton/Halley on an array of independent scalar equations; raise if any fails."""
    x0 = np.asarray(x0, dtype=float)
    flat = x0.ravel()
    flat_args = tuple(np.broadcast_to(a, x0.shape).ravel() for a in args)
    if flat.size == 0:
        return x0.copy()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        try:
            root, converged = _scipy_newton(func, fprime, fprime2, flat, flat_args, tol)
        except RuntimeError as exc:  # SciPy raises when every element fails
            raise SimulationError(f"{what} did not converge: {exc}") from None
    if not np.all(converged) or not np.all(np.isfinite(root)):
        raise SimulationError(f"{what} did not converge for {np.count_nonzero(~converged)} of {flat.size} values")
    return root.reshape(x0.shape)


def _scipy_newton(func, fprime, fprime2, flat, flat_args, tol):
    """`scipy.optimize.newton` returning (roots, converged) for one or many equations."""
    if flat.size == 1:
        root, info = newton(func, flat[0], fprime, args=tuple(a[0] for a in flat_args), tol=tol,
                            maxiter=50, fprime2=fprime2, full_output=True, disp=False)
        return np.array([root]), np.array([info.converged])
    root, converged, _ = newton(func, flat, fprime, args=flat_args, tol=tol, maxiter=50, fprime2=fprime2,
                                full_output=True)
    return root, converged


def _kepler(E, M, e):
    return E - e * np.sin(E) - M


def _kepler_d1(E, M, e):
    return 1.0 - e * np.cos(E)


def _kepler_d2(E, M, e):
    return e * np.sin(E)


def kepler_eccentric_anomaly(M, e):
    r"""Eccentric anomaly E solving Kepler's equation :math:`M = E - e \sin E` (0 <= e < 1).

    Halley iterations (`scipy.optimize.newton` with ``fprime2``) from Danby's starter
    :math:`E_0 = M + 0.85\,e\,\mathrm{sign}(\sin M)`, with M reduced to (-pi, pi]; the
    revolution count of M is restored on return, so E - M is periodic.

    Examples
    --------
    Vallado (2013), Example 2-1: M = 235.4 deg, e = 0.4 gives E = 220.512074767522 deg.

    >>> round(float(np.degrees(kepler_eccentric_anomaly(np.radians(235.4), 0.4))) % 360, 9)
    220.512074768
    """
    M, e = np.broadcast_arrays(np.asarray(M, dtype=float), np.asarray(e, dtype=float))
    Mw = wrap_angle(M)
    E0 = Mw + 0.85 * e * np.sign(np.sin(Mw))
    # Newton's step is |residual| / (1 - e cos E): allow for that conditioning in the step tolerance
    tol = min(4.0 * np.pi * EPS / (1.0 - float(np.max(e, initial=0.0))), 1e-10)
    E = solve_scalar_equations(_kepler, _kepler_d1, _kepler_d2, E0, (Mw, e), tol, "Kepler's equation")
    residual = np.abs(_kepler(E, Mw, e))
    if np.any(residual > 64.0 * EPS * (1.0 + np.abs(Mw))):
        raise SimulationError("Kepler's equation: residual above round-off after convergence")
    return E + (M - Mw)
