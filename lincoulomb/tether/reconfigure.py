r"""Reconfiguration of the two-craft tether: nonlinear MPC against the PD law tracking a reference.

A manoeuvre takes the formation from its nadir equilibrium at the design's separation L_ref to
the one at L_target in ``duration_orbits``. Both controllers fly the nonlinear inertial model of
Eq. (48) (`lincoulomb.tether.nonlinear.equations`) with the charge product sampled and held every
``control_period_s`` on the sampled-data engine (`lincoulomb.core.sampled.SampledLoop`, CVODES).

Equilibrium charge along the way
--------------------------------
On the nadir at separation L the Coulomb attraction balances the linearized gravity gradient
(Natarajan & Schaub, Eq. 7 at L instead of L_ref):

.. math::

    k_c \frac{Q_{eq}(L)}{L^2} = -3\Omega^2\mu_r L
    \quad\Rightarrow\quad Q_{eq}(L) = -\frac{3\Omega^2\mu_r L^3}{k_c} = Q_{ref}\left(\frac{L}{L_{ref}}\right)^3

(`equilibrium_charge_product`). In canonical units (l = L/L_ref, u = Q/|Q_ref|, tau = Omega t) the
in-plane radial equation of the Hill frame, :math:`l'' - l[(1+\psi')^2 - 1 + 3\cos^2\psi] = 3u/l^2`,
gives the charge that flies a reference l_r(tau) with psi = 0:

.. math:: u_r = -l_r^3 + \tfrac{1}{3} l_r^2 l_r''

Reference
---------
:math:`l_r(\tau) = 1 + (l_T - 1)\,s(\tau/T)` over the manoeuvre's T = 2 pi ``duration_orbits``, l_T
afterwards, with the minimum-jerk quintic :math:`s = 10\sigma^3 - 15\sigma^4 + 6\sigma^5`
(``reference = "minimum-jerk"``, default) or the cosine blend :math:`s = (1 - \cos\pi\sigma)/2`
(``"cosine"``).

The optimal control problem
---------------------------
States x (12): the centre of mass R, R' and the relative vector rho, rho' of the nonlinear model;
from x the exact Hill coordinates (l, psi, theta, l', psi', theta') (`TetherModel.hill`). Input:
the held charge product u_j on each interval. Stage cost (the *same* for both controllers, and
the cost every result reports):

.. math::

    \ell = w_L (l - l_r)^2 + w_{\dot L} (l' - l_r')^2 + w_\psi \psi^2 + w_{\dot\psi} \psi'^2
           + w_q (u - u_r)^2

with the weights ``weight_separation``, ``weight_separation_rate``, ``weight_angle``,
``weight_angle_rate``, ``weight_charge``. Discretization: direct multiple shooting on the control
grid (interval h = Omega ``control_period_s``), each interval integrated by `SHOOTING_STEPS` steps of
CasADi's Runge-Kutta 4 (`lincoulomb.core.integrate.fixed_step`); the NLP is solved by IPOPT.

.. math::

    \min_{X, U}\ \sum_{j=0}^{N-1} h\,\ell(X_j, U_j, \tau_j) + V(X_N)
    \quad\text{s.t.}\quad X_0 = x(\tau_k),\ X_{j+1} = F(X_j, U_j),\
    -q_{max}^2/|Q_{ref}| \le U_j \le q_{max}^2/|Q_{ref}|

* `plan` solves it once over the whole manoeuvre (N = T/h) from the equilibrium at L_ref, with the
  terminal equality l = l_T, l' = psi = psi' = 0 instead of V (the open-loop plan).
* `reconfigure` flies it in receding horizon: at each control instant the NLP over ``horizon_orbits``
  (built once, the state and the reference's nodes as parameters, warm-started from the previous
  solution shifted) with the terminal cost :math:`V = w_T\, z_N^T P z_N` at the horizon's end,
  z = (psi, psi', l - l_r, l' - l_r') and P the discrete LQR cost-to-go of the same weights on the
  nadir linearization at l_r (``weight_terminal``, 1 by default); the first charge is held until
  the next instant. A step whose solve fails holds the previous solution's next charge and is
  counted. The flight runs the manoeuvre and ``settle_orbits`` more.

Both flights and the plan start at rest on the nadir at L_ref (the design's
``simulation.reference_charge`` equilibrium; the design's initial departures are not used).

The PD tracker flies the design's law about the moving reference with the feedforward u_r, its
gains K (`ChargeLaw.gain_nd`) read in the canonical units of the reference separation (lengths in
l_r L_ref, charge products in |Q_ref| l_r^3), clipped to the bound:

.. math:: u = u_r - l_r^3\,K\,(\psi,\ \psi',\ (l - l_r)/l_r,\ (l' - l_r')/l_r)

The scaling keeps the design's closed loop at every separation: linearized about the nadir at l,
:math:`\xi'' = 2\psi' + 9\xi + 3\,\delta u/l^3` with :math:`\xi = \delta l/l`, so gains fixed in
L_ref units lose authority as l grows: with the paper's K = (0, 0, 4, 1.32) the radial stiffness
9 - 12/l^2 changes sign beyond l = 2/sqrt(3), 28.9 m for L_ref = 25 m. Both flights' cost is
:math:`J = \sum_k h\,\ell(x(\tau_k), u_k, \tau_k)` over every control instant of the flight.

Charge bound: |q_i| <= q_max, i.e. |Q| <= q_max^2, with q_max the manoeuvre's
``max_abs_charge_uC``, else the design's ``max_abs_charge``, else `DEFAULT_CHARGE_MARGIN` times
the largest equal-magnitude charge of the reference's feedforward.

Manoeuvre keys (a ``[manoeuvre]`` section maps onto `Manoeuvre` field by field): ``target_separation_m``,
``duration_orbits`` (required); ``control_period_s`` (600), ``horizon_orbits`` (0.5),
``settle_orbits`` (0.5), ``reference`` ("minimum-jerk"), ``max_abs_charge_uC``, and the weights
above (1, 1, 1, 1, 0.1 and ``weight_terminal`` 1).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ..core.errors import ParameterError, SimulationError
from ..core.fmt import brief
from .manoeuvre import REFERENCES, Manoeuvre
from .params import InitialState

if TYPE_CHECKING:
    import numpy as np

    from ..core.history import TimeHistory
    from .params import TetherDesign

__all__ = ["Manoeuvre", "Plan", "ControllerMetrics", "Reconfiguration", "equilibrium_charge_product",
           "check_manoeuvre", "plan", "reconfigure", "REFERENCES", "SHOOTING_STEPS", "DEFAULT_CHARGE_MARGIN"]

#: Runge-Kutta 4 steps per shooting interval.
SHOOTING_STEPS = 2
#: Without a given bound, q_max is this factor times the largest charge of the reference's feedforward.
DEFAULT_CHARGE_MARGIN = 1.5
#: IPOPT's options of the receding-horizon NLP on top of `_IPOPT`: warm-started primal and dual.
_WARM = {"ipopt.warm_start_init_point": "yes", "ipopt.mu_init": 1e-4, "ipopt.warm_start_bound_push": 1e-6,
         "ipopt.warm_start_mult_bound_push": 1e-6}
_IPOPT = {"ipopt.print_level": 0, "ipopt.sb": "yes", "print_time": False, "ipopt.max_iter": 200,
          "ipopt.tol": 1e-8}


def equilibrium_charge_product(formation: Any, separation: float) -> float:
    """Q_eq(L) = Q_ref (L/L_ref)^3 [C^2], the nadir equilibrium charge product at separation L [m] (Eq. 7)."""
    return float(formation.reference_charge_product * (separation / formation.separation) ** 3)


class _Reference:
    """l_r, l_r', l_r'' and the feedforward u_r of the manoeuvre in canonical units, at canonical times."""

    def __init__(self, formation, manoeuvre):
        self.l_target = manoeuvre.target_separation_m / formation.separation
        self.duration = 2.0 * math.pi * manoeuvre.duration_orbits
        self.kind = manoeuvre.reference

    def __call__(self, tau):
        import numpy as np

        tau = np.asarray(tau, dtype=float)
        big_t, change = self.duration, self.l_target - 1.0
        sigma = np.clip(tau / big_t, 0.0, 1.0)
        inside = (tau > 0) & (tau < big_t)
        if self.kind == "minimum-jerk":
            s = 10 * sigma**3 - 15 * sigma**4 + 6 * sigma**5
            ds = (30 * sigma**2 - 60 * sigma**3 + 30 * sigma**4) / big_t
            dds = (60 * sigma - 180 * sigma**2 + 120 * sigma**3) / big_t**2
        else:
            s = 0.5 * (1 - np.cos(np.pi * sigma))
            ds = 0.5 * np.pi / big_t * np.sin(np.pi * sigma)
            dds = 0.5 * (np.pi / big_t) ** 2 * np.cos(np.pi * sigma)
        ds, dds = np.where(inside, ds, 0.0), np.where(inside, dds, 0.0)
        length = 1.0 + change * s
        rate, accel = change * ds, change * dds
        return length, rate, -length**3 + length**2 * accel / 3.0


