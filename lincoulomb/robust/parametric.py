r"""Parametric stability of the tether loop: Debye shielding r = L_ref/lambda and actuator gain error k.

Derivation (canonical units, tau = Omega t, x = dL/L_ref, u = dQ/|Q_ref| with the vacuum Q_ref of
Natarajan & Schaub 2006, Eq. 7). The relative vector rho = r_1 - r_2 obeys, in the Hill frame (the
linearized gravity gradient of Eq. 2 written for rho, mu_r = m_1 m_2/(m_1 + m_2)),

.. math::  \ddot{\boldsymbol\rho} + 2\Omega\hat z\times\dot{\boldsymbol\rho}
           = \Omega^2\,\mathrm{diag}(3, 0, -1)\,\boldsymbol\rho + \frac{k_c Q f(L)}{\mu_r L^3}\boldsymbol\rho,
   \qquad f(L) = (1 + L/\lambda)\,e^{-L/\lambda}                                            (P1)

and in polar form (in plane)

.. math::  \ddot L = L\dot\psi^2 + 2\Omega L\dot\psi + 3\Omega^2 L\cos^2\psi + \frac{k_c Q f(L)}{\mu_r L^2},
   \qquad L\ddot\psi + 2\dot L(\dot\psi + \Omega) = -3\Omega^2 L\sin\psi\cos\psi               (P2, P3)

The Coulomb force is central: it enters (P2) only, so the psi and theta rows are the vacuum ones
(Eqs. 41a-b) whatever lambda.

* Shielded equilibrium (L = L_ref, psi = 0): :math:`Q_{eq} = Q_{ref}/f(r)`.                   (P4)
* Stiffness: :math:`L f'/f = -r^2/(1 + r)`; linearizing :math:`k_c Q_{eq} f(L)/(\mu_r L^2)` about
  L_ref and adding the :math:`3\Omega^2` of the gravity gradient gives
  :math:`s(r) = 3 + 6 + 3r^2/(1 + r) = 9 + 3r^2/(1 + r)`.                                    (P5)
* Input: the craft realise k dQ; it enters (P2) as :math:`3\Omega^2 L_{ref}\, k f(r)\, u`, so

.. math::  \psi'' = -3\psi - 2x', \qquad x'' = 2\psi' + s(r)\,x + 3k f(r)\,u, \qquad \theta'' = -4\theta   (P6)

which is Eq. (43) at r = 0, k = 1. Under the PD law 3u = -C1 x - C2 x' (Eq. 18), with
a = k f C1 - s and b = k f C2,

.. math::  p(\lambda) = \lambda^4 + b\lambda^3 + (a + 7)\lambda^2 + 3b\lambda + 3a                (P7)

(Eq. 44 at r = 0, k = 1). Its Routh first column 1, b, a + 4, 12b/(a + 4), 3a gives

.. math::  k f(r) C_2 > 0 \quad\text{and}\quad k C_1 (1 + r)^2 e^{-r} > 3r^2 + 9r + 9            (P8)

(C1 > 9, C2 > 0 at r = 0, k = 1: Eq. 45). f decreases and s increases with r, so for k C1 > 9 the
boundary in r is the single root of

.. math::  k C_1 (1 + r)^2 e^{-r} = 9(1 + r) + 3r^2                                            (P9)

a polynomial equal to a polynomial times an exponential: no closed form in elementary or Lambert
functions; it is solved with a CasADi rootfinder (small-r estimate
:math:`r^{*2} \approx (kC_1 - 9)/(3 + kC_1/2)`), and :math:`\lambda_{min} = L_{ref}/r^*`. At fixed r
the gain-error interval is closed form:

.. math::  k > \frac{s(r)}{f(r)\,C_1} \quad (C_1, C_2 > 0), \qquad\text{no upper limit}          (P10)

With the paper's shielding (``debye_model = "paper"``, Natarajan & Schaub's Eq. 2: f = e^{-r},
`lincoulomb.core.coulomb.shielding`) the log-slope is -L f'/f = r instead of r^2/(1 + r), so

.. math::  s(r) = 9 + 3r, \qquad k C_1 e^{-r} > 9 + 3r                                              (P8')

whose boundary has a closed form in Lambert's W: :math:`(3 + r) e^{3 + r} = k C_1 e^3/3`, so
:math:`r^* = W(k C_1 e^3/3) - 3` (P9'), and k > s(r)/(f(r) C1) as in (P10). For Table 1 the
boundary moves from lambda_min = 33.65 m to 114.87 m.

The derived model is checked against the nonlinear inertial model (`lincoulomb.tether.nonlinear`)
linearized about the shielded equilibrium, by CasADi's exact jacobian and by central finite
differences (`nonlinear_linearization`).

Every boundary is a transcritical bifurcation (a real pole through 0): below lambda_min the nadir
equilibrium is unstable and the nonlinear loop settles on another branch of the force balance
(`lincoulomb.robust.offset`) rather than diverging.
"""

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from ..core.coulomb import DEFAULT_DEBYE_MODEL, debye_factor, shielding_slope
from ..core.errors import ParameterError
from ..core.fmt import brief, num
from ..lti.routh import routh_array
from ..lti.symbolic import characteristic_polynomial, reduce_positivity, to_sympy
from ..tether.linear import CANONICAL_STATES, IN_PLANE
from ..tether.polynomial import pd_gain_symbols

