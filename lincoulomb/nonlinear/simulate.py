"""Closed-loop nonlinear simulation of a tether design with a CasADi integrator.

The charge law is evaluated on the exact Hill-frame coordinates of the state
(`lincoulomb.nonlinear.equations`), either continuously inside the integration
or sampled and held every ``control_period`` seconds. The charge product is

    Q = Q_eq + dQ,   dQ = -|Q_ref| K z    (Eq. 18 for the PD law)

with Q_eq the reference equilibrium (`lincoulomb.nonlinear.equilibrium`) and z
the in-plane canonical state (psi, psi', x, x').
"""

import re

import casadi as ca
import numpy as np

from ..errors import SimulationError
from ..formation import equal_magnitude_charges
from ..response import Response, time_grid
from .equations import tether_model
from .equilibrium import reference_equilibrium
from .kinematics import initial_state

__all__ = ["charge_law", "integrate", "nonlinear_response", "COLLISION_FRACTION"]

#: The craft are taken to have collided when L falls below this fraction of L_ref.
COLLISION_FRACTION = 0.1


def charge_law(model, law, formation, equilibrium):
    """CasADi expression of Q / |Q_ref| in the model state for a state-feedback law."""
    hill = model.hill_expr
    z = ca.vertcat(hill[1], hill[4], hill[0] - 1.0, hill[3])
    k = ca.DM(np.asarray(law.gain_nd, dtype=float)).T
    u = -ca.mtimes(k, z)
    return equilibrium.charge_product / abs(formation.reference_charge_product) + u


def _options(settings):
    options = {"reltol": settings.rel_tol, "abstol": settings.abs_tol, "max_num_steps": 200000,
               "disable_internal_warnings": True}
    if settings.integrator == "cvodes":
        # Adams-Moulton suits this smooth, non-stiff orbital problem: 30x smaller error than BDF
        # at the same tolerance and cost (measured against the Encke reference of the tests)
        options["linear_multistep_method"] = "adams"
    return options


def integrate(model, x0, tau, q_expr, settings, control_steps=None):
    """Integrate the model from x0 and return the states at the canonical times ``tau``.

    Parameters
    ----------
    model : TetherModel
    x0 : array (12,)
    tau : array
        Output times in 1/Omega, starting at 0.
    q_expr : casadi.SX
        Q/|Q_ref| as an expression of ``model.x`` (and nothing else).
    settings : SimulationSettings
        Integrator plugin and tolerances.
    control_steps : array, optional
        Canonical times of the sample-and-hold instants; None for continuous control.

    Returns
    -------
    states : ndarray (12, len(tau))
    q : ndarray (len(tau),)
        Q/|Q_ref| applied at each output time.
    """
    q_fun = ca.Function("q_law", [model.x], [q_expr])
    x0 = np.asarray(x0, dtype=float)
    if control_steps is None:
        ode = ca.substitute(model.ode, model.q, q_expr)
        f = ca.integrator("nonlinear_tether", settings.integrator, {"x": model.x, "ode": ode},
                          0.0, list(tau[1:]), _options(settings))
        xf = np.asarray(_run_call(f, x0))
        states = np.hstack([x0[:, None], xf])
        q = np.asarray(q_fun.map(states.shape[1])(states)).ravel()
        return _checked(states), q
    # sample and hold: one integrator over s in [0, 1] with duration h and held q as parameters
    h = ca.SX.sym("h")
    q_held = ca.SX.sym("q_held")
    ode = h * ca.substitute(model.ode, model.q, q_held)
    step = ca.integrator("nonlinear_tether_held", settings.integrator,
                         {"x": model.x, "p": ca.vertcat(q_held, h), "ode": ode}, 0.0, 1.0, _options(settings))
    events = np.union1d(tau, control_steps[control_steps <= tau[-1]])
    is_control = np.isin(events, control_steps)
    is_output = np.isin(events, tau)
    x = x0.copy()
    held = float(q_fun(x))
    states, q = [x.copy()], [held]
    for k in range(1, events.size):
        x = np.asarray(_run_call(step, x, [held, events[k] - events[k - 1]])).ravel()
        if not np.all(np.isfinite(x)):
            raise SimulationError(f"a non-finite state appeared at t = {events[k] / (2 * np.pi):.3f} orbits")
        if is_control[k]:
            held = float(q_fun(x))
        if is_output[k]:
            states.append(x.copy())
            q.append(held)
    states = np.array(states).T
    return _checked(states), np.array(q)


def _run_call(f, x0, p=None):
    try:
        out = f(x0=x0) if p is None else f(x0=x0, p=p)
    except RuntimeError as exc:
        flag = re.search(r'returned "(\w+)"', str(exc))
        reason = flag.group(1) if flag else (str(exc).strip().splitlines() or ["unknown error"])[-1]
        raise SimulationError(f"the CasADi {f.name()} integration failed ({reason}): the step size "
                              "collapsed, the craft have probably collided or the state diverged") from None
    return out["xf"]


def _checked(states):
    if not np.all(np.isfinite(states)):
        bad = int(np.argmax(~np.all(np.isfinite(states), axis=0)))
        raise SimulationError(f"a non-finite state appeared at output sample {bad}")
    return states


def nonlinear_response(design, orbits=None, gravity=True):
    """Simulate a design with the nonlinear inertial model (Eq. 48) and return a `Response`.

    Parameters
    ----------
    design : TetherDesign
        Its ``simulation`` settings choose the reference charge, the control
        period, the integrator and its tolerances.
    orbits : float, optional
        Overrides ``design.simulation.orbits``.
    gravity : bool
        False switches gravity off.

    Raises
    ------
    SimulationError
        If the integrator fails, a state becomes non-finite or the craft collide
        (L below `COLLISION_FRACTION` L_ref).
    """
    formation, settings = design.formation, design.simulation
    model = tether_model(formation, gravity=gravity)
    equilibrium = reference_equilibrium(formation, settings.reference_charge)
    x0 = initial_state(formation, design.initial, equilibrium)
    t = time_grid(formation, settings, orbits)
    tau = t * formation.orbit_rate
    control_steps = None
    if settings.control_period is not None:
        control_steps = np.arange(0.0, tau[-1] + 1e-12, settings.control_period * formation.orbit_rate)
    q_expr = charge_law(model, design.law, formation, equilibrium)
    states, q_rel = integrate(model, x0, tau, q_expr, settings, control_steps)
    hill = np.asarray(model.hill.map(states.shape[1])(states))
    length = hill[0] * formation.separation
    if np.min(length) < COLLISION_FRACTION * formation.separation:
        k = int(np.argmax(length < COLLISION_FRACTION * formation.separation))
        raise SimulationError(f"the craft collided: L = {length[k]:.3g} m at t = "
                              f"{t[k] / formation.orbit_period:.3f} orbits")
    w = formation.orbit_rate
    product = q_rel * abs(formation.reference_charge_product)
    q1, q2 = equal_magnitude_charges(product)
    return Response(t=t, orbit_period=formation.orbit_period, dL=length - formation.separation,
                    psi=hill[1], theta=hill[2], dL_dot=hill[3] * formation.separation * w,
                    psi_dot=hill[4] * w, theta_dot=hill[5] * w, charge_product=product, q1=q1, q2=q2)