def check_manoeuvre(design, manoeuvre, reference=None):
    """(q_max [C], q_max^2/|Q_ref|) of a manoeuvre of a design; ParameterError (naming the key) if it does not
    suit the formation (`Manoeuvre.check`) or its charge bound cannot fly the reference."""
    import numpy as np

    manoeuvre.check(design.formation)
    if reference is None:
        reference = _Reference(design.formation, manoeuvre)
    q_scale = abs(design.formation.reference_charge_product)
    tau = np.linspace(0.0, reference.duration, 2001)
    peak_u = float(np.max(np.abs(reference(tau)[2])))
    if manoeuvre.max_abs_charge_uC is not None:
        q_max, source = manoeuvre.max_abs_charge_uC * 1e-6, ""
    elif design.max_abs_charge is not None:
        q_max, source = design.max_abs_charge, " (the design's [charge] max_abs_uC)"
    else:
        q_max, source = DEFAULT_CHARGE_MARGIN * math.sqrt(peak_u * q_scale), None
    bound = q_max**2 / q_scale
    if source is not None and bound <= peak_u * 1.02:
        raise ParameterError("max_abs_charge_uC", f"the charge bound {q_max * 1e6:.4g} μC{source} cannot fly the "
                             f"reference, whose feedforward needs {math.sqrt(peak_u * q_scale) * 1e6:.4g} μC")
    return q_max, bound


