r"""The tractor flown on the nonlinear plant: both craft in inertial space, the law inside the loop.

Each craft moves under point-mass gravity :math:`-\mu\mathbf r/r^3`; the Coulomb force of the two spheres
(charges from the two-sphere elastance at the current separation, Debye-shielded,
`lincoulomb.tractor.physics`) acts on both, and the servicer's thrust is Hogan & Schaub's law
(`lincoulomb.tractor.law`, exactly as Basilisk's ``etSphericalControl`` computes it) fed with the exact
states and the exact electrostatic force (continuous feedback: the law's time constants, hours, are far
above any control period).  CasADi CVODES (`lincoulomb.core.integrate`) integrates the twelve states.

The debris's osculating semi-major axis (vis-viva) along the run gives the measured drift: the slope of a
least-squares line through it, to compare with the Gauss rate of `lincoulomb.tractor.physics.gauss_rate`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..core.coulomb import debye_factor
from ..core.errors import SimulationError
from ..core.integrate import integrator, solve
from ..core.sampled import SampledLoop
from .law import hill_frame, hogan_schaub_function, thrust_command
from .physics import charges, gauss_rate, osculating_semi_major_axis

__all__ = ["TractorRun", "initial_state", "simulate", "simulate_sampled"]


@dataclass(frozen=True)
class TractorRun:
    """One nonlinear run: times [s], states (k, 12: r_T, v_T, r_D, v_D inertial), the osculating semi-major
    axes [m] of the debris and the servicer, the separation [m], the distance of the debris from its hover
    point in the servicer's Hill frame [m], the debris's fitted drift [m/s] and the Gauss rate at the run's
    mean semi-major axis [m/s]."""

    t: np.ndarray
    states: np.ndarray
    debris_a: np.ndarray
    servicer_a: np.ndarray
    separation: np.ndarray
    hover_error: np.ndarray
    measured_rate: float
    gauss_rate: float

    @property
    def relative_difference(self) -> float:
        """|measured - Gauss| / |Gauss|."""
        return abs(self.measured_rate - self.gauss_rate) / abs(self.gauss_rate)

    def to_dict(self):
        return {"duration_s": float(self.t[-1]), "measured_da_km_per_day": self.measured_rate * 86.4,
                "gauss_da_km_per_day": self.gauss_rate * 86.4, "relative_difference": self.relative_difference,
                "max_separation_error_m": float(np.max(np.abs(self.separation - self.separation[0]))),
                "final_separation_m": float(self.separation[-1]),
                "max_hover_error_m": float(np.max(self.hover_error)), "final_hover_error_m": float(self.hover_error[-1])}


def initial_state(design, offset=(0.0, 0.0, 0.0)):
    """Both craft on the circular orbit in the equatorial plane, the debris at (a, 0, 0), the servicer
    along the track (ahead when leading), both rotating rigidly at n; ``offset`` [m] moves the debris
    in the servicer's Hill frame (radial, along-track, normal)."""
    a, n, L = design.orbit_radius, design.orbit_rate, design.separation
    r_d = np.array([a, 0.0, 0.0])
    r_t = r_d + np.array([0.0, design.direction * L, 0.0])
    r_d = r_d + np.asarray(offset, dtype=float)
    w = np.array([0.0, 0.0, n])
    return np.concatenate([r_t, np.cross(w, r_t), r_d, np.cross(w, r_d)])


def _coulomb(design, rt, rd, ca):
    """The electrostatic force on the servicer [N] (inertial), charges from the elastance at the separation."""
    d = rt - rd
    L = ca.norm_2(d)
    q_t, q_d = charges(design, L)
    return design.coulomb_constant * q_t * q_d * debye_factor(L, design.debye_length) * d / L**3


def _plant(design, x, thrust, fc, ca):
    rt, vt, rd, vd = x[0:3], x[3:6], x[6:9], x[9:12]
    mu = design.mu
    at = -mu * rt / ca.norm_2(rt)**3 + (fc + thrust) / design.servicer_mass
    ad = -mu * rd / ca.norm_2(rd)**3 - fc / design.debris_mass
    return ca.vertcat(vt, at, vd, ad)