__all__ = ["shielding", "stiffness", "parametric_symbols", "parametric_matrices", "parametric_model",
           "closed_loop_matrix", "parametric_characteristic_polynomial", "parametric_routh", "law_routh",
           "reduced_parametric_conditions", "min_debye_ratio", "paper_min_debye_ratio", "min_stable_debye_ratio",
           "gain_interval",
           "hill_dynamics", "nonlinear_linearization", "HILL_TO_CANONICAL", "ParametricResult",
           "parametric_analysis"]

_R, _K = ca.SX.sym("r"), ca.SX.sym("k")


def shielding(r, model=DEFAULT_DEBYE_MODEL):
    r"""Debye factor at r = L/lambda (floats, arrays, CasADi): :math:`f(r) = (1 + r)e^{-r}`, Eq. (P1), or
    the paper's :math:`e^{-r}` for ``model="paper"`` (`lincoulomb.core.coulomb.shielding`).

    >>> round(float(shielding(0.25)), 6)
    0.973501
    """
    return debye_factor(r, 1.0, model)


def stiffness(r, model=DEFAULT_DEBYE_MODEL):
    r"""Open-loop canonical stiffness of x, :math:`s(r) = 9 + 3r^2/(1 + r)`, Eq. (P5); 9 + 3r, Eq. (P8'), for
    the paper's shielding.

    3 from the gravity gradient, 6 from the 1/L^2 of the Coulomb force at Q_eq, 3 times the
    log-slope -L f'/f of the shielding (`lincoulomb.core.coulomb.shielding_slope`) from the shielding.

    >>> stiffness(0.0), round(stiffness(1.0), 6), stiffness(1.0, "paper")
    (9.0, 10.5, 12.0)
    """
    return 9.0 + 3.0 * shielding_slope(r, model)


def parametric_symbols():
    """CasADi symbols (C1, C2, r, k): the PD gains (`lincoulomb.tether.polynomial.pd_gain_symbols`), r, k."""
    c1, c2 = pd_gain_symbols()
    return c1, c2, _R, _K