def _setup(design, manoeuvre):
    """Canonical quantities of a manoeuvre: (model, reference, h, bound (u units), q_max [C], x0, equilibrium)."""

    from .nonlinear.equations import tether_model
    from .nonlinear.equilibrium import reference_equilibrium
    from .nonlinear.kinematics import initial_state

    formation = design.formation
    reference = _Reference(formation, manoeuvre)
    q_max, bound = check_manoeuvre(design, manoeuvre, reference)
    equilibrium = reference_equilibrium(formation, design.simulation.reference_charge)
    x0 = initial_state(formation, InitialState(), equilibrium)
    h = manoeuvre.control_period_s * formation.orbit_rate
    return tether_model(formation), reference, h, bound, q_max, x0, equilibrium


class _Shooting:
    """The multiple-shooting NLP over ``n`` intervals, built once (parameters: x0 and the reference's nodes).

    MX over mapped SX Functions: one RK4 interval and one stage cost, each mapped over the horizon.
    """

    def __init__(self, model, manoeuvre, h, n, bound, terminal, expand, warm=False):
        import casadi as ca
        import numpy as np

        from ..core.integrate import fixed_step

        self.n, self.h = n, h
        step = fixed_step("reconfigure_rk4", model.x, model.q, model.ode, SHOOTING_STEPS)
        m = manoeuvre
        x, u, ref = model.x, ca.SX.sym("u"), ca.SX.sym("ref", 3)
        c = model.hill_expr
        state_cost = (m.weight_separation * (c[0] - ref[0]) ** 2 + m.weight_separation_rate * (c[3] - ref[1]) ** 2
                      + m.weight_angle * c[1] ** 2 + m.weight_angle_rate * c[4] ** 2)
        stage = ca.Function("reconfigure_stage", [x, u, ref], [h * (state_cost + m.weight_charge * (u - ref[2]) ** 2)])
        big_p = ca.SX.sym("P", 4, 4)
        z = ca.vertcat(c[1], c[4], c[0] - ref[0], c[3] - ref[1])
        final = ca.Function("reconfigure_final", [x, ref, big_p], [ca.bilin(big_p, z, z)])
        edge = ca.Function("reconfigure_edge", [x, ref], [ca.vertcat(c[0] - ref[0], c[1], c[3], c[4])])
        xs, us = ca.MX.sym("X", 12, n + 1), ca.MX.sym("U", 1, n)
        x0 = ca.MX.sym("x0", 12)
        refs = ca.MX.sym("refs", 3, n + 1)          # l_r, l_r', u_r at the nodes
        terminal_p = ca.MX.sym("P", 4, 4 if terminal == "cost" else 0)
        cost = ca.sum2(stage.map(n)(xs[:, :n], us, refs[:, :n]))
        gaps = [xs[:, 0] - x0, ca.vec(step.map(n)(xs[:, :n], us, h) - xs[:, 1:])]
        if terminal == "constraint":
            gaps.append(edge(xs[:, n], refs[:, n]))
        else:
            cost += m.weight_terminal * final(xs[:, n], refs[:, n], terminal_p)
        w = ca.vertcat(ca.vec(xs), ca.vec(us))
        p = ca.vertcat(x0, ca.vec(refs), ca.vec(terminal_p))
        self.solver = ca.nlpsol("reconfigure_nlp", "ipopt", {"x": w, "f": cost, "g": ca.vertcat(*gaps), "p": p},
                                {**_IPOPT, **(_WARM if warm else {}), "expand": bool(expand)})
        self.lbw = np.concatenate([np.full(12 * (n + 1), -np.inf), np.full(n, -bound)])
        self.ubw = np.concatenate([np.full(12 * (n + 1), np.inf), np.full(n, bound)])

    def solve(self, x0, ref, guess, terminal=None, multipliers=None):
        """(X (12, n+1), U (n,), success, seconds, status, cost) from x0 with the reference nodes, a guess and
        the terminal cost's matrix (`_terminal_matrix`) if the NLP has one."""
        import numpy as np

        extra = [] if terminal is None else [np.asarray(terminal, dtype=float).T.ravel()]
        p = np.concatenate([x0, np.vstack(ref).T.ravel()] + extra)
        start = time.perf_counter()
        warm = {} if multipliers is None else {"lam_x0": multipliers[0], "lam_g0": multipliers[1]}
        out = self.solver(x0=guess, p=p, lbx=self.lbw, ubx=self.ubw, lbg=0.0, ubg=0.0, **warm)
        seconds = time.perf_counter() - start
        stats = self.solver.stats()
        self.multipliers = (np.asarray(out["lam_x"]).ravel(), np.asarray(out["lam_g"]).ravel())
        self.iterations = int(stats["iter_count"])
        w = np.asarray(out["x"]).ravel()
        xs = w[:12 * (self.n + 1)].reshape(self.n + 1, 12).T
        return xs, w[12 * (self.n + 1):], bool(stats["success"]), seconds, str(stats["return_status"]), \
            float(out["f"])


