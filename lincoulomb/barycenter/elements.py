r"""Classical orbit elements and inertial Cartesian states (Schaub & Kim 2004, Eqs. 40-43).

An element set is an array whose last axis holds, in this order and in SI units,

    (a [m], e, i [rad], raan Omega [rad], argp omega [rad], M [rad])

and a state an array whose last axis holds (R [m], Rdot [m/s]) in the inertial frame N.
Every function is vectorized over the leading axes. The map of Eq. (40),
:math:`X = \Gamma(\boldsymbol\alpha)`, is `elements_to_state`; `state_to_elements` inverts it.

Kepler's equation is solved by `lincoulomb.kepler.kepler_eccentric_anomaly`.

`state_offset` evaluates :math:`\Gamma(\boldsymbol\alpha + \delta\boldsymbol\alpha) -
\Gamma(\boldsymbol\alpha)` directly from the element differences, so offsets of a few hundred
metres on a 7000 km orbit keep their full relative precision (a plain difference of two
states would keep only about 9 of its 16 digits).
"""

import numpy as np

from ..core.constants import MU_EARTH
from ..core.errors import ParameterError
from ..core.kepler import EPS, kepler_eccentric_anomaly, solve_scalar_equations, wrap_angle

__all__ = [
    "ELEMENT_NAMES", "ANGLE_ELEMENTS",
    "wrap_angle", "element_differences", "check_elements",
    "kepler_eccentric_anomaly", "true_from_eccentric", "eccentric_from_true",
    "true_anomaly", "mean_anomaly", "rotation_matrix",
    "elements_to_state", "state_to_elements", "state_offset",
]

#: Order of the element axis, and the keys used in design files and JSON.
ELEMENT_NAMES = ("a", "e", "i", "raan", "argp", "M")

#: Which elements are angles (differences of these are wrapped to (-pi, pi]).
ANGLE_ELEMENTS = np.array([False, False, True, True, True, True])

def element_differences(elements, reference):
    """``elements - reference`` with the angle differences wrapped to (-pi, pi]."""
    diff = np.asarray(elements, dtype=float) - np.asarray(reference, dtype=float)
    return np.where(ANGLE_ELEMENTS, wrap_angle(diff), diff)


def check_elements(elements, field="elements"):
    """Raise `ParameterError` unless every set describes an elliptic orbit (a > 0, 0 <= e < 1)."""
    el = np.asarray(elements, dtype=float)
    if el.shape[-1:] != (6,):
        raise ParameterError(field, f"must have 6 elements (a, e, i, raan, argp, M), got shape {el.shape}")
    if not np.all(np.isfinite(el)):
        raise ParameterError(field, "must be finite")
    if np.any(el[..., 0] <= 0):
        raise ParameterError(f"{field}.a", "semi-major axis must be positive (elliptic orbits only)")
    if np.any((el[..., 1] < 0) | (el[..., 1] >= 1)):
        raise ParameterError(f"{field}.e", "eccentricity must be in [0, 1) (elliptic orbits only)")
    return el


def true_from_eccentric(E, e):
    r"""True anomaly of the eccentric anomaly, in the same revolution as E.

    :math:`f = E + 2\arctan\frac{\beta\sin E}{1 - \beta\cos E}`, :math:`\beta = e/(1 + \eta)`,
    the exact form of :math:`\tan(f/2) = \sqrt{(1+e)/(1-e)}\tan(E/2)` that keeps f - E accurate
    for near-circular orbits and has no branch cut.
    """
    E, e = np.asarray(E, dtype=float), np.asarray(e, dtype=float)
    beta = e / (1.0 + np.sqrt((1.0 - e) * (1.0 + e)))
    return E + 2.0 * np.arctan(beta * np.sin(E) / (1.0 - beta * np.cos(E)))


def eccentric_from_true(f, e):
    r"""Eccentric anomaly of the true anomaly, :math:`E = f - 2\arctan\frac{\beta\sin f}{1 + \beta\cos f}`."""
    f, e = np.asarray(f, dtype=float), np.asarray(e, dtype=float)
    beta = e / (1.0 + np.sqrt((1.0 - e) * (1.0 + e)))
    return f - 2.0 * np.arctan(beta * np.sin(f) / (1.0 + beta * np.cos(f)))


def true_anomaly(M, e):
    """True anomaly f(M, e) through Kepler's equation (the dependence f = f(M, e) of Eq. 42)."""
    return true_from_eccentric(kepler_eccentric_anomaly(M, e), e)