def parametric_matrices(r=0.0, k=1.0, model=DEFAULT_DEBYE_MODEL):
    """In-plane canonical (A 4x4, B 4x1) of Eq. (P6) as CasADi SX (numbers or symbols).

    States (psi, psi', x, x'), input u = dQ/|Q_ref| (vacuum Q_ref); r = L_ref/lambda, k the actuator gain,
    ``model`` the shielding (`lincoulomb.core.coulomb.DEBYE_MODELS`).
    """
    a = ca.SX.zeros(4, 4)
    a[0, 1] = a[2, 3] = 1
    a[1, 0], a[1, 3] = -3, -2
    a[3, 1], a[3, 2] = 2, stiffness(r, model)
    b = ca.SX.zeros(4, 1)
    b[3, 0] = 3 * k * shielding(r, model)
    return a, b


def _numeric(r, k, model=DEFAULT_DEBYE_MODEL):
    a, b = parametric_matrices(float(r), float(k), model)
    return np.array(ca.DM(ca.evalf(a))), np.array(ca.DM(ca.evalf(b)))


def parametric_model(r=0.0, k=1.0, model=DEFAULT_DEBYE_MODEL):
    """The six-state model of Eq. (P6) as a python-control `StateSpace` (`canonical_model` at r = 0, k = 1)."""
    import control as ct

    a4, b4 = _numeric(r, k, model)
    a = np.zeros((6, 6))
    a[IN_PLANE, IN_PLANE] = a4
    a[4, 5], a[5, 4] = 1.0, -4.0
    b = np.zeros((6, 1))
    b[IN_PLANE, :] = b4
    return ct.ss(a, b, np.eye(6), np.zeros((6, 1)), states=list(CANONICAL_STATES), inputs=["u"],
                 outputs=list(CANONICAL_STATES), name="tether_shielded")


def closed_loop_matrix(gain, r=0.0, k=1.0, model=DEFAULT_DEBYE_MODEL):
    """Numeric in-plane closed-loop matrix A - B K of Eq. (P6) for the law u = -K z (K over psi, psi', x, x')."""
    a, b = _numeric(r, k, model)
    return a - b @ np.asarray(gain, dtype=float).reshape(1, 4)


def parametric_characteristic_polynomial(c1=None, c2=None, r=None, k=None, model=DEFAULT_DEBYE_MODEL):
    """det(lambda I - A + B K) of Eq. (P6) under the PD law (Eq. P7), highest power first, CasADi SX.

    Derived with `lincoulomb.lti.symbolic.characteristic_polynomial`; every argument left None is the
    symbol of `parametric_symbols`.
    """
    s1, s2, sr, sk = parametric_symbols()
    c1, c2 = (s1 if c1 is None else c1), (s2 if c2 is None else c2)
    r, k = (sr if r is None else r), (sk if k is None else k)
    a, b = parametric_matrices(r, k, model)
    return characteristic_polynomial(a - ca.mtimes(b, ca.horzcat(0, 0, c1 / 3, c2 / 3)))


@lru_cache(maxsize=2)
def parametric_routh(model=DEFAULT_DEBYE_MODEL):
    """The symbolic Routh array of Eq. (P7) in (C1, C2, r, k) (`lincoulomb.lti.routh.routh_array`), built once
    per shielding model."""
    return routh_array(parametric_characteristic_polynomial(model=model), symbols=list(parametric_symbols()))


@lru_cache(maxsize=16)
def law_routh(gain, model=DEFAULT_DEBYE_MODEL):
    """Symbolic Routh array in (r, k) for a law with the numeric gain ``gain`` (tuple K over psi, psi', x, x')."""
    a, b = parametric_matrices(_R, _K, model)
    coefficients = characteristic_polynomial(a - ca.mtimes(b, ca.DM(gain).T))
    return routh_array(coefficients, symbols=[_R, _K])


@lru_cache(maxsize=2)
def _pd_texts(model=DEFAULT_DEBYE_MODEL):
    """(polynomial, conditions, reduced conditions) of the PD law as text: the same for every PD design of a
    shielding model."""
    from ..lti.symbolic import readable

    routh = parametric_routh(model)
    return (tuple(readable(c) for c in parametric_characteristic_polynomial(model=model)),
            tuple(routh.readable_conditions()), tuple(str(c) for c in reduced_parametric_conditions(routh.conditions)))