def _terminal_matrix(manoeuvre, length, h):
    """P of the discrete LQR cost-to-go at separation l (canonical) for the in-plane z = (psi, psi', dl, dl').

    The nadir linearization at l, :math:`\\psi'' = -3\\psi - 2\\delta l'/l`,
    :math:`\\delta l'' = 2l\\psi' + 9\\delta l + 3\\delta u/l^2`, held over h, with the stage weights times h.
    """
    import numpy as np
    from scipy.linalg import expm, solve_discrete_are

    m = manoeuvre
    a = np.array([[0.0, 1.0, 0.0, 0.0], [-3.0, 0.0, 0.0, -2.0 / length], [0.0, 0.0, 0.0, 1.0],
                  [0.0, 2.0 * length, 9.0, 0.0]])
    b = np.array([[0.0], [0.0], [0.0], [3.0 / length**2]])
    block = np.zeros((5, 5))
    block[:4, :4], block[:4, 4:] = a, b
    phi = expm(block * h)
    weights = np.diag([m.weight_angle, m.weight_angle_rate, m.weight_separation, m.weight_separation_rate])
    return solve_discrete_are(phi[:4, :4], phi[:4, 4:], h * weights, np.array([[h * m.weight_charge]]))


def _ref_nodes(reference, tau0, h, n):
    import numpy as np

    tau = tau0 + h * np.arange(n + 1)
    return reference(tau)


