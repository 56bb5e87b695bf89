r"""Angular momentum and the OEB of an N-craft charged formation (Schaub & Kim 2004, Sec. IV).

N point masses with time-varying charges :math:`q_i(t)` orbit the Earth (point mass, optionally
J2) and push on each other with Coulomb forces (optionally Debye-shielded,
`lincoulomb.coulomb.debye_factor`):

.. math:: m_i\ddot{\mathbf R}_i = m_i\,\mathbf g(\mathbf R_i) + \sum_{j\ne i} k_c\,\frac{q_i q_j\,f(d_{ij})}{d_{ij}^3}(\mathbf R_i - \mathbf R_j)

The Coulomb forces are internal and central, so they cancel in the total force and torque:
the total inertial angular momentum :math:`\mathbf H = \sum_i m_i \mathbf R_i\times\dot{\mathbf R}_i` (Eq. 31)
changes only by the gravity torque :math:`\boldsymbol\tau_g = \sum_i m_i\mathbf R_i\times\mathbf g(\mathbf R_i)`,
which vanishes for a point-mass Earth and not with J2. `simulate_formation` integrates
:math:`\boldsymbol\tau_g`, the total Coulomb torque and each craft's Coulomb torque about the Earth's
centre as quadratures beside the states, so :math:`\mathbf H(t) - \mathbf H(0) - \int\boldsymbol\tau_g\,dt`
measures how well the claim holds.

It also takes the osculating elements of every craft and of the Cartesian barycenter and forms
:math:`\mathbf S(t) = \frac1M\sum_i m_i(\boldsymbol\alpha_i - \boldsymbol\alpha_{CB})` (Eq. 30 with the CB
as reference): its first-order part is the Jacobian of Gamma^-1 applied to
:math:`\sum_i m_i(\mathbf r_i, \mathbf v_i) = 0`, so S is of second order in the separations whatever the
charges do. `oeb_scaling` shows it: scaling every relative position and velocity by s and the
charges by :math:`s^{3/2}` keeps the relative motion self-similar to first order, and S grows as
:math:`s^2` while the element differences grow as s.

Numerics. The craft are 6.7e6 m from the Earth and tens of metres apart, so the state is the
barycenter (R_c, V_c) plus the relative vectors r_i = R_i - R_c (r_i, v_i), each block in its own
canonical unit (a and a n for the barycenter, the largest initial separation l and l n for the
relative vectors, time n t), and the differential point-mass gravity uses Battin's form

.. math:: \mathbf g(\mathbf R + \mathbf r) - \mathbf g(\mathbf R) = -\frac{\mu}{|\mathbf R + \mathbf r|^3}\left[\mathbf r - F(q)\,\mathbf R\right],
          \quad q = \frac{\mathbf r\cdot(2\mathbf R + \mathbf r)}{R^2},\quad F(q) = \frac{q(3 + 3q + q^2)}{1 + (1 + q)^{3/2}}

which forms no difference of nearly equal numbers. The integrator is CasADi's CVODES (Adams).
"""

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ..core.constants import J2_EARTH, MU_EARTH, R_EARTH
from ..core.coulomb import debye_factor
from ..core.fmt import brief
from ..core.history import TimeHistory
from ..core.integrate import COLLISION_FRACTION, check_collision, check_finite, integrator, solve
from .deviation import element_barycenter_residual
from .params import ChargedFormation
from .elements import ELEMENT_NAMES, check_elements, element_differences, elements_to_state, state_to_elements

__all__ = ["ChargedFormation", "SIGNALS", "formation_summary", "ScalingResult",
           "initial_relative_states", "charges_at", "simulate_formation", "oeb_scaling"]



def _hill_frame(state):
    """Rows x (radial), y (along-track), z (orbit normal) of the Hill frame, and its rate |h|/r^2."""
    R, V = state[:3], state[3:]
    h = np.cross(R, V)
    x = R / np.linalg.norm(R)
    z = h / np.linalg.norm(h)
    return np.array([x, np.cross(z, x), z]), np.linalg.norm(h) / np.dot(R, R)