def _ode(design, x, ca):
    rt, vt, rd, vd = x[0:3], x[3:6], x[6:9], x[9:12]
    fc = _coulomb(design, rt, rd, ca)
    law = hogan_schaub_function(True)
    thrust = law(rt, vt, rd, vd, fc, ca.DM([design.servicer_mass, design.debris_mass]),
                 ca.DM(list(design.stiffness_gains)), ca.DM(list(design.damping_gains)),
                 ca.DM([design.separation, design.reference_theta, 0.0]), design.mu)
    return _plant(design, x, thrust, fc, ca)


def simulate(design, orbits=3.0, samples_per_orbit=96, offset=(0.0, 0.0, 0.0)):
    """Integrate the tractor for ``orbits`` orbits from `initial_state` (module notes); a `TractorRun`."""
    import casadi as ca

    x = ca.SX.sym("x", 12)
    count = max(2, int(math.ceil(orbits * samples_per_orbit)))
    grid = np.linspace(0.0, orbits * design.orbit_period, count + 1)
    f = integrator("tractor", {"x": x, "ode": _ode(design, x, ca)}, grid=grid[1:], rel_tol=1e-12, abs_tol=1e-7)
    x0 = initial_state(design, offset)
    out = solve(f, "tractor", x0=x0)["xf"]
    return _run(design, grid, np.vstack([x0, np.asarray(out).T]))


def simulate_sampled(design, orbits=3.0, offset=(0.0, 0.0, 0.0), control_period=None):
    """The law flown sampled: every ``control_period`` [s] (the design's ``[simulation] control_period_s``)
    it reads the states and the electrostatic force and its thrust is held until the next instant, as
    Basilisk's flight software runs it; through the shared sampled-data engine
    (`lincoulomb.core.sampled.SampledLoop`).  Outputs at the control instants; a `TractorRun`."""
    import casadi as ca

    period = design.simulation.control_period if control_period is None else float(control_period)
    x, u = ca.SX.sym("x", 12), ca.SX.sym("u", 3)
    loop = SampledLoop("tractor_sampled", x, u, _plant(design, x, u, _coulomb(design, x[0:3], x[6:9], ca), ca),
                       threads=1, rel_tol=1e-12, abs_tol=1e-7)
    force = ca.Function("tractor_coulomb", [x], [_coulomb(design, x[0:3], x[6:9], ca)])
    steps = max(1, int(round(orbits * design.orbit_period / period)))
    times = np.arange(steps + 1) * period

    def controller(k, t, states, runs):
        out = np.zeros((3, states.shape[1]))
        for j in range(states.shape[1]):
            s = states[:, j]
            fc = np.asarray(force(s), dtype=float).ravel()
            out[:, j] = thrust_command(design, s[0:3], s[3:6], s[6:9], s[9:12], fc)
        return out

    run = loop.run(initial_state(design, offset), times, controller)[0]
    if run.error is not None:
        raise SimulationError(f"the sampled tractor run failed: {run.error}")
    return _run(design, run.t, run.states.T)


def _run(design, grid, states):
    a_d = osculating_semi_major_axis(states[:, 6:9], states[:, 9:12], design.mu)
    a_t = osculating_semi_major_axis(states[:, 0:3], states[:, 3:6], design.mu)
    slope = float(np.polyfit(grid, a_d - a_d[0], 1)[0])
    sep = np.linalg.norm(states[:, 0:3] - states[:, 6:9], axis=1)
    target = np.array([0.0, -design.direction * design.separation, 0.0])
    error = np.array([np.linalg.norm(hill_frame(x[0:3], x[3:6]) @ (x[6:9] - x[0:3]) - target) for x in states])
    return TractorRun(grid, states, a_d, a_t, sep, error, slope, float(gauss_rate(design, float(np.mean(a_d)))))
