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
from typing import TYPE_CHECKING

import numpy as np

from ..core.errors import ParameterError, SimulationError

if TYPE_CHECKING:
    from ..tether.params import TetherDesign

__all__ = ["TRACKING_TIME_S", "ActuatorResponse", "actuator_response", "actuator_responses", "capture_search",
           "reference_voltages", "CaptureSearch", "CurrentLimitStudy", "current_limit_study",
           "voltage_capture_separation"]

#: Time constant of the emitter's tracking when only a current limit is given [s].
TRACKING_TIME_S = 1.0
#: Below this lag (Omega tau_c) the current is reported as the target charges' rate (see `_simulator`).
FAST_LAG_ND = 1e-6
#: Orbits each capture-search run lasts before convergence is judged on its last orbit.
CAPTURE_ORBITS = 4.0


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
    from .elastance import craft_elastance

    s_c = craft_elastance(a.craft_spheres([[f.separation, 0.0, 0.0], [0.0, 0.0, 0.0]]), f.coulomb_constant)
    return s_c @ q


@dataclass(frozen=True)
class ActuatorResponse:
    """Histories of the nonlinear loop with the actuator (SI units).

    ``response`` is the tether `lincoulomb.tether.response.Response` (δL, ψ, θ, realised charges);
    ``voltages`` (2, n) the potentials of the realised charges (within the limit up to the lag), ``commanded_voltages`` (2, n) those the
    law's charges would need, ``currents`` (2, n) dq/dt [A].
    """

    response: object
    voltages: np.ndarray
    commanded_voltages: np.ndarray
    currents: np.ndarray
    max_abs_voltage: float | None
    max_abs_current: float | None

    @property
    def peak_voltage(self) -> float:
        return float(np.max(np.abs(self.voltages)))

    @property
    def peak_commanded_voltage(self) -> float:
        return float(np.max(np.abs(self.commanded_voltages)))

    @property
    def peak_current(self) -> float:
        return float(np.max(np.abs(self.currents)))

    @property
    def voltage_saturated_fraction(self) -> float:
        if self.max_abs_voltage is None:
            return 0.0
        return float(np.mean(np.any(np.abs(self.commanded_voltages) > self.max_abs_voltage * (1 + 1e-12), axis=0)))

    @property
    def current_saturated_fraction(self) -> float:
        if self.max_abs_current is None:
            return 0.0
        return float(np.mean(np.any(np.abs(self.currents) >= self.max_abs_current * (1 - 1e-9), axis=0)))

    def settling_orbits(self):
        """2 % settling of δL and ψ [orbits] (the larger; None if either has not settled)."""
        times = [self.response.settling_orbits("dL"), self.response.settling_orbits("psi")]
        return None if None in times else max(times)

    def to_dict(self):
        return {"peak_voltage_kV": self.peak_voltage / 1e3, "peak_commanded_voltage_kV": self.peak_commanded_voltage / 1e3,
                "peak_current_uA": self.peak_current * 1e6,
                "voltage_saturated_fraction": self.voltage_saturated_fraction,
                "current_saturated_fraction": self.current_saturated_fraction,
                "settling_orbits_dL": self.response.settling_orbits("dL"),
                "settling_orbits_psi": self.response.settling_orbits("psi")}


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


@lru_cache(maxsize=16)
def _simulator(formation, gain, q_eq, settings, tau_end, n_samples, actuator, collision_fraction):
    import casadi as ca

    from ..core.integrate import integrator
    from ..tether.nonlinear.equations import tether_model

    r1, r2, v_max, tau_c, i_max = actuator
    model = tether_model(formation)
    w = formation.orbit_rate
    scale = np.sqrt(abs(formation.reference_charge_product))     # canonical charge unit [C]
    k_c = formation.coulomb_constant
    qs = ca.SX.sym("q", 2)                                        # realised charges / scale
    hill = model.hill_expr
    z = (hill[1], hill[4], hill[0] - 1.0, hill[3])
    q_cmd = q_eq - sum((k * zk for k, zk in zip(gain, z) if k != 0.0), ca.SX(0))
    s = ca.sqrt(ca.fabs(q_cmd))
    q1c, q2c = s, ca.if_else(q_cmd < 0, -s, s)
    length = hill[0] * formation.separation                       # current L [m]
    v1c = k_c * scale * (q1c / r1 + q2c / length)
    v2c = k_c * scale * (q2c / r2 + q1c / length)
    if v_max is not None:
        v1, v2 = ca.fmin(ca.fmax(v1c, -v_max), v_max), ca.fmin(ca.fmax(v2c, -v_max), v_max)
    else:
        v1, v2 = v1c, v2c
    det = k_c * (1.0 / (r1 * r2) - 1.0 / length**2)
    t1 = (v1 / r2 - v2 / length) / det / scale                    # target charges / scale
    t2 = (v2 / r1 - v1 / length) / det / scale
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
    # the lag is stiff (1/tau_nd ~ 1e4): BDF with Newton iterations
    flow = integrator("tether_actuator", {"x": xa, "ode": ode}, tau[1:], method=settings.integrator,
                      rel_tol=settings.rel_tol, abs_tol=settings.abs_tol, linear_multistep_method="bdf")
    # current in A, voltages of the realised charges in V
    vr1 = k_c * scale * (qs[0] / r1 + qs[1] / length)
    vr2 = k_c * scale * (qs[1] / r2 + qs[0] / length)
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
    post = ca.Function("actuator_post", [xa], [ca.vertcat(hill, qs, vr1, vr2, v1c, v2c, reported * w * scale)])
    targets = ca.Function("actuator_targets", [model.x], [ca.vertcat(t1, t2)])
    x0 = ca.MX.sym("x0", xa.numel())
    traj = ca.horzcat(x0, flow(x0=x0)["xf"])
    whole = ca.Function("actuator_whole", [x0], [traj, post.map(tau.size)(traj)])
    return whole, targets, tau, scale