def initial_relative_states(chief, formation, scale=1.0, mu=MU_EARTH):
    """Inertial barycenter state and relative vectors at t = 0.

    Returns
    -------
    barycenter : ndarray, (6,)
        Gamma(chief): the chief elements are the CB's osculating elements at t = 0.
    r, v : ndarray, (N, 3)
        Inertial relative positions and velocities, with sum m_i r_i = sum m_i v_i = 0.
    """
    chief = check_elements(chief, "chief")
    X = elements_to_state(chief, mu)
    HN, rate = _hill_frame(X)
    m = np.array(formation.masses)
    pos = scale * np.array(formation.positions)
    if formation.velocities is None:
        n = np.sqrt(mu / chief[0]**3)
        vel = np.zeros_like(pos)
        vel[:, 1] = -2.0 * n * pos[:, 0]
    else:
        vel = scale * np.array(formation.velocities)
    r = pos @ HN
    v = vel @ HN + np.cross(rate * HN[2], r)
    r -= m @ r / m.sum()
    v -= m @ v / m.sum()
    return X, r, v


def charges_at(formation, t, scale=1.0):
    r"""Charges :math:`q_i(t) = s^{3/2} Q_i\cos(2\pi t/P_i + \phi_i)` [C], shape (len(t), N)."""
    t = np.asarray(t, dtype=float)[..., None]
    amp = scale**1.5 * np.array(formation.charge_amplitudes)
    return amp * np.cos(2 * np.pi * t / np.array(formation.charge_periods) + np.array(formation.charge_phases))


def _gravity(R, mu, j2):
    """Point-mass plus optional J2 acceleration (CasADi)."""
    r2 = ca.dot(R, R)
    r = ca.sqrt(r2)
    g = -mu * R / (r2 * r)
    return g + _j2(R, mu) if j2 else g


def _j2(R, mu):
    r2 = ca.dot(R, R)
    r = ca.sqrt(r2)
    k = -1.5 * J2_EARTH * mu * R_EARTH**2 / (r2 * r2 * r)
    z2 = R[2]**2 / r2
    return k * ca.vertcat(R[0] * (1 - 5 * z2), R[1] * (1 - 5 * z2), R[2] * (3 - 5 * z2))


def _differential_gravity(R, r, mu, j2):
    """g(R + r) - g(R) without cancellation (Battin's F(q) for the point mass)."""
    rho = R + r
    q = ca.dot(r, 2 * R + r) / ca.dot(R, R)
    F = q * (3 + 3 * q + q**2) / (1 + (1 + q)**1.5)
    rho3 = ca.dot(rho, rho)**1.5
    dg = -mu / rho3 * (r - F * R)
    return dg + (_j2(rho, mu) - _j2(R, mu)) if j2 else dg