def _reference_states(formation, equilibrium, reference, tau):
    """The canonical states (12, len(tau)) flying the reference exactly on the nadir: the initial guesses.

    The centre of mass on the equilibrium's circular orbit, rho = l_r along its radial (the kinematics
    of `lincoulomb.tether.nonlinear.kinematics.initial_state`).
    """
    import numpy as np

    tau = np.atleast_1d(np.asarray(tau, dtype=float))
    rate = equilibrium.formation_rate / formation.orbit_rate
    radius = equilibrium.orbit_radius / formation.orbit_radius
    length, speed, _ = reference(tau)
    c, s, z = np.cos(rate * tau), np.sin(rate * tau), np.zeros_like(tau)
    return np.vstack([radius * c, radius * s, z, -radius * rate * s, radius * rate * c, z,
                      length * c, length * s, z, speed * c - length * rate * s, speed * s + length * rate * c, z])


@dataclass(frozen=True, repr=False)
class Plan:
    """The open-loop OCP solution over the whole manoeuvre.

    Attributes
    ----------
    t : ndarray (N+1,)
        Shooting nodes [s].
    states : ndarray (12, N+1)
        The canonical nonlinear state at the nodes.
    hill : ndarray (6, N+1)
        Their Hill coordinates (L/L_ref, psi, theta, L'/L_ref, psi', theta'), tau-rates.
    charge_product : ndarray (N,)
        Q held over each interval [C^2].
    converged : bool
    status : str
        IPOPT's return status.
    cost : float
        The OCP's cost (module notes, canonical units).
    solve_time_s : float
    max_abs_charge : float
        The bound q_max [C].
    separation, target_separation : float
        L_ref and L_target [m].
    """

    t: np.ndarray
    states: np.ndarray
    hill: np.ndarray
    charge_product: np.ndarray
    converged: bool
    status: str
    cost: float
    solve_time_s: float
    max_abs_charge: float
    separation: float
    target_separation: float

    @property
    def final_error_m(self) -> float:
        """L - L_target at the end of the plan [m]."""
        return float(self.hill[0, -1] * self.separation - self.target_separation)

    @property
    def peak_abs_charge(self) -> float:
        """max |q| [C] of the plan."""
        import numpy as np

        return float(np.sqrt(np.max(np.abs(self.charge_product))))

    def __repr__(self) -> str:
        return brief(self, f"{self.t.size - 1} intervals, {'converged' if self.converged else self.status}",
                     f"final error {self.final_error_m:.3g} m, peak |q| {self.peak_abs_charge * 1e6:.4g} μC",
                     f"cost {self.cost:.4g}, solved in {self.solve_time_s:.3g} s")

    def to_dict(self) -> dict:
        return {"converged": self.converged, "status": self.status, "cost": self.cost,
                "solve_time_s": self.solve_time_s, "intervals": int(self.t.size - 1),
                "final_error_m": self.final_error_m, "final_psi_rad": float(self.hill[1, -1]),
                "peak_abs_charge_uC": self.peak_abs_charge * 1e6, "max_abs_charge_uC": self.max_abs_charge * 1e6,
                "t_s": self.t.tolist(), "charge_product_uC2": (self.charge_product * 1e12).tolist()}


