r"""Holding a spinning three-craft shape with charge feedback: the law, the nonlinear proof, the capture limit.

The law (`design_hold_law`) runs at a control period :math:`T_s = P/N` with
sample-and-hold charges. At step k it measures the shape coordinates
:math:`y(x_k)` (`lincoulomb.invariant.plant.ShapePlant.coordinates`, exact
nonlinear functions of the relative state) and commands the products

.. math:: p_k = \lambda_k\,p_0 - K_k\,(y_k - y^*_k)_{\rm shape} + \gamma_k\,\hat N

* :math:`K_k`: python-control ``dlqr`` on the exact sampled reduced model
  (`lincoulomb.invariant.control.sampled_model`): one gain for a circular shape, a
  gain per phase for an elliptic one ("frozen-phase" DARE, or the exact periodic LQR
  with ``method="periodic"``), verified by the Floquet multipliers of the periodic
  sampled closed loop.
* :math:`\lambda_k` (``momentum_feedforward``): the angular momentum is conserved and
  measurable but not controllable. At :math:`H_z = kH_0` the design shape is still an
  exact relative equilibrium when the products are scaled by
  :math:`\lambda = 1 + (k^2-1)(1 + e\cos f)` (circular: :math:`k^2`): from the radial
  Kepler equation :math:`\ddot r - r\dot f^2 = a_r` with the angular rate scaled by k
  and :math:`r^3\dot f^2/\mu = p/r = 1 + e\cos f`, the same factor for every craft.
  Without it the law holds the shape offset by `lincoulomb.invariant.control.momentum_offset`
  (Hussein & Schaub's "neighbourhood"), spinning at H/I.
* :math:`\gamma_k \hat N` (``bending_damper``): the out-of-plane bending is not
  controllable at first order, but along the null vector N the charges change its
  stiffness and nothing else to first order, :math:`\ddot b = -\omega_b^2 b + \kappa\gamma b`
  (:math:`b = \zeta_u - \zeta_s`), so
  :math:`\gamma = -\gamma_{max}\,\mathrm{sgn}(\kappa)\,2\omega_b b\dot b/(\omega_b^2b^2 + \dot b^2)`
  pumps energy out of the mode (parametric damping; averaged amplitude decay rate
  :math:`|\kappa|\gamma_{max}/(4\omega_b)` per unit time in 1/n).

Allocation: `lincoulomb.invariant.allocate.ProductAllocator`. The plant is
integrated step by step with CVODES through `lincoulomb.core.integrate.batch`:
several initial states (the proof's cases, or the points of a capture search) run
in one mapped call per control step.
"""

import math
from dataclasses import dataclass, field, replace
from functools import lru_cache

import numpy as np

from ..core.errors import ParameterError
from .allocate import ProductAllocator
from .plant import HZ, PHASE, SHAPE, pair_jacobian
from .shape import craft_positions

__all__ = ["HoldLaw", "design_hold_law", "check_charge_bound", "bending_parameters", "damper_amplitude",
           "bend_offsets", "perturbed_state", "perturbation_size", "run_history", "simulate_hold", "hold_metrics",
           "capture_runs", "hold_capture", "ESCAPE_FACTOR", "STEP_TOLERANCES"]

#: A run stops when a separation exceeds this many times its apoapsis value (the formation flew apart).
ESCAPE_FACTOR = 10.0
#: CVODES tolerances of the closed-loop steps: tight enough that the conserved H_z drifts by < 1e-8 over 20
#: periods (rtol 1e-10 drifted 4e-7, which shifts an angular-momentum offset by 4e-4 of itself).
STEP_TOLERANCES = {"rel_tol": 1e-12, "abs_tol": 1e-14}


