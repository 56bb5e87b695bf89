"""Time histories of a tether design: the linear response, and the one history type every tether simulation returns.

`tether_history` makes the `lincoulomb.core.history.TimeHistory` of a tether run from its SI
histories, so the linear model, the nonlinear model and the loop with actuators return the
same signals: the states δL [m], ψ, θ [rad] and their rates, the inputs q1, q2 [μC] and the
charge product Q [μC²] the charges make (with ``Q_cmd``, what the law asked for, when the
charges are bounded).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..core.history import TimeHistory, settling_time
from .formation import equal_magnitude_charges
from .linear import IN_PLANE, canonical_model, closed_loop_matrix, state_scaling

if TYPE_CHECKING:
    from .params import TetherDesign

__all__ = ["STATES", "SIGNALS", "tether_history", "linear_response", "settling_time", "time_grid"]

#: The tether's signals: name -> (unit, label).
SIGNALS = {"dL": ("m", "δL"), "psi": ("rad", "ψ"), "theta": ("rad", "θ"), "dL_dot": ("m/s", "δL̇"),
           "psi_dot": ("rad/s", "ψ̇"), "theta_dot": ("rad/s", "θ̇"), "q1": ("μC", "q₁"), "q2": ("μC", "q₂"),
           "Q": ("μC²", "Q = q₁q₂"), "Q_cmd": ("μC²", "Q commanded")}
#: The state signals, in the order of `lincoulomb.tether.params.InitialState`.
STATES = ("dL", "psi", "theta", "dL_dot", "psi_dot", "theta_dot")


def tether_history(t: np.ndarray, orbit_period: float, states: dict[str, np.ndarray], charge_product: np.ndarray,
                   commanded: np.ndarray | None = None, hold: bool = False, title: str = "",
                   extra: dict[str, tuple[np.ndarray, str, str]] | None = None) -> TimeHistory:
    """The `TimeHistory` of a tether run.

    Parameters
    ----------
    t : ndarray
        Time [s].
    orbit_period : float
        [s].
    states : dict
        `STATES` name -> SI history (m, rad, m/s, rad/s).
    charge_product : ndarray
        Q = q1 q2 the charges make [C²]; the charges follow with equal magnitudes (Eqs. 21-22).
    commanded : ndarray, optional
        The Q the law asked for [C²] when the charges are bounded.
    hold : bool
        The charges are held over each control period.
    extra : dict, optional
        More inputs or outputs: name -> (history, unit, label).
    """
    signals = {name: states[name] for name in STATES}
    with np.errstate(over="ignore"):  # the linear response of an unstable design may leave the float range: inf
        q1, q2 = equal_magnitude_charges(charge_product)
        signals.update(q1=q1 * 1e6, q2=q2 * 1e6, Q=np.asarray(charge_product) * 1e12)
        if commanded is not None:
            signals["Q_cmd"] = np.asarray(commanded) * 1e12
    inputs = ["q1", "q2", "Q"] + (["Q_cmd"] if commanded is not None else [])
    units = {name: unit for name, (unit, _) in SIGNALS.items()}
    labels = {name: label for name, (_, label) in SIGNALS.items()}
    for name, (value, unit, label) in (extra or {}).items():
        signals[name], units[name], labels[name] = value, unit, label
    return TimeHistory(t, signals, units, state_names=STATES, input_names=tuple(inputs), labels=labels, period=orbit_period,
                       hold=hold, title=title)


def time_grid(formation, settings, orbits=None):
    """Sample times [s]: ``samples_per_orbit`` per orbit over ``orbits`` (default the settings')."""
    orbits = settings.orbits if orbits is None else orbits
    count = max(2, int(round(orbits * settings.samples_per_orbit)) + 1)
    return np.linspace(0.0, orbits * formation.orbit_period, count)


def linear_response(design: TetherDesign, orbits: float | None = None) -> TimeHistory:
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
    states = {"psi": s[0], "psi_dot": s[1], "dL": s[2], "dL_dot": s[3], "theta": s[4], "theta_dot": s[5]}
    return tether_history(t, formation.orbit_period, states, product, commanded, title="linear")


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