def plan(design: TetherDesign, manoeuvre: Manoeuvre) -> Plan:
    """Solve the OCP once over the whole manoeuvre, from the equilibrium at L_ref to rest at L_target.

    The terminal equality l = l_T, l' = psi = psi' = 0 closes the problem (module notes). IPOPT's
    failure is reported (``converged``, ``status``), not raised.
    """
    import numpy as np

    model, reference, h, bound, q_max, x0, equilibrium = _setup(design, manoeuvre)
    n = int(round(reference.duration / h))
    h = reference.duration / n
    ocp = _Shooting(model, manoeuvre, h, n, bound, "constraint", expand=False)
    ref = _ref_nodes(reference, 0.0, h, n)
    guess_u = np.clip(ref[2][:n], -bound, bound)
    nodes = _reference_states(design.formation, equilibrium, reference, h * np.arange(n + 1))
    guess = np.concatenate([nodes.T.ravel(), guess_u])
    xs, us, ok, seconds, status, cost = ocp.solve(x0, ref, guess)
    hill = np.asarray(model.hill.map(n + 1)(xs))
    q_scale = abs(design.formation.reference_charge_product)
    t = np.arange(n + 1) * h / design.formation.orbit_rate
    return Plan(t, xs, hill, us * q_scale, ok, status, cost, seconds, q_max, design.formation.separation,
                manoeuvre.target_separation_m)


@dataclass(frozen=True)
class ControllerMetrics:
    """How one controller flew the manoeuvre.

    Attributes
    ----------
    final_error_m : float
        L - L_target at the end of the flight [m].
    final_psi_rad : float
    peak_abs_charge : float
        max |q_i| applied [C].
    cost : float
        J of the module notes (canonical units), the same for both controllers.
    solve_time_median_s, solve_time_max_s : float
        Wall time of the controller's computation per control instant [s].
    """

    final_error_m: float
    final_psi_rad: float
    peak_abs_charge: float
    cost: float
    solve_time_median_s: float
    solve_time_max_s: float

    def to_dict(self) -> dict:
        return {"final_error_m": self.final_error_m, "final_psi_rad": self.final_psi_rad,
                "peak_abs_charge_uC": self.peak_abs_charge * 1e6, "cost": self.cost,
                "solve_time_median_s": self.solve_time_median_s, "solve_time_max_s": self.solve_time_max_s}


@dataclass(frozen=True, repr=False)
class Reconfiguration:
    """The receding-horizon NMPC and the PD tracker flying one manoeuvre on the nonlinear plant.

    Attributes
    ----------
    manoeuvre : Manoeuvre
    max_abs_charge : float
        The bound q_max [C] both flew with.
    nmpc, pd : TimeHistory
        The flights (`lincoulomb.tether.response.tether_history` signals, dL about L_ref, plus ``L`` and
        ``L_reference`` [m]), charges held.
    nmpc_metrics, pd_metrics : ControllerMetrics
    solve_times_s : ndarray
        IPOPT's wall time at each control instant [s].
    failed_steps : int
        Control instants whose solve did not converge (the previous solution's next charge was held).
    steps : int
        Control instants of the flight.
    """

    manoeuvre: Manoeuvre
    max_abs_charge: float
    nmpc: TimeHistory
    pd: TimeHistory
    nmpc_metrics: ControllerMetrics
    pd_metrics: ControllerMetrics
    solve_times_s: np.ndarray
    failed_steps: int
    steps: int

    def __repr__(self) -> str:
        m = self.manoeuvre
        a, b = self.nmpc_metrics, self.pd_metrics
        return brief(self, f"to {m.target_separation_m:g} m in {m.duration_orbits:g} orbits, "
                     f"|q| ≤ {self.max_abs_charge * 1e6:.4g} μC",
                     f"NMPC error {a.final_error_m:.3g} m, cost {a.cost:.4g}, {self.failed_steps} of "
                     f"{self.steps} solves failed", f"PD error {b.final_error_m:.3g} m, cost {b.cost:.4g}")

    def to_dict(self) -> dict:
        from dataclasses import asdict

        return {"manoeuvre": asdict(self.manoeuvre), "max_abs_charge_uC": self.max_abs_charge * 1e6,
                "nmpc": self.nmpc_metrics.to_dict(), "pd": self.pd_metrics.to_dict(),
                "failed_steps": self.failed_steps, "steps": self.steps}


