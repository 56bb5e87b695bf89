r"""What charges can and cannot do to a spinning three-craft shape, and the LQR that holds it.

Controllability (`controllability`). Coulomb forces are internal: they cannot
change the total linear momentum (removed already by the relative state and the
fixed centre of mass) nor the angular momentum :math:`\mathbf H`. In the frame
spinning at n the linearized :math:`\delta H_z` is a left null vector of
:math:`[A\ \ B]` (PBH rank deficiency at :math:`\lambda = 0`), and
:math:`(\delta H_x, \delta H_y)`, the tilt of the spin plane, which rotates at
-n in that frame, are left eigenvectors of :math:`\lambda = \pm i` orthogonal
to B. At the collinear design every Coulomb force lies along the line, so
:math:`\partial\ddot z/\partial Q = 0`: the whole out-of-plane block (rigid tilt
at :math:`\pm i` *and* the out-of-plane bending at :math:`\pm i\omega_b`) is
uncontrollable at first order, like the out-of-plane :math:`\theta` of Natarajan &
Schaub's two-craft tether. The shape is therefore controllable in the plane only
(both separations and the in-plane bend). The spin phase is a symmetry, not an
uncontrollable mode: it lies in the controllable subspace (a shape excursion
changes the spin for a while), but no shape coordinate depends on it, so the law
leaves it alone.

Reduction (`reduced_model`). In the shape coordinates
:math:`y = (r_{12}, r_{23}, \beta, \dot r_{12}, \dot r_{23}, \dot\beta, \varphi, H_z, \dots)`
(`lincoulomb.invariant.plant.COORDINATES`) the phase column of :math:`TAT^{-1}`
and the :math:`H_z` row vanish (checked, not assumed), so the six in-plane shape
coordinates obey

.. math:: \dot z = A_r z + B_r\,\delta p + e_H\,\delta H_z

the linear form of the Routhian reduction Hussein & Schaub (2009) use: the phase
is dropped and :math:`\delta H_z` is a constant disturbance.

LQR (`bryson_weights`, `lqr_design`): python-control ``lqr`` on :math:`(A_r, B_r)`,
:math:`J = \int z^TQz + \delta p^TR\,\delta p\,d\tau`. The law runs with
sample-and-hold at the control period, and at P/100 the continuous gain destabilizes
the sampled loop (`sampled_spectral_radius`), so the gain flown is python-control
``dlqr`` on the exact discretization (`sampled_model`: CVODES sensitivities of the
nonlinear flow over one step, equal to ``c2d`` of the reduced model for circular
shapes). Elliptic shapes have a periodic sampled model; three periodic designs:

* `frozen_lqr` (the default): a DARE per phase on the exact one-step map, verified
  by `closed_loop_multipliers` (Floquet multipliers of the periodic closed loop);
* `cyclic_periodic_lqr` (``method = "periodic"``): the exact periodic optimum via
  the 6N-state cyclic reformulation (seconds to tens of seconds);
* `lifted_periodic_lqr`: the one-period lifted DARE. Right where well posed, but
  here the open loop grows by 3e6 and the optimal closed loop shrinks by ~1e-30 per
  period, and SciPy's DARE fails ("symplectic pencil ... too close to the unit
  circle"); kept to show why it is not used.
"""

import math
from dataclasses import dataclass

import control as ct
import numpy as np

from ..core.errors import ParameterError, SimulationError
from .plant import COORDINATES, HZ, IN_PLANE, OUT_OF_PLANE, PHASE, SHAPE

__all__ = ["Controllability", "controllability", "ReducedModel", "reduced_model", "bryson_weights", "LQRDesign",
           "lqr_design", "SampledModel", "sampled_model", "sampled_spectral_radius", "frozen_lqr",
           "cyclic_periodic_lqr", "lifted_periodic_lqr", "closed_loop_multipliers", "momentum_offset",
           "sampled_momentum_offset", "PAIR_NAMES", "uncontrollable_summary",
           "periodic_controllability"]

#: Names of the product inputs.
PAIR_NAMES = ("Q12", "Q13", "Q23")


def _rank(m, rtol=1e-9):
    sv = np.linalg.svd(m, compute_uv=False)
    return int(np.sum(sv > rtol * sv[0]))