def reduced_parametric_conditions(conditions=None, nonnegative=("r",)):
    """Simplest conjunction equivalent to all(conditions > 0), using r >= 0 (r = L_ref/lambda).

    Each step is an equivalence given r >= 0 and the conditions kept so far:

    1. each condition (`lincoulomb.lti.symbolic.to_sympy`) is cancelled, its numerator times
       denominator factored, and factors SymPy proves positive for r >= 0 (1 + r, exp(r)) dropped;
    2. an expression already required positive is divided out of a later condition
       (12 b/(a + 4) > 0 with b > 0 becomes a + 4 > 0);
    3. duplicates are dropped, and c_i whenever c_i - c_j is provably positive for a kept c_j
       (a + 4 > 0 is implied by a > 0);
    4. exp(r) is divided out for reading; one-symbol conditions go through
       `lincoulomb.lti.symbolic.reduce_positivity` (``C1 > 9``).

    Returns SymPy relationals: ``[C2*k > 0, C1*k*(r + 1)**2*exp(-r) - 3*r**2 - 9*r - 9 > 0]`` for
    Eq. (P7) (that is Eq. P8), ``[C1 > 9, C2 > 0]`` at r = 0, k = 1 (Eq. 45).
    """
    import sympy as sp

    if conditions is None:
        conditions = parametric_routh().conditions
    pos = {sp.Symbol(n): sp.Symbol(n, nonnegative=True) for n in nonnegative}
    back = {v: s for s, v in pos.items()}
    exprs = []
    for c in conditions:
        e = (to_sympy(c) if not isinstance(c, sp.Basic) else c).subs(pos)
        num, den = sp.fraction(sp.cancel(sp.together(e)))
        const, factors = sp.factor_list(sp.expand(num * den))
        kept = sp.Integer(1) if const > 0 else sp.Integer(-1)
        for fac, power in factors:
            if fac.is_positive or (power % 2 == 0 and fac.is_nonzero):
                continue
            kept *= fac**power
        if kept == 1:
            continue
        if kept == -1:
            return [sp.false]
        for known in exprs:
            ratio = sp.cancel(kept / known)
            if sp.fraction(ratio)[1] == 1 and not ratio.is_number:
                kept = ratio
        exprs.append(kept)
    unique = []
    for e in exprs:
        if not any(sp.simplify(e - u) == 0 for u in unique):
            unique.append(e)
    final = [e for i, e in enumerate(unique)
             if not any(j != i and sp.simplify(e - o).is_positive for j, o in enumerate(unique))]
    out, single = [], []
    for e in final:
        for r in pos.values():
            if e.has(sp.exp(r)):
                e = sp.collect(sp.expand(e * sp.exp(-r)), sp.Symbol("C1"), sp.factor)
        e = e.subs(back)
        (single if len(e.free_symbols) == 1 else out).append(e)
    return (reduce_positivity(single) if single else []) + [sp.StrictGreaterThan(e, 0) for e in out]


