r"""Nonlinear verification of an invariant-shape design: Eq. (4) integrated with CasADi/CVODES.

The state is the pair of relative vectors :math:`\mathbf s = \mathbf r_2 - \mathbf r_1`
(r12) and :math:`\mathbf u = \mathbf r_3 - \mathbf r_2` (r23) and their rates, in units
of the apoapsis separation r12 and of time :math:`1/n`, so every state is of order
one and the shape ratio and collinearity are read directly from it. The centre
of mass is fixed (Eq. 1); the inertial positions follow from the relative
vectors and the masses. No gravity; optional Debye shielding of Eq. (4).
A circular shape is integrated in the frame spinning with it, where the design
is a fixed point: there the integrator's truncation error vanishes (with
shielding it otherwise excites the instability a hundred times more than
rounding does). An elliptic shape is integrated in the inertial frame; without
shielding the inverse-square force keeps the computed motion homographic, so
truncation errors stay in the neutral scale and phase directions.

The shape is open-loop unstable. A perturbation of the relative equilibrium
grows like :math:`e^{\lambda t}`, :math:`\lambda = 2.384\,n` for the paper's
example (1.83 n with the nominal products): a factor of about :math:`3 \times 10^6` per
period (`floquet_multipliers`). The
rounding of the initial state and of the right-hand side (:math:`10^{-16}`) thus
reaches order one after about three periods of forward integration, whatever the
integrator and however well the equations are scaled; that growth measures the
instability, not the design. `verify_design` therefore integrates the trajectory
through the design state over a window of ``periods`` periods centred on it,
forward and backward in time (backward = forward from the state with reversed
velocities, the dynamics being time-reversible), which halves the exponent, and
also reports the forward-only run period by period, with the growth rate the
monodromy matrix predicts.
"""

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..core.coulomb import shielding
from ..core.errors import SimulationError
from ..core.fmt import brief
from ..core.history import TimeHistory
from ..core.integrate import COLLISION_FRACTION, check_collision, check_finite, integrator, solve
from ..core.kepler import kepler_eccentric_anomaly

__all__ = ["trajectory", "separations", "Verification", "StabilityFigures", "initial_state", "integrate",
           "design_separations",
           "floquet_multipliers", "relative_equilibrium_eigenvalues", "verify_design", "trajectory_deviations"]

RTOL = 1e-13
ATOL = 1e-15
# BDF, as the verification was validated with (the shapes are unstable: any method's error grows alike)
_METHOD = {"linear_multistep_method": "bdf"}
#: The verification measures how far an (unstable) shape departs from the design, so it stops only when two
#: craft nearly touch, at this fraction of their periapsis separation (not the default collision threshold).
VERIFICATION_COLLISION_FRACTION = 1e-3


def trajectory(t, positions, velocities, period, shape=None):
    """The `TimeHistory` of the three craft's motion (SI, centre of mass at the origin).

    States ``r`` (n, 3 craft, 3) [m] and ``v`` [m/s]; outputs the separations ``r12``, ``r23`` [m] and
    ``collinearity``, craft 2's distance from the line through craft 1 and 3, |s x u| / |s + u| [m];
    with the design's ``shape``, also its separations at the same times, ``r12_design`` and
    ``r23_design`` [m] (`design_separations`, time from periapsis).
    """
    positions, velocities = np.asarray(positions, dtype=float), np.asarray(velocities, dtype=float)
    s = positions[:, 1] - positions[:, 0]
    u = positions[:, 2] - positions[:, 1]
    signals = {"r": positions, "v": velocities, "r12": np.linalg.norm(s, axis=1), "r23": np.linalg.norm(u, axis=1),
               "collinearity": np.linalg.norm(np.cross(s, u), axis=1) / np.linalg.norm(s + u, axis=1)}
    units = {"r": "m", "v": "m/s", "r12": "m", "r23": "m", "collinearity": "m"}
    labels = {"r": "craft positions", "v": "craft velocities", "r12": "r₁₂", "r23": "r₂₃",
              "collinearity": "craft 2 from the line 1-3"}
    if shape is not None:
        design = design_separations(shape, t)
        signals.update(r12_design=design[:, 0], r23_design=design[:, 1])
        units.update(r12_design="m", r23_design="m")
        labels.update(r12_design="r₁₂ of the design", r23_design="r₂₃ of the design")
    return TimeHistory(t, signals, units, state_names=("r", "v"), labels=labels, period=period, title="three craft")