def _group_eigenvalues(values, tol=1e-6):
    groups = []
    for v in values:
        for g in groups:
            if abs(g[0] - v) < tol:
                g.append(v)
                break
        else:
            groups.append([v])
    return [(complex(np.mean(g)), len(g)) for g in groups]


@dataclass(frozen=True)
class Controllability:
    """Kalman and PBH tests of a time-invariant `LinearModel` (see `controllability`).

    Attributes
    ----------
    kalman_rank : int
        Rank of [B, AB, ..., A^11 B].
    modes : list of dict
        Per distinct eigenvalue: ``eigenvalue``, ``multiplicity``, ``pbh_deficiency`` (12 - rank[A - lam I, B])
        and ``left_vectors`` (uncontrollable left eigenvectors in shape coordinates, each a dict
        coordinate -> weight, normalized to the largest weight).
    phase_controllable : bool
        Whether the phase direction lies in the controllable subspace.
    reduced_rank : int
        Kalman rank of the reduced 6-state in-plane shape model.
    """

    kalman_rank: int
    modes: list
    phase_controllable: bool
    reduced_rank: int

    @property
    def uncontrollable(self):
        """The modes with a PBH rank deficiency."""
        return [m for m in self.modes if m["pbh_deficiency"] > 0]


def _name_direction(vector):
    keys = set(vector)
    if keys == {"Hz"}:
        return "angular-momentum level H_z"
    out_of_plane = keys <= {"zeta_s", "zeta_u", "zeta_s'", "zeta_u'"}
    if out_of_plane:
        s, u = complex(vector.get("zeta_s", 0.0)), complex(vector.get("zeta_u", 0.0))
        if abs(s) > 1e-6 and abs(u) > 1e-6 and (s / u).real < 0:
            return "out-of-plane bending"
        return "tilt of the spin plane (H_x, H_y)"
    return "mixed"


def uncontrollable_summary(report):
    """The uncontrollable modes of a `Controllability` as plain dicts: eigenvalue [n], direction name, vector."""
    out = []
    for m in report.uncontrollable:
        for vec in m["left_vectors"]:
            out.append({"eigenvalue": [m["eigenvalue"].real, m["eigenvalue"].imag], "direction": _name_direction(vec),
                        "left_vector": {k: [v.real, v.imag] for k, v in vec.items()}})
    return out


def controllability(model, rtol=1e-9):
    """Kalman rank and PBH test of a time-invariant `lincoulomb.invariant.linearize.LinearModel`.

    PBH: mode lambda is uncontrollable when rank [A - lambda I, B] < 12; the left null
    vectors w (w^H A = lambda w^H, w^H B = 0) are reported in shape coordinates,
    w^H T^-1, so that ``Hz`` or ``zeta_s`` name the direction.
    """
    a, b, t = model.a, model.b_products, model.t
    n = a.shape[0]
    kalman = _rank(ct.ctrb(a, b), rtol)
    modes = []
    t_inv = np.linalg.inv(t)
    for lam, mult in _group_eigenvalues(np.linalg.eigvals(a)):
        lam = complex(round(lam.real, 10), round(lam.imag, 10))
        m = np.hstack([a - lam * np.eye(n), b])
        _, sv, vh = np.linalg.svd(m.conj().T)       # m^H = U S V^H: the null space of m^H is in the last rows of vh
        deficiency = n - int(np.sum(sv > rtol * sv[0]))
        vectors = []
        for k in range(deficiency):
            w_y = vh[-(k + 1)] @ t_inv
            w_y = w_y / w_y[np.argmax(np.abs(w_y))]
            vectors.append({COORDINATES[i]: complex(np.round(w_y[i], 6)) for i in range(n) if abs(w_y[i]) > 1e-6})
        modes.append({"eigenvalue": lam, "multiplicity": mult, "pbh_deficiency": deficiency, "left_vectors": vectors})
    cy = ct.ctrb(model.a_y, model.b_y)
    e_phase = np.zeros(n)
    e_phase[PHASE] = 1.0
    phase_ok = _rank(np.column_stack([cy, e_phase]), rtol) == _rank(cy, rtol)
    red = reduced_model(model)
    return Controllability(kalman, modes, bool(phase_ok), _rank(ct.ctrb(red.a, red.b), rtol))


