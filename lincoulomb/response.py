"""Time responses of a tether design and the figures taken from them.

`Response` holds the histories that both the linear and (later) the nonlinear
simulation produce, in SI units, so renderers and metrics treat them alike.
"""

from dataclasses import dataclass

import control as ct
import numpy as np

from .formation import equal_magnitude_charges
from .linear import closed_loop, state_scaling

__all__ = ["Response", "linear_response", "settling_time", "time_grid"]


@dataclass(frozen=True)
class Response:
    """Histories of a tether simulation (SI units).

    Attributes
    ----------
    t : ndarray
        Time [s].
    orbit_period : float
        2 pi / Omega [s], to express time in orbits.
    dL, psi, theta, dL_dot, psi_dot, theta_dot : ndarray
        Separation error [m], yaw and pitch [rad] and their rates.
    charge_product : ndarray
        Q = q1 q2 [C^2].
    q1, q2 : ndarray
        Craft charges [C].
    """

    t: np.ndarray
    orbit_period: float
    dL: np.ndarray
    psi: np.ndarray
    theta: np.ndarray
    dL_dot: np.ndarray
    psi_dot: np.ndarray
    theta_dot: np.ndarray
    charge_product: np.ndarray
    q1: np.ndarray
    q2: np.ndarray

    @property
    def t_orbits(self):
        return self.t / self.orbit_period

    def csv_text(self):
        """The history as CSV: t_s, t_orbits, dL_m, psi_rad, theta_rad, the rates, q1_C, q2_C."""
        columns = {"t_s": self.t, "t_orbits": self.t_orbits, "dL_m": self.dL, "psi_rad": self.psi,
                   "theta_rad": self.theta, "dL_dot_m_s": self.dL_dot, "psi_dot_rad_s": self.psi_dot,
                   "theta_dot_rad_s": self.theta_dot, "q1_C": self.q1, "q2_C": self.q2}
        lines = [",".join(columns)]
        data = np.column_stack(list(columns.values()))
        lines += [",".join(f"{v:.17g}" for v in row) for row in data]
        return "\n".join(lines) + "\n"

    def settling_orbits(self, name, fraction=0.02):
        """2 % settling time of history ``name`` in orbits (None if it has not settled)."""
        ts = settling_time(self.t, getattr(self, name), fraction)
        return None if ts is None else ts / self.orbit_period


def time_grid(formation, settings, orbits=None):
    """Sample times [s]: ``samples_per_orbit`` per orbit over ``orbits`` (default the settings')."""
    orbits = settings.orbits if orbits is None else orbits
    count = max(2, int(round(orbits * settings.samples_per_orbit)) + 1)
    return np.linspace(0.0, orbits * formation.orbit_period, count)


def settling_time(t, y, fraction=0.02):
    """Time after which ``|y|`` stays within ``fraction`` of its peak ``max |y|``.

    Returns None when the last sample is still outside the band (not settled
    within the record), and 0 for an identically zero history.
    """
    y = np.abs(np.asarray(y, dtype=float))
    peak = y.max()
    if peak == 0.0:
        return 0.0
    outside = np.flatnonzero(y > fraction * peak)
    last = outside[-1]
    if last == y.size - 1:
        return None
    return float(t[last + 1])


def linear_response(design, orbits=None):
    """Simulate the closed-loop linear model of a design from its initial state.

    The canonical closed loop (`lincoulomb.linear.closed_loop`) is integrated in
    tau = Omega t with python-control and mapped back to SI units; the charges
    follow Eqs. (20)-(22) with Q = Q_ref + dQ.
    """
    formation = design.formation
    t = time_grid(formation, design.simulation, orbits)
    tau = t * formation.orbit_rate
    t_scale = state_scaling(formation)
    z0 = t_scale @ np.asarray(design.initial.dimensional_vector())
    sys = closed_loop(design.law)
    out = ct.initial_response(sys, tau, z0)
    z = np.asarray(out.outputs)[:6]
    u = np.asarray(out.outputs)[6]
    s = np.linalg.solve(t_scale, z)
    q_ref = formation.reference_charge_product
    product = q_ref + abs(q_ref) * u
    q1, q2 = equal_magnitude_charges(product)
    return Response(t=t, orbit_period=formation.orbit_period, psi=s[0], psi_dot=s[1], dL=s[2],
                    dL_dot=s[3], theta=s[4], theta_dot=s[5], charge_product=product, q1=q1, q2=q2)