def separations(history):
    """(r12, r23) of a `trajectory` at every sample [m], shape (n, 2)."""
    return np.column_stack([history.r12, history.r23])


def initial_state(shape):
    """Positions and velocities (3 x 3 each, SI) at periapsis, on the x axis, spinning about +z.

    Craft i sits at its periapsis distance from the centre of mass with the
    vis-viva speed of Eq. (32), perpendicular to the line.
    """
    x = shape.periapsis_positions
    speeds = shape.periapsis_speeds
    positions = np.zeros((3, 3))
    velocities = np.zeros((3, 3))
    positions[:, 0] = x
    velocities[:, 1] = np.sign(x) * speeds
    return positions, velocities


def _units(shape):
    return shape.separations[0], 1.0 / shape.mean_motion


def _dynamics(shape, products, spin=0.0):
    """CasADi expression of Eq. (4) in the scaled relative state (s, u, s', u').

    ``spin`` is the rate (in units of n, about +z) of the frame the state is
    written in: 0 for the inertial frame, +-1 for a frame in which a circular
    shape is at rest, where Coriolis and centrifugal terms are added.
    ``products`` are numbers [C^2], or a CasADi expression of them (the control
    plant, `lincoulomb.invariant.plant`, differentiates the same equations with
    respect to the products).
    """
    length, time = _units(shape)
    m1, m2, m3 = shape.masses
    if not isinstance(products, (ca.SX, ca.MX)):
        products = np.asarray(products, dtype=float)
    kappa = shape.coulomb_constant * products * time**2 / length**3
    x = ca.SX.sym("x", 12)
    s, u, sd, ud = x[0:3], x[3:6], x[6:9], x[9:12]

    def pair(d, k):
        r = ca.norm_2(d)
        f = kappa[k] * d / r**3
        if shape.debye_length is not None:
            ratio = r * length / shape.debye_length
            f = f * shielding(ratio)
        return f

    f12, f13, f23 = pair(s, 0), pair(s + u, 1), pair(u, 2)
    a1 = -(f12 + f13) / m1
    a2 = (f12 - f23) / m2
    a3 = (f13 + f23) / m3
    acc_s, acc_u = a2 - a1, a3 - a2
    if spin:
        def frame(r, v):  # -2 w z x v - w z x (w z x r)
            return ca.vertcat(2 * spin * v[1] + spin**2 * r[0], -2 * spin * v[0] + spin**2 * r[1], 0)
        acc_s, acc_u = acc_s + frame(s, sd), acc_u + frame(u, ud)
    return x, ca.vertcat(sd, ud, acc_s, acc_u)


def _spin_cross(spin, r):
    """w z x r for rows of r (n, 3)."""
    return spin * np.column_stack([-r[:, 1], r[:, 0], np.zeros(len(r))])


def _scaled_state(shape, positions, velocities, spin=0.0):
    length, time = _units(shape)
    rel = np.array([positions[1] - positions[0], positions[2] - positions[1]]) / length
    rel_v = np.array([velocities[1] - velocities[0], velocities[2] - velocities[1]]) * time / length
    rel_v = rel_v - _spin_cross(spin, rel)
    return np.concatenate([rel[0], rel[1], rel_v[0], rel_v[1]])