@dataclass(frozen=True)
class ReducedModel:
    """In-plane shape model dz/dtau = a z + b dp + e_hz dHz (z = shape coordinates minus design, scaled).

    ``residuals`` holds the largest entries the reduction drops, relative (they must be rounding):
    the phase column, the H_z row and the in-plane/out-of-plane coupling.
    """

    a: np.ndarray
    b: np.ndarray
    e_hz: np.ndarray
    residuals: dict

    def ss(self):
        """python-control state space (inputs: the three products; outputs: the six shape coordinates)."""
        return ct.ss(self.a, self.b, np.eye(6), np.zeros((6, 3)), states=list(COORDINATES[SHAPE]),
                     inputs=[f"d{p}" for p in PAIR_NAMES], outputs=list(COORDINATES[SHAPE]))


#: Largest relative entry the reduction may drop (they vanish by symmetry and momentum conservation).
REDUCTION_TOL = 1e-8


def reduced_model(model):
    """Reduce a `LinearModel` to the in-plane shape: drop the phase, keep dH_z as a disturbance.

    Raises
    ------
    SimulationError
        If a dropped coupling is not negligible.
    """
    a_y, b_y = model.a_y, model.b_y
    scale = np.max(np.abs(a_y))
    res = {"phase_column": float(np.max(np.abs(a_y[:, PHASE])) / scale),
           "hz_row": float(max(np.max(np.abs(a_y[HZ])) / scale, np.max(np.abs(b_y[HZ])) / np.max(np.abs(b_y)))),
           "in_out_coupling": float(max(np.max(np.abs(a_y[IN_PLANE, OUT_OF_PLANE])),
                                        np.max(np.abs(a_y[OUT_OF_PLANE, IN_PLANE]))) / scale),
           "out_of_plane_input": float(np.max(np.abs(b_y[OUT_OF_PLANE])) / np.max(np.abs(b_y)))}
    if max(res.values()) > REDUCTION_TOL:
        raise SimulationError(f"the shape reduction drops non-negligible terms: {res}")
    return ReducedModel(a_y[SHAPE, SHAPE].copy(), b_y[SHAPE].copy(), a_y[SHAPE, HZ].copy(), res)


def bryson_weights(plant, separation_error, charge_margin):
    r"""Bryson's-rule weights of the reduced shape model.

    Parameters
    ----------
    plant : ShapePlant
    separation_error : float
        Allowed error of r12 and r23 [m], and allowed distance of craft 2 from the line 1-3 [m].
    charge_margin : float
        Allowed charge change as a fraction of the largest design charge; each product
        :math:`Q_{ij} = q_iq_j` may then change by :math:`\mu\max|q|\,(|q_i| + |q_j|)`.

    Returns
    -------
    q : ndarray (6, 6)
        diag(1/dr^2, 1/dr^2, 1/dbeta^2, 0, 0, 0) in scaled units, dr = separation_error / r12 and
        :math:`d\beta = e\,(r_{12} + r_{23})/(r_{12} r_{23})` (the bend that puts craft 2 ``e`` off the line).
    r : ndarray (3, 3)
        diag(1/dp_ij^2) for the product input in units of ``plant.product_scale``.
    """
    r12, r23 = plant.shape.separations
    dr = separation_error / plant.length
    dbeta = separation_error * (r12 + r23) / (r12 * r23)
    q = np.diag([1 / dr**2, 1 / dr**2, 1 / dbeta**2, 0.0, 0.0, 0.0])
    charges = np.abs(plant.charges)
    dq = charge_margin * charges.max()
    dp = np.array([dq * (charges[i] + charges[j]) for i, j in ((0, 1), (0, 2), (1, 2))]) / plant.product_scale
    return q, np.diag(1 / dp**2)


@dataclass(frozen=True)
class LQRDesign:
    """Continuous LQR on the reduced model: dp = -K z (product input units, scaled shape coordinates)."""

    gain: np.ndarray
    riccati: np.ndarray
    poles: np.ndarray

    @property
    def slowest_decay(self):
        """Smallest -Re(pole) [units of n]."""
        return float(-np.max(self.poles.real))


def lqr_design(reduced, q, r):
    """python-control ``lqr`` on (A_r, B_r), J = int z'Qz + dp'R dp; poles in units of n."""
    k, s, _ = ct.lqr(reduced.a, reduced.b, q, r)
    k = np.asarray(k)
    return LQRDesign(k, np.asarray(s), np.linalg.eigvals(reduced.a - reduced.b @ k))