def _flight(design, manoeuvre, model, reference, h, bound, x0, controller, title):
    """Fly a controller (tau, hill (6,), tau-index -> (u_cmd, seconds)) on the nonlinear plant, held."""
    import casadi as ca
    import numpy as np

    from ..core.sampled import SampledLoop
    from .response import tether_history

    formation, settings = design.formation, design.simulation
    held = ca.SX.sym("held", 2)
    loop = SampledLoop(f"reconfigure_{title}", model.x, held, ca.substitute(model.ode, model.q, held[0]),
                       method=settings.integrator, rel_tol=settings.rel_tol, abs_tol=settings.abs_tol, stiffness=10.0)
    run_orbits = manoeuvre.duration_orbits + manoeuvre.settle_orbits
    steps = int(round(2 * math.pi * run_orbits / h))
    control = h * np.arange(steps + 1)
    out_count = max(steps + 1, int(round(run_orbits * settings.samples_per_orbit)) + 1)
    outputs = np.union1d(np.linspace(0.0, control[-1], out_count), control)
    records = {"seconds": [], "u": [], "x": []}

    def fly(k, tau, xs, runs):
        x = xs[:, 0]
        command, seconds = controller(k, tau, x)
        applied = float(np.clip(command, -bound, bound))
        records["seconds"].append(seconds)
        records["u"].append(applied)
        records["x"].append(x.copy())
        return np.array([[applied], [command]])

    (run,) = loop.run(x0, control, fly, output_times=outputs, time_unit=(1 / (2 * np.pi), " orbits"))
    if run.error is not None:
        raise SimulationError(f"the {title} flight failed: {run.error}")
    hill = np.asarray(model.hill.map(run.t.size)(run.states))
    q_scale = abs(formation.reference_charge_product)
    l_ref, w = formation.separation, formation.orbit_rate
    t = run.t / w
    lr = reference(run.t)[0]
    states = {"dL": hill[0] * l_ref - l_ref, "psi": hill[1], "theta": hill[2], "dL_dot": hill[3] * l_ref * w,
              "psi_dot": hill[4] * w, "theta_dot": hill[5] * w}
    history = tether_history(t, formation.orbit_period, states, run.inputs[0] * q_scale, run.inputs[1] * q_scale,
                             hold=True, title=title,
                             extra={"L": (hill[0] * l_ref, "m", "L"), "L_reference": (lr * l_ref, "m", "L reference")})
    # the cost J over the control instants of the flight (module notes)
    xs = np.array(records["x"]).T
    us = np.array(records["u"])
    node_hill = np.asarray(model.hill.map(xs.shape[1])(xs))
    lr_k, dlr_k, ur_k = reference(control[:xs.shape[1]])
    m = manoeuvre
    stage = (m.weight_separation * (node_hill[0] - lr_k) ** 2 + m.weight_separation_rate * (node_hill[3] - dlr_k) ** 2
             + m.weight_angle * node_hill[1] ** 2 + m.weight_angle_rate * node_hill[4] ** 2
             + m.weight_charge * (us - ur_k) ** 2)
    cost = float(h * np.sum(stage[:-1]))      # the last instant ends the flight: no interval follows it
    seconds = np.array(records["seconds"])
    metrics = ControllerMetrics(final_error_m=float(hill[0, -1] * l_ref - m.target_separation_m),
                                final_psi_rad=float(hill[1, -1]),
                                peak_abs_charge=float(np.sqrt(np.max(np.abs(run.inputs[0])) * q_scale)),
                                cost=cost, solve_time_median_s=float(np.median(seconds)),
                                solve_time_max_s=float(np.max(seconds)))
    return history, metrics, seconds, steps + 1


