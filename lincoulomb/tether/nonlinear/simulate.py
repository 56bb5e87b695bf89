"""Closed-loop nonlinear simulation of a tether design with a CasADi integrator.

The charge law is evaluated on the exact Hill-frame coordinates of the state
(`lincoulomb.nonlinear.equations`), either continuously inside the integration
or sampled and held every ``control_period`` seconds. The charge product is

    Q = Q_eq + dQ,   dQ = -|Q_ref| K z    (Eq. 18 for the PD law)

with Q_eq the reference equilibrium (`lincoulomb.nonlinear.equilibrium`) and z
the in-plane canonical state (psi, psi', x, x').
"""

from functools import lru_cache

import casadi as ca
import numpy as np

from ...core.allocation import ChargeAllocator
from ...core.errors import ParameterError, SimulationError
from ...core.integrate import COLLISION_FRACTION, check_collision, check_finite, integrator, quiet, solve
from ..formation import equal_magnitude_charges
from ..response import Response, time_grid
from .equations import tether_model
from .equilibrium import reference_equilibrium
from .kinematics import initial_state

__all__ = ["Simulator", "integrate", "nonlinear_response"]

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
    delay : int
        Samples of computational delay of sampled control: the command computed at control instant
        k is held from instant k + delay on (``initial_command`` until then).
    initial_command : float, optional
        The Q/|Q_ref| held before the first delayed command arrives (needed when ``delay`` > 0).
    """

    def __init__(self, model, tau, q_expr, settings, control_steps=None, bound=None, delay=0,
                 initial_command=None):
        self.tau = np.asarray(tau, dtype=float)
        self.bound = bound
        if delay and (control_steps is None or initial_command is None):
            raise ParameterError("delay", "a computational delay needs sampled control and an initial command")
        self.delay, self.initial_command = int(delay), initial_command
        self.q_fun = ca.Function("q_law", [model.x], [q_expr])
        q_applied = q_expr if bound is None else ca.fmin(ca.fmax(q_expr, -bound), bound)
        self.q_map = ca.Function("q_law_map", [model.x], [q_expr, q_applied]).map(self.tau.size)
        self.hill_map = model.hill.map(self.tau.size)
        tolerances = {"rel_tol": settings.rel_tol, "abs_tol": settings.abs_tol}
        if control_steps is None:
            ode = ca.substitute(model.ode, model.q, q_applied)
            self.flow = integrator("nonlinear_tether", {"x": model.x, "ode": ode}, self.tau[1:],
                                   method=settings.integrator, **tolerances)
            self.events = None
        else:
            # one integrator over s in [0, 1] with the duration h and the held q as parameters
            h, q_held = ca.SX.sym("h"), ca.SX.sym("q_held")
            ode = h * ca.substitute(model.ode, model.q, q_held)
            self.flow = integrator("nonlinear_tether_held", {"x": model.x, "p": ca.vertcat(q_held, h), "ode": ode},
                                   method=settings.integrator, **tolerances)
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
        t_orbits = self.tau / (2 * np.pi)
        if self.events is None:
            xf = solve(self.flow, x0=x0)["xf"]
            states = check_finite(np.hstack([x0[:, None], xf]), t_orbits, " orbits")
            commanded, applied = self.q_map(states)
            return states, np.asarray(commanded).ravel(), np.asarray(applied).ravel()
        # the allocator works in units where q_max = 1
        allocator = None if self.bound is None else ChargeAllocator(2, 1.0)
        x = x0.copy()
        command = float(self.q_fun(x))
        pending = [self.initial_command] * self.delay + [command]    # computed, not yet applied
        held = self._held(pending.pop(0), allocator)
        states, commanded, applied = [x.copy()], [command], [held]
        with quiet():
            for k in range(1, self.events.size):
                x = np.asarray(_step(self.flow, x, [held, self.events[k] - self.events[k - 1]])).ravel()
                if not np.all(np.isfinite(x)):
                    raise SimulationError(f"a non-finite state appeared at t = {self.events[k] / (2 * np.pi):.3f} "
                                          "orbits")
                if self.is_control[k]:
                    command = float(self.q_fun(x))
                    pending.append(command)
                    held = self._held(pending.pop(0), allocator)
                if self.is_output[k]:
                    states.append(x.copy())
                    commanded.append(command)
                    applied.append(held)
        return check_finite(np.array(states).T, t_orbits, " orbits"), np.array(commanded), np.array(applied)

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
def _tether_simulator(formation, gravity, gain, q_eq, settings, tau_end, n_samples, bound, delay=0):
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
    return Simulator(model, tau, q_expr, settings, control_steps, bound, delay, q_eq if delay else None)


def _step(flow, x0, p):
    try:
        return flow(x0=x0, p=p)["xf"]
    except RuntimeError:
        return solve(flow, x0=x0, p=p)["xf"]      # again, to raise the SimulationError with the reason


def nonlinear_response(design, orbits=None, gravity=True, collision_fraction=COLLISION_FRACTION, delay=0):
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
    collision_fraction : float
        The craft have collided when L falls below this fraction of L_ref
        (`lincoulomb.core.integrate.COLLISION_FRACTION`).
    delay : int
        Samples of computational delay of sampled control (``control_period``): the charge computed
        at a control instant is applied ``delay`` periods later, the equilibrium charge until then.

    Raises
    ------
    SimulationError
        If the integrator fails, a state becomes non-finite or the craft collide
        (see ``collision_fraction``).
    """
    formation, settings = design.formation, design.simulation
    equilibrium = reference_equilibrium(formation, settings.reference_charge)
    x0 = initial_state(formation, design.initial, equilibrium)
    t = time_grid(formation, settings, orbits)
    q_eq = equilibrium.charge_product / abs(formation.reference_charge_product)
    gain = tuple(float(k) for k in design.law.gain_nd)
    q_scale = abs(formation.reference_charge_product)
    bound = None if design.max_abs_charge is None else design.max_abs_charge**2 / q_scale
    if delay and settings.control_period is None:
        raise ParameterError("delay", "a computational delay needs sampled control (simulation.control_period_s)")
    sim = _tether_simulator(formation, gravity, gain, q_eq, settings, float(t[-1] * formation.orbit_rate), t.size,
                            bound, int(delay))
    states, commanded, applied = sim.run(x0)
    hill = sim.hill(states)
    length = hill[0] * formation.separation
    check_collision(length, formation.separation, t / formation.orbit_period, " orbits", collision_fraction)
    w = formation.orbit_rate
    product = applied * q_scale
    q1, q2 = equal_magnitude_charges(product)
    return Response(t=t, orbit_period=formation.orbit_period, dL=length - formation.separation,
                    psi=hill[1], theta=hill[2], dL_dot=hill[3] * formation.separation * w,
                    psi_dot=hill[4] * w, theta_dot=hill[5] * w, charge_product=product, q1=q1, q2=q2,
                    commanded_charge_product=None if bound is None else commanded * q_scale)