@dataclass(frozen=True)
class SampledModel:
    """Exact zero-order-hold discretization of the reduced shape model over one control step, at each phase.

    Attributes
    ----------
    f, g : ndarray
        (N, 6, 6) and (N, 6, 3): z_{k+1} = F_k z_k + G_k dp_k (one phase for a circular shape).
    e : ndarray
        (N, 6): the dH_z column (the response to an angular-momentum mismatch).
    dt : float
        Control step in units of 1/n.
    steps : int
        Control steps per period.
    residuals : dict
        Largest dropped phase / H_z / out-of-plane terms and the mismatch of the propagated design state.
    f_full, g_full : ndarray
        (N, 12, 12) and (N, 12, 3): the whole one-step maps in shape coordinates (for the controllability
        of the periodic system, `periodic_controllability`).
    """

    f: np.ndarray
    g: np.ndarray
    e: np.ndarray
    dt: float
    steps: int
    residuals: dict
    f_full: np.ndarray
    g_full: np.ndarray

    def periodic(self):
        """(F, G) with one entry per control step of a period (a circular model repeated)."""
        if len(self.f) == self.steps:
            return self.f, self.g
        return np.repeat(self.f, self.steps, axis=0), np.repeat(self.g, self.steps, axis=0)


def _step_sensitivities(plant, dt):
    import casadi as ca

    from ..core.integrate import integrator

    x, p, rhs = plant._sym
    step = integrator("shape_step", {"x": x, "p": p, "ode": rhs}, tf=dt, rel_tol=1e-12, abs_tol=1e-14)
    x0 = ca.MX.sym("x0", 12)
    p0 = ca.MX.sym("p0", 3)
    xf = step(x0=x0, p=p0)["xf"]
    return ca.Function("shape_step_jacobian", [x0, p0], [xf, ca.jacobian(xf, x0), ca.jacobian(xf, p0)],
                       ["x0", "p0"], ["xf", "phi", "gamma"])


def sampled_model(plant, steps):
    r"""Exact discretization of the reduced shape model with a zero-order hold of 2 pi / ``steps``.

    The nonlinear flow over one control step from the design state at :math:`\tau_k` with
    held products is differentiated with CVODES forward sensitivities,
    :math:`\Phi_k = \partial x_{k+1}/\partial x_k`, :math:`\Gamma_k = \partial x_{k+1}/\partial p`;
    in shape coordinates :math:`M_k = T_{k+1}\Phi_kT_k^{-1}`, :math:`G_k = T_{k+1}\Gamma_k`. A circular
    shape has one phase (the design is a fixed point of the spinning frame); an elliptic one
    ``steps`` phases.

    Returns
    -------
    SampledModel
    """
    from ..core.integrate import solve

    dt = 2 * math.pi / steps
    phases = 1 if not plant.shape.elliptic else steps
    tau = np.arange(phases + 1) * dt
    xs = plant.design_state(tau)
    jac = _step_sensitivities(plant, dt)
    ts = [np.array(plant.coordinate_jacobian(xs[:, k])) for k in range(phases + 1)]
    f_list, g_list, e_list, full_f, full_g = [], [], [], [], []
    worst = {"phase_column": 0.0, "hz_row": 0.0, "out_of_plane": 0.0, "design_propagation": 0.0}
    e_hz = np.zeros(12)
    e_hz[HZ] = 1.0
    for k in range(phases):
        out = solve(jac, what="control-step sensitivity", x0=xs[:, k], p0=plant.p0)
        m = ts[k + 1] @ out["phi"] @ np.linalg.inv(ts[k])
        g = ts[k + 1] @ out["gamma"]
        worst["phase_column"] = max(worst["phase_column"], np.max(np.abs(m[SHAPE, PHASE])))
        worst["hz_row"] = max(worst["hz_row"], np.max(np.abs(m[HZ] - e_hz)), np.max(np.abs(g[HZ])))
        worst["out_of_plane"] = max(worst["out_of_plane"], np.max(np.abs(m[IN_PLANE, OUT_OF_PLANE])),
                                    np.max(np.abs(g[OUT_OF_PLANE])))
        worst["design_propagation"] = max(worst["design_propagation"],
                                          np.max(np.abs(out["xf"].ravel() - xs[:, k + 1])))
        f_list.append(m[SHAPE, SHAPE])
        g_list.append(g[SHAPE])
        e_list.append(m[SHAPE, HZ])
        full_f.append(m)
        full_g.append(g)
    return SampledModel(np.array(f_list), np.array(g_list), np.array(e_list), dt, steps,
                        {k: float(v) for k, v in worst.items()}, np.array(full_f), np.array(full_g))