def reconfigure(design: TetherDesign, manoeuvre: Manoeuvre) -> Reconfiguration:
    """Fly the manoeuvre with the receding-horizon NMPC and with the PD tracker on the nonlinear plant.

    Raises
    ------
    ParameterError
        If the manoeuvre does not suit the design (`check_manoeuvre`).
    SimulationError
        If the plant's integration fails (never for a failed IPOPT solve: module notes).
    """
    import numpy as np

    model, reference, h, bound, q_max, x0, equilibrium = _setup(design, manoeuvre)
    n = max(1, int(round(2 * math.pi * manoeuvre.horizon_orbits / h)))
    ocp = _Shooting(model, manoeuvre, h, n, bound, "cost", expand=True, warm=True)
    n_x = 12 * (n + 1)
    state: dict[str, Any] = {"w": None, "lam": None, "failed": 0}
    hill = model.hill

    def nmpc(k, tau, x):
        ref = _ref_nodes(reference, tau, h, n)
        if state["w"] is None:
            us = np.clip(ref[2][:n], -bound, bound)
            nodes = _reference_states(design.formation, equilibrium, reference, tau + h * np.arange(n + 1))
            nodes[:, 0] = x
        else:
            xs_prev, us_prev = state["w"]
            us = np.append(us_prev[1:], np.clip(ref[2][n - 1], -bound, bound))
            last = _reference_states(design.formation, equilibrium, reference, tau + h * n)
            nodes = np.hstack([x[:, None], xs_prev[:, 2:], last])
        guess = np.concatenate([nodes.T.ravel(), us])
        multipliers = None
        if state["lam"] is not None:      # shifted by one interval, as the primal guess
            lam_x, lam_g = state["lam"]
            blocks = lam_g.reshape(-1, 12)
            multipliers = (np.concatenate([np.zeros(n_x), lam_x[n_x + 1:], lam_x[-1:]]),
                           np.vstack([blocks[1:], blocks[-1:]]).ravel())
        xs, us, ok, seconds, _, _ = ocp.solve(x, ref, guess, _terminal_matrix(manoeuvre, float(ref[0][-1]), h),
                                              multipliers)
        state["lam"] = ocp.multipliers if ok else None
        if ok and np.all(np.isfinite(us)):
            state["w"] = (xs, us)
            return float(us[0]), seconds
        state["failed"] += 1
        if state["w"] is None:          # no previous solution: the reference's feedforward
            return float(np.clip(ref[2][0], -bound, bound)), seconds
        xs_prev, us_prev = state["w"]
        state["w"] = (np.hstack([xs_prev[:, 1:], xs_prev[:, -1:]]), np.append(us_prev[1:], us_prev[-1]))
        return float(us_prev[1] if us_prev.size > 1 else us_prev[0]), seconds

    gain = np.asarray(design.law.gain_nd, dtype=float)

    def pd(k, tau, x):
        start = time.perf_counter()
        c = np.asarray(hill(x)).ravel()
        lr, dlr, ur = (float(v) for v in reference(tau))
        # the design's law in the canonical units of the reference separation (l_r L_ref, Q_ref l_r^3)
        z = np.array([c[1], c[4], (c[0] - lr) / lr, (c[3] - dlr) / lr])
        command = ur - lr**3 * float(gain @ z)
        return command, time.perf_counter() - start

    nmpc_history, nmpc_metrics, solve_times, steps = _flight(design, manoeuvre, model, reference, h, bound, x0,
                                                             nmpc, "NMPC")
    pd_history, pd_metrics, _, _ = _flight(design, manoeuvre, model, reference, h, bound, x0, pd, "PD")
    return Reconfiguration(manoeuvre, q_max, nmpc_history, pd_history, nmpc_metrics, pd_metrics, solve_times,
                           int(state["failed"]), steps)