def min_debye_ratio(c1, k=1.0, model=DEFAULT_DEBYE_MODEL):
    """Largest stable r = L_ref/lambda of the PD law with gain C1 (C2 > 0), the root r* of Eq. (P9), or of
    Eq. (P8') for the paper's shielding.

    The left side minus the right of (P9) decreases strictly for r >= 0, so the root is unique when
    k C1 > 9 (returns 0.0 otherwise: unstable even in vacuum). CasADi Newton rootfinder on the log of
    the boundary in z = log r, started from the small-r estimate r^2 = (kC1 - 9)/(3 + kC1/2)
    (r = (kC1 - 9)/(kC1 + 3) for the paper's shielding, whose root is also `paper_min_debye_ratio`).

    >>> round(min_debye_ratio(12.0), 10), round(min_debye_ratio(12.0, model="paper"), 10)
    (0.7428802571, 0.217644722)
    """
    gain = k * c1
    if gain <= 9.0:
        return 0.0
    z = ca.SX.sym("z")
    r = ca.exp(z)
    if model == "paper":
        residual = ca.log(gain) - r - ca.log(9 + 3 * r)
        guess = (gain - 9.0) / (gain + 3.0)
    else:
        residual = ca.log(gain) + 2 * ca.log(1 + r) - r - ca.log(9 * (1 + r) + 3 * r**2)
        guess = np.sqrt((gain - 9.0) / (3.0 + gain / 2.0))
    solver = ca.rootfinder("min_debye_ratio", "newton", ca.Function("p9", [z], [residual]),
                           {"abstol": 1e-14, "abstolStep": 1e-16, "max_iter": 100})
    return float(np.exp(float(solver(np.log(guess)))))


def paper_min_debye_ratio(c1, k=1.0):
    """r* of Eq. (P9') in closed form, the paper's shielding: W(k C1 e^3/3) - 3 (Lambert W, SciPy); 0.0 when
    k C1 <= 9.

    >>> round(paper_min_debye_ratio(12.0), 10)
    0.217644722
    """
    from scipy.special import lambertw

    gain = k * c1
    if gain <= 9.0:
        return 0.0
    return float(lambertw(gain * np.exp(3.0) / 3.0).real) - 3.0


def _max_real(gain, r, k, model=DEFAULT_DEBYE_MODEL):
    return float(np.linalg.eigvals(closed_loop_matrix(gain, r, k, model)).real.max())


def min_stable_debye_ratio(gain, k=1.0, r_max=50.0, model=DEFAULT_DEBYE_MODEL):
    """Largest r such that the loop u = -K z is stable on [0, r] (any law; numeric).

    Scans r on a logarithmic grid up to ``r_max`` for the first unstable point and refines the
    crossing of the largest real part of the closed-loop poles of Eq. (P6) with SciPy's brentq.
    Returns 0.0 if unstable at r = 0 and inf if stable up to ``r_max``. For the PD law it equals
    `min_debye_ratio` (a test checks it).
    """
    from scipy.optimize import brentq

    if _max_real(gain, 0.0, k, model) >= 0:
        return 0.0
    previous = 0.0
    for r in np.geomspace(1e-3, r_max, 400):
        if _max_real(gain, r, k, model) >= 0:
            return float(brentq(lambda v: _max_real(gain, v, k, model), previous, r, xtol=1e-14, rtol=1e-13))
        previous = r
    return float("inf")


def gain_interval(c1, c2, r=0.0, model=DEFAULT_DEBYE_MODEL):
    """Actuator gains k for which the PD loop is stable, Eq. (P10): (lo, hi), None if empty.

    (s(r)/(f(r) C1), inf) for C1, C2 > 0; (-inf, s(r)/(f(r) C1)) for C1, C2 < 0.

    >>> gain_interval(12.0, 3.949)
    (0.75, inf)
    """
    if c1 == 0.0:
        return None
    edge = float(stiffness(r, model) / (shielding(r, model) * c1))
    if c1 > 0 and c2 > 0:
        return (edge, float("inf"))
    if c1 < 0 and c2 < 0:
        return (float("-inf"), edge)
    return None


def _numeric_gain_interval(gain, r, model=DEFAULT_DEBYE_MODEL):
    """Interval of k around 1 where u = -K z is stable (any law): log grid [1e-3, 1e3], brentq at the edges."""
    from scipy.optimize import brentq

    grid = np.geomspace(1e-3, 1e3, 601)
    ok = np.array([_max_real(gain, r, k, model) < 0 for k in grid])
    if not ok.any():
        return None
    idx = np.flatnonzero(ok)
    start = idx[np.argmin(np.abs(np.log(grid[idx])))]
    i, j = start, start
    while i > 0 and ok[i - 1]:
        i -= 1
    while j < grid.size - 1 and ok[j + 1]:
        j += 1
    g = lambda k: _max_real(gain, r, k, model)  # noqa: E731
    lo = 0.0 if i == 0 else float(brentq(g, grid[i - 1], grid[i], xtol=1e-14))
    hi = float("inf") if j == grid.size - 1 else float(brentq(g, grid[j], grid[j + 1], xtol=1e-14))
    return (lo, hi)


