r"""The nonlinear two-craft closed loop with real actuators: voltages commanded, charges lagging.

Built on the CasADi model of `lincoulomb.tether.nonlinear.equations` (Natarajan & Schaub 2006, Eq. 48)
with the two craft charges as two more states.  At every instant:

1. the law asks for the charge product :math:`Q_c = Q_{eq} - |Q_{ref}| K z` (as in
   `lincoulomb.tether.nonlinear.simulate`), split into equal-magnitude charges
   :math:`q_{1c} = \sqrt{|Q_c|}`, :math:`q_{2c} = \mathrm{sign}(Q_c)\, q_{1c}` (Eqs. 21-22);
2. each craft's power supply holds the potential those charges need at the current separation L,
   through the two-sphere elastance (`lincoulomb.actuator.elastance.two_sphere_voltages`)

   .. math:: V_i = k_c\left(\frac{q_{ic}}{R_i} + \frac{q_{jc}}{L}\right)

   clipped to :math:`\pm V_{max}`; with :math:`q_1 = -q_2 = q` and equal radii R this is
   :math:`V_{1,2} = \pm k_c q (1/R - 1/L)`, so the limit allows :math:`|q| \le V_{max}/(k_c (1/R - 1/L))`,
   4 % more than an isolated sphere's :math:`V_{max} R/k_c` at 25 m between 1 m spheres;
3. the charges those clipped potentials hold (the 2x2 inverse, `two_sphere_charges`) are the targets
   :math:`q^*_i` the realised charges follow with the first-order lag and the emitter current limit

   .. math:: \dot q_i = \mathrm{sat}_{I_{max}}\!\left(\frac{q^*_i - q_i}{\tau_c}\right)

   (a rate saturation).  With a current limit but no ``charging_time_constant_s`` the emitter tracks
   with `TRACKING_TIME_S`.

With ``simulation.control_period_s`` the law is sampled on the sampled-data engine
(`lincoulomb.core.sampled`): at each control instant the flight computer allocates the commanded product
within the voltage limit (the charges of least product error whose potentials stay within it:
`lincoulomb.core.allocation`, in closed form for equal spheres, by the voltage-bounded OSQP allocator
otherwise), sets those charges' potentials at the measured separation and holds them until the next
instant; between instants the target charges follow the held potentials as the separation changes (the
exported Basilisk scenario holds voltages the same way).

The force is the point-charge force of the realised charges, exact for single spheres (the multi-sphere
method with one sphere per craft: `lincoulomb.actuator.elastance.msm_forces` gives the same).  Craft
made of several spheres are not simulated here (`ParameterError`).  The charges start at the targets of
the first command.  Integrated by CasADi's CVODES with BDF and Newton (the lag is stiff: τ̃ = Ω τ_c is
1e-4 for a 1 s lag at GEO) through `lincoulomb.core.integrate`.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING, Any

import numpy as np

from ..core.errors import ParameterError, SimulationError
from ..core.fmt import brief, num
from ..core.history import TimeHistory
from ..tether.laws.command import charge_command, measured_state
from .elastance import craft_elastance, two_sphere_charges, two_sphere_elastance, two_sphere_voltages

if TYPE_CHECKING:
    from ..tether.params import TetherDesign

__all__ = ["TRACKING_TIME_S", "actuator_response", "actuator_responses", "actuator_figures", "capture_dL",
           "reference_voltages", "CaptureSearch", "CurrentLimitStudy", "current_limit_study",
           "voltage_capture_separation"]

#: Time constant of the emitter's tracking when only a current limit is given [s].
TRACKING_TIME_S = 1.0
#: Below this lag (Omega tau_c) the current is reported as the target charges' rate (see `_loop`).
FAST_LAG_ND = 1e-6
#: Orbits each capture-search run lasts before convergence is judged on its last orbit.
CAPTURE_ORBITS = 4.0
#: The actuator's signals beside the tether's: name -> (unit, label).
SIGNALS = {"V1": ("kV", "V₁"), "V2": ("kV", "V₂"), "V1_cmd": ("kV", "V₁ commanded"), "V2_cmd": ("kV", "V₂ commanded"),
           "I1": ("μA", "dq₁/dt"), "I2": ("μA", "dq₂/dt")}


def reference_voltages(design: TetherDesign):
    """Potentials [V] the two craft hold at the reference charges (Eqs. 21-22) and separation L_ref.

    Single spheres: :math:`V_i = k_c (q_i/R_i + q_j/L)`; multi-sphere craft: the craft elastance of
    `lincoulomb.actuator.elastance.craft_elastance` with craft 1 at +L_ref on the radial (body frames
    aligned with the orbit frame).
    """
    a = design.actuator
    if a is None:
        raise ParameterError("actuator", "the design has no [actuator] section")
    f = design.formation
    q = np.array(f.reference_charges)
    s_c = craft_elastance(a.craft_spheres([[f.separation, 0.0, 0.0], [0.0, 0.0, 0.0]]), f.coulomb_constant)
    return s_c @ q


def _peak(history: TimeHistory, *names: str) -> float:
    return float(max(np.max(np.abs(history[n])) for n in names))


def actuator_figures(history: TimeHistory, max_abs_voltage_V: float | None,
                     max_abs_current_A: float | None) -> dict[str, Any]:
    """Peaks and saturated fractions of the loop with the actuator (its `TimeHistory`), SI and display units."""
    v = np.abs(np.vstack([history.V1_cmd, history.V2_cmd])) * 1e3
    i = np.abs(np.vstack([history.I1, history.I2])) * 1e-6
    return {"peak_voltage_kV": _peak(history, "V1", "V2"), "peak_commanded_voltage_kV": _peak(history, "V1_cmd", "V2_cmd"),
            "peak_current_uA": _peak(history, "I1", "I2"),
            "voltage_saturated_fraction": 0.0 if max_abs_voltage_V is None else
            float(np.mean(np.any(v > max_abs_voltage_V * (1 + 1e-12), axis=0))),
            "current_saturated_fraction": 0.0 if max_abs_current_A is None else
            float(np.mean(np.any(i >= max_abs_current_A * (1 - 1e-9), axis=0))),
            "settling_orbits_dL": history.settling_orbits("dL"), "settling_orbits_psi": history.settling_orbits("psi")}


def _actuator_numbers(design):
    a = design.actuator
    if a is None:
        raise ParameterError("actuator", "the design has no [actuator] section")
    if not a.single_spheres:
        raise ParameterError("actuator.sphere_radii_m", "the nonlinear actuator loop simulates one sphere per craft "
                                                        "at its centre of mass (multi-sphere craft: not implemented)")
    tau_c = a.charging_time_constant_s
    if tau_c is None:
        tau_c = TRACKING_TIME_S
    return (a.sphere_radii_m[0][0], a.sphere_radii_m[1][0], a.max_abs_voltage_V, float(tau_c), a.max_abs_current_A)


def _clip(value, limit):
    import casadi as ca

    return value if limit is None else ca.fmin(ca.fmax(value, -limit), limit)


@lru_cache(maxsize=16)
def _loop(formation, gain, q_eq, settings, tau_end, n_samples, actuator, collision_fraction):
    """The loop's CasADi pieces: continuous control (the law inside the right-hand side) or, with a control
    period, the plant under held voltages on the sampled-data engine (`lincoulomb.core.sampled`)."""
    import casadi as ca

    from ..core.integrate import integrator
    from ..core.sampled import SampledLoop
    from ..tether.nonlinear.equations import tether_model

    r1, r2, v_max, tau_c, i_max = actuator
    model = tether_model(formation)
    w = formation.orbit_rate
    scale = np.sqrt(abs(formation.reference_charge_product))     # canonical charge unit [C]
    k_c = formation.coulomb_constant
    qs = ca.SX.sym("q", 2)                                        # realised charges / scale
    hill = model.hill_expr
    q_cmd = charge_command(gain, q_eq, hill)
    s = ca.sqrt(ca.fabs(q_cmd))
    q1c, q2c = s * scale, ca.if_else(q_cmd < 0, -s, s) * scale    # Eqs. 21-22 [C]
    length = hill[0] * formation.separation                       # current L [m]
    v1c, v2c = two_sphere_voltages(q1c, q2c, r1, r2, length, k_c)
    held = ca.SX.sym("held", 2)                                   # voltages held over a control period [V]
    sampled = settings.control_period is not None
    v1, v2 = (held[0], held[1]) if sampled else (_clip(v1c, v_max), _clip(v2c, v_max))
    t1, t2 = (c / scale for c in two_sphere_charges(v1, v2, r1, r2, length, k_c))    # target charges / scale
    tau_nd = tau_c * w
    rate = ca.vertcat(t1 - qs[0], t2 - qs[1]) / tau_nd            # d(q/scale)/dtau
    if i_max is not None:
        i_nd = i_max / (w * scale)
        rate = ca.fmin(ca.fmax(rate, -i_nd), i_nd)
    ode_x = ca.substitute(model.ode, model.q, qs[0] * qs[1])
    ode = ca.vertcat(ode_x, rate)
    if collision_fraction is not None:
        alive = ca.dot(model.x[6:9], model.x[6:9]) > collision_fraction**2
        ode = ca.if_else(alive, ode, ca.SX.zeros(ode.shape))
    xa = ca.vertcat(model.x, qs)
    tau = np.linspace(0.0, tau_end, n_samples)
    # current in A, voltages of the realised charges in V
    vr1, vr2 = two_sphere_voltages(qs[0] * scale, qs[1] * scale, r1, r2, length, k_c)
    # The current (t - q)/tau_nd carries the integrator's error on q divided by tau_nd: for a lag far faster
    # than the orbit it is noise (7x the true peak at tau_c = 1e-6 s). There the realised charges are the
    # targets to O(tau_nd), so the current is the targets' own rate along the flow, limited as the emitter is.
    # While the limit binds, the current is the limit itself, exactly.
    reported = rate
    if tau_nd < FAST_LAG_ND:
        reported = ca.jtimes(ca.vertcat(t1, t2), model.x, ode_x)
        if i_max is not None:
            gap = ca.vertcat(t1 - qs[0], t2 - qs[1])
            binding = ca.fabs(gap) >= i_nd * tau_nd
            reported = ca.if_else(binding, ca.sign(gap) * i_nd, ca.fmin(ca.fmax(reported, -i_nd), i_nd))
    commanded = ca.vertcat(v1c, v2c)
    post = ca.Function("actuator_post", [xa, held], [ca.vertcat(hill, qs, vr1, vr2, commanded, reported * w * scale)])
    # the lag is stiff (1/tau_nd ~ 1e4): BDF with Newton iterations
    options = {"rel_tol": settings.rel_tol, "abs_tol": settings.abs_tol, "linear_multistep_method": "bdf",
               "method": settings.integrator}
    targets = ca.Function("actuator_targets", [model.x, held], [ca.vertcat(t1, t2)])
    if sampled:
        loop = SampledLoop("tether_actuator", xa, held, ode, **options)
        law = ca.Function("actuator_law", [xa], [ca.vertcat(q_cmd * scale**2, length)])
        hill_of = ca.Function("actuator_hill", [xa], [hill])
        return {"loop": loop, "law": law, "hill": hill_of, "post": post, "targets": targets, "tau": tau,
                "scale": scale, "spheres": (r1, r2, v_max, k_c)}
    flow = integrator("tether_actuator", {"x": xa, "ode": ode}, tau[1:], **options)
    x0 = ca.MX.sym("x0", xa.numel())
    traj = ca.horzcat(x0, flow(x0=x0)["xf"])
    none = ca.DM.zeros(2, tau.size)
    whole = ca.Function("actuator_whole", [x0], [traj, post.map(tau.size)(traj, none)])
    return {"whole": whole, "post": post, "targets": targets, "tau": tau, "scale": scale}


def _setup(design, orbits, collision_fraction):
    from ..tether.nonlinear.equilibrium import reference_equilibrium
    from ..tether.response import time_grid

    formation, settings = design.formation, design.simulation
    equilibrium = reference_equilibrium(formation, settings.reference_charge)
    t = time_grid(formation, settings, orbits)
    q_eq = equilibrium.charge_product / abs(formation.reference_charge_product)
    gain = tuple(float(k) for k in design.law.gain_nd)
    sim = _loop(formation, gain, float(q_eq), settings, float(t[-1] * formation.orbit_rate), t.size,
                _actuator_numbers(design), collision_fraction)
    return sim, equilibrium, t


def _x0s(design, equilibrium, sim, initials, command=None):
    """Initial states: the tether's, and the charges at the targets of the first command (``command(x)``: the
    held voltages of a sampled law at the state x, the gain's by default)."""
    from ..tether.nonlinear.kinematics import initial_state

    out = []
    for initial in initials:
        x0 = initial_state(design.formation, initial, equilibrium)
        volts = np.zeros(2)
        if command is not None:
            volts = command(np.concatenate([x0, np.zeros(2)]))
        elif "law" in sim:
            product, length = np.asarray(sim["law"](np.concatenate([x0, np.zeros(2)]))).ravel()
            volts = _held_voltages(sim["spheres"], product, length, None)
        out.append(np.concatenate([x0, np.asarray(sim["targets"](x0, volts)).ravel()]))
    return np.array(out)