def bending_parameters(plant):
    r"""(:math:`\omega_b`, :math:`\kappa`): out-of-plane bending frequency [n] and its stiffness change per unit gamma.

    From the linear model at the design state (periapsis for elliptic shapes):
    :math:`\ddot b = -\omega_b^2 b + \kappa\gamma b` with :math:`b = \zeta_u - \zeta_s` and
    :math:`\gamma` the product change along the unit null vector in input units. The model is
    linear in the products, so the derivative in :math:`\gamma` is a difference with unit step.
    """
    n_hat = plant.null / np.linalg.norm(plant.null)
    t = np.array(plant.coordinate_jacobian(plant.x0))
    t_inv = np.linalg.inv(t)

    def bend_row(p):
        a = t @ plant.linearize(plant.x0, p)[0] @ t_inv
        row = a[11, 8:10] - a[10, 8:10]              # b'' on (zeta_s, zeta_u)
        return row @ np.array([-0.5, 0.5])           # along the bend direction

    omega2 = -bend_row(plant.p0)
    return math.sqrt(max(omega2, 0.0)), float(bend_row(plant.p0 + n_hat) - bend_row(plant.p0))


def damper_amplitude(plant, charge_fraction):
    r"""Null-space amplitude :math:`\gamma_{max}` (input units, unit null vector) that moves no charge by more than
    ``charge_fraction`` of the largest design charge: :math:`\delta q = (\partial Q/\partial q)^{-1}\hat N\,Q_s\gamma`."""
    if charge_fraction <= 0:
        return 0.0
    n_hat = plant.null / np.linalg.norm(plant.null)
    dq = np.linalg.solve(pair_jacobian(plant.charges), n_hat * plant.product_scale)
    return float(charge_fraction * np.max(np.abs(plant.charges)) / np.max(np.abs(dq)))


def check_charge_bound(plant, q_max):
    """Raise `ParameterError` (field ``q_max``) when no charges within ``q_max`` hold the shape.

    The least largest charge over the whole solution line (Hogan & Schaub Sec. III.C,
    `lincoulomb.invariant.charge_bound`) is the smallest bound that can hold the design even
    from a perfect initial state; the message says how far to raise the bound.
    """
    from .charges import charge_bound, design_charges

    bound = charge_bound(design_charges(plant.shape), q_max)
    if not bound.satisfied:
        raise ParameterError("q_max", bound.message())
    return bound


@dataclass(frozen=True)
class HoldLaw:
    """A sampled charge law for one shape (see the module notes). Build with `design_hold_law`.

    Attributes
    ----------
    plant : ShapePlant
    steps : int
        Control steps per period.
    gains : ndarray (steps, 3, 6)
        dp = -K_k z at phase k (product input units, scaled shape coordinates).
    reference : ndarray (steps, 12)
        Design shape coordinates at the control instants.
    q_max : float
        Charge bound [C].
    multipliers : ndarray
        Floquet multipliers of the sampled periodic closed loop (reduced model).
    method : str
        ``"dlqr"`` (circular), ``"frozen"`` or ``"periodic"`` (elliptic).
    momentum_feedforward : bool
    damper : float
        Bending damper amplitude gamma_max (input units, unit null vector); 0 is off.
    bending : (float, float)
        (omega_b, kappa) of `bending_parameters`.
    use_null_space : bool
    anomaly_mid_step : ndarray (steps,)
        True anomaly of the design at the middle of each step (elliptic feed-forward).
    """

    plant: object
    steps: int
    gains: np.ndarray
    reference: np.ndarray
    q_max: float
    multipliers: np.ndarray
    method: str
    momentum_feedforward: bool = True
    damper: float = 0.0
    bending: tuple = (0.0, 0.0)
    use_null_space: bool = True
    anomaly_mid_step: np.ndarray | None = field(default=None, repr=False)

    @property
    def dt(self):
        """Control period in units of 1/n."""
        return 2 * math.pi / self.steps

    @property
    def max_abs_multiplier(self):
        """Largest |Floquet multiplier| of the sampled closed loop per period."""
        return float(np.max(np.abs(self.multipliers)))

    def with_options(self, **kwargs):
        """A copy with some options changed (``momentum_feedforward``, ``damper``, ``use_null_space``, ``q_max``)."""
        return replace(self, **kwargs)