def _setup(design, orbits, collision_fraction):
    from ..tether.nonlinear.equilibrium import reference_equilibrium
    from ..tether.response import time_grid

    formation, settings = design.formation, design.simulation
    if settings.control_period is not None:
        raise ParameterError("simulation.control_period_s", "the actuator loop evaluates the law continuously "
                                                            "(sampled control with the actuator: not implemented)")
    equilibrium = reference_equilibrium(formation, settings.reference_charge)
    t = time_grid(formation, settings, orbits)
    q_eq = equilibrium.charge_product / abs(formation.reference_charge_product)
    gain = tuple(float(k) for k in design.law.gain_nd)
    sim = _simulator(formation, gain, float(q_eq), settings, float(t[-1] * formation.orbit_rate), t.size,
                     _actuator_numbers(design), collision_fraction)
    return sim, equilibrium, t


def _x0(design, equilibrium, targets):
    from ..tether.nonlinear.kinematics import initial_state

    x0 = initial_state(design.formation, design.initial, equilibrium)
    return np.concatenate([x0, np.asarray(targets(x0)).ravel()])


def _response(design, t, states, post, collision_fraction):
    from ..core.integrate import check_collision, check_finite
    from ..tether.response import Response

    f = design.formation
    check_finite(states, t / f.orbit_period, " orbits")
    length = post[0] * f.separation
    check_collision(length, f.separation, t / f.orbit_period, " orbits", collision_fraction)
    scale = np.sqrt(abs(f.reference_charge_product))
    q1, q2 = post[6] * scale, post[7] * scale
    w = f.orbit_rate
    resp = Response(t=t, orbit_period=f.orbit_period, dL=length - f.separation, psi=post[1], theta=post[2],
                    dL_dot=post[3] * f.separation * w, psi_dot=post[4] * w, theta_dot=post[5] * w,
                    charge_product=q1 * q2, q1=q1, q2=q2)
    a = design.actuator
    return ActuatorResponse(response=resp, voltages=post[8:10].copy(), commanded_voltages=post[10:12].copy(),
                            currents=post[12:14].copy(), max_abs_voltage=a.max_abs_voltage_V,
                            max_abs_current=a.max_abs_current_A)


def _run(design, sim, equilibrium, t, collision_fraction):
    from ..core.integrate import evaluate

    whole, targets, tau, _ = sim
    x0 = _x0(design, equilibrium, targets)
    out = evaluate(whole, x0, ((tau.size, x0.size), (tau.size, 14)))
    if out is None:
        raise SimulationError("the actuator loop's integration failed (CVODES gave up)")
    states, post = out
    return _response(design, t, np.asarray(states).T, np.asarray(post).T, collision_fraction)


def actuator_response(design: TetherDesign, orbits: float | None = None,
                      collision_fraction: float | None = None) -> ActuatorResponse:
    """Simulate the design's nonlinear closed loop with its ``[actuator]`` (module docstring).

    Raises
    ------
    ParameterError
        Without ``[actuator]``, for multi-sphere craft or sampled control (not implemented).
    SimulationError
        If the integration fails, a state becomes non-finite or the craft collide.
    """
    from ..core.integrate import COLLISION_FRACTION

    cf = COLLISION_FRACTION if collision_fraction is None else collision_fraction
    sim, equilibrium, t = _setup(design, orbits, cf)
    return _run(design, sim, equilibrium, t, cf)


