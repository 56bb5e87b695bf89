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
initial states advance together on the sampled-data engine, one batched CVODES call
per step (`lincoulomb.core.sampled.SampledLoop`).
"""

import dataclasses
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..core.gravity import differential_gravity
from ..core.errors import ParameterError

__all__ = ["NonlinearTrio", "nonlinear_model", "initial_state", "perturbation_size", "simulate",
           "metrics", "hold_errors", "trio_capture", "STEP_TOLERANCES"]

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

    @cached_property
    def loop(self):
        """The plant under products held over each control step (`lincoulomb.core.sampled.SampledLoop`)."""
        from ..core.sampled import SampledLoop

        x, p, ode, _ = self._sym
        return SampledLoop("trio", x, p, ode, **STEP_TOLERANCES)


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


#: A run stops when a separation leaves [COLLISION_FRACTION, ESCAPE_FACTOR] times its equilibrium value.
ESCAPE_FACTOR = 10.0


def simulate(model, law, equilibrium, x0, orbits, open_loop=False, use_null_space=True):
    """Integrate the tether under the sampled law from nonlinear states ``x0`` (18 or 18 x N).

    The runs advance together on the sampled-data engine (`lincoulomb.core.sampled.SampledLoop`).

    Returns
    -------
    list of TimeHistory
        One per initial state (`lincoulomb.invariant.hold.run_history`: the Hill-frame ``s``, ``u`` and their
        rates, the held charges ``q``, the products, ``saturated``, the scaled Hill-frame state ``hill``); a
        failing run (integrator, collision, escape) keeps its history with ``error``.
    """
    from ..core.integrate import COLLISION_FRACTION
    from ..invariant.allocate import ProductAllocator
    from ..invariant.hold import run_history
    from .linear import IN_PLANE

    t = model.tether
    xs = np.asarray(x0, dtype=float).reshape(18, -1)
    count = xs.shape[1]
    total = int(round(orbits * law.steps))
    qs = model.product_scale
    p0 = np.asarray(equilibrium.products) / qs
    y0 = np.array([1.0, 0, 0, t.chi, 0, 0, 0, 0, 0, 0, 0, 0])
    idx = list(IN_PLANE)
    seps0 = np.array([1.0, t.chi])
    allocators = [ProductAllocator(equilibrium.null, law.q_max, use_null_space) for _ in range(count)]

    def controller(k, time, x, runs):
        ys = np.array(model.hill(x)).reshape(12, -1)
        out = {"charges": np.zeros((len(runs), 3)), "realized": np.zeros((len(runs), 3)),
               "saturated": np.zeros((len(runs), 1)), "converged": np.ones((len(runs), 1))}
        for col, j in enumerate(runs):
            if open_loop:
                out["charges"][col], out["realized"][col] = equilibrium.charges, p0 * qs
                continue
            z = (ys[:, col] - y0)[idx]
            a = allocators[j].solve((p0 - law.gain @ z) * qs)
            out["charges"][col], out["saturated"][col], out["realized"][col] = a.charges, a.saturated, a.products
            out["converged"][col] = a.converged
        return out["realized"].T / qs, out

    def events(time, x, runs):
        found = []
        for s12, s23 in zip((np.linalg.norm(x[6:9], axis=0) / seps0[0]).tolist(),
                            (np.linalg.norm(x[9:12], axis=0) / seps0[1]).tolist()):
            if s12 < COLLISION_FRACTION or s23 < COLLISION_FRACTION:
                found.append(f"craft collide at {time / (2 * math.pi):.3g} orbits")
            elif s12 > ESCAPE_FACTOR or s23 > ESCAPE_FACTOR:
                found.append(f"the tether flies apart at {time / (2 * math.pi):.3g} orbits")
            else:
                found.append(None)
        return found

    runs = model.loop.run(xs, np.arange(total + 1) * law.dt, controller, events=events,
                          time_unit=(1 / (2 * math.pi), " orbits"))
    out = []
    for run in runs:
        hill = np.array(model.hill(run.states)).reshape(12, -1) if run.states.shape[1] else np.empty((12, 0))
        if run.error is None and not np.all(np.isfinite(hill)):
            run = dataclasses.replace(run, error="a non-finite state appeared")
        out.append(run_history(dataclasses.replace(run, states=hill), t.length, 1.0 / t.orbit_rate, t.orbit_period,
                               "held three-craft tether", "Hill frame", "hill"))
    return out


def hold_errors(tether, run):
    """The errors of a held tether at each sample of a run (its `TimeHistory`), by name.

    Returns
    -------
    dict
        ``separation_m`` (the larger of r12's and r23's error), ``pitch_rad`` (|psi|, in-plane rotation of
        the line 1-3), ``bend_in_plane_m``, ``tilt_rad`` (|theta|, out of the orbit plane) and
        ``bend_out_of_plane_m`` (craft 2 off the line 1-3), each an array (n,).
    """
    y = run.hill
    s, u = y[:, 0:3] * tether.length, y[:, 3:6] * tether.length
    sep = np.maximum(np.abs(np.linalg.norm(s, axis=1) - tether.separations[0]),
                     np.abs(np.linalg.norm(u, axis=1) - tether.separations[1]))
    line = s + u
    ell = line / np.linalg.norm(line, axis=1)[:, None]
    off = s - np.sum(s * ell, axis=1)[:, None] * ell
    return {"separation_m": sep, "pitch_rad": np.abs(np.arctan2(line[:, 1], line[:, 0])),
            "bend_in_plane_m": np.abs(off[:, 1]), "tilt_rad": np.abs(np.arcsin(ell[:, 2])),
            "bend_out_of_plane_m": np.abs(off[:, 2])}


def metrics(tether, run, last_orbits=2.0):
    """Errors over the last orbits of a run (its `TimeHistory`), and the charge use over the whole run.

    Returns
    -------
    dict
        ``completed``, ``error``, ``orbits``, ``max_separation_error_m``, ``max_ratio_error``, ``max_pitch_rad``
        (psi: in-plane rotation of the line 1-3), ``max_tilt_rad`` (theta: out of the orbit plane),
        ``max_collinearity_error_m`` (craft 2's distance from the line 1-3), split into
        ``max_bend_in_plane_m`` and ``max_bend_out_of_plane_m``, ``max_abs_charge_uC``, ``saturated_fraction``.
    """
    y, tau = run.hill.T, run.t * tether.orbit_rate
    sel = tau >= tau[-1] - last_orbits * 2 * math.pi - 1e-9
    length = tether.length
    s, u = y[0:3].T * length, y[3:6].T * length
    r12, r23 = np.linalg.norm(s, axis=1), np.linalg.norm(u, axis=1)
    line = s + u
    ell = line / np.linalg.norm(line, axis=1)[:, None]
    off = s - np.sum(s * ell, axis=1)[:, None] * ell
    applied = run.t.size - 1
    q = np.abs(run.q[:applied]) * 1e-6
    saturated = run.saturated[:applied]
    return {"completed": run.error is None, "unconverged_allocations": int(np.sum(~run.converged[:applied])), "error": run.error, "orbits": float(tau[-1] / (2 * math.pi)),
            "max_separation_error_m": float(max(np.max(np.abs(r12[sel] - tether.separations[0])),
                                                np.max(np.abs(r23[sel] - tether.separations[1])))),
            "max_ratio_error": float(np.max(np.abs(r23[sel] / r12[sel] - tether.chi))),
            "max_pitch_rad": float(np.max(np.abs(np.arctan2(line[sel, 1], line[sel, 0])))),
            "max_tilt_rad": float(np.max(np.abs(np.arcsin(ell[sel, 2])))),
            "max_collinearity_error_m": float(np.max(np.linalg.norm(off[sel], axis=1))),
            "max_bend_in_plane_m": float(np.max(np.abs(off[sel, 1]))),
            "max_bend_out_of_plane_m": float(np.max(np.abs(off[sel, 2]))),
            "max_abs_charge_uC": float(q.max() * 1e6) if q.size else None,
            "saturated_fraction": float(np.mean(saturated)) if saturated.size else 0.0}


def trio_capture(model, law, equilibrium, perturbation, lo, hi, orbits=4.0, tol=0.05, limits=None, batch=3,
                 max_rounds=12):
    """Largest scale a of ``perturbation(a)`` (a nonlinear state) the law still holds: the capture search of
    `lincoulomb.invariant.hold.capture_runs` over ``orbits``-orbit runs. Held: the run completes and over its last
    orbit every metric named in ``limits`` is within it.

    Returns
    -------
    dict
        ``captured``, ``failed`` (None when ``hi`` holds) and ``runs`` (scale, held, metrics).
    """
    from ..invariant.hold import capture_runs

    t = model.tether
    limits = limits or {"max_separation_error_m": 1e-3 * t.length, "max_pitch_rad": 1e-3}

    def run_many(scales):
        return simulate(model, law, equilibrium, np.column_stack([perturbation(a) for a in scales]), orbits)

    return capture_runs(run_many, lambda run: metrics(t, run, last_orbits=1.0), limits, lo, hi, tol, batch,
                        max_rounds)