def product_limits(spheres, length, q_scale, charge_bound=None):
    """The range [lowest, highest] of the product Q/|Q_ref| two craft make with their potentials within the limit.

    The potentials V = S q of the two spheres at separation ``length`` (S the elastance); the most attracting
    product is that of V = (V_max, -V_max), the most repelling that of V = (V_max, V_max), each charge vector
    S^-1 V; ``charge_bound`` (q_max^2/|Q_ref|) bounds both further.
    """
    r1, r2, v_max, k_c = spheres
    s = two_sphere_elastance(r1, r2, length, k_c)
    lowest, highest = -np.inf, np.inf
    if v_max is not None:
        q_att = np.linalg.solve(s, [v_max, -v_max])
        q_rep = np.linalg.solve(s, [v_max, v_max])
        lowest, highest = q_att[0] * q_att[1] / q_scale, q_rep[0] * q_rep[1] / q_scale
    if charge_bound is not None:
        lowest, highest = max(lowest, -charge_bound), min(highest, charge_bound)
    return lowest, highest


def held_charges(spheres, product, length, allocator):
    """The charges [C] a flight computer sets for the commanded product [C²] at the measured separation, and the
    elastance S of the two spheres there.

    Within the voltage limit, the charges of least product error (`lincoulomb.core.allocation`): for equal
    spheres in closed form (`two_craft_charges_voltage_bounded`, exact there), otherwise by the
    voltage-bounded allocator; the potentials S q are then never beyond the limit.
    """
    from ..core.allocation import two_craft_charges, two_craft_charges_voltage_bounded

    r1, r2, v_max, k_c = spheres
    s = two_sphere_elastance(r1, r2, length, k_c)
    if v_max is None:
        q = np.array(two_craft_charges(product), dtype=float)
    elif r1 == r2 or allocator is None:
        q = np.array(two_craft_charges_voltage_bounded(product, s, v_max), dtype=float)
    else:
        q = allocator.solve([product], elastance=s).charges
    return q, s