def _inertial(shape, states, tau, spin=0.0):
    """Positions and velocities (n, 3, 3) [SI] from scaled relative states (12, n) at scaled times tau."""
    length, time = _units(shape)
    m1, m2, m3 = shape.masses
    total = m1 + m2 + m3
    cos, sin = np.cos(spin * tau), np.sin(spin * tau)

    def rotate(v):  # frame -> inertial, about z by spin * tau
        return np.column_stack([cos * v[:, 0] - sin * v[:, 1], sin * v[:, 0] + cos * v[:, 1], v[:, 2]])

    s, u = states[0:3].T, states[3:6].T
    sd, ud = states[6:9].T + _spin_cross(spin, s), states[9:12].T + _spin_cross(spin, u)
    out = []
    for a, b, scale in ((s, u, length), (sd, ud, length / time)):
        a, b = rotate(a) * scale, rotate(b) * scale
        r1 = -(m2 * a + m3 * (a + b)) / total
        out.append(np.stack([r1, r1 + a, r1 + a + b], axis=1))
    return out


def integrate(shape, products, duration, samples, reverse=False, rtol=RTOL, atol=ATOL, state=None, frame=None,
              collision_fraction=COLLISION_FRACTION):
    """Integrate Eq. (4) with CVODES from the design state (or ``state``) over ``duration`` [s].

    Parameters
    ----------
    shape : InvariantShape
    products : (Q12, Q13, Q23) [C^2]
    duration : float
        Integration time [s].
    samples : int
        Output intervals (``samples + 1`` points).
    reverse : bool
        Integrate backward in time (returned with negative times).
    state : (positions, velocities), optional
        Initial state (default `initial_state`).
    frame : {"inertial", "spinning"}, optional
        Frame the equations are integrated in. By default a circular shape is
        integrated in the frame spinning with it at n, where the design is a
        fixed point (the integrator's truncation error vanishes there, leaving
        only rounding to excite the unstable mode), an elliptic one in the
        inertial frame. The output is inertial either way.
    collision_fraction : float
        Two craft have collided when a separation falls below this fraction of
        its periapsis value (`lincoulomb.core.integrate.COLLISION_FRACTION`).

    Raises
    ------
    SimulationError
        If CVODES fails, the state becomes non-finite, or two craft collide.
    """
    positions, velocities = initial_state(shape) if state is None else state
    if reverse:
        velocities = -velocities
    if frame is None:
        frame = "inertial" if shape.elliptic else "spinning"
    spin = 0.0 if frame == "inertial" else (-1.0 if reverse else 1.0)
    x, rhs = _dynamics(shape, products, spin)
    _, time = _units(shape)
    grid = np.linspace(0.0, duration / time, int(samples) + 1)
    solver = integrator("invariant", {"x": x, "ode": rhs}, grid, rel_tol=rtol, abs_tol=atol, **_METHOD)
    x0 = _scaled_state(shape, positions, velocities, spin)
    t = grid * time
    states = check_finite(solve(solver, what="three-craft", x0=x0)["xf"], t / shape.period, " periods")
    pos, vel = _inertial(shape, states, grid, spin)
    if reverse:
        t, vel = -t, -vel
    traj = trajectory(t, pos, vel, shape.period, shape)
    check_collision(separations(traj) / np.asarray(shape.periapsis), 1.0, t / shape.period, " periods",
                    collision_fraction)
    return traj


def design_separations(shape, t):
    r"""Design separations (r12, r23) at times ``t`` [s] after periapsis, shape (n, 2) [m].

    Each separation is a Kepler radius :math:`a(1 - e\cos E)` with
    :math:`E - e\sin E = n t` (Kepler's equation, `lincoulomb.kepler.kepler_eccentric_anomaly`).
    """
    t = np.atleast_1d(np.asarray(t, dtype=float))
    e = shape.eccentricity
    apo, peri = np.asarray(shape.separations), np.asarray(shape.periapsis)
    if e == 0.0:
        return np.tile(apo, (t.size, 1))
    anomaly = kepler_eccentric_anomaly(shape.mean_motion * t, e)
    return np.outer(1 - e * np.cos(anomaly), 0.5 * (apo + peri))