def _b1(psi, theta):
    return ca.vertcat(ca.cos(theta) * ca.cos(psi), ca.cos(theta) * ca.sin(psi), -ca.sin(theta))


def hill_dynamics(formation):
    """CasADi Function (h, q) -> dh/dtau of the nonlinear inertial model in Hill coordinates.

    h = (l, psi, theta, l', psi', theta'), l = L/L_ref, q = Q/|Q_ref| (vacuum Q_ref). The 12-state
    model (`lincoulomb.tether.nonlinear.equations.tether_model`: point-mass gravity on each craft,
    the Debye factor of ``formation.debye_length``) is evaluated at the inertial state the exact
    kinematics give (`lincoulomb.tether.nonlinear.kinematics`, written here in CasADi): centre of
    mass on its circular orbit at (1, 0, 0) moving along y, rho = l b1(psi, theta), rho' = l' b1 +
    l (psi' d_psi b1 + theta' d_theta b1) + z x rho. The Hill accelerations are the exact derivative of
    the model's Hill rates along its ODE.
    """
    from ..tether.nonlinear.equations import tether_model

    model = tether_model(formation)
    h = ca.SX.sym("h", 6)
    b1 = _b1(h[1], h[2])
    rho = h[0] * b1
    rho_dot = (h[3] * b1 + h[0] * (h[4] * ca.jacobian(b1, h[1]) + h[5] * ca.jacobian(b1, h[2]))
               + ca.cross(ca.DM([0, 0, 1]), rho))
    x_of_h = ca.vertcat(1, 0, 0, 0, 1, 0, rho, rho_dot)
    rates = model.hill_expr[3:6]
    accel = ca.jtimes(rates, model.x, model.ode)
    g_h = ca.substitute(ca.vertcat(rates, accel), model.x, x_of_h)
    return ca.Function("hill_dynamics", [h, model.q], [g_h], ["h", "q"], ["h_dot"])


#: Hill order (l, psi, theta, l', psi', theta') -> canonical order (psi, psi', x, x', theta, theta').
HILL_TO_CANONICAL = [1, 4, 0, 3, 2, 5]


def nonlinear_linearization(formation, k=1.0, method="jacobian", step=1e-5):
    """Canonical (A, B) of the nonlinear model linearized about the shielded nadir equilibrium.

    Independent of Eq. (P6): `hill_dynamics` differentiated at h = (1, 0, 0, 0, 0, 0) and
    q = -1/f(L_ref) (Eq. P4), by CasADi's jacobian (``method="jacobian"``) or by central finite
    differences of step ``step`` (``"finite-difference"``). B = k dh''/dq.

    Returns
    -------
    a : ndarray (6, 6), b : ndarray (6, 1)
        In the canonical order (psi, psi', x, x', theta, theta').
    residual : ndarray (6,)
        dh/dtau at that point: the exact point-mass equilibrium differs from the linearized one
        by O(L/r_c) for unequal masses, O((L/r_c)^2) for equal ones.
    """
    fun = hill_dynamics(formation)
    q0 = -1.0 / float(debye_factor(formation.separation, formation.debye_length, formation.debye_model))
    h0 = np.array([1.0, 0, 0, 0, 0, 0])
    g0 = np.array(fun(h0, q0)).ravel()
    if method == "jacobian":
        h, q = ca.SX.sym("h", 6), ca.SX.sym("q")
        g = fun(h, q)
        jac = ca.Function("hill_jac", [h, q], [ca.jacobian(g, h), ca.jacobian(g, q)])
        jh, jq = (np.array(v) for v in jac(h0, q0))
    elif method == "finite-difference":
        jh = np.zeros((6, 6))
        for j in range(6):
            e = np.zeros(6)
            e[j] = step
            jh[:, j] = (np.array(fun(h0 + e, q0)).ravel() - np.array(fun(h0 - e, q0)).ravel()) / (2 * step)
        jq = ((np.array(fun(h0, q0 + step)).ravel() - np.array(fun(h0, q0 - step)).ravel()) / (2 * step))[:, None]
    else:
        raise ParameterError("method", f"must be 'jacobian' or 'finite-difference', got {method!r}")
    order = HILL_TO_CANONICAL
    return jh[np.ix_(order, order)], k * jq[order, :], g0[order]