def _held_voltages(spheres, product, length, allocator):
    """The potentials [V] of `held_charges`: V = S q."""
    q, s = held_charges(spheres, product, length, allocator)
    return s @ q


def _history(design, t, states, post, collision_fraction, hold):
    from ..core.integrate import check_collision, check_finite
    from ..tether.response import tether_history

    f = design.formation
    check_finite(states, t / f.orbit_period, " orbits")
    length = post[0] * f.separation
    check_collision(length, f.separation, t / f.orbit_period, " orbits", collision_fraction)
    scale = np.sqrt(abs(f.reference_charge_product))
    q1, q2 = post[6] * scale, post[7] * scale
    w = f.orbit_rate
    tether_states = {"dL": length - f.separation, "psi": post[1], "theta": post[2],
                     "dL_dot": post[3] * f.separation * w, "psi_dot": post[4] * w, "theta_dot": post[5] * w}
    extra = {name: (values, *SIGNALS[name]) for name, values in
             zip(("V1", "V2", "V1_cmd", "V2_cmd"), post[8:12] / 1e3)}
    extra.update({"I1": (post[12] * 1e6, *SIGNALS["I1"]), "I2": (post[13] * 1e6, *SIGNALS["I2"])})
    history = tether_history(t, f.orbit_period, tether_states, q1 * q2, hold=hold, title="nonlinear with actuators",
                             extra=extra)
    # the realised charges need not have equal magnitudes (a lag, unequal spheres): q1, q2 as they are
    signals = dict(history.signals, q1=q1 * 1e6, q2=q2 * 1e6)
    return history.replace(signals=signals, input_names=history.input_names + tuple(SIGNALS))


