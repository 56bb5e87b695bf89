"""Closed-loop nonlinear simulation of a tether design with a CasADi integrator.

The charge law is evaluated on the exact Hill-frame coordinates of the state
(`lincoulomb.nonlinear.equations`), either continuously inside the integration
or sampled and held every ``control_period`` seconds. The charge product is

    Q = Q_eq + dQ,   dQ = -|Q_ref| K z    (Eq. 18 for the PD law)

with Q_eq the reference equilibrium (`lincoulomb.nonlinear.equilibrium`) and z
the in-plane canonical state (psi, psi', x, x').
"""

import re
from functools import lru_cache

import casadi as ca
import numpy as np

from ...core.allocation import ChargeAllocator
from ...core.errors import SimulationError
from ..formation import equal_magnitude_charges
from ..response import Response, time_grid
from .equations import tether_model
from .equilibrium import reference_equilibrium
from .kinematics import initial_state

__all__ = ["Simulator", "integrate", "nonlinear_response", "COLLISION_FRACTION"]

#: The craft are taken to have collided when L falls below this fraction of L_ref.
COLLISION_FRACTION = 0.1


def _options(settings):
    options = {"reltol": settings.rel_tol, "abstol": settings.abs_tol, "max_num_steps": 200000,
               "disable_internal_warnings": True}
    if settings.integrator == "cvodes":
        # Adams-Moulton suits this smooth, non-stiff orbital problem: 30x smaller error than BDF
        # at the same tolerance and cost (measured against the Encke reference of the tests)
        options["linear_multistep_method"] = "adams"
    return options


class Simulator:
    """A nonlinear closed-loop simulation built once and run from any initial state.

    Parameters
    ----------
    model : TetherModel
    tau : array
        Output times in 1/Omega, starting at 0.
    q_expr : casadi.SX
        Commanded Q/|Q_ref| as an expression of ``model.x`` (and nothing else).
    settings : SimulationSettings
        Integrator plugin and tolerances.
    control_steps : array, optional
        Canonical times of the sample-and-hold instants; None for continuous control.
    bound : float, optional
        Largest |Q|/|Q_ref| the charges can make, q_max^2/|Q_ref| for two craft.
        Continuous control applies the two-craft allocation in closed form
        (the product clipped to the bound, charges of equal magnitude) inside the
        integration; sampled control calls the OSQP allocator
        (`lincoulomb.allocation.ChargeAllocator`) at every control step.
    """

    def __init__(self, model, tau, q_expr, settings, control_steps=None, bound=None):
        self.tau = np.asarray(tau, dtype=float)
        self.bound = bound
        self.q_fun = ca.Function("q_law", [model.x], [q_expr])
        q_applied = q_expr if bound is None else ca.fmin(ca.fmax(q_expr, -bound), bound)
        self.q_map = ca.Function("q_law_map", [model.x], [q_expr, q_applied]).map(self.tau.size)
        self.hill_map = model.hill.map(self.tau.size)
        options = _options(settings)
        if control_steps is None:
            ode = ca.substitute(model.ode, model.q, q_applied)
            self.flow = ca.integrator("nonlinear_tether", settings.integrator, {"x": model.x, "ode": ode},
                                      0.0, list(self.tau[1:]), options)
            self.events = None
        else:
            # one integrator over s in [0, 1] with the duration h and the held q as parameters
            h, q_held = ca.SX.sym("h"), ca.SX.sym("q_held")
            ode = h * ca.substitute(model.ode, model.q, q_held)
            self.flow = ca.integrator("nonlinear_tether_held", settings.integrator,
                                      {"x": model.x, "p": ca.vertcat(q_held, h), "ode": ode}, 0.0, 1.0, options)
            control_steps = np.asarray(control_steps, dtype=float)
            self.events = np.union1d(self.tau, control_steps[control_steps <= self.tau[-1]])
            self.is_control = np.isin(self.events, control_steps)
            self.is_output = np.isin(self.events, self.tau)

    def _held(self, command, allocator):
        if allocator is None:
            return command
        return float(allocator.solve([command / self.bound]).products[0]) * self.bound

    def run(self, x0):
        """States (12, n) at the output times, and the commanded and applied Q/|Q_ref| there."""
        x0 = np.asarray(x0, dtype=float)
        if self.events is None:
            states = _checked(np.hstack([x0[:, None], np.asarray(_run_call(self.flow, x0))]))
            commanded, applied = self.q_map(states)
            return states, np.asarray(commanded).ravel(), np.asarray(applied).ravel()
        # the allocator works in units where q_max = 1
        allocator = None if self.bound is None else ChargeAllocator(2, 1.0)
        x = x0.copy()
        command = float(self.q_fun(x))
        held = self._held(command, allocator)
        states, commanded, applied = [x.copy()], [command], [held]
        for k in range(1, self.events.size):
            x = np.asarray(_run_call(self.flow, x, [held, self.events[k] - self.events[k - 1]])).ravel()
            if not np.all(np.isfinite(x)):
                raise SimulationError(f"a non-finite state appeared at t = {self.events[k] / (2 * np.pi):.3f} orbits")
            if self.is_control[k]:
                command = float(self.q_fun(x))
                held = self._held(command, allocator)
            if self.is_output[k]:
                states.append(x.copy())
                commanded.append(command)
                applied.append(held)
        return _checked(np.array(states).T), np.array(commanded), np.array(applied)

    def hill(self, states):
        """Exact (L/L_ref, psi, theta and their tau-rates) of each output state."""
        return np.asarray(self.hill_map(states))


