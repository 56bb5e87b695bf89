r"""What a charging lag does to the tether's stability: the lag-augmented loop and its Routh-Hurwitz bound.

The realised charge of each craft follows the commanded one with a first-order lag of time constant
:math:`\tau_c`; linearized about the reference, the realised charge product does the same.  In the
canonical units of Natarajan & Schaub (2006), Eq. (42) (time :math:`\tau = \Omega t`), with
:math:`\tilde\tau = \Omega \tau_c` and the law :math:`u_c = -K z` (z = ψ, ψ', x, x'):

.. math:: \tilde\tau\, u' = u_c - u, \qquad z' = A z + B u

The augmented loop's characteristic polynomial :math:`\det(\lambda E - A_a)`, E = diag(1, 1, 1, 1, τ̃),
is derived in CasADi (`lag_characteristic_polynomial`).  It is

.. math:: P(\lambda) = \tilde\tau\,\lambda\,D(\lambda) + D_{cl}(\lambda), \qquad D = \lambda^4 - 2\lambda^2 - 27

with :math:`D_{cl}` the charge-only closed loop (Eq. 44 for the PD law).  For the PD law:

.. math:: P = \tilde\tau\lambda^5 + \lambda^4 + (\tilde C_2 - 2\tilde\tau)\lambda^3 + (\tilde C_1 - 2)\lambda^2
          + 3(\tilde C_2 - 9\tilde\tau)\lambda + 3(\tilde C_1 - 9)

whose Routh array in (C̃1, C̃2, τ̃) reduces to :math:`\tilde C_1 > 9,\ \tilde\tau > 0,\ \tilde C_2 > \tilde C_1\tilde\tau`
(first column τ̃, 1, C̃2 − C̃1 τ̃, C̃1 − 5, 12 (C̃2 − C̃1 τ̃)/(C̃1 − 5), 3 (C̃1 − 9); at τ̃ → 0 the last
four are the charge-only column of Eq. 44).  So the largest tolerable lag has the closed form

.. math:: \tilde\tau^* = \tilde C_2 / \tilde C_1, \qquad \tau_c^* = \frac{\tilde C_2}{\tilde C_1\,\Omega}

At τ̃ = τ̃* the polynomial factors as :math:`(\tilde\tau\lambda + 1)(\lambda^4 + (\tilde C_1 - 2)\lambda^2 +
3(\tilde C_1 - 9))`: the lag cancels the law's damping exactly (at low frequency the lagged law is the
PD law with C̃2 − C̃1 τ̃), and both coupled pairs reach the imaginary axis together.  For other laws
(LQR) `max_lag_nd` finds τ̃* numerically: the first loss of the CasADi Routh conditions on a log grid,
refined by bisection, and checked against the eigenvalues of the augmented matrix.
"""

from functools import lru_cache

import numpy as np

__all__ = ["lag_symbol", "augmented_matrix", "lag_characteristic_polynomial", "lag_routh_array",
           "law_lag_routh_array", "pd_max_lag_nd", "max_lag_nd", "max_real_pole", "LAG_SEARCH_RANGE", "lag_sweep"]

#: The τ̃ range `max_lag_nd` searches: a law still stable at τ̃ = 1e3 (a lag of 160 orbits) "tolerates any".
LAG_SEARCH_RANGE = (1e-8, 1e3)

_TAU = None


def lag_symbol():
    """The CasADi symbol ``tau`` of τ̃ = Ω τ_c (always the same one)."""
    global _TAU
    if _TAU is None:
        import casadi as ca

        _TAU = ca.SX.sym("tau")
    return _TAU


def _plant():
    from ..tether.linear import IN_PLANE, canonical_matrices

    a, b = canonical_matrices()
    return a[IN_PLANE, IN_PLANE], b[IN_PLANE, :]


def augmented_matrix(gain, tau):
    """The 5x5 canonical loop matrix with the lag state u (NumPy): [[A, B], [-K/τ̃, -1/τ̃]] for τ̃ > 0."""
    a, b = _plant()
    k = np.asarray(gain, dtype=float).reshape(1, 4)
    out = np.zeros((5, 5))
    out[:4, :4], out[:4, 4:] = a, b
    out[4, :4] = -k[0] / tau
    out[4, 4] = -1.0 / tau
    return out


def max_real_pole(gain, tau):
    """Largest real part of the lag-augmented loop's eigenvalues (NumPy ``eigvals``); the charge-only loop at τ̃ = 0."""
    if tau == 0:
        a, b = _plant()
        return float(np.max(np.linalg.eigvals(a - b @ np.asarray(gain, dtype=float).reshape(1, 4)).real))
    return float(np.max(np.linalg.eigvals(augmented_matrix(gain, tau)).real))