def mean_anomaly(f, e):
    """Mean anomaly M = E - e sin E of the true anomaly f."""
    E = eccentric_from_true(f, e)
    return E - np.asarray(e, dtype=float) * np.sin(E)


def _c1(angle):
    """Single-axis rotation [C_1(angle)] as (..., 3, 3)."""
    c, s = np.cos(angle), np.sin(angle)
    one, zero = np.ones_like(c), np.zeros_like(c)
    return np.stack([np.stack([one, zero, zero], -1),
                     np.stack([zero, c, s], -1),
                     np.stack([zero, -s, c], -1)], -2)


def _c3(angle):
    """Single-axis rotation [C_3(angle)] as (..., 3, 3)."""
    c, s = np.cos(angle), np.sin(angle)
    one, zero = np.ones_like(c), np.zeros_like(c)
    return np.stack([np.stack([c, s, zero], -1),
                     np.stack([-s, c, zero], -1),
                     np.stack([zero, zero, one], -1)], -2)


def rotation_matrix(raan, inc, argp):
    r"""Perifocal-to-inertial rotation :math:`[C(\Omega, i, \omega)] = [C_3(-\Omega)][C_1(-i)][C_3(-\omega)]` (Eq. 43).

    Returns an array of shape (..., 3, 3).
    """
    raan, inc, argp = (np.asarray(x, dtype=float) for x in (raan, inc, argp))
    return _c3(-raan) @ _c1(-inc) @ _c3(-argp)


def elements_to_state(elements, mu=MU_EARTH):
    r"""Inertial state :math:`X = (\mathbf R, \dot{\mathbf R}) = \Gamma(\boldsymbol\alpha)` (Eqs. 40-43).

    .. math::

        \mathbf R = \varrho\,[C]\begin{pmatrix}\cos f\\ \sin f\\ 0\end{pmatrix},\qquad
        \dot{\mathbf R} = \sqrt{\mu/p}\,[C]\begin{pmatrix}-\sin f\\ e + \cos f\\ 0\end{pmatrix},\qquad
        \varrho = \frac{p}{1 + e\cos f},\ p = a(1 - e^2),\ f = f(M, e)

    Parameters
    ----------
    elements : array_like, (..., 6)
        (a, e, i, raan, argp, M) in m and rad.
    mu : float
        Gravitational parameter [m^3/s^2].

    Returns
    -------
    ndarray, (..., 6)
        (R [m], Rdot [m/s]).

    Examples
    --------
    Vallado (2013), Example 2-6: p = 11067.790 km, e = 0.83285, i = 87.87 deg, Omega = 227.89 deg,
    omega = 53.38 deg, f = 92.335 deg give R = (6525.368, 6861.532, 6449.119) km.
    """
    el = check_elements(elements)
    a, e, inc, raan, argp, M = np.moveaxis(el, -1, 0)
    f = true_anomaly(M, e)
    p = a * (1.0 - e) * (1.0 + e)
    rho = p / (1.0 + e * np.cos(f))
    C = rotation_matrix(raan, inc, argp)
    zero = np.zeros_like(f)
    pos = (rho[..., None] * np.stack([np.cos(f), np.sin(f), zero], -1))[..., None]
    vel = (np.sqrt(mu / p)[..., None] * np.stack([-np.sin(f), e + np.cos(f), zero], -1))[..., None]
    return np.concatenate([(C @ pos)[..., 0], (C @ vel)[..., 0]], axis=-1)