def _mpc_voltages(design, equilibrium, sim):
    """A factory of the model predictive law's held voltages: each call makes one OSQP problem (`MPCPolicy`),
    then ``voltages(x, allocator)`` bounds its product by the potentials at the measured separation
    (`product_limits`) and the charge bound, plans, and sets the potentials of that product."""
    from ..tether.laws.mpc import MPCPolicy

    formation = design.formation
    q_scale = abs(formation.reference_charge_product)
    q_eq = equilibrium.charge_product / q_scale
    bound = design.charge_bound_nd

    def factory():
        policy = MPCPolicy(design.law, q_eq, bound)

        def voltages(x, allocator=None):
            hill = np.asarray(sim["hill"](x)).ravel()
            length = hill[0] * formation.separation
            policy.limit(*product_limits(sim["spheres"], length, q_scale, bound))
            product = policy.command(measured_state(hill)) * q_scale
            return _held_voltages(sim["spheres"], product, length, allocator)

        return voltages

    return factory


def _runs(design, initials, orbits, collision_fraction, threads=2):
    """The histories (or SimulationErrors) of the loop from several initial states."""
    from ..core.integrate import evaluate_batch

    sim, equilibrium, t = _setup(design, orbits, collision_fraction)
    tau = sim["tau"]
    out = []
    mpc = design.law if design.law.name == "mpc" else None
    first = None
    if mpc is not None:
        first = _mpc_voltages(design, equilibrium, sim)
    x0s = _x0s(design, equilibrium, sim, initials, None if first is None else first())
    if "loop" in sim:
        w = design.formation.orbit_rate
        control = np.arange(0.0, tau[-1] + 1e-12, design.simulation.control_period * w)

        r1, r2, v_max, _ = sim["spheres"]
        allocators = {}
        if v_max is not None and r1 != r2:
            from ..core.allocation import ChargeAllocator

            allocators = {j: ChargeAllocator(2, None, v_max=v_max) for j in range(x0s.shape[0])}
        planner = None if first is None else first()

        def controller(k, t_k, xs, runs):
            if planner is not None:
                return np.column_stack([planner(xs[:, col], allocators.get(j)) for col, j in enumerate(runs)])
            laws = np.asarray(sim["law"].map(xs.shape[1])(xs)).reshape(2, -1)
            return np.column_stack([_held_voltages(sim["spheres"], laws[0, col], laws[1, col], allocators.get(j))
                                    for col, j in enumerate(runs)])

        runs = sim["loop"].run(x0s.T, control, controller, output_times=tau, time_unit=(1 / (2 * np.pi), " orbits"))
        for run in runs:
            if run.error is not None:
                out.append(SimulationError(f"the actuator loop's integration failed: {run.error}"))
                continue
            post = np.asarray(sim["post"].map(tau.size)(run.states, run.inputs))
            try:
                out.append(_history(design, t, run.states, post, collision_fraction, True))
            except SimulationError as exc:
                out.append(exc)
        return out
    shapes = ((tau.size, x0s.shape[1]), (tau.size, 14))
    for res in evaluate_batch(sim["whole"], x0s, shapes, threads):
        if res is None:
            out.append(SimulationError("the actuator loop's integration failed (CVODES gave up)"))
            continue
        try:
            states, post = res
            out.append(_history(design, t, np.asarray(states).T, np.asarray(post).T, collision_fraction, False))
        except SimulationError as exc:
            out.append(exc)
    return out