def _build(formation, chief, scale, mu):
    """CasADi CVODES integrator of the scaled barycenter-plus-relative state, with torque quadratures."""
    N = formation.size
    m = np.array(formation.masses)
    M = m.sum()
    a = float(chief[0])
    n = np.sqrt(mu / a**3)
    ell = scale * max(np.linalg.norm(np.array(formation.positions), axis=1))
    x = ca.SX.sym("x", 6 + 6 * N)
    tau = ca.SX.sym("tau")
    p = ca.SX.sym("q_amplitude", N)
    t = tau / n
    Rc, Vc = a * x[0:3], a * n * x[3:6]
    r = [ell * x[6 + 6 * i: 9 + 6 * i] for i in range(N)]
    v = [ell * n * x[9 + 6 * i: 12 + 6 * i] for i in range(N)]
    q = [p[i] * ca.cos(2 * np.pi * t / formation.charge_periods[i] + formation.charge_phases[i]) for i in range(N)]

    g0 = _gravity(Rc, mu, formation.j2)
    dg = [_differential_gravity(Rc, r[i], mu, formation.j2) for i in range(N)]
    mean_dg = sum(m[i] * dg[i] for i in range(N)) / M
    force = [ca.SX.zeros(3) for _ in range(N)]
    for i in range(N):
        for j in range(i + 1, N):
            d = r[i] - r[j]
            dist = ca.sqrt(ca.dot(d, d))
            fij = formation.coulomb_constant * q[i] * q[j] * debye_factor(dist, formation.debye_length) / dist**3 * d
            force[i] += fij
            force[j] -= fij
    Rdd = g0 + mean_dg
    ode = [Vc / (a * n), Rdd / (a * n**2)]
    for i in range(N):
        ode += [v[i] / (ell * n), (dg[i] - mean_dg + force[i] / m[i]) / (ell * n**2)]

    R_i = [Rc + r[i] for i in range(N)]
    tau_gravity = sum(m[i] * ca.cross(R_i[i], g0 + dg[i]) for i in range(N))
    tau_coulomb = [ca.cross(R_i[i], force[i]) for i in range(N)]
    quad = ca.vertcat(tau_gravity, sum(tau_coulomb), *tau_coulomb) / n

    grid = np.linspace(0.0, 2 * np.pi * formation.orbits, int(formation.samples))
    dae = {"x": x, "t": tau, "p": p, "ode": ca.vertcat(*ode), "quad": quad}
    flow = integrator("charged_formation", dae, grid[1:], rel_tol=1e-13, abs_tol=1e-13, max_steps=1_000_000)
    return flow, grid / n, a, n, ell


#: The signals of a charged formation's history: name -> (unit, label).
SIGNALS = {"barycenter": ("m, m/s", "CB state (R_c, V_c)"), "r": ("m", "relative positions"),
           "v": ("m/s", "relative velocities"), "charges": ("C", "charges"),
           "H": ("kg m²/s", "total angular momentum (Eq. 31)"), "H_cb": ("kg m²/s", "angular momentum of the CB (Eq. 37)"),
           "gravity_impulse": ("kg m²/s", "∫ gravity torque dt"), "coulomb_impulse": ("kg m²/s", "∫ Coulomb torque dt"),
           "coulomb_craft_impulse": ("kg m²/s", "∫ each craft's Coulomb torque dt"),
           "momentum_residual": ("kg m²/s", "H − H(0) − ∫ gravity torque dt"),
           "cb_elements": ("m, rad", "osculating elements of the CB"),
           "element_differences": ("m, rad", "craft elements − CB elements"), "oeb_sum": ("m, rad", "OEB sum S(t)")}


def formation_summary(history):
    """Scalar measures of a charged formation's run (norms maximised over time)."""

    def peak(x):
        return float(np.max(np.linalg.norm(x, axis=-1)))

    h = history
    d_first = h.element_differences - h.element_differences[0]
    gaps = np.linalg.norm(h.r[:, :, None, :] - h.r[:, None, :, :], axis=-1)
    iu = np.triu_indices(h.r.shape[1], 1)
    return {
        "H0_kg_m2_s": float(np.linalg.norm(h.H[0])),
        "max_momentum_residual_kg_m2_s": peak(h.momentum_residual),
        "max_gravity_impulse_kg_m2_s": peak(h.gravity_impulse),
        "max_coulomb_impulse_kg_m2_s": peak(h.coulomb_impulse),
        "max_craft_coulomb_impulse_kg_m2_s": float(np.max(np.linalg.norm(h.coulomb_craft_impulse, axis=-1))),
        "max_H_minus_H_cb_kg_m2_s": peak(h.H - h.H_cb),
        "max_abs_oeb_sum": np.max(np.abs(h.oeb_sum), axis=0),
        "max_abs_element_difference": np.max(np.abs(h.element_differences), axis=(0, 1)),
        "max_abs_element_difference_change": np.max(np.abs(d_first), axis=(0, 1)),
        "min_separation_m": float(np.min(gaps[:, iu[0], iu[1]])),
        "max_separation_m": float(np.max(gaps[:, iu[0], iu[1]])),
        "max_abs_charge_C": float(np.max(np.abs(h.charges))),
    }