@dataclass(frozen=True)
class ParametricResult:
    """Stability of a design against the Debye ratio and the actuator gain (`parametric_analysis`).

    Attributes
    ----------
    symbols : tuple of str
        Symbols of the conditions: ("C1", "C2", "r", "k") for a PD law, ("r", "k") otherwise.
    polynomial : tuple of str
        Characteristic polynomial (Eq. P7), highest power first, as text.
    conditions, reduced_conditions : tuple of str
        The Routh-Hurwitz conditions, readable and reduced for r >= 0 (Eq. P8).
    debye_ratio : float
        The design's nominal r = L_ref/lambda (0 in vacuum).
    min_debye_ratio : float
        r* of Eq. (P9) at k = 1 (0: unstable in vacuum; inf: stable for every lambda).
    min_debye_length : float
        lambda_min = L_ref/r* [m]; inf when unstable even in vacuum.
    gain_interval : tuple or None
        Stable actuator gains (k_lo, k_hi) at the nominal r (Eq. P10 for a PD law).
    linearization_error : dict
        Largest |A_nl - A(P6)| and |B_nl - B(P6)| at the nominal r, for the CasADi jacobian and the
        finite-difference linearization of the nonlinear model.
    boundary_check : dict
        Largest real part of the poles of the finite-difference linearization just above and just
        below lambda_min (it changes sign there).
    debye_model : str
        The shielding every number assumes (`lincoulomb.core.coulomb.DEBYE_MODELS`).
    """

    symbols: tuple
    polynomial: tuple
    conditions: tuple
    reduced_conditions: tuple
    debye_ratio: float
    min_debye_ratio: float
    min_debye_length: float
    gain_interval: tuple | None
    closed_form: bool
    linearization_error: dict
    boundary_check: dict | None
    debye_model: str = DEFAULT_DEBYE_MODEL

    def __repr__(self) -> str:
        k = ("none" if self.gain_interval is None else
             f"({num(self.gain_interval[0], '.4g')}, {num(self.gain_interval[1], '.4g', none='inf')})")
        return brief(self, f"{self.debye_model} shielding", f"stable down to λ_min = {self.min_debye_length:.5g} m",
                     f"feedback gain k in {k}", " and ".join(self.reduced_conditions))

    def to_dict(self):
        lo, hi = self.gain_interval if self.gain_interval is not None else (None, None)
        paper = self.debye_model == "paper"
        boundary = ("k*C1*exp(-r) = 9 + 3*r (closed form: r* = W(k*C1*e**3/3) - 3, Lambert W)" if paper else
                    "k*C1*(1 + r)**2*exp(-r) = 9*(1 + r) + 3*r**2 (no closed form; root r*)")
        form = ("k > s(r)/(f(r)*C1), s = 9 + 3*r, f = exp(-r)" if paper else
                "k > s(r)/(f(r)*C1), s = 9 + 3*r**2/(1 + r), f = (1 + r)*exp(-r)")
        return {"debye_model": self.debye_model, "symbols": list(self.symbols),
                "characteristic_polynomial": list(self.polynomial),
                "conditions": list(self.conditions), "reduced_conditions": list(self.reduced_conditions),
                "boundary_equation": boundary if self.closed_form else "largest real pole = 0 (numeric)",
                "debye_ratio": self.debye_ratio, "min_stable_debye_ratio": self.min_debye_ratio,
                "min_stable_debye_length_m": self.min_debye_length,
                "actuator_gain_interval": None if self.gain_interval is None else [lo, hi],
                "actuator_gain_interval_form": form if self.closed_form else "numeric",
                "linearization_error": self.linearization_error, "boundary_check": self.boundary_check}


