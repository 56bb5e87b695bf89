"""Closed-loop nonlinear simulation of a tether design with a CasADi integrator.

The charge law is evaluated on the exact Hill-frame coordinates of the state
(`lincoulomb.nonlinear.equations`), either continuously inside the integration
or sampled and held every ``control_period`` seconds. The charge product is

    Q = Q_eq + dQ,   dQ = -|Q_ref| K z    (Eq. 18 for the PD law)

with Q_eq the reference equilibrium (`lincoulomb.nonlinear.equilibrium`) and z
the in-plane canonical state (psi, psi', x, x').
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from functools import lru_cache
from typing import TYPE_CHECKING, Any

import casadi as ca
import numpy as np

from ...core.allocation import two_craft_charges
from ...core.errors import ParameterError, SimulationError
from ...core.integrate import (COLLISION_FRACTION, check_collision, check_finite, evaluate, evaluate_batch,
                               integrator, solve)
from ...core.sampled import SampledLoop
from ..laws.command import charge_command, measured_state
from ..laws.modulation import LibrationCommand
from ..laws.mpc import MPCPolicy
from ..response import tether_history, time_grid
from ..stability import coupled_poles
from .equations import tether_model
from .equilibrium import reference_equilibrium
from .kinematics import initial_state

if TYPE_CHECKING:
    from ...core.history import TimeHistory
    from ..params import InitialState, TetherDesign

__all__ = ["Simulator", "integrate", "nonlinear_response", "nonlinear_responses"]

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
        Canonical times of the sample-and-hold instants; None for continuous control. Sampled control
        runs on the sampled-data engine (`lincoulomb.core.sampled.SampledLoop`).
    stiffness : float, optional
        Largest |closed-loop pole| in 1/Omega; a non-stiff loop is integrated with
        functional iteration (`lincoulomb.core.integrate.options`).
    collision_fraction : float, optional
        The state freezes once L falls below this fraction of L_ref: a collision
        then ends the run at once (and is reported from the samples) instead of
        exhausting the integrator's steps at the 1/L^2 singularity. Runs that stay
        above it are unchanged.
    bound : float, optional
        Largest |Q|/|Q_ref| the charges can make, q_max^2/|Q_ref| for two craft.
        Both continuous and sampled control apply the two-craft allocation in
        closed form (`lincoulomb.core.allocation.two_craft_charges`: the product
        clipped to the bound, charges of equal magnitude), a hundred times faster
        than the OSQP allocator (`ChargeAllocator`), which reproduces it (tested)
        and serves formations of more craft.
    delay : int
        Samples of computational delay of sampled control: the command computed at control instant
        k is held from instant k + delay on (``initial_command`` until then).
    initial_command : float, optional
        The Q/|Q_ref| held before the first delayed command arrives (needed when ``delay`` > 0).
    policy : callable, optional
        For sampled control: a factory of the law that computes each command instead of ``q_expr``, an
        object whose ``command(z)`` gives Q/|Q_ref| from the measured in-plane state z (the model
        predictive law, `lincoulomb.tether.laws.mpc.MPCPolicy`); one is made per initial state (so each
        warm-starts from its own previous step), and the first initial state's is kept as ``policy_used``
        (its solve statistics).
    """

    def __init__(self, model, tau, q_expr, settings, control_steps=None, bound=None, stiffness=None,
                 collision_fraction=None, delay=0, initial_command=None, policy=None):
        self.tau = np.asarray(tau, dtype=float)
        self.bound = bound
        if delay and (control_steps is None or initial_command is None):
            raise ParameterError("delay", "a computational delay needs sampled control and an initial command")
        self.delay, self.initial_command = int(delay), initial_command
        if policy is not None and control_steps is None:
            raise ParameterError("policy", "a control policy needs sampled control (a control period)")
        self.policy, self.policy_used = policy, None
        self.q_fun = ca.Function("q_law", [model.x], [q_expr])
        q_applied = q_expr if bound is None else ca.fmin(ca.fmax(q_expr, -bound), bound)
        self.hill_one = model.hill
        self.hill_map = model.hill.map(self.tau.size)
        tolerances = {"rel_tol": settings.rel_tol, "abs_tol": settings.abs_tol, "stiffness": stiffness}
        ode = model.ode
        if collision_fraction is not None:
            alive = ca.dot(model.x[6:9], model.x[6:9]) > collision_fraction**2
            ode = ca.if_else(alive, ode, ca.SX.zeros(ode.shape))
        self.loop = None
        if control_steps is None:
            ode = ca.substitute(ode, model.q, q_applied)
            self.flow = integrator("nonlinear_tether", {"x": model.x, "ode": ode}, self.tau[1:],
                                   method=settings.integrator, **tolerances)
            # one Function from the initial state to every output: the states, their exact Hill coordinates
            # and the charge law, evaluated in place (no conversion between CasADi and NumPy per output)
            x0 = ca.MX.sym("x0", model.x.numel())
            traj = ca.horzcat(x0, self.flow(x0=x0)["xf"])
            post = ca.Function("tether_post", [model.x], [ca.vertcat(model.hill_expr, q_expr, q_applied)])
            self.whole = ca.Function("tether_whole", [x0], [traj, post.map(self.tau.size)(traj)],
                                     ["x0"], ["states", "post"])
        else:
            # the held charge and, carried along for the record, the latest command
            held = ca.SX.sym("held", 2)
            self.loop = SampledLoop("nonlinear_tether_held", model.x, held, ca.substitute(ode, model.q, held[0]),
                                    method=settings.integrator, **tolerances)
            control_steps = np.asarray(control_steps, dtype=float)
            self.control_steps = control_steps[control_steps <= self.tau[-1]]
            self.q_many = {}

    def _shapes(self, x0):
        return (self.tau.size, np.size(x0)), (self.tau.size, 8)

    def _unpack(self, outputs, x0):
        if outputs is None:
            solve(self.flow, x0=x0)             # again, to raise the SimulationError with the reason
        states, post = outputs
        check_finite(states.T, self.tau / (2 * np.pi), " orbits")
        return states.T, post[:, :6].T, post[:, 6].copy(), post[:, 7].copy()

    def run_batch(self, x0s, threads=2):
        """`run` for many initial states (rows of ``x0s``) at once; a failing run gives its SimulationError.

        Each result equals the single run's.
        """
        x0s = np.atleast_2d(np.asarray(x0s, dtype=float))
        if self.loop is not None:
            return [_outcome(self._finish, run) for run in self._sampled(x0s)]
        results = evaluate_batch(self.whole, x0s, self._shapes(x0s[0]), threads)
        return [_outcome(self._unpack, out, x0) for out, x0 in zip(results, x0s)]

    def _held(self, command):
        if self.bound is None:
            return command
        q1, q2 = two_craft_charges(command / self.bound, 1.0)       # units where q_max = 1
        return float(q1 * q2) * self.bound

    def _commands(self, xs, policies=None, runs=()):
        count = xs.shape[1]
        if policies is not None:
            if ("hill", count) not in self.q_many:
                self.q_many["hill", count] = self.hill_one.map(count)
            hill = np.asarray(self.q_many["hill", count](xs))
            return np.array([policies[j].command(measured_state(hill[:, col])) for col, j in enumerate(runs)])
        if count not in self.q_many:
            self.q_many[count] = self.q_fun.map(count)
        return np.asarray(self.q_many[count](xs)).ravel()

    def _sampled(self, x0s):
        """The sampled-control runs of the initial states (rows of ``x0s``) on the sampled-data engine."""
        pending = [[self.initial_command] * self.delay for _ in range(len(x0s))]   # computed, not yet applied
        policies = None if self.policy is None else [self.policy() for _ in range(len(x0s))]
        self.policy_used = None if policies is None else policies[0]

        def controller(k, t, xs, runs):
            commands = self._commands(xs, policies, runs)
            held = np.empty((2, len(runs)))
            for col, j in enumerate(runs):
                pending[j].append(float(commands[col]))
                held[:, col] = self._held(pending[j].pop(0)), commands[col]
            return held

        return self.loop.run(x0s.T, self.control_steps, controller, output_times=self.tau,
                             time_unit=(1 / (2 * np.pi), " orbits"))

    def _finish(self, run):
        if run.error is not None:
            raise SimulationError(run.error)
        states = check_finite(run.states, self.tau / (2 * np.pi), " orbits")
        return states, self.hill(states), run.inputs[1].copy(), run.inputs[0].copy()

    def run(self, x0):
        """States (12, n) at the output times, their Hill coordinates (6, n), and the commanded and applied
        Q/|Q_ref| there."""
        x0 = np.asarray(x0, dtype=float)
        if self.loop is None:
            return self._unpack(evaluate(self.whole, x0, self._shapes(x0)), x0)
        return self._finish(self._sampled(x0[None, :])[0])

    def hill(self, states):
        """Exact (L/L_ref, psi, theta and their tau-rates) of each output state."""
        return np.asarray(self.hill_map(states))


