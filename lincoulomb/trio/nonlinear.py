r"""The three-craft tether under point-mass gravity and its sampled charge law: the nonlinear proof.

State (18): the centre of mass :math:`\mathbf R, \mathbf V` (in units of the orbit
radius and :math:`1/\Omega`) and the inertial relative vectors
:math:`\mathbf s = \mathbf r_2 - \mathbf r_1`, :math:`\mathbf u = \mathbf r_3 - \mathbf r_2`
with their rates (in units of :math:`r_{12}`). Every craft feels point-mass gravity;
the relative vectors feel the difference of two craft's gravity, written without
cancellation (`lincoulomb.core.gravity.differential_gravity`), and the Coulomb
forces. The law measures the relative vectors in the Hill frame of the *actual*
centre of mass, with exact CasADi rates, commands the products
:math:`p = p_0 - K_d(y_{in} - y^*_{in})` at every control step, and the allocation
(`lincoulomb.invariant.allocate.ProductAllocator`: null-space shift, closed form,
warm-started OSQP when saturated) gives the charges held over the step. Several
initial states advance together, one batched CVODES call per step
(`lincoulomb.core.integrate.batch_step`).
"""

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..core.gravity import differential_gravity
from ..core.errors import ParameterError

__all__ = ["NonlinearTrio", "nonlinear_model", "initial_state", "perturbation_size", "TrioRun", "simulate",
           "metrics", "largest_captured", "STEP_TOLERANCES"]

#: CVODES tolerances of the closed-loop steps (state of order one in these units).
STEP_TOLERANCES = {"rel_tol": 1e-11, "abs_tol": 1e-13}


@dataclass(frozen=True)
class NonlinearTrio:
    """CasADi pieces of the point-mass-gravity model (see the module notes)."""

    tether: object
    product_scale: float

    @cached_property
    def _sym(self):
        import casadi as ca

        from .linear import _coulomb

        t = self.tether
        m = np.asarray(t.masses, dtype=float)
        total = m.sum()
        eps = t.length / t.orbit_radius
        mu = t.mu / (t.orbit_rate**2 * t.orbit_radius**3)
        x = ca.SX.sym("X", 18)
        p = ca.SX.sym("p", 3)
        big_r, big_v, s, u, sd, ud = x[0:3], x[3:6], x[6:9], x[9:12], x[12:15], x[15:18]
        rho1 = -(m[1] * s + m[2] * (s + u)) / total
        rho = [rho1, rho1 + s, rho1 + s + u]
        r = [big_r + eps * q for q in rho]
        com = -mu * sum(m[i] * r[i] / ca.norm_2(r[i]) ** 3 for i in range(3)) / total
        cs, cu = _coulomb(t, self.product_scale, s, u, p)
        ode = ca.vertcat(big_v, com, sd, ud, differential_gravity(r[1], r[0], s, mu) + cs,
                         differential_gravity(r[2], r[1], u, mu) + cu)
        kinematics = ca.vertcat(big_v, com, sd, ud, ca.DM.zeros(6))
        o_r = big_r / ca.norm_2(big_r)
        o_h = ca.cross(big_r, big_v)
        o_h = o_h / ca.norm_2(o_h)
        o_t = ca.cross(o_h, o_r)
        comps = ca.vertcat(*[ca.dot(vec, e) for vec in (s, u) for e in (o_r, o_t, o_h)])
        # exact rates in the rotating Hill frame: the derivative of the components along the motion
        hill = ca.vertcat(comps, ca.jtimes(comps, x, kinematics))
        return x, p, ode, hill

    @cached_property
    def hill(self):
        """casadi.Function X -> the Hill-frame relative state (12, `lincoulomb.trio.linear.STATES`)."""
        import casadi as ca

        x, _, _, hill = self._sym
        return ca.Function("trio_hill", [x], [hill])

    def step(self, dt):
        """A CVODES integrator over one control step ``dt`` (1/Omega) with the products as parameters."""
        from ..core.integrate import integrator

        x, p, ode, _ = self._sym
        return integrator("trio_step", {"x": x, "p": p, "ode": ode}, tf=dt, **STEP_TOLERANCES)


def nonlinear_model(tether, product_scale):
    """The `NonlinearTrio` of a tether (inputs in units of ``product_scale`` C^2)."""
    return NonlinearTrio(tether, float(product_scale))