def design_hold_law(plant, steps=100, separation_error=0.05, charge_margin=0.1, q_max=None, method="frozen",
                    weights=None, momentum_feedforward=True, bending_damper=0.0, use_null_space=True, sampled=None):
    """Design the sampled LQR hold law of a `ShapePlant`.

    Parameters
    ----------
    plant : ShapePlant
    steps : int
        Control steps per period (T_s = P / steps).
    separation_error, charge_margin : float
        Bryson's rule (`lincoulomb.invariant.control.bryson_weights`) [m], [fraction of the largest charge].
    q_max : float, optional
        Charge bound [C]; (1 + charge_margin) times the largest design charge by default.
    method : {"frozen", "periodic"}
        Elliptic shapes: a DARE per phase on the exact one-step maps (default) or the exact
        periodic LQR by the cyclic-reformulation DARE (a 6N-state DARE: tens of seconds at N = 100).
    weights : (q, r), optional
        LQR weights (6 x 6 on the scaled shape coordinates, 3 x 3 on the product input) instead of Bryson's.
    momentum_feedforward : bool
        Scale the products by the measured angular momentum (module notes).
    bending_damper : float
        Fraction of the charge margin spent on the out-of-plane bending damper (0: off).
    use_null_space : bool
        Shift each command to the member of least largest charge.
    sampled : SampledModel, optional
        The exact discretization, when already computed (`lincoulomb.invariant.control.sampled_model`).

    Returns
    -------
    HoldLaw

    Raises
    ------
    ParameterError
        ``q_max`` below the least largest equilibrium charge (with the reason), or an unknown ``method``.
    """
    from .control import bryson_weights, closed_loop_multipliers, cyclic_periodic_lqr, frozen_lqr, sampled_model

    if method not in ("frozen", "periodic"):
        raise ParameterError("method", f"must be 'frozen' or 'periodic', got {method!r}")
    if q_max is not None:
        check_charge_bound(plant, q_max)
    sm = sampled_model(plant, steps) if sampled is None else sampled
    q, r = bryson_weights(plant, separation_error, charge_margin) if weights is None else weights
    q, r = np.asarray(q) * sm.dt, np.asarray(r) * sm.dt          # the continuous cost over one step
    f, g = sm.periodic()
    if not plant.shape.elliptic:
        k = frozen_lqr(sm.f, sm.g, q, r)[0]
        gains, used = np.repeat(k[None], steps, axis=0), "dlqr"
    elif method == "periodic":
        gains, used = cyclic_periodic_lqr(f, g, q, r)[0], "periodic"
    else:
        gains, used = frozen_lqr(f, g, q, r), "frozen"
    tau = np.arange(steps) * sm.dt
    if q_max is None:
        q_max = (1 + charge_margin) * float(np.max(np.abs(plant.charges)))
    return HoldLaw(plant, steps, gains, plant.design_coordinates(tau).T, float(q_max),
                   closed_loop_multipliers(f, g, gains), used, bool(momentum_feedforward),
                   damper_amplitude(plant, bending_damper * charge_margin), bending_parameters(plant),
                   bool(use_null_space), plant.true_anomaly(tau + 0.5 * sm.dt))


# --- initial states -------------------------------------------------------------------------------
def bend_offsets(masses, x):
    """Unit bending pattern w: sum m w = 0, sum m x w = 0, craft 2 one unit off the line 1-3."""
    m = np.asarray(masses, dtype=float)
    lever = (x[1] - x[0]) / (x[2] - x[0])
    mat = np.array([m, m * x, [-(1 - lever), 1.0, -lever]])
    return np.linalg.solve(mat, np.array([0.0, 0.0, 1.0]))