def _linearization_error(formation, r, k=1.0):
    model = parametric_model(r, k, formation.debye_model)
    a_ref, b_ref = model.A, model.B
    out = {}
    for method in ("jacobian", "finite-difference"):
        a, b, _ = nonlinear_linearization(formation, k, method)
        out[method] = {"max_abs_dA": float(np.abs(a - a_ref).max()), "max_abs_dB": float(np.abs(b - b_ref).max())}
    return out


def _fd_max_real(formation, debye_length, gain):
    """Largest real pole of the finite-difference linearization of the nonlinear model under u = -K z."""
    import dataclasses

    shielded = dataclasses.replace(formation, debye_length=debye_length)
    a, b, _ = nonlinear_linearization(shielded, method="finite-difference")
    k6 = np.zeros((1, 6))
    k6[0, IN_PLANE] = gain
    return float(np.linalg.eigvals((a - b @ k6)[IN_PLANE, IN_PLANE]).real.max())


@lru_cache(maxsize=8)
def parametric_analysis(design):
    """The `ParametricResult` of a `lincoulomb.tether.TetherDesign` (PD law: closed forms; any law: numeric).

    Computed once per design (a hashable, frozen `TetherDesign`)."""
    from ..lti.symbolic import readable
    from ..tether.laws import PDLaw

    formation, law = design.formation, design.law
    model = formation.debye_model
    gain = tuple(float(v) for v in law.gain_nd)
    r0 = 0.0 if formation.debye_length is None else formation.separation / formation.debye_length
    if isinstance(law, PDLaw):
        symbols = ("C1", "C2", "r", "k")
        polynomial, conditions, reduced = _pd_texts(model)
        r_star = min_debye_ratio(law.c1, model=model) if law.c2 > 0 else 0.0
        interval = gain_interval(law.c1, law.c2, r0, model)
        closed = True
    else:
        routh = law_routh(gain, model)
        symbols = ("r", "k")
        a, b = parametric_matrices(_R, _K, model)
        polynomial = tuple(readable(c) for c in characteristic_polynomial(a - ca.mtimes(b, ca.DM(gain).T)))
        conditions = tuple(routh.readable_conditions())
        reduced = tuple(str(c) for c in reduced_parametric_conditions(routh.conditions))
        r_star = min_stable_debye_ratio(gain, model=model)
        interval = _numeric_gain_interval(gain, r0, model)
        closed = False
    lam_min = float("inf") if r_star == 0.0 else formation.separation / r_star
    check = None
    if np.isfinite(lam_min) and lam_min > formation.separation / 50.0:
        check = {"debye_length_m": [lam_min * 1.001, lam_min * 0.999],
                 "max_real_pole_nd": [_fd_max_real(formation, lam_min * 1.001, gain),
                                      _fd_max_real(formation, lam_min * 0.999, gain)],
                 "method": "central finite differences of the nonlinear inertial model (step 1e-5)"}
    return ParametricResult(symbols=symbols, polynomial=polynomial, conditions=conditions,
                            reduced_conditions=reduced, debye_ratio=r0, min_debye_ratio=r_star,
                            min_debye_length=lam_min, gain_interval=interval, closed_form=closed,
                            linearization_error=_linearization_error(formation, r0), boundary_check=check,
                            debye_model=model)