def initial_state(tether, dr12=0.0, dr23=0.0, psi=0.0, bend_in=0.0, theta=0.0, bend_out=0.0):
    """Nonlinear state of a departure from the equilibrium, at rest in the Hill frame.

    ``psi``/``theta`` rotate the whole line in/out of the orbit plane [rad]; ``bend_in``/``bend_out`` bend it
    (craft 2 off the line 1-3 by bend r12 r23 / r13, centre of mass kept, the line neither rotated nor
    tilted) [rad]; ``dr12``, ``dr23`` [m]. The centre of mass starts on the circular chief orbit.
    """
    from ..invariant.hold import bend_offsets
    from ..invariant.shape import craft_positions

    r12, r23 = tether.separations[0] + dr12, tether.separations[1] + dr23
    if r12 <= 0 or r23 <= 0:
        raise ParameterError("dr12" if r12 <= 0 else "dr23", "the perturbed separation must stay positive")
    xs = craft_positions(tether.masses, r12, r23 / r12)
    w = bend_offsets(tether.masses, xs)
    off = r12 * r23 / (r12 + r23)
    pos = np.zeros((3, 3))
    pos[:, 0] = xs
    pos[:, 1] = math.sin(bend_in) * off * w
    pos[:, 2] = math.sin(bend_out) * off * w
    c, s_ = math.cos(psi), math.sin(psi)
    rot_z = np.array([[c, -s_, 0], [s_, c, 0], [0, 0, 1]])
    c, s_ = math.cos(theta), math.sin(theta)
    rot_y = np.array([[c, 0, -s_], [0, 1, 0], [s_, 0, c]])
    pos = pos @ (rot_y @ rot_z).T
    s, u = (pos[1] - pos[0]) / tether.length, (pos[2] - pos[1]) / tether.length
    w_vec = np.array([0.0, 0.0, 1.0])        # at rest in the Hill frame: inertial rate Omega z x r
    return np.concatenate([[1.0, 0, 0], [0, 1.0, 0], s, u, np.cross(w_vec, s), np.cross(w_vec, u)])


def perturbation_size(tether, dr12=0.0, dr23=0.0, psi=0.0, bend_in=0.0, theta=0.0, bend_out=0.0):
    """Largest initial displacement of a craft from its equilibrium position [m] for `initial_state`'s arguments."""
    x0 = initial_state(tether)
    x1 = initial_state(tether, dr12, dr23, psi, bend_in, theta, bend_out)
    m = np.asarray(tether.masses, dtype=float)

    def craft(x):
        s, u = x[6:9] * tether.length, x[9:12] * tether.length
        r1 = -(m[1] * s + m[2] * (s + u)) / m.sum()
        return np.array([r1, r1 + s, r1 + s + u])

    return float(np.max(np.linalg.norm(craft(x1) - craft(x0), axis=1)))


@dataclass(frozen=True)
class TrioRun:
    """History of one closed-loop (or open-loop) run at the control instants.

    ``hill`` (12, n + 1): Hill-frame relative state (`lincoulomb.trio.linear.STATES`); ``charges`` (n, 3) [C];
    ``saturated`` (n,); ``error``: why the run stopped early, or None.
    """

    tau: np.ndarray
    hill: np.ndarray
    charges: np.ndarray
    saturated: np.ndarray
    error: str | None = None


#: A run stops when a separation leaves [COLLISION_FRACTION, ESCAPE_FACTOR] times its equilibrium value.
ESCAPE_FACTOR = 10.0


def simulate(model, law, equilibrium, x0, orbits, open_loop=False, use_null_space=True):
    """Integrate the tether under the sampled law from nonlinear states ``x0`` (18 or 18 x N).

    Returns
    -------
    list of TrioRun
        One per initial state; a failing run (integrator, collision, escape) keeps its history with ``error``.
    """
    from ..core.integrate import COLLISION_FRACTION, batch_step
    from ..invariant.allocate import ProductAllocator
    from .linear import IN_PLANE

    t = model.tether
    xs = np.asarray(x0, dtype=float).reshape(18, -1).copy()
    count = xs.shape[1]
    total = int(round(orbits * law.steps))
    step = model.step(law.dt)
    qs = model.product_scale
    p0 = np.asarray(equilibrium.products) / qs
    y0 = np.array([1.0, 0, 0, t.chi, 0, 0, 0, 0, 0, 0, 0, 0])
    idx = list(IN_PLANE)
    seps0 = np.array([1.0, t.chi])
    allocators = [ProductAllocator(equilibrium.null, law.q_max, use_null_space) for _ in range(count)]
    hill = np.full((count, 12, total + 1), np.nan)
    hill[:, :, 0] = np.array(model.hill(xs)).reshape(12, -1).T
    charges = np.zeros((count, total, 3))
    saturated = np.zeros((count, total), dtype=bool)
    done = np.zeros(count, dtype=int)
    errors = [None] * count
    active = list(range(count))
    for k in range(total):
        if not active:
            break
        ps = np.zeros((3, len(active)))
        for col, j in enumerate(active):
            if open_loop:
                charges[j, k], ps[:, col] = equilibrium.charges, p0
                continue
            z = (hill[j, :, k] - y0)[idx]
            a = allocators[j].solve((p0 - law.gain @ z) * qs)
            charges[j, k], saturated[j, k] = a.charges, a.saturated
            ps[:, col] = a.products / qs
        new, failures = batch_step(step, xs[:, active], ps, "three-craft tether step")
        ys = np.array(model.hill(np.nan_to_num(new))).reshape(12, -1)
        still = []
        for col, j in enumerate(active):
            if failures is not None and failures[col] is not None:
                errors[j] = f"step {k + 1}: {failures[col]}"
                continue
            y = ys[:, col]
            if not np.all(np.isfinite(new[:, col])) or not np.all(np.isfinite(y)):
                errors[j] = f"a non-finite state appeared at step {k + 1}"
                continue
            xs[:, j] = new[:, col]
            hill[j, :, k + 1] = y
            done[j] = k + 1
            seps = np.array([np.linalg.norm(y[0:3]), np.linalg.norm(y[3:6])]) / seps0
            if np.any(seps < COLLISION_FRACTION):
                errors[j] = f"craft collide at {(k + 1) / law.steps:.3g} orbits"
            elif np.any(seps > ESCAPE_FACTOR):
                errors[j] = f"the tether flies apart at {(k + 1) / law.steps:.3g} orbits"
            else:
                still.append(j)
        active = still
    tau = np.arange(total + 1) * law.dt
    return [TrioRun(tau[:done[j] + 1], hill[j, :, :done[j] + 1], charges[j, :done[j]], saturated[j, :done[j]],
                    errors[j]) for j in range(count)]