def perturbed_state(plant, dr12=0.0, dr23=0.0, bend_in=0.0, bend_out=0.0, dh=0.0):
    """A perturbed initial state at periapsis, in the plant's scaled frame.

    Parameters
    ----------
    dr12, dr23 : float
        Separation errors [m].
    bend_in, bend_out : float
        Bending angles [rad] in and out of the spin plane: craft 2 is put ``bend * r12 r23 / r13``
        off the line 1-3 by displacements that keep the centre of mass and neither rotate nor
        tilt the line (sum m w = 0, sum m x w = 0).
    dh : float
        Relative angular-momentum mismatch: the craft spin rigidly about z at the rate that makes
        H_z = (1 + dh) H_0 (dh = 0: the design angular momentum, whatever the perturbation).
    """
    shape = plant.shape
    r12, r23 = shape.periapsis
    r12, r23 = r12 + dr12, r23 + dr23
    if r12 <= 0 or r23 <= 0:
        raise ParameterError("dr12" if r12 <= 0 else "dr23", "the perturbed separation must stay positive")
    x = craft_positions(shape.masses, r12, r23 / r12)
    w = bend_offsets(shape.masses, x)
    offset = r12 * r23 / (r12 + r23)
    pos = np.zeros((3, 3))
    pos[:, 0] = x
    pos[:, 1] = math.sin(bend_in) * offset * w
    pos[:, 2] = math.sin(bend_out) * offset * w
    m = np.asarray(shape.masses, dtype=float)
    h0 = plant.h0 * m.sum() * plant.length**2 / plant.time
    omega = (1 + dh) * h0 / float(np.sum(m * (pos[:, 0] ** 2 + pos[:, 1] ** 2)))
    vel = np.zeros((3, 3))
    vel[:, 0] = -omega * pos[:, 1]
    vel[:, 1] = omega * pos[:, 0]
    from .simulate import _scaled_state

    return _scaled_state(shape, pos, vel, spin=plant.spin)


def perturbation_size(plant, dr12=0.0, dr23=0.0, bend_in=0.0, bend_out=0.0, dh=0.0):
    """Largest displacement of a craft from its design position in a `perturbed_state` [m] (``dh`` moves none)."""
    m = np.asarray(plant.shape.masses, dtype=float)

    def craft(x):
        s, u = x[0:3] * plant.length, x[3:6] * plant.length
        r1 = -(m[1] * s + m[2] * (s + u)) / m.sum()
        return np.array([r1, r1 + s, r1 + s + u])

    moved = craft(perturbed_state(plant, dr12, dr23, bend_in, bend_out)) - craft(perturbed_state(plant))
    return float(np.max(np.linalg.norm(moved, axis=1)))


# --- closed-loop simulation --------------------------------------------------------------------------
def held_inputs(records, name, count, width):
    """A controller record as a held input over ``count`` samples: one row per applied step, the last repeated."""
    rows = np.asarray(records.get(name, np.empty((0, width))), dtype=float).reshape(-1, width)[:count - 1]
    if rows.shape[0] == 0:
        return np.full((count, width), np.nan)
    return np.vstack([rows, rows[-1:]])