def actuator_responses(design, initials, orbits=None, threads=2):
    """`actuator_response` from many initial states (CasADi map over the built loop); failures as errors."""
    from ..core.integrate import COLLISION_FRACTION, evaluate_batch

    sim, equilibrium, t = _setup(design, orbits, COLLISION_FRACTION)
    whole, targets, tau, _ = sim
    out = []
    trials = [dataclasses.replace(design, initial=i) for i in initials]
    x0s = np.array([_x0(d, equilibrium, targets) for d in trials])
    results = evaluate_batch(whole, x0s, ((tau.size, x0s.shape[1]), (tau.size, 14)), threads)
    for d, res in zip(trials, results):
        if res is None:
            out.append(SimulationError("the actuator loop's integration failed"))
            continue
        try:
            states, post = res
            out.append(_response(d, t, np.asarray(states).T, np.asarray(post).T, COLLISION_FRACTION))
        except SimulationError as exc:
            out.append(exc)
    return out


@dataclass(frozen=True)
class CaptureSearch:
    """Largest initial δL [m] (outward) from which the loop with the actuator still converges."""

    largest_dL_m: float | None
    bracket: tuple | None
    limit_m: float
    orbits: float
    static_dL_m: float | None = None     # L_max - L_ref of `voltage_capture_separation`

    def to_dict(self):
        return {"largest_captured_dL_m": self.largest_dL_m, "bracket_m": self.bracket, "searched_up_to_m": self.limit_m,
                "orbits": self.orbits, "static_capture_dL_m": self.static_dL_m}


def capture_search(design: TetherDesign, limit: float | None = None, iterations: int = 12,
                   batch: int = 4) -> CaptureSearch:
    """Largest initial δL that the actuator loop still captures: a multisection over nonlinear runs.

    Each round runs ``batch`` evenly spaced probes inside the current bracket at once (the CasADi map),
    shrinking it by ``batch + 1``; convergence as `lincoulomb.tether.saturation.converges` (the last of
    `CAPTURE_ORBITS` orbits within the libration residual band).
    """
    from ..tether.saturation import converges

    limit = 2.0 * design.formation.separation if limit is None else float(limit)

    def ok(values):
        initials = [dataclasses.replace(design.initial, dL=v) for v in values]
        results = actuator_responses(design, initials, orbits=CAPTURE_ORBITS)
        return [not isinstance(r, Exception) and converges(dataclasses.replace(design, initial=i), r.response)
                for i, r in zip(initials, results)]

    l_max = voltage_capture_separation(design)
    static = None if l_max is None else l_max - design.formation.separation
    first = ok([0.0, limit])
    if not first[0]:
        return CaptureSearch(None, None, limit, CAPTURE_ORBITS, static)
    if first[1]:
        return CaptureSearch(limit, None, limit, CAPTURE_ORBITS, static)
    lo, hi = 0.0, limit
    for _ in range(iterations):
        probes = list(np.linspace(lo, hi, batch + 2)[1:-1])
        verdicts = ok(probes)
        new_lo, new_hi = lo, hi
        for p, v in zip(probes, verdicts):
            if v:
                new_lo = p
            else:
                new_hi = p
                break
        lo, hi = new_lo, new_hi
        if hi - lo < 1e-4 * design.formation.separation:
            break
    return CaptureSearch(lo, (lo, hi), limit, CAPTURE_ORBITS, static)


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

    def to_dict(self):
        return {"unlimited_peak_current_uA": self.unlimited_peak_A * 1e6,
                "rows": [{"max_abs_current_uA": i * 1e6, "design_converges": ok, **c.to_dict()}
                         for i, ok, c in self.rows]}


def current_limit_study(design: TetherDesign, factors=CURRENT_FACTORS, iterations: int = 10) -> CurrentLimitStudy:
    """The capture search (`capture_search`) at current limits ``factors`` x the unlimited loop's peak current."""
    from ..tether.saturation import converges

    act = design.actuator
    if act is None:
        raise ParameterError("actuator", "the design has no [actuator] section")
    free = dataclasses.replace(design, actuator=dataclasses.replace(act, max_abs_current_uA=None))
    peak = actuator_response(free, orbits=CAPTURE_ORBITS).peak_current
    rows = []
    for factor in factors:
        limited = dataclasses.replace(design, actuator=dataclasses.replace(act, max_abs_current_uA=factor * peak * 1e6))
        try:
            ok = converges(limited, actuator_response(limited, orbits=CAPTURE_ORBITS).response)
        except SimulationError:
            ok = False
        rows.append((factor * peak, ok, capture_search(limited, iterations=iterations)))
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