def _energy_momentum(shape, products, traj):
    m = np.asarray(shape.masses)
    kinetic = 0.5 * np.einsum("i,nij,nij->n", m, traj.v, traj.v)
    potential = np.zeros_like(kinetic)
    for (i, j), q in zip(((0, 1), (0, 2), (1, 2)), products):
        r = np.linalg.norm(traj.r[:, j] - traj.r[:, i], axis=1)
        shield = 1.0 if shape.debye_length is None else np.exp(-r / shape.debye_length)
        potential += shape.coulomb_constant * q * shield / r
    momentum = np.einsum("i,nij->nj", m, np.cross(traj.r, traj.v))
    return kinetic + potential, momentum, kinetic


def trajectory_deviations(shape, products, traj):
    """Largest departures of a trajectory from the design, and the drift of its first integrals."""
    seps = separations(traj)
    design = design_separations(shape, traj.t)
    energy, momentum, kinetic = _energy_momentum(shape, products, traj)
    h0 = np.linalg.norm(momentum[0])
    return {
        "max_ratio_error": float(np.max(np.abs(seps[:, 1] / seps[:, 0] - shape.chi))),
        "max_collinearity_error_m": float(np.max(traj.collinearity)),
        "max_separation_error_m": float(np.max(np.abs(seps - design))),
        "separation_range_m": {"r12": [float(seps[:, 0].min()), float(seps[:, 0].max())],
                               "r23": [float(seps[:, 1].min()), float(seps[:, 1].max())]},
        "max_energy_drift_rel": float(np.max(np.abs(energy - energy[0])) / max(abs(energy[0]), kinetic[0])),
        "max_angular_momentum_drift_rel": float(np.max(np.linalg.norm(momentum - momentum[0], axis=1)) / h0),
    }


def floquet_multipliers(shape, products, rtol=RTOL, atol=ATOL):
    """Eigenvalues of the one-period monodromy matrix of the design orbit (scaled relative state).

    The sensitivity of the CVODES flow to the initial state (forward
    sensitivities through `casadi.jacobian`); for an invariant shape its
    eigenvalues come in pairs (mu, 1/mu) plus the unit multipliers of the
    symmetries. ``max |mu| > 1`` means the shape is unstable.
    """
    x, rhs = _dynamics(shape, products)
    solver = integrator("monodromy", {"x": x, "ode": rhs}, tf=2.0 * math.pi, rel_tol=rtol, abs_tol=atol, **_METHOD)
    x0 = ca.MX.sym("x0", 12)
    jac = ca.Function("monodromy_matrix", [x0], [ca.jacobian(solver(x0=x0)["xf"], x0)], ["x0"], ["monodromy"])
    monodromy = solve(jac, what="monodromy (CVODES sensitivity)", x0=_scaled_state(shape, *initial_state(shape)))
    return np.linalg.eigvals(monodromy["monodromy"])


def relative_equilibrium_eigenvalues(shape, products):
    """Eigenvalues of Eq. (4) linearized in the frame spinning at n (circular shapes), in units of n.

    An independent check of `floquet_multipliers` (which works in the inertial
    frame): for a circular shape the multipliers are exp(2 pi lambda).
    """
    x, rhs = _dynamics(shape, products, spin=1.0)
    jac = ca.Function("spinning_jacobian", [x], [ca.jacobian(rhs, x)])
    return np.linalg.eigvals(np.array(jac(_scaled_state(shape, *initial_state(shape), spin=1.0))))


@dataclass(frozen=True)
class StabilityFigures:
    """Open-loop stability of the design orbit."""

    multipliers: np.ndarray
    period: float

    @property
    def largest(self):
        """Largest |Floquet multiplier|: growth of the worst perturbation per period."""
        return float(np.max(np.abs(self.multipliers)))

    @property
    def growth_rate(self):
        """ln(largest)/P [1/s]."""
        return math.log(self.largest) / self.period

    @property
    def e_folding_time(self):
        """1/growth_rate [s] (inf when stable)."""
        return math.inf if self.growth_rate <= 0 else 1.0 / self.growth_rate

    def __repr__(self) -> str:
        return brief(self, f"largest |Floquet multiplier| {self.largest:.4g} per period of {self.period:.6g} s",
                     f"e-folding time {self.e_folding_time:.4g} s")

    def to_dict(self):
        return {"unstable": self.largest > 1.0 + 1e-6, "max_floquet_multiplier": self.largest,
                "growth_rate_per_period": math.log(self.largest), "e_folding_time_s": self.e_folding_time,
                "e_folding_time_periods": self.e_folding_time / self.period}