def run_history(run, length, time, period, title, frame_states, scaled_name):
    """The `TimeHistory` of a three-craft run of the sampled-data engine (`lincoulomb.core.sampled.SampledRun`).

    States ``s`` and ``u`` [m] (the relative vectors r2 - r1, r3 - r2 in ``frame_states``' frame) and their rates
    [m/s]; inputs the held charges ``q`` [μC], the products commanded ``Q_cmd`` and realized ``Q`` [μC²] and
    ``saturated``; the scaled state itself as the output ``scaled_name`` (lengths in ``length`` m, time in
    ``time`` s).
    """
    from ..core.history import TimeHistory

    x = np.asarray(run.states, dtype=float)
    count = x.shape[1]
    signals = {"s": x[0:3].T * length, "u": x[3:6].T * length, "s_dot": x[6:9].T * length / time,
               "u_dot": x[9:12].T * length / time}
    rec = run.records
    signals["q"] = held_inputs(rec, "charges", count, 3) * 1e6
    if "commanded" in rec:
        signals["Q_cmd"] = held_inputs(rec, "commanded", count, 3) * 1e12
    signals["Q"] = held_inputs(rec, "realized", count, 3) * 1e12
    signals["saturated"] = held_inputs(rec, "saturated", count, 1)[:, 0] > 0.5
    signals["converged"] = held_inputs(rec, "converged", count, 1)[:, 0] > 0.5 if "converged" in rec else \
        np.ones(count, dtype=bool)
    signals[scaled_name] = x.T
    units = {"s": "m", "u": "m", "s_dot": "m/s", "u_dot": "m/s", "q": "μC", "Q_cmd": "μC²", "Q": "μC²"}
    labels = {"s": f"r₂ − r₁ ({frame_states})", "u": f"r₃ − r₂ ({frame_states})", "s_dot": "ṡ", "u_dot": "u̇",
              "q": "q₁, q₂, q₃", "Q_cmd": "Q commanded", "Q": "Q realized", "saturated": "saturated",
              "converged": "allocation converged",
              scaled_name: f"scaled state (lengths in {length:g} m, time in {time:.6g} s)"}
    inputs = tuple(n for n in ("q", "Q_cmd", "Q", "saturated", "converged") if n in signals)
    return TimeHistory(np.asarray(run.t) * time, signals, units, state_names=("s", "u", "s_dot", "u_dot"), input_names=inputs,
                       labels=labels, period=period, hold=True, error=run.error, title=title)


def steps_of(history):
    """The control steps a run applied (its samples less one)."""
    return history.t.size - 1


@lru_cache(maxsize=16)
def _hold_loop(plant):
    from ..core.sampled import SampledLoop

    x, p, rhs = plant._sym
    return SampledLoop("hold", x, p, rhs, **STEP_TOLERANCES)