def simulate_formation(chief, formation, scale=1.0, mu=MU_EARTH, collision_fraction=COLLISION_FRACTION):
    """Integrate the charged formation with CasADi/CVODES and evaluate momentum and OEB measures.

    Parameters
    ----------
    chief : array_like, (6,)
        Osculating elements of the CB at t = 0 [m, rad].
    formation : ChargedFormation
    scale : float
        Separation scale s (relative states times s, charges times s^1.5).
    collision_fraction : float
        Two craft have collided when they come closer than this fraction of their
        smallest initial separation (`lincoulomb.core.integrate.COLLISION_FRACTION`).

    Returns
    -------
    TimeHistory
        At the output times [s] (T of them, N craft): the states ``barycenter`` (T, 6) (R_c, V_c),
        ``r``, ``v`` (T, N, 3) relative to it, the input ``charges`` (T, N) [C], and the outputs ``H``,
        ``H_cb`` (total angular momentum, Eq. 31, and that of the CB, M R_c x V_c, Eq. 37), the time
        integrals ``gravity_impulse``, ``coulomb_impulse`` (T, 3) and ``coulomb_craft_impulse`` (T, N, 3)
        of the torques, ``momentum_residual`` = H - H(0) - the gravity impulse (zero when the Coulomb
        forces are internal), ``cb_elements`` (T, 6), ``element_differences`` (T, N, 6) (angles
        wrapped) and ``oeb_sum`` (T, 6), S(t) = (1/M) sum m_i delta alpha_i (module docstring).

    Raises
    ------
    SimulationError
        If the integrator fails, the state stops being finite, or two craft collide.
    """
    chief = check_elements(chief, "chief").astype(float)
    N = formation.size
    m = np.array(formation.masses)
    flow, t, a, n, ell = _build(formation, chief, scale, mu)
    X0, r0, v0 = initial_relative_states(chief, formation, scale, mu)
    x0 = np.concatenate([X0[:3] / a, X0[3:] / (a * n)] + [np.concatenate([r0[i] / ell, v0[i] / (ell * n)])
                                                         for i in range(N)])
    amplitudes = scale**1.5 * np.array(formation.charge_amplitudes)
    out = solve(flow, what="charged-formation", x0=x0, p=amplitudes)
    orbits = t / (2 * np.pi / n)
    xs = check_finite(np.column_stack([x0, out["xf"]]), orbits, " orbits").T
    qs = check_finite(np.column_stack([np.zeros(3 * N + 6), out["qf"]]), orbits, " orbits", "torque integral").T

    cb = np.concatenate([a * xs[:, 0:3], a * n * xs[:, 3:6]], axis=1)
    blocks = xs[:, 6:].reshape(len(t), N, 6)
    r, v = ell * blocks[:, :, :3], ell * n * blocks[:, :, 3:]
    gaps = np.linalg.norm(r[:, :, None, :] - r[:, None, :, :], axis=-1)
    iu = np.triu_indices(N, 1)
    check_collision(gaps[:, iu[0], iu[1]], np.min(gaps[0, iu[0], iu[1]]), orbits, " orbits", collision_fraction)

    M = m.sum()
    H_cb = M * np.cross(cb[:, :3], cb[:, 3:])
    H = H_cb + np.einsum("i,tij->tj", m, np.cross(r, v))
    craft = np.concatenate([cb[:, None, :3] + r, cb[:, None, 3:] + v], axis=-1)
    cb_el = state_to_elements(cb, mu)
    craft_el = state_to_elements(craft, mu)
    diffs = element_differences(craft_el, cb_el[:, None, :])
    signals = {"barycenter": cb, "r": r, "v": v, "charges": charges_at(formation, t, scale), "H": H, "H_cb": H_cb,
               "gravity_impulse": qs[:, 0:3], "coulomb_impulse": qs[:, 3:6],
               "coulomb_craft_impulse": qs[:, 6:].reshape(len(t), N, 3), "momentum_residual": H - H[0] - qs[:, 0:3],
               "cb_elements": cb_el, "element_differences": diffs,
               "oeb_sum": element_barycenter_residual(craft_el, m, cb_el)}
    return TimeHistory(t, signals, {k: u for k, (u, _) in SIGNALS.items()}, state_names=("barycenter", "r", "v"),
                       input_names=("charges",), labels={k: label for k, (_, label) in SIGNALS.items()},
                       period=2 * np.pi / n, title=f"charged formation, scale {scale:g}")