def metrics(tether, run, last_orbits=2.0):
    """Errors over the last orbits of a `TrioRun`, and the charge use over the whole run.

    Returns
    -------
    dict
        ``completed``, ``error``, ``orbits``, ``max_separation_error_m``, ``max_ratio_error``, ``max_pitch_rad``
        (psi: in-plane rotation of the line 1-3), ``max_tilt_rad`` (theta: out of the orbit plane),
        ``max_collinearity_error_m`` (craft 2's distance from the line 1-3), split into
        ``max_bend_in_plane_m`` and ``max_bend_out_of_plane_m``, ``max_abs_charge_uC``, ``saturated_fraction``.
    """
    y, tau = run.hill, run.tau
    sel = tau >= tau[-1] - last_orbits * 2 * math.pi - 1e-9
    length = tether.length
    s, u = y[0:3].T * length, y[3:6].T * length
    r12, r23 = np.linalg.norm(s, axis=1), np.linalg.norm(u, axis=1)
    line = s + u
    ell = line / np.linalg.norm(line, axis=1)[:, None]
    off = s - np.sum(s * ell, axis=1)[:, None] * ell
    q = np.abs(run.charges)
    return {"completed": run.error is None, "error": run.error, "orbits": float(tau[-1] / (2 * math.pi)),
            "max_separation_error_m": float(max(np.max(np.abs(r12[sel] - tether.separations[0])),
                                                np.max(np.abs(r23[sel] - tether.separations[1])))),
            "max_ratio_error": float(np.max(np.abs(r23[sel] / r12[sel] - tether.chi))),
            "max_pitch_rad": float(np.max(np.abs(np.arctan2(line[sel, 1], line[sel, 0])))),
            "max_tilt_rad": float(np.max(np.abs(np.arcsin(ell[sel, 2])))),
            "max_collinearity_error_m": float(np.max(np.linalg.norm(off[sel], axis=1))),
            "max_bend_in_plane_m": float(np.max(np.abs(off[sel, 1]))),
            "max_bend_out_of_plane_m": float(np.max(np.abs(off[sel, 2]))),
            "max_abs_charge_uC": float(q.max() * 1e6) if q.size else None,
            "saturated_fraction": float(np.mean(run.saturated)) if run.saturated.size else 0.0}


def largest_captured(model, law, equilibrium, perturbation, lo, hi, orbits=4.0, tol=0.05, limits=None, batch=3,
                     max_rounds=12):
    """Largest scale a of ``perturbation(a)`` (a nonlinear state) the law still holds: a multisection through
    the batch runner (as `lincoulomb.invariant.hold.largest_captured`). Held: the run completes and over its
    last orbit every metric named in ``limits`` is within it.

    Returns
    -------
    dict
        ``captured``, ``failed`` (None when ``hi`` holds) and ``runs`` (scale, held, metrics).
    """
    from ..invariant.hold import multisection

    t = model.tether
    limits = limits or {"max_separation_error_m": 1e-3 * t.length, "max_pitch_rad": 1e-3}
    runs = []

    def held(scales):
        out = simulate(model, law, equilibrium, np.column_stack([perturbation(a) for a in scales]), orbits)
        flags = []
        for a, run in zip(scales, out):
            met = metrics(t, run, last_orbits=1.0)
            ok = met["completed"] and all(met[k] <= v for k, v in limits.items())
            runs.append((float(a), bool(ok), met))
            flags.append(ok)
        return flags

    return {**multisection(held, lo, hi, tol, batch, max_rounds), "runs": runs}
