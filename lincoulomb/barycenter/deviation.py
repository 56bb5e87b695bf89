r"""Cartesian and orbit-element barycenters and their deviation (Schaub & Kim 2004, Secs. III and V).

* The Cartesian barycenter (CB), Eqs. (2)-(3): :math:`X_c = \frac1M\sum_i m_i X_i`.
* The orbit-element barycenter (OEB), Eqs. (30)/(39): the element set :math:`\tilde{\boldsymbol\alpha}`
  about which the mass-weighted element differences vanish, :math:`\sum_i m_i\,\delta\boldsymbol\alpha_i = 0`.
* The deviation of the CB from the OEB, Eq. (45):
  :math:`\Delta X = X^* - \tilde X = \frac1M\sum_i m_i\,\Gamma(\tilde{\boldsymbol\alpha} + \delta\boldsymbol\alpha_i)
  - \Gamma(\tilde{\boldsymbol\alpha})`, computed exactly (`barycenter_deviation`), to second order with
  the Hessian of Gamma (`second_order_deviation`, CasADi automatic differentiation), and, for one
  element varied at a time, with the Appendix constants :math:`c_{\Delta R}, c_{\Delta\dot R}` of
  Eqs. (52)-(63) (`deviation_constants`, `approximate_deviation`, Eq. 48).

Correction to the printed equations: Eq. (59) as printed, :math:`\frac{p}{1 + e\cos f}\frac{|\sin f|}{\sqrt8(1 - e^2)}\sqrt{\cdots}`,
is smaller than the exact norm :math:`\|\partial^2\mathbf R/\partial e^2\|` by the factor :math:`1 - e^2`
(checked against the automatic-differentiation Hessian at many anomalies and eccentricities); the
leading factor must be :math:`a/(1 + e\cos f)`, i.e. :math:`p/(1 - e^2)^2` in place of
:math:`p/(1 - e^2)`. `deviation_constants` uses the corrected form. For Table 1's chief the
difference is :math:`e^2 = 8.1\times10^{-7}` relative. Eq. (53) is garbled in the available text
(a repeated :math:`(36 + 11e^2)\cos 3f` term); read with each term once it agrees with the Hessian
to round-off, as do Eqs. (52), (54)-(58) and (60)-(63).
"""

from functools import lru_cache

import casadi as ca
import numpy as np

from ..core.constants import MU_EARTH
from ..core.errors import ParameterError
from .params import check_masses
from .elements import (ANGLE_ELEMENTS, check_elements, element_differences, state_offset, true_anomaly,
                       wrap_angle)

__all__ = [
    "cartesian_barycenter", "orbit_element_barycenter", "element_barycenter_residual",
    "barycenter_deviation", "state_hessian", "second_order_deviation", "deviation_constants",
    "approximate_deviation",
]


def cartesian_barycenter(states, masses):
    r"""Cartesian barycenter :math:`(\mathbf R_c, \dot{\mathbf R}_c) = \frac1M\sum_i m_i(\mathbf R_i, \dot{\mathbf R}_i)` (Eqs. 2-3).

    Parameters
    ----------
    states : array_like, (..., N, 6)
    masses : array_like, (N,)

    Returns
    -------
    ndarray, (..., 6)
    """
    x = np.asarray(states, dtype=float)
    m = check_masses(masses, x.shape[-2])
    return np.einsum("i,...ij->...j", m, x) / m.sum()


def orbit_element_barycenter(elements, masses, reference=None):
    r"""Orbit-element barycenter :math:`\tilde{\boldsymbol\alpha}`: the mass-weighted mean element set (Eqs. 30, 39).

    It is the element set about which :math:`\sum_i m_i\,\delta\boldsymbol\alpha_i = 0`, the six
    first-order barycenter and momentum conditions of Eq. (30). Angle differences are taken
    modulo 2 pi about ``reference`` (default: the first craft), so a formation straddling
    M = +-pi is averaged correctly.

    Parameters
    ----------
    elements : array_like, (..., N, 6)
    masses : array_like, (N,)
    reference : array_like, (..., 6), optional

    Returns
    -------
    ndarray, (..., 6)
    """
    el = check_elements(elements)
    m = check_masses(masses, el.shape[-2])
    ref = el[..., 0, :] if reference is None else np.asarray(reference, dtype=float)
    diffs = element_differences(el, ref[..., None, :])
    mean = ref + np.einsum("i,...ij->...j", m, diffs) / m.sum()
    return np.where(ANGLE_ELEMENTS, wrap_angle(mean), mean)