@dataclass(frozen=True)
class ScalingResult:
    """How the OEB sum S and the element differences grow with the separation scale.

    ``max_abs_oeb_sum`` and ``max_abs_element_difference`` are (len(scales), 6), maximised over time
    (and craft); ``exponents`` are the least-squares slopes of log max|S| against log s (2 expected)
    and ``difference_exponents`` those of the element differences (1 expected).
    """

    scales: np.ndarray
    max_abs_oeb_sum: np.ndarray
    max_abs_element_difference: np.ndarray
    max_H_minus_H_cb: np.ndarray
    max_momentum_residual: np.ndarray
    exponents: np.ndarray
    difference_exponents: np.ndarray
    momentum_exponent: float
    histories: tuple = field(repr=False, default=())     # one TimeHistory per scale, in the order of scales

    def __repr__(self) -> str:
        return brief(self, f"scales {', '.join(f'{s:g}' for s in self.scales)}",
                     "OEB sum growth exponents " + ", ".join(f"{k} {v:.3f}" for k, v in zip(ELEMENT_NAMES, self.exponents)),
                     f"H - H_cb exponent {self.momentum_exponent:.3f}")

    def reference(self):
        """(scale, history) of the run nearest scale 1."""
        k = int(np.argmin(np.abs(np.log(self.scales))))
        return float(self.scales[k]), self.histories[k]

    def to_dict(self):
        def per_element(a):
            return {k: a[:, j] for j, k in enumerate(ELEMENT_NAMES)}

        return {
            "scales": self.scales,
            "max_abs_oeb_sum": per_element(self.max_abs_oeb_sum),
            "max_abs_element_difference": per_element(self.max_abs_element_difference),
            "oeb_sum_exponents": dict(zip(ELEMENT_NAMES, self.exponents)),
            "element_difference_exponents": dict(zip(ELEMENT_NAMES, self.difference_exponents)),
            "max_H_minus_H_cb_kg_m2_s": self.max_H_minus_H_cb,
            "H_minus_H_cb_exponent": self.momentum_exponent,
            "max_momentum_residual_kg_m2_s": self.max_momentum_residual,
        }


def _slope(s, y):
    return float(np.polyfit(np.log(s), np.log(y), 1)[0])


def oeb_scaling(chief, formation, mu=MU_EARTH):
    """Run `simulate_formation` at each of ``formation.scales`` and fit the growth exponents.

    Returns
    -------
    ScalingResult
    """
    scales = np.array(formation.scales)
    runs = tuple(simulate_formation(chief, formation, s, mu) for s in scales)
    sums = np.array([np.max(np.abs(h.oeb_sum), axis=0) for h in runs])
    diffs = np.array([np.max(np.abs(h.element_differences), axis=(0, 1)) for h in runs])
    hc = np.array([np.max(np.linalg.norm(h.H - h.H_cb, axis=-1)) for h in runs])
    res = np.array([np.max(np.linalg.norm(h.momentum_residual, axis=-1)) for h in runs])
    return ScalingResult(scales, sums, diffs, hc, res,
                         np.array([_slope(scales, sums[:, j]) for j in range(6)]),
                         np.array([_slope(scales, diffs[:, j]) for j in range(6)]),
                         _slope(scales, hc), runs)