def actuator_response(design: TetherDesign, orbits: float | None = None,
                      collision_fraction: float | None = None) -> TimeHistory:
    """Simulate the design's nonlinear closed loop with its ``[actuator]`` (module docstring).

    Returns the tether's `TimeHistory` with the potentials ``V1``, ``V2`` [kV] the craft hold, ``V1_cmd``,
    ``V2_cmd`` those the law's charges would need, and the currents ``I1``, ``I2`` = dq/dt [μA].

    Raises
    ------
    ParameterError
        Without ``[actuator]``, or for multi-sphere craft (not implemented).
    SimulationError
        If the integration fails, a state becomes non-finite or the craft collide.
    """
    from ..core.integrate import COLLISION_FRACTION

    cf = COLLISION_FRACTION if collision_fraction is None else collision_fraction
    outcome = _runs(design, [design.initial], orbits, cf, threads=1)[0]
    if isinstance(outcome, SimulationError):
        raise outcome
    return outcome


def actuator_responses(design, initials, orbits=None, threads=2):
    """`actuator_response` from many initial states at once (CasADi map over the built loop); failures as
    errors."""
    from ..core.integrate import COLLISION_FRACTION

    return _runs(design, list(initials), orbits, COLLISION_FRACTION, threads)


@dataclass(frozen=True)
class CaptureSearch:
    """Largest initial δL [m] (outward) from which the loop with the actuator still converges."""

    largest_dL_m: float | None
    bracket: tuple | None
    limit_m: float
    orbits: float
    static_dL_m: float | None = None     # L_max - L_ref of `voltage_capture_separation`

    def __repr__(self) -> str:
        return brief(self, f"captured up to δL(0) = {num(self.largest_dL_m, '.4g', ' m')} ({self.orbits:g}-orbit runs, "
                           f"searched to {self.limit_m:.4g} m)", f"static limit {num(self.static_dL_m, '.4g', ' m')}")

    def to_dict(self):
        return {"largest_captured_dL_m": self.largest_dL_m, "bracket_m": self.bracket, "searched_up_to_m": self.limit_m,
                "orbits": self.orbits, "static_capture_dL_m": self.static_dL_m}