def integrate(model, x0, tau, q_expr, settings, control_steps=None):
    """Integrate the model from x0; returns the states at ``tau`` and the Q/|Q_ref| applied.

    A one-off `Simulator` without charge bound; see it for the parameters.
    """
    states, _, _, applied = Simulator(model, tau, q_expr, settings, control_steps).run(x0)
    return states, applied


@lru_cache(maxsize=64)
def _tether_simulator(formation, gravity, gain, q_eq, settings, tau_end, n_samples, bound, stiffness=None,
                      collision_fraction=None, delay=0, extra=None, mpc=None):
    """The `Simulator` of a design, cached: bisections and sweeps rebuild nothing.

    ``extra`` (hashable, callable on the Hill coordinates, None for nothing) adds a term to the law's
    command (`lincoulomb.tether.libration`); without it the command is the law's alone. ``mpc`` (an
    `lincoulomb.tether.laws.mpc.MPCLaw`) computes the sampled commands instead of the law's gain.
    """
    model = tether_model(formation, gravity=gravity)
    tau = np.linspace(0.0, tau_end, n_samples)
    control_steps = None
    if settings.control_period is not None:
        control_steps = np.arange(0.0, tau_end + 1e-12, settings.control_period * formation.orbit_rate)
    q_expr = charge_command(gain, q_eq, model.hill_expr)
    if extra is not None:
        q_expr = q_expr + extra(model.hill_expr)
    policy = None
    if mpc is not None:
        if extra is not None:
            raise ParameterError("extra", "the model predictive law takes no added command term")

        def policy():
            return MPCPolicy(mpc, q_eq, bound)
    return Simulator(model, tau, q_expr, settings, control_steps, bound, stiffness, collision_fraction, delay,
                     q_eq if delay else None, policy)