def periodic_controllability(model, rtol=1e-9):
    r"""Reachability of the periodic sampled system over one period, and its uncontrollable modes.

    :math:`\mathcal R = [\Phi_{N,1}G_0,\ \Phi_{N,2}G_1,\ \dots,\ G_{N-1}]` with
    :math:`\Phi_{N,k} = M_{N-1}\cdots M_k` (shape coordinates, `SampledModel.f_full`). The
    in-plane and out-of-plane blocks decouple exactly, so the left null space of each block of
    :math:`\mathcal R` is found on its own, and its directions are split into modes by the
    monodromy restricted to it: :math:`w^H\Phi = \mu w^H`.

    Returns
    -------
    dict
        ``reachability_rank`` (of 12), ``reduced_rank`` (of the 6 in-plane shape coordinates) and
        ``modes``: per uncontrollable left eigenvector its ``floquet_multiplier`` ([re, im]),
        ``direction`` and ``left_vector`` (coordinate -> [re, im]).
    """
    f, g = model.f_full, model.g_full
    if len(f) == 1:
        f, g = np.repeat(f, model.steps, axis=0), np.repeat(g, model.steps, axis=0)
    n = f.shape[1]
    cols, mono = [], np.eye(n)
    for k in range(len(f)):
        cols = [f[k] @ c for c in cols] + [g[k]]
        mono = f[k] @ mono
    reach = np.hstack(cols)
    modes = []
    for block in (np.arange(0, 8), np.arange(8, 12)):
        sub = reach[block]
        scale = np.max(np.abs(reach))
        u, sv, _ = np.linalg.svd(sub)
        rank = int(np.sum(sv > rtol * scale))
        null = u[:, rank:]                               # w^H sub = 0 for w in span(null)
        if null.shape[1] == 0:
            continue
        restricted = null.conj().T @ mono[np.ix_(block, block)] @ null    # w^H Phi = mu w^H inside the span
        values, vectors = np.linalg.eig(restricted.T)
        for mu, v in zip(values, vectors.T):
            w = null.conj() @ v
            w = w / w[np.argmax(np.abs(w))]
            vec = {COORDINATES[block[i]]: complex(np.round(w[i], 6)) for i in range(len(block)) if abs(w[i]) > 1e-6}
            modes.append({"floquet_multiplier": [float(mu.real), float(mu.imag)], "direction": _name_direction(vec),
                          "left_vector": {k: [v_.real, v_.imag] for k, v_ in vec.items()}})
    shape_rows = reach[SHAPE]
    sv = np.linalg.svd(shape_rows, compute_uv=False)
    return {"reachability_rank": _rank(reach, rtol), "reduced_rank": int(np.sum(sv > rtol * sv[0])), "modes": modes}


def sampled_spectral_radius(reduced, gain, dt):
    """Spectral radius per step of the continuous gain flown with a zero-order hold of ``dt`` (``c2d``)."""
    sysd = ct.c2d(reduced.ss(), dt, "zoh")
    return float(np.max(np.abs(np.linalg.eigvals(sysd.A - sysd.B @ gain))))


def frozen_lqr(f, g, q, r):
    """Pointwise ("frozen-phase") discrete LQR: python-control ``dlqr(F_k, G_k, Q, R)`` at every phase."""
    return np.array([np.asarray(ct.dlqr(f[k], g[k], q, r)[0]) for k in range(len(f))])