def state_to_elements(state, mu=MU_EARTH):
    r"""Osculating classical elements of inertial states, the inverse of `elements_to_state`.

    The argument of latitude :math:`\theta = \omega + f` is measured in the orbit plane from the
    ascending node; omega from the eccentricity vector; f = theta - omega. Conventions where an
    angle is undefined: a circular orbit (e at round-off level, below 32 eps) has omega = 0 (M is
    then the mean argument of latitude), an equatorial orbit (i = 0 or pi) has raan = 0. Near these
    cases omega and M, or raan and omega, are individually ill-conditioned but omega + M (resp.
    raan + omega) stays accurate.

    Parameters
    ----------
    state : array_like, (..., 6)
        (R [m], Rdot [m/s]).

    Returns
    -------
    ndarray, (..., 6)
        (a, e, i, raan, argp, M); i in [0, pi], the other angles in (-pi, pi].

    Raises
    ------
    ParameterError
        If a state is not on an elliptic orbit (zero angular momentum, parabolic or hyperbolic).

    Examples
    --------
    Curtis (2014), Example 4.3: R = (-6045, -3490, 2500) km, V = (-3.457, 6.618, 2.533) km/s
    (mu = 398600 km^3/s^2) give e = 0.1712, i = 153.2 deg, raan = 255.3 deg, argp = 20.07 deg.
    """
    x = np.asarray(state, dtype=float)
    if x.shape[-1:] != (6,):
        raise ParameterError("state", f"must have 6 components (R, Rdot), got shape {x.shape}")
    R, V = x[..., :3], x[..., 3:]
    r = np.linalg.norm(R, axis=-1)
    v2 = np.sum(V * V, axis=-1)
    h = np.cross(R, V)
    hn = np.linalg.norm(h, axis=-1)
    inv_a = 2.0 / r - v2 / mu
    if np.any(hn <= 0) or np.any(inv_a <= 0):
        raise ParameterError("state", "not an elliptic orbit (rectilinear, parabolic or hyperbolic)")
    a = 1.0 / inv_a
    e_vec = ((v2 - mu / r)[..., None] * R - np.sum(R * V, axis=-1)[..., None] * V) / mu
    h_hat = h / hn[..., None]
    inc = np.arctan2(np.hypot(h[..., 0], h[..., 1]), h[..., 2])
    node = np.stack([-h[..., 1], h[..., 0], np.zeros_like(hn)], -1)
    node_n = np.linalg.norm(node, axis=-1)
    equatorial = node_n <= 16.0 * EPS * hn
    n_hat = np.where(equatorial[..., None], np.array([1.0, 0.0, 0.0]),
                     node / np.where(equatorial, 1.0, node_n)[..., None])
    m_hat = np.cross(h_hat, n_hat)
    raan = np.where(equatorial, 0.0, np.arctan2(n_hat[..., 1], n_hat[..., 0]))
    theta = np.arctan2(np.sum(R * m_hat, -1), np.sum(R * n_hat, -1))
    e = np.linalg.norm(e_vec, axis=-1)
    # an eccentricity vector at round-off level has no direction: treat the orbit as circular
    argp = np.where(e > 32.0 * EPS, np.arctan2(np.sum(e_vec * m_hat, -1), np.sum(e_vec * n_hat, -1)), 0.0)
    f = theta - argp
    M = mean_anomaly(f, e)
    return np.stack([a, e, inc, wrap_angle(raan), wrap_angle(argp), wrap_angle(M)], axis=-1)


def _dcos(x, d):
    """cos(x + d) - cos(x) without cancellation."""
    return -2.0 * np.sin(x + 0.5 * d) * np.sin(0.5 * d)


def _dsin(x, d):
    """sin(x + d) - sin(x) without cancellation."""
    return 2.0 * np.cos(x + 0.5 * d) * np.sin(0.5 * d)


def _rotation_offsets(angle, d, axis):
    """(C_axis(-(angle + d)), C_axis(-(angle + d)) - C_axis(-angle)) for axis 1 or 3."""
    rot = _c1 if axis == 1 else _c3
    # C_k(-x) entries are cos x and +-sin x; their differences come from _dcos/_dsin
    dc, ds = _dcos(angle, d), _dsin(angle, d)
    zero = np.zeros_like(dc)
    if axis == 1:
        diff = np.stack([np.stack([zero, zero, zero], -1),
                         np.stack([zero, dc, -ds], -1),
                         np.stack([zero, ds, dc], -1)], -2)
    else:
        diff = np.stack([np.stack([dc, -ds, zero], -1),
                         np.stack([ds, dc, zero], -1),
                         np.stack([zero, zero, zero], -1)], -2)
    return rot(-(angle + d)), diff


def _kepler_offset(E0, e0, de, dM):
    r"""dE = E(M + dM, e + de) - E(M, e) from the difference of Kepler's equations.

    Solves :math:`\delta E - (e+\delta e)[\sin(E_0 + \delta E) - \sin E_0] - \delta e \sin E_0 = \delta M`
    for the scaled unknown dE / s (s its first-order size), so the tolerance is relative.
    """
    e1 = e0 + de
    lin = (dM + de * np.sin(E0)) / (1.0 - e1 * np.cos(E0))
    s = np.where(lin != 0, np.abs(lin), 1.0)

    def g(u, E0, e1, de, dM, s):
        return s * u - e1 * _dsin(E0, s * u) - de * np.sin(E0) - dM

    def g1(u, E0, e1, de, dM, s):
        return s * (1.0 - e1 * np.cos(E0 + s * u))

    def g2(u, E0, e1, de, dM, s):
        return s * s * e1 * np.sin(E0 + s * u)

    u = solve_scalar_equations(g, g1, g2, lin / s, np.broadcast_arrays(E0, e1, de, dM, s), 8.0 * EPS, "Kepler offset")
    return s * u