def _outcome(fn, *args):
    try:
        return fn(*args)
    except SimulationError as exc:
        return exc


def _simulator(design, orbits, gravity, collision_fraction, delay=0, extra=None):
    formation, settings = design.formation, design.simulation
    equilibrium = reference_equilibrium(formation, settings.reference_charge)
    t = time_grid(formation, settings, orbits)
    q_eq = equilibrium.charge_product / abs(formation.reference_charge_product)
    gain = tuple(float(k) for k in design.law.gain_nd)
    q_scale = abs(formation.reference_charge_product)
    bound = None if design.max_abs_charge is None else design.max_abs_charge**2 / q_scale
    # the closed loop's fastest pole (the uncontrollable theta pair at 2 is always there) sets the stiffness
    stiffness = max(2.0, float(np.max(np.abs(coupled_poles(design.law)))))
    if delay and settings.control_period is None:
        raise ParameterError("delay", "a computational delay needs sampled control (simulation.control_period_s)")
    libration = design.libration
    if libration is not None and libration.active:
        if extra is not None:
            raise ParameterError("extra", "the design's libration modulation is its added command term already")
        extra = LibrationCommand(libration, gain)
    mpc = design.law if design.law.name == "mpc" else None
    if mpc is not None:
        period = settings.control_period
        if period is None or not math.isclose(mpc.period_nd, period * formation.orbit_rate, rel_tol=1e-12):
            raise ParameterError("control_period", "the MPC law's period must be the design's control period "
                                                   "(simulation.control_period_s)")
    sim = _tether_simulator(formation, gravity, gain, q_eq, settings, float(t[-1] * formation.orbit_rate), t.size,
                            bound, stiffness, collision_fraction, int(delay), extra, mpc)
    return sim, equilibrium, t


