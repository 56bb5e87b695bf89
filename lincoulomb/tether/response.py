"""Time responses of a tether design and the figures taken from them.

`Response` holds the histories that both the linear and (later) the nonlinear
simulation produce, in SI units, so renderers and metrics treat them alike.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .formation import equal_magnitude_charges
from .linear import IN_PLANE, canonical_model, closed_loop_matrix, state_scaling

if TYPE_CHECKING:
    from .params import TetherDesign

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
    commanded_charge_product : ndarray, optional
        Q the law asked for [C^2] when the charges are bounded (``charge_product``
        is then what the bounded charges achieved); None without a bound.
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
    commanded_charge_product: np.ndarray | None = None

    @property
    def t_orbits(self):
        return self.t / self.orbit_period

    def csv_text(self):
        """The history as CSV: t_s, t_orbits, dL_m, psi_rad, theta_rad, the rates, q1_C, q2_C
        (and Q_commanded_C2, Q_achieved_C2 when the charges are bounded)."""
        columns = {"t_s": self.t, "t_orbits": self.t_orbits, "dL_m": self.dL, "psi_rad": self.psi,
                   "theta_rad": self.theta, "dL_dot_m_s": self.dL_dot, "psi_dot_rad_s": self.psi_dot,
                   "theta_dot_rad_s": self.theta_dot, "q1_C": self.q1, "q2_C": self.q2}
        if self.commanded_charge_product is not None:
            columns["Q_commanded_C2"] = self.commanded_charge_product
            columns["Q_achieved_C2"] = self.charge_product
        lines = [",".join(columns)]
        data = np.column_stack(list(columns.values()))
        lines += [",".join(map(repr, row.tolist())) for row in data]      # shortest round-trip decimals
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


def settling_time(t: np.ndarray, y: np.ndarray, fraction: float = 0.02) -> float | None:
    """Time after which ``|y|`` stays within ``fraction`` of its peak ``max |y|``.

    Returns None when the last sample is still outside the band (not settled
    within the record) or the history is not finite (a diverging linear model
    overflows), and 0 for an identically zero history.
    """
    y = np.abs(np.asarray(y, dtype=float))
    if not np.all(np.isfinite(y)):
        return None
    peak = y.max()
    if peak == 0.0:
        return 0.0
    outside = np.flatnonzero(y > fraction * peak)
    last = outside[-1]
    if last == y.size - 1:
        return None
    return float(t[last + 1])


def linear_response(design: TetherDesign, orbits: float | None = None) -> Response:
    """Simulate the closed-loop linear model of a design from its initial state.

    The canonical closed loop (`lincoulomb.tether.linear.closed_loop`) is solved
    exactly in tau = Omega t (matrix exponential) and mapped back to SI units; the charges
    follow Eqs. (20)-(22) with Q = Q_ref + dQ. With a charge bound the loop gets
    a saturation block: the product the bounded charges can make is
    |Q| <= q_max^2 (the two-craft allocation, `lincoulomb.allocation`), and the
    closed loop becomes a python-control nonlinear system.
    """
    formation = design.formation
    t = time_grid(formation, design.simulation, orbits)
    tau = t * formation.orbit_rate
    t_scale = state_scaling(formation)
    z0 = t_scale @ np.asarray(design.initial.dimensional_vector())
    q_ref = formation.reference_charge_product
    bound = design.charge_bound_nd
    if bound is None:
        z, u = _free_response(design.law, tau, z0)
        commanded = None
    else:
        z, u_cmd, u = _saturated_loop(design.law, bound, tau, z0)
        commanded = q_ref + abs(q_ref) * u_cmd
    s = np.linalg.solve(t_scale, z)
    product = q_ref + abs(q_ref) * u
    q1, q2 = equal_magnitude_charges(product)
    return Response(t=t, orbit_period=formation.orbit_period, psi=s[0], psi_dot=s[1], dL=s[2],
                    dL_dot=s[3], theta=s[4], theta_dot=s[5], charge_product=product, q1=q1, q2=q2,
                    commanded_charge_product=commanded)


def _free_response(law, tau, z0):
    """The unforced closed loop sampled on the uniform grid ``tau``: z_k = expm(A_cl h)^k z0, u_k = -K z_k.

    The exact solution of the linear ODE, computed as python-control's
    `initial_response` does (one matrix exponential of A_cl h, then its powers),
    without loading python-control.
    """
    from scipy.linalg import expm

    a = closed_loop_matrix(law)
    k6 = np.zeros((1, 6))
    k6[0, IN_PLANE] = np.asarray(law.gain_nd, dtype=float)
    c = np.vstack([np.eye(6), -k6])
    step = (tau[-1] - tau[0]) / (tau.size - 1)
    with np.errstate(over="ignore", invalid="ignore"):   # an unstable loop may overflow: a legal result
        propagator = expm(a * step)
        z = np.zeros((6, tau.size))
        z[:, 0] = z0
        for i in range(1, tau.size):
            z[:, i] = propagator @ z[:, i - 1]
        y = c @ z
    return y[:6], y[6]


def _saturated_loop(law, bound, tau, z0):
    """Canonical closed loop with the charge product saturated at |Q|/|Q_ref| <= bound."""
    import control as ct

    plant = canonical_model()
    a, b = plant.A, plant.B[:, 0]
    k = np.zeros(6)
    k[:4] = law.gain_nd

    def applied(z):
        command = -k @ z
        return command, np.clip(-1.0 + command, -bound, bound) + 1.0   # Q/|Q_ref| = -1 + u

    def update(t, z, u, params):
        return a @ z + b * applied(z)[1]

    def output(t, z, u, params):
        return np.concatenate([z, applied(z)])

    sys = ct.nlsys(update, output, states=6, inputs=0, outputs=8, name="tether_saturated")
    out = ct.input_output_response(sys, tau, 0, z0, solve_ivp_method="DOP853",
                                   solve_ivp_kwargs={"rtol": 1e-10, "atol": 1e-12})
    y = np.asarray(out.outputs)
    return y[:6], y[6], y[7]