def cyclic_periodic_lqr(f, g, q, r):
    r"""Exact periodic discrete LQR via python-control ``dlqr`` on the cyclic reformulation.

    The N-periodic system is one time-invariant system of dimension 6N whose state stacks
    the phases, :math:`\mathcal A` having the blocks :math:`F_k` at (k+1, k) (Bittanti &
    Colaneri's cyclic lifting). Its DARE solution is block-diagonal with the periodic Riccati
    solutions, and its gain holds the periodic gains :math:`K_k`. Every block is one control
    step, so it is well conditioned, but it costs a 6N-state DARE.

    Returns
    -------
    gains : ndarray (N, 3, 6)
    off_block : float
        Largest entry of the cyclic gain outside its phase blocks (zero in exact arithmetic).
    """
    steps, n, m = g.shape
    a_c = np.zeros((steps * n, steps * n))
    b_c = np.zeros((steps * n, steps * m))
    for k in range(steps):
        k1 = (k + 1) % steps
        a_c[k1 * n:(k1 + 1) * n, k * n:(k + 1) * n] = f[k]
        b_c[k1 * n:(k1 + 1) * n, k * m:(k + 1) * m] = g[k]
    k_c = np.asarray(ct.dlqr(a_c, b_c, np.kron(np.eye(steps), q), np.kron(np.eye(steps), r))[0])
    gains = np.array([k_c[k * m:(k + 1) * m, k * n:(k + 1) * n] for k in range(steps)])
    mask = np.kron(np.eye(steps), np.ones((m, n))).astype(bool)
    return gains, float(np.max(np.abs(k_c[~mask]))) if (~mask).any() else 0.0


def _lift(f, g, q, r, start):
    """One-period lifted system from phase ``start``: z_{k+N} = Phi z_k + Gam U, cost blocks (Q_L, R_L, N_L)."""
    steps, n, m = g.shape
    psi = np.eye(n)
    lam = np.zeros((n, m * steps))
    q_l = np.zeros((n, n))
    n_l = np.zeros((n, m * steps))
    r_l = np.kron(np.eye(steps), r)
    for i in range(steps):
        k = (start + i) % steps
        q_l += psi.T @ q @ psi
        n_l += psi.T @ q @ lam
        r_l += lam.T @ q @ lam
        lam = f[k] @ lam
        lam[:, m * i:m * (i + 1)] += g[k]
        psi = f[k] @ psi
    return psi, lam, 0.5 * (q_l + q_l.T), 0.5 * (r_l + r_l.T), n_l


def lifted_periodic_lqr(f, g, q, r, phases=None):
    r"""Periodic discrete LQR gains by python-control ``dlqr`` on the one-period lifted systems.

    Over one period the periodic system :math:`z_{k+1} = F_kz_k + G_ku_k` from phase k is the
    time-invariant lifted system :math:`z_{k+N} = \Phi z_k + \Gamma U`,
    :math:`U = (u_k,\dots,u_{k+N-1})`, with a per-period cost quadratic in :math:`(z_k, U)` with a
    cross term; the first block row of its DARE gain is the optimal periodic feedback at phase k.
    Correct where well posed; for the invariant shapes (open loop x3e6 and optimal closed loop
    ~x1e-30 per period) SciPy's DARE raises ``LinAlgError`` (symplectic pencil eigenvalues too close
    to the unit circle), which is why the hold law does not use it.

    Returns
    -------
    gains : ndarray (len(phases), 3, 6)
    """
    steps = g.shape[0]
    m = g.shape[2]
    gains = []
    for k in (range(steps) if phases is None else phases):
        phi, gam, q_l, r_l, n_l = _lift(f, g, q, r, k)
        gains.append(np.asarray(ct.dlqr(phi, gam, q_l, r_l, n_l)[0])[:m])
    return np.array(gains)


def closed_loop_multipliers(f, g, gains):
    r"""Floquet multipliers of the periodic sampled closed loop: eigenvalues of :math:`\prod_k (F_k - G_kK_k)`."""
    mono = np.eye(f.shape[1])
    for k in range(len(f)):
        mono = (f[k] - g[k] @ gains[k]) @ mono
    return np.linalg.eigvals(mono)


def momentum_offset(reduced, gain):
    r"""Steady shape offset per unit :math:`\delta H_z` under dp = -K z (continuous): :math:`-(A_r - B_rK)^{-1} e_H`.

    A shape-feedback law cannot remove it: the angular momentum is not controllable, and at
    another level the shape that the law holds is not the design (Hussein & Schaub's
    "neighbourhood").
    """
    return -np.linalg.solve(reduced.a - reduced.b @ gain, reduced.e_hz)


def sampled_momentum_offset(model, gain):
    r"""Sampled version of `momentum_offset` for a circular shape: :math:`(I - F + GK)^{-1} e_H`."""
    if len(model.f) != 1:
        raise ParameterError("model", "the steady momentum offset is defined for a time-invariant (circular) model")
    f, g, e = model.f[0], model.g[0], model.e[0]
    return np.linalg.solve(np.eye(f.shape[0]) - (f - g @ gain), e)