def simulate_hold(law, x0, periods=20.0, open_loop=False, collision_fraction=None):
    """Integrate the three craft under the sampled law from scaled states ``x0`` (12 or 12 x N).

    Parameters
    ----------
    law : HoldLaw
    x0 : array (12,) or (12, N)
        Initial states (`perturbed_state`); N runs advance together on the sampled-data engine
        (`lincoulomb.core.sampled.SampledLoop`), one batched CVODES call per step.
    periods : float
    open_loop : bool
        Hold the design charges instead of the law (the unstable open loop, for comparison).
    collision_fraction : float, optional
        A run stops when a separation falls below this fraction of its periapsis value
        (`lincoulomb.core.integrate.COLLISION_FRACTION` by default).

    Returns
    -------
    list of TimeHistory
        One per initial state (`run_history`: ``s``, ``u`` in the plant's frame, the held charges ``q``, the
        products, ``saturated``, the scaled state ``x``); a run that fails (integrator, collision, escape) keeps
        its history so far with ``error`` set, and never raises.
    """
    from ..core.integrate import COLLISION_FRACTION

    plant = law.plant
    fraction = COLLISION_FRACTION if collision_fraction is None else collision_fraction
    xs = np.asarray(x0, dtype=float).reshape(12, -1)
    count = xs.shape[1]
    total = int(round(periods * law.steps))
    allocators = [ProductAllocator(plant.null, law.q_max, law.use_null_space) for _ in range(count)]
    n_hat = plant.null / np.linalg.norm(plant.null)
    qs = plant.product_scale
    e = plant.shape.eccentricity
    omega_b, kappa = law.bending
    peri = np.asarray(plant.shape.periapsis) / plant.length
    apo = np.asarray(plant.shape.separations) / plant.length

    def controller(k, t, x, runs):
        phase = k % law.steps
        ys = np.array(plant.coordinates(x)).reshape(12, -1)
        out = {name: np.zeros((len(runs), 3)) for name in ("charges", "commanded", "realized")}
        out["saturated"] = np.zeros((len(runs), 1))
        out["converged"] = np.ones((len(runs), 1))
        for col, j in enumerate(runs):
            y = ys[:, col]
            if open_loop:
                out["commanded"][col] = np.asarray(plant.p0) * qs
                out["charges"][col], out["realized"][col] = plant.charges, np.asarray(plant.products)
                continue
            lam = 1.0
            if law.momentum_feedforward:
                ratio2 = (y[HZ] / plant.h0) ** 2
                lam = ratio2 if e == 0 else 1 + (ratio2 - 1) * (1 + e * math.cos(law.anomaly_mid_step[phase]))
            p = lam * plant.p0 - law.gains[phase] @ (y[SHAPE] - law.reference[phase, SHAPE])
            extra = None
            if law.damper:
                b, bd = y[9] - y[8], y[11] - y[10]
                den = omega_b**2 * b * b + bd * bd
                gam = 0.0 if den == 0 else -law.damper * math.copysign(1.0, kappa) * 2 * omega_b * b * bd / den
                extra = gam * n_hat * qs
            out["commanded"][col] = p * qs
            a = allocators[j].solve(out["commanded"][col], extra)
            out["charges"][col], out["realized"][col], out["saturated"][col] = a.charges, a.products, a.saturated
            out["converged"][col] = a.converged
        return out["realized"].T / qs, out

    def events(t, x, runs):
        found = []
        when = t / (2 * math.pi)
        (low12, low23), (high12, high23) = (fraction * peri).tolist(), (ESCAPE_FACTOR * apo).tolist()
        for s12, s23 in zip(np.linalg.norm(x[0:3], axis=0).tolist(), np.linalg.norm(x[3:6], axis=0).tolist()):
            r12, r23 = s12 * plant.length, s23 * plant.length
            if s12 < low12 or s23 < low23:
                found.append(f"craft collide at {when:.3g} periods (r12 = {r12:.4g} m, r23 = {r23:.4g} m)")
            elif s12 > high12 or s23 > high23:
                found.append(f"the formation flies apart at {when:.3g} periods (r12 = {r12:.4g} m, r23 = {r23:.4g} m)")
            else:
                found.append(None)
        return found

    runs = _hold_loop(plant).run(xs, np.arange(total + 1) * law.dt, controller, events=events,
                                 time_unit=(1 / (2 * math.pi), " periods"))
    return [run_history(run, plant.length, plant.time, plant.shape.period, "held shape", "plant frame", "x")
            for run in runs]