def capture_dL(design: TetherDesign, limit: float | None = None, iterations: int = 12,
               batch: int = 4) -> CaptureSearch:
    """Largest initial δL that the actuator loop still captures.

    The capture search (`lincoulomb.core.capture.capture_search`): each round runs ``batch`` evenly spaced
    probes inside the current bracket at once (the CasADi map), shrinking it by ``batch + 1``, until it is
    narrower than 1e-4 L_ref; convergence as `lincoulomb.tether.saturation.converges` (the last of
    `CAPTURE_ORBITS` orbits within the libration residual band).
    """
    from ..core.capture import capture_search
    from ..tether.saturation import converges

    limit = 2.0 * design.formation.separation if limit is None else float(limit)

    def held(probes):
        initials = [dataclasses.replace(design.initial, dL=v) for _, v in probes]
        results = actuator_responses(design, initials, orbits=CAPTURE_ORBITS)
        return [not isinstance(r, Exception) and converges(dataclasses.replace(design, initial=i), r)
                for i, r in zip(initials, results)]

    l_max = voltage_capture_separation(design)
    static = None if l_max is None else l_max - design.formation.separation
    found = capture_search(held, [(0.0, limit)], batch=batch, rounds=iterations,
                           abs_tol=1e-4 * design.formation.separation)[0]
    return CaptureSearch(found.captured, found.bracket, limit, CAPTURE_ORBITS, static)