def _response(design, t, outcome, collision_fraction):
    formation = design.formation
    if isinstance(outcome, SimulationError):
        raise outcome
    states, hill, commanded, applied = outcome
    length = hill[0] * formation.separation
    check_collision(length, formation.separation, t / formation.orbit_period, " orbits", collision_fraction)
    w = formation.orbit_rate
    q_scale = abs(formation.reference_charge_product)
    states = {"dL": length - formation.separation, "psi": hill[1], "theta": hill[2],
              "dL_dot": hill[3] * formation.separation * w, "psi_dot": hill[4] * w, "theta_dot": hill[5] * w}
    return tether_history(t, formation.orbit_period, states, applied * q_scale,
                          None if design.max_abs_charge is None else commanded * q_scale,
                          hold=design.simulation.control_period is not None, title="nonlinear")


def nonlinear_response(design: TetherDesign, orbits: float | None = None, gravity: bool = True,
                       collision_fraction: float = COLLISION_FRACTION, delay: int = 0,
                       extra: Callable[[Any], Any] | None = None) -> TimeHistory:
    """Simulate a design with the nonlinear inertial model (Eq. 48) and return its `lincoulomb.core.history.TimeHistory`.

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
    extra : callable, optional
        A term added to the law's command Q_c/|Q_ref|: called with the Hill coordinates (CasADi SX:
        L/L_ref, psi, theta and their tau-rates), it returns an SX expression of them. It must be hashable
        (the simulator is cached on it), a frozen dataclass such as
        `lincoulomb.tether.libration.LibrationCommand`. None (default): the law alone, unchanged.

    Raises
    ------
    SimulationError
        If the integrator fails, a state becomes non-finite or the craft collide
        (see ``collision_fraction``).
    """
    sim, equilibrium, t = _simulator(design, orbits, gravity, collision_fraction, delay, extra)
    x0 = initial_state(design.formation, design.initial, equilibrium)
    return _response(design, t, _outcome(sim.run, x0), collision_fraction)


def nonlinear_responses(design: TetherDesign, initials: Sequence[InitialState], orbits: float | None = None,
                        gravity: bool = True, collision_fraction: float = COLLISION_FRACTION,
                        threads: int = 2) -> list[TimeHistory | SimulationError]:
    """`nonlinear_response` of ``design`` from many initial states at once (the batch runner).

    Parameters
    ----------
    design : TetherDesign
    initials : sequence of InitialState
    orbits, gravity, collision_fraction
        As for `nonlinear_response`.
    threads : int
        Worker threads of the CasADi map.

    Returns
    -------
    list
        One `TimeHistory` per initial state, or the `SimulationError` of a run that
        failed. Every response equals the one `nonlinear_response` gives for that
        initial state (a test asserts it).
    """
    sim, equilibrium, t = _simulator(design, orbits, gravity, collision_fraction)
    x0s = np.array([initial_state(design.formation, initial, equilibrium) for initial in initials])
    outcomes = sim.run_batch(x0s, threads) if len(x0s) else []
    return [_outcome(_response, design, t, outcome, collision_fraction) for outcome in outcomes]