def hold_metrics(law, run, last_periods=2.0):
    """Errors of a held-shape run (its `TimeHistory`) over its last ``last_periods`` periods, and the charge use over the whole run.

    Returns
    -------
    dict
        ``completed``, ``error``, ``periods`` (simulated), ``max_ratio_error``, ``max_separation_error_m``
        (r12 and r23 against the design at the same time), ``max_collinearity_error_m`` (craft 2's distance
        from the line 1-3), split into ``max_collinearity_in_plane_m`` and ``max_collinearity_out_of_plane_m``
        (along the angular momentum), ``max_abs_charge_uC``, ``saturated_fraction``, ``unconverged_allocations``
        (control steps whose allocation QP stopped short of its solution), ``spin_rate_ratio``
        (mean spin over the last periods / n, circular shapes), ``hz_ratio`` (H_z / H_0 at the end).
    """
    plant = law.plant
    length = plant.length
    xs, tau = run.x.T, run.t / plant.time
    sel = tau >= tau[-1] - last_periods * 2 * math.pi - 1e-9
    s, u = xs[0:3].T * length, xs[3:6].T * length
    r12, r23 = np.linalg.norm(s, axis=1), np.linalg.norm(u, axis=1)
    design = plant.design_state(tau)
    d12, d23 = np.linalg.norm(design[0:3], axis=0) * length, np.linalg.norm(design[3:6], axis=0) * length
    h = np.array(plant.angular_momentum(xs)).reshape(3, -1).T
    h_hat = h / np.linalg.norm(h, axis=1)[:, None]
    line = (s + u) / np.linalg.norm(s + u, axis=1)[:, None]
    off = s - np.sum(s * line, axis=1)[:, None] * line
    out = np.sum(off * h_hat, axis=1)
    inp = np.linalg.norm(off - out[:, None] * h_hat, axis=1)
    coords = np.array(plant.coordinates(xs)).reshape(12, -1)
    spin = None
    if not plant.shape.elliptic and sel.sum() > 2:
        phase = np.unwrap(coords[PHASE, sel])
        spin = float(plant.spin + (phase[-1] - phase[0]) / (tau[sel][-1] - tau[sel][0]))
    applied = steps_of(run)
    q = np.abs(run.q[:applied]) * 1e-6
    saturated = run.saturated[:applied]
    unconverged = int(np.sum(~run.converged[:applied]))
    return {
        "completed": run.error is None,
        "error": run.error,
        "periods": float(tau[-1] / (2 * math.pi)),
        "max_ratio_error": float(np.max(np.abs(r23[sel] / r12[sel] - plant.shape.chi))),
        "max_separation_error_m": float(max(np.max(np.abs(r12[sel] - d12[sel])), np.max(np.abs(r23[sel] - d23[sel])))),
        "max_collinearity_error_m": float(np.max(np.linalg.norm(off[sel], axis=1))),
        "max_collinearity_in_plane_m": float(np.max(inp[sel])),
        "max_collinearity_out_of_plane_m": float(np.max(np.abs(out[sel]))),
        "max_abs_charge_uC": float(q.max() * 1e6) if q.size else None,
        "saturated_fraction": float(np.mean(saturated)) if saturated.size else 0.0,
        "unconverged_allocations": unconverged,
        "spin_rate_ratio": spin,
        "hz_ratio": float(coords[HZ, -1] / plant.h0),
    }


def capture_runs(run_many, measure, limits, lo, hi, tol=0.05, batch=3, max_rounds=12):
    """The capture search (`lincoulomb.core.capture.capture_search`) of a held formation.

    ``run_many(scales)`` runs the closed loop from the perturbations of those scales together and
    returns their histories; ``measure(history)`` their metrics over the last period (or orbit). A
    scale is held when its run completes with every metric named in ``limits`` within it. Every round
    runs ``batch`` scales between the largest held and the smallest failed one, spaced geometrically
    while they differ by more than a factor 4, until they differ by less than ``tol`` of the held one.

    Returns
    -------
    dict
        ``captured`` (largest scale found to hold, None if not even ``lo``), ``failed`` (smallest found
        not to hold, None if ``hi`` holds), ``runs`` (list of (scale, held, metrics)).
    """
    from ..core.capture import capture_search

    runs = []

    def held(probes):
        scales = [a for _, a in probes]
        flags = []
        for a, run in zip(scales, run_many(scales)):
            met = measure(run)
            ok = met["completed"] and all(met[k] <= v for k, v in limits.items())
            runs.append((float(a), bool(ok), met))
            flags.append(ok)
        return flags

    found = capture_search(held, [(lo, hi)], batch=batch, rounds=max_rounds, rel_tol=tol, spacing="auto")[0]
    return {"captured": found.captured, "failed": found.failed, "runs": runs}


def hold_capture(law, perturbation, lo, hi, periods=5.0, tol=0.05, limits=None, batch=3, max_rounds=12):
    """Largest scale a of ``perturbation(a)`` (an initial state) from which the law still holds the shape
    (`capture_runs` over ``periods``-period runs). Held means: the run completes and over its last period the
    separation and collinearity errors are within ``limits`` (default 1e-3 r12 each)."""
    limit = 1e-3 * law.plant.length
    limits = limits or {"max_separation_error_m": limit, "max_collinearity_error_m": limit}
    return capture_runs(lambda scales: simulate_hold(law, np.column_stack([perturbation(a) for a in scales]), periods),
                        lambda run: hold_metrics(law, run, last_periods=1.0), limits, lo, hi, tol, batch, max_rounds)