def element_barycenter_residual(elements, masses, barycenter):
    r"""Mass-averaged element differences :math:`\frac1M\sum_i m_i(\boldsymbol\alpha_i - \boldsymbol\alpha_b)` (Eq. 30 over M).

    Zero when ``barycenter`` is the OEB of the craft; for the osculating elements of the
    Cartesian barycenter it is of second order in the separations (Sec. III).

    Returns
    -------
    ndarray, (..., 6)
    """
    el = check_elements(elements)
    m = check_masses(masses, el.shape[-2])
    diffs = element_differences(el, np.asarray(barycenter, dtype=float)[..., None, :])
    return np.einsum("i,...ij->...j", m, diffs) / m.sum()


def barycenter_deviation(oeb, d_elements, masses, mu=MU_EARTH):
    r"""Exact CB-OEB deviation :math:`\Delta X = X^* - \tilde X` (Eq. 45) [m, m/s].

    .. math:: \Delta X = \frac1M\sum_i m_i\left[\Gamma(\tilde{\boldsymbol\alpha} + \delta\boldsymbol\alpha_i)
              - \Gamma(\tilde{\boldsymbol\alpha})\right]

    Each bracket comes from `lincoulomb.barycenter.elements.state_offset`, so the deviation
    (centimetres, where the states are 7000 km) is free of cancellation.

    Parameters
    ----------
    oeb : array_like, (..., 6)
        OEB element sets.
    d_elements : array_like, (..., N, 6)
        Craft element differences from the OEB (they should satisfy Eq. 30; no check).
    masses : array_like, (N,)

    Returns
    -------
    ndarray, (..., 6)
        (Delta R, Delta Rdot).
    """
    d = np.asarray(d_elements, dtype=float)
    m = check_masses(masses, d.shape[-2])
    offsets = state_offset(np.asarray(oeb, dtype=float)[..., None, :], d, mu)
    return np.einsum("i,...ij->...j", m, offsets) / m.sum()


def _gamma_mx(mu):
    """CasADi MX expression of Gamma (Eqs. 40-43) with Kepler's equation solved by a rootfinder."""
    E, p = ca.SX.sym("E"), ca.SX.sym("p", 2)
    kepler = ca.rootfinder("kepler", "newton", {"x": E, "p": p, "g": E - p[1] * ca.sin(E) - p[0]},
                           {"abstol": 1e-15})
    x = ca.MX.sym("alpha", 6)
    a, e, inc, raan, argp, M = ca.vertsplit(x)
    Ek = kepler(M, ca.vertcat(M, e))
    f = 2 * ca.atan2(ca.sqrt(1 + e) * ca.sin(Ek / 2), ca.sqrt(1 - e) * ca.cos(Ek / 2))
    pp = a * (1 - e**2)
    rho = pp / (1 + e * ca.cos(f))

    def c1(t):
        return ca.blockcat([[1, 0, 0], [0, ca.cos(t), ca.sin(t)], [0, -ca.sin(t), ca.cos(t)]])

    def c3(t):
        return ca.blockcat([[ca.cos(t), ca.sin(t), 0], [-ca.sin(t), ca.cos(t), 0], [0, 0, 1]])

    C = ca.mtimes([c3(-raan), c1(-inc), c3(-argp)])
    R = rho * ca.mtimes(C, ca.vertcat(ca.cos(f), ca.sin(f), 0))
    V = ca.sqrt(mu / pp) * ca.mtimes(C, ca.vertcat(-ca.sin(f), e + ca.cos(f), 0))
    return x, ca.vertcat(R, V)


@lru_cache(maxsize=4)
def _hessian_function(mu):
    x, X = _gamma_mx(mu)
    return ca.Function("gamma_hessian", [x], [ca.hessian(X[k], x)[0] for k in range(6)])


def state_hessian(elements, mu=MU_EARTH):
    r"""Second derivatives :math:`\partial^2 X_k / \partial\alpha_j\partial\alpha_l` of Gamma (Eq. 40) by CasADi AD.

    Kepler's equation enters through a CasADi rootfinder, differentiated by the implicit
    function theorem, so f = f(M, e) as the Appendix prescribes.

    Parameters
    ----------
    elements : array_like, (6,)

    Returns
    -------
    ndarray, (6, 6, 6)
        [k, j, l]: component k of (R, Rdot), elements j and l.
    """
    el = check_elements(elements)
    if el.ndim != 1:
        raise ParameterError("elements", "state_hessian takes a single element set")
    return np.array([np.array(h) for h in _hessian_function(float(mu))(el)])