@dataclass(frozen=True)
class Verification:
    """Results of `verify_design`: the centred window, the forward run, and the stability figures."""

    periods: float
    window: TimeHistory
    deviations: dict
    forward: TimeHistory | None
    forward_deviations: list
    forward_error: str | None
    stability: StabilityFigures
    frame: str = "inertial"

    def __repr__(self) -> str:
        d = self.deviations
        return brief(self, f"{self.periods:g} periods: |r23/r12 − χ| ≤ {d['max_ratio_error']:.3g}, collinearity ≤ "
                           f"{d['max_collinearity_error_m']:.3g} m, separation error ≤ {d['max_separation_error_m']:.3g} m",
                     f"open loop: largest Floquet multiplier {self.stability.largest:.4g}")

    def to_dict(self):
        out = dict(self.deviations)
        out["periods"] = self.periods
        out["window_s"] = [float(self.window.t[0]), float(self.window.t[-1])]
        out["integrator"] = {"solver": "cvodes", "rtol": RTOL, "atol": ATOL,
                             "state": "relative vectors r12, r23 scaled by r12 (apoapsis) and 1/n",
                             "frame": self.frame}
        out["forward"] = {"periods": self.periods, "per_period": self.forward_deviations,
                          "completed": self.forward_error is None, "error": self.forward_error}
        out["stability"] = self.stability.to_dict()
        return out


def verify_design(shape, products, periods=3.0, samples_per_period=400):
    """Integrate Eq. (4) from the design state and measure how well the shape holds.

    Parameters
    ----------
    shape : InvariantShape
    products : (Q12, Q13, Q23) [C^2]
    periods : float
        Length of the centred window, and of the forward-only run, in periods.
    samples_per_period : int

    Returns
    -------
    Verification

    Raises
    ------
    SimulationError
        If the centred integration fails (the forward-only run records its failure instead).
    """
    half = 0.5 * periods * shape.period
    count = max(2, int(math.ceil(0.5 * periods * samples_per_period)))
    close = {"collision_fraction": VERIFICATION_COLLISION_FRACTION}
    fwd = integrate(shape, products, half, count, **close)
    bwd = integrate(shape, products, half, count, reverse=True, **close)
    window = trajectory(np.concatenate([bwd.t[:0:-1], fwd.t]), np.concatenate([bwd.r[:0:-1], fwd.r]),
                        np.concatenate([bwd.v[:0:-1], fwd.v]), shape.period, shape)
    deviations = trajectory_deviations(shape, products, window)
    forward, per_period, error = None, [], None
    try:
        forward = integrate(shape, products, periods * shape.period,
                            max(2, int(math.ceil(periods * samples_per_period))), **close)
    except SimulationError as exc:
        error = str(exc)
    if forward is not None:
        index = np.minimum((forward.t / shape.period).astype(int), int(math.ceil(periods)) - 1)
        for k in range(int(math.ceil(periods))):
            sel = np.flatnonzero(index == k)
            part = trajectory(forward.t[sel], forward.r[sel], forward.v[sel], shape.period)
            d = trajectory_deviations(shape, products, part)
            per_period.append({"period": k + 1, "max_ratio_error": d["max_ratio_error"],
                               "max_collinearity_error_m": d["max_collinearity_error_m"],
                               "max_separation_error_m": d["max_separation_error_m"]})
    stability = StabilityFigures(floquet_multipliers(shape, products), shape.period)
    return Verification(periods, window, deviations, forward, per_period, error, stability,
                        "inertial" if shape.elliptic else "spinning at n")