def state_offset(elements, d_elements, mu=MU_EARTH):
    r"""State offset :math:`\Gamma(\boldsymbol\alpha + \delta\boldsymbol\alpha) - \Gamma(\boldsymbol\alpha)`
    computed from the differences themselves, free of cancellation.

    Uses the eccentric-anomaly form of Eq. (41), :math:`\boldsymbol\xi = (a(\cos E - e),\ a\eta\sin E, 0)`,
    :math:`\dot{\boldsymbol\xi} = \frac{\sqrt{\mu a}}{r}(-\sin E,\ \eta\cos E, 0)`, and writes every
    difference of products and of trigonometric functions exactly
    (:math:`\cos(x + d) - \cos x = -2\sin(x + d/2)\sin(d/2)`, ...), with the eccentric-anomaly offset
    from the difference of the two Kepler equations. The result has the relative precision of the
    offset, not of the states (a 1000 m offset of a 7000 km orbit to ~1e-13 m).

    Parameters
    ----------
    elements : array_like, (..., 6)
        Reference element sets alpha.
    d_elements : array_like, (..., 6)
        Differences delta alpha (broadcast against ``elements``).

    Returns
    -------
    ndarray, (..., 6)
        (delta R [m], delta Rdot [m/s]).
    """
    el = check_elements(elements)
    d = np.asarray(d_elements, dtype=float)
    el, d = np.broadcast_arrays(el, d)
    check_elements(el + d, "elements + d_elements")
    a0, e0, i0, O0, w0, M0 = np.moveaxis(el, -1, 0)
    da, de, di, dO, dw, dM = np.moveaxis(d, -1, 0)
    a1, e1 = a0 + da, e0 + de

    E0 = kepler_eccentric_anomaly(M0, e0)
    dE = _kepler_offset(E0, e0, de, dM)
    E1 = E0 + dE
    dcosE, dsinE = _dcos(E0, dE), _dsin(E0, dE)

    eta0 = np.sqrt((1.0 - e0) * (1.0 + e0))
    eta1 = np.sqrt((1.0 - e1) * (1.0 + e1))
    deta = -de * (e0 + e1) / (eta0 + eta1)

    zero = np.zeros_like(a0)
    xi0 = np.stack([a0 * (np.cos(E0) - e0), a0 * eta0 * np.sin(E0), zero], -1)
    dxi = np.stack([da * (np.cos(E1) - e1) + a0 * (dcosE - de),
                    da * eta1 * np.sin(E1) + a0 * (deta * np.sin(E1) + eta0 * dsinE), zero], -1)

    s0 = np.sqrt(mu / a0)
    ds = -np.sqrt(mu) * da / (np.sqrt(a0 * a1) * (np.sqrt(a0) + np.sqrt(a1)))
    D0 = 1.0 - e0 * np.cos(E0)
    D1 = 1.0 - e1 * np.cos(E1)
    dD = -(de * np.cos(E1) + e0 * dcosE)
    k0 = s0 / D0
    dk = (ds * D0 - s0 * dD) / (D0 * D1)
    g0 = np.stack([-np.sin(E0), eta0 * np.cos(E0), zero], -1)
    g1 = np.stack([-np.sin(E1), eta1 * np.cos(E1), zero], -1)
    dg = np.stack([-dsinE, deta * np.cos(E1) + eta0 * dcosE, zero], -1)
    vxi0 = k0[..., None] * g0
    dvxi = dk[..., None] * g1 + k0[..., None] * dg

    A1, dA = _rotation_offsets(O0, dO, 3)
    B1, dB = _rotation_offsets(i0, di, 1)
    W1, dW = _rotation_offsets(w0, dw, 3)
    A0, B0 = A1 - dA, B1 - dB
    C1 = A1 @ B1 @ W1
    dC = dA @ B1 @ W1 + A0 @ dB @ W1 + A0 @ B0 @ dW

    def apply(m, v):
        return (m @ v[..., None])[..., 0]

    dR = apply(C1, dxi) + apply(dC, xi0)
    dV = apply(C1, dvxi) + apply(dC, vxi0)
    return np.concatenate([dR, dV], axis=-1)