def integrate(model, x0, tau, q_expr, settings, control_steps=None):
    """Integrate the model from x0; returns the states at ``tau`` and the Q/|Q_ref| applied.

    A one-off `Simulator` without charge bound; see it for the parameters.
    """
    states, _, applied = Simulator(model, tau, q_expr, settings, control_steps).run(x0)
    return states, applied


@lru_cache(maxsize=64)
def _tether_simulator(formation, gravity, gain, q_eq, settings, tau_end, n_samples, bound):
    """The `Simulator` of a design, cached: bisections and sweeps rebuild nothing."""
    model = tether_model(formation, gravity=gravity)
    tau = np.linspace(0.0, tau_end, n_samples)
    control_steps = None
    if settings.control_period is not None:
        control_steps = np.arange(0.0, tau_end + 1e-12, settings.control_period * formation.orbit_rate)
    hill = model.hill_expr
    z = (hill[1], hill[4], hill[0] - 1.0, hill[3])
    # only the measured states enter: the PD law never builds the psi expressions into the ODE
    q_expr = q_eq - sum((k * zk for k, zk in zip(gain, z) if k != 0.0), ca.SX(0))
    return Simulator(model, tau, q_expr, settings, control_steps, bound)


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
    equilibrium = reference_equilibrium(formation, settings.reference_charge)
    x0 = initial_state(formation, design.initial, equilibrium)
    t = time_grid(formation, settings, orbits)
    q_eq = equilibrium.charge_product / abs(formation.reference_charge_product)
    gain = tuple(float(k) for k in design.law.gain_nd)
    q_scale = abs(formation.reference_charge_product)
    bound = None if design.max_abs_charge is None else design.max_abs_charge**2 / q_scale
    sim = _tether_simulator(formation, gravity, gain, q_eq, settings, float(t[-1] * formation.orbit_rate), t.size,
                            bound)
    states, commanded, applied = sim.run(x0)
    hill = sim.hill(states)
    length = hill[0] * formation.separation
    if np.min(length) < COLLISION_FRACTION * formation.separation:
        k = int(np.argmax(length < COLLISION_FRACTION * formation.separation))
        raise SimulationError(f"the craft collided: L = {length[k]:.3g} m at t = "
                              f"{t[k] / formation.orbit_period:.3f} orbits")
    w = formation.orbit_rate
    product = applied * q_scale
    q1, q2 = equal_magnitude_charges(product)
    return Response(t=t, orbit_period=formation.orbit_period, dL=length - formation.separation,
                    psi=hill[1], theta=hill[2], dL_dot=hill[3] * formation.separation * w,
                    psi_dot=hill[4] * w, theta_dot=hill[5] * w, charge_product=product, q1=q1, q2=q2,
                    commanded_charge_product=None if bound is None else commanded * q_scale)