def second_order_deviation(oeb, d_elements, masses, mu=MU_EARTH):
    r"""Second-order deviation vector of Eq. (46), for any combination of element differences.

    .. math:: \Delta X \approx \frac{1}{2M}\sum_i m_i\,\delta\boldsymbol\alpha_i^T
              \frac{\partial^2\Gamma}{\partial\boldsymbol\alpha^2}\Big|_{\tilde{\boldsymbol\alpha}}\delta\boldsymbol\alpha_i

    (the first-order terms vanish by Eq. 30).

    Parameters
    ----------
    oeb : array_like, (6,)
    d_elements : array_like, (N, 6)
    masses : array_like, (N,)

    Returns
    -------
    ndarray, (6,)
    """
    d = np.asarray(d_elements, dtype=float)
    m = check_masses(masses, d.shape[-2])
    H = state_hessian(oeb, mu)
    return np.einsum("i,kjl,ij,il->k", m, H, d, d) / (2.0 * m.sum())


def deviation_constants(elements, mu=MU_EARTH):
    r"""Appendix constants :math:`c_{\Delta R}`, :math:`c_{\Delta\dot R}` (Table 3, Eqs. 52-63).

    :math:`c_{\Delta R} = \|\partial^2\mathbf R/\partial\alpha^2\|`,
    :math:`c_{\Delta\dot R} = \|\partial^2\dot{\mathbf R}/\partial\alpha^2\|`.

    Eqs. (52)-(63), evaluated at the true anomaly f = f(M, e) of each element set, for
    alpha = a, e, i, raan, argp, M in that order; Eq. (59) with its factor 1 - e^2 corrected
    (module docstring).

    Parameters
    ----------
    elements : array_like, (..., 6)

    Returns
    -------
    ndarray, (..., 6, 2)
        [..., element, 0] = c_dR [m per unit^2], [..., element, 1] = c_dRdot [m/s per unit^2].
    """
    el = check_elements(elements)
    a, e, inc, raan, argp, M = np.moveaxis(el, -1, 0)
    f = true_anomaly(M, e)
    cf, sf = np.cos(f), np.sin(f)
    theta = argp + f
    p = a * (1 - e**2)
    one_e2 = 1 - e**2
    v = np.sqrt(mu / p)
    rho = p / (1 + e * cf)
    speed = np.sqrt(1 + 2 * e * cf + e**2)
    c = np.cos
    eq53_a = (-20 * e + 2 * (-10 + 9 * e**2) * cf + 48 * e * c(2 * f) + (36 + 11 * e**2) * c(3 * f)
              + 20 * e * c(4 * f) + 3 * e**2 * c(5 * f))
    eq53_b = (12 + 29 * e**2 + 76 * e * cf + 4 * (9 + 4 * e**2) * c(2 * f) + 20 * e * c(3 * f)
              + 3 * e**2 * c(4 * f))
    dRdot = np.stack([
        v * 3 / (4 * a**2) * speed,                                                       # (52)
        v / (16 * one_e2**2) * np.sqrt(eq53_a**2 + 4 * eq53_b**2 * sf**2),                # (53)
        v * np.abs(np.cos(theta) + e * np.cos(argp)),                                     # (54)
        v * np.sqrt(np.maximum(speed**2 - np.sin(inc)**2 * (e * np.cos(argp) + np.cos(theta))**2, 0)),  # (55)
        v * speed,                                                                        # (56)
        v * (1 + e * cf)**3 / one_e2**3 * np.sqrt((2 + 4 * e * cf + 5 * e**2 - 3 * e**2 * c(2 * f)) / 2),  # (57)
    ], -1)
    dR = np.stack([
        np.zeros_like(a),                                                                 # (58)
        a / (1 + e * cf) * np.abs(sf) / (np.sqrt(8) * one_e2)                             # (59), corrected
        * np.sqrt(20 - 12 * c(2 * f) + 8 * e * (5 * cf - c(3 * f)) + e**2 * (33 - c(4 * f))),
        rho * np.abs(np.sin(theta)),                                                      # (60)
        rho * np.sqrt(1 - np.sin(inc)**2 * np.sin(theta)**2),                             # (61)
        rho,                                                                              # (62)
        a * (1 + e * cf)**2 / one_e2**2,                                                  # (63)
    ], -1)
    return np.stack([dR, dRdot], -1)


def approximate_deviation(oeb, element, d_values, masses, mu=MU_EARTH):
    r"""Second-order magnitudes :math:`c\,\frac{1}{2M}\sum_i m_i\,\delta\alpha_i^2` of Eq. (48) for one varied element.

    Parameters
    ----------
    oeb : array_like, (..., 6)
    element : int
        Index of the varied element (0 = a, ..., 5 = M).
    d_values : array_like, (..., N)
        The craft differences of that element.
    masses : array_like, (N,)

    Returns
    -------
    ndarray, (..., 2)
        (Delta R, Delta Rdot) to second order [m, m/s].
    """
    d = np.asarray(d_values, dtype=float)
    m = check_masses(masses, d.shape[-1])
    consts = deviation_constants(oeb, mu)[..., element, :]
    return consts * (np.einsum("i,...i->...", m, d**2) / (2.0 * m.sum()))[..., None]