def lag_characteristic_polynomial(gain=None, tau=None):
    r"""det(λE − A_a) of the lag-augmented loop, highest power first (CasADi SX), derived in CasADi.

    ``gain`` is the law's K over (ψ, ψ', x, x') (numbers or SX); None: the PD law in the symbols C1, C2
    (u = −(C̃1 x + C̃2 x')/3).  ``tau`` None: the symbol `lag_symbol`.
    """
    import casadi as ca

    from ..tether.polynomial import pd_gain_symbols

    tau = lag_symbol() if tau is None else tau
    if gain is None:
        c1, c2 = pd_gain_symbols()
        k = ca.horzcat(0, 0, c1 / 3, c2 / 3)
    else:
        k = ca.SX(ca.DM(np.asarray(gain, dtype=float).reshape(1, 4))) if not isinstance(gain, ca.SX) else gain
    a, b = _plant()
    lam = ca.SX.sym("lambda")
    a_aug = ca.SX.zeros(5, 5)
    a_aug[:4, :4] = ca.SX(a)
    a_aug[:4, 4] = ca.SX(b)
    a_aug[4, :4] = -k
    a_aug[4, 4] = -1
    e = ca.diag(ca.vertcat(1, 1, 1, 1, tau))
    coeffs = ca.poly_coeff(ca.det(lam * e - a_aug), lam)
    return [ca.simplify(coeffs[i]) for i in range(coeffs.numel())]


@lru_cache(maxsize=1)
def lag_routh_array():
    """The symbolic Routh array of the PD loop with the lag, in (C1, C2, tau), built once."""
    from ..lti.routh import routh_array
    from ..tether.polynomial import pd_gain_symbols

    return routh_array(lag_characteristic_polynomial(), symbols=[*pd_gain_symbols(), lag_symbol()])


@lru_cache(maxsize=16)
def law_lag_routh_array(gain):
    """Symbolic Routh array in tau alone for a law with numeric gain ``gain`` (a tuple K over ψ, ψ', x, x')."""
    from ..lti.routh import routh_array

    return routh_array(lag_characteristic_polynomial(gain), symbols=[lag_symbol()])


def pd_max_lag_nd(c1, c2):
    """τ̃* = C̃2/C̃1 of a stable PD law (module docstring); 0.0 when the charge-only loop is not stable."""
    if not (c1 > 9.0 and c2 > 0.0):
        return 0.0
    return float(c2) / float(c1)


def _routh_stable(gain):
    fun = law_lag_routh_array(tuple(float(k) for k in gain)).stable_function()
    return lambda taus: np.asarray(fun.map(len(taus))(np.asarray(taus, dtype=float).reshape(1, -1))).ravel() > 0.5


def max_lag_nd(gain, iterations=60):
    """Largest τ̃ up to which the loop with gain ``gain`` stays stable, from the CasADi Routh conditions.

    Returns (τ̃*, bracket): the first τ̃ of a log grid over `LAG_SEARCH_RANGE` where the conditions fail,
    refined by bisection to a relative width of 1e-12; (inf, None) if none fails up to the range's end;
    (0.0, None) if the loop is unstable already without lag (or for the smallest lag).
    """
    stable = _routh_stable(gain)
    if max_real_pole(gain, 0.0) >= 0:
        return 0.0, None
    grid = np.geomspace(*LAG_SEARCH_RANGE, 221)
    ok = stable(grid)
    if not ok[0]:
        return 0.0, None
    if ok.all():
        return float("inf"), None
    first_bad = int(np.argmin(ok))
    lo, hi = float(grid[first_bad - 1]), float(grid[first_bad])
    for _ in range(iterations):
        if hi - lo <= 1e-12 * hi:
            break
        mid = 0.5 * (lo + hi)
        if stable([mid])[0]:
            lo = mid
        else:
            hi = mid
    return lo, (lo, hi)


def lag_sweep(law, orbit_rate, tau_star_nd=None, tau_actual_nd=None, count=241):
    """(τ_c [s], largest Re(pole) [Ω]) over a log grid of lags: from three decades below τ̃* (or below the
    design's lag τ̃, if smaller) to ten times τ̃* (1e-4 to 10 without a finite bound).

    The eigenvalues of `augmented_matrix` at each lag: the figure of the lag margin.
    """
    if tau_star_nd is not None and np.isfinite(tau_star_nd) and tau_star_nd > 0:
        lo = tau_star_nd * 1e-3 if tau_actual_nd is None else min(tau_star_nd * 1e-3, tau_actual_nd / 3.0)
        grid = np.geomspace(lo, tau_star_nd * 10.0, count)
    else:
        grid = np.geomspace(1e-4, 10.0, count)
    gain = np.asarray(law.gain_nd, dtype=float)
    return grid / orbit_rate, np.array([max_real_pole(gain, t) for t in grid])