#: Current limits of `current_limit_study`, as multiples of the peak |dq/dt| of the loop without a limit.
CURRENT_FACTORS = (0.7, 0.8, 0.85, 0.9, 1.0, 1.25, 1.5, 2.0)


@dataclass(frozen=True)
class CurrentLimitStudy:
    """What the emitter current limit does: per limit, whether the design's manoeuvre converges and the capture.

    ``unlimited_peak_A`` is the peak |dq/dt| of the loop without a current limit (the voltage clip and the lag
    kept); ``rows`` are (limit [A], design's manoeuvre converges, `CaptureSearch`).
    """

    unlimited_peak_A: float
    rows: tuple

    def __repr__(self) -> str:
        return brief(self, f"peak current without a limit {self.unlimited_peak_A * 1e6:.3g} μA",
                     "capture per limit: " + ", ".join(f"{i * 1e6:.3g} μA -> {num(c.largest_dL_m, '.3g', ' m')}"
                                                       for i, _, c in self.rows[:4]) + (", ..." if len(self.rows) > 4
                                                                                         else ""))

    def to_dict(self):
        return {"unlimited_peak_current_uA": self.unlimited_peak_A * 1e6,
                "rows": [{"max_abs_current_uA": i * 1e6, "design_converges": ok, **c.to_dict()}
                         for i, ok, c in self.rows]}


def current_limit_study(design: TetherDesign, factors=CURRENT_FACTORS, iterations: int = 10) -> CurrentLimitStudy:
    """The capture search (`capture_dL`) at current limits ``factors`` x the unlimited loop's peak current."""
    from ..tether.saturation import converges

    act = design.actuator
    if act is None:
        raise ParameterError("actuator", "the design has no [actuator] section")
    free = dataclasses.replace(design, actuator=dataclasses.replace(act, max_abs_current_uA=None))
    peak = _peak(actuator_response(free, orbits=CAPTURE_ORBITS), "I1", "I2") * 1e-6
    rows = []
    for factor in factors:
        limited = dataclasses.replace(design, actuator=dataclasses.replace(act, max_abs_current_uA=factor * peak * 1e6))
        try:
            ok = converges(limited, actuator_response(limited, orbits=CAPTURE_ORBITS))
        except SimulationError:
            ok = False
        rows.append((factor * peak, ok, capture_dL(limited, iterations=iterations)))
    return CurrentLimitStudy(unlimited_peak_A=peak, rows=tuple(rows))


def voltage_capture_separation(design: TetherDesign) -> float | None:
    r"""Largest separation L_max [m] at which potentials bounded by V_max still hold the craft on the nadir.

    The equal-magnitude charge the limit allows at separation L (single spheres, module docstring) is
    :math:`q_{max}(L) = V_{max} / (k_c\,\max_i |1/R_i - 1/L|)`; the charge product the nadir needs grows as
    :math:`|Q_{ref}| (L/L_{ref})^3` (Eq. 7), so L_max solves :math:`q_{max}(L)^2 = |Q_{ref}| (L/L_{ref})^3`
    (SciPy ``brentq`` between L_ref and the first L where the balance fails).  None without a voltage limit
    or when the limit cannot hold even L_ref.  The static counterpart of the capture search, as
    `lincoulomb.tether.saturation.capture_separation` is for a charge bound.
    """
    from scipy.optimize import brentq

    r1, r2, v_max, _, _ = _actuator_numbers(design)
    if v_max is None:
        return None
    f = design.formation
    k_c, q_ref, l_ref = f.coulomb_constant, abs(f.reference_charge_product), f.separation

    def balance(length):
        q_max = v_max / (k_c * max(abs(1.0 / r1 - 1.0 / length), abs(1.0 / r2 - 1.0 / length)))
        return np.log(q_max**2) - np.log(q_ref * (length / l_ref) ** 3)

    if balance(l_ref) <= 0:
        return None
    hi = 2.0 * l_ref
    while balance(hi) > 0:
        hi *= 2.0
    return float(brentq(balance, l_ref, hi, xtol=1e-12 * l_ref, rtol=1e-14))
