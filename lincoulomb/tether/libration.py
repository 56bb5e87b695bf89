r"""Damping the out-of-plane libration by modulating the separation.

No charge moves the pitch angle theta of the two-craft tether in the linear model
(Natarajan & Schaub 2006, Eq. 41a: theta'' = -4 theta in tau = Omega t). The Coulomb
force is central, so it exerts no torque, but it sets the separation L, and L enters
the libration through the relative angular momentum. From the Lagrangian of the
relative motion in the Hill frame (rotating at 1 in canonical units),

.. math::

    T = \tfrac12\left[L'^2 + L^2\theta'^2 + L^2\cos^2\theta\,(1+\psi')^2\right], \qquad
    V = \tfrac12 L^2 \left(1 - 3\cos^2\theta\cos^2\psi\right),

the theta equation is :math:`(L^2\theta')' = -L^2\sin\theta\cos\theta\,[(1+\psi')^2 + 3\cos^2\psi]`,
to first order in the in-plane states (x = dL/L_ref, psi)

.. math:: \theta'' = -4\theta - 2x'\theta' - 2\psi'\theta .

The libration energy :math:`E = \theta'^2/2 + 2\theta^2` then obeys
:math:`E' = -2x'\theta'^2 - 2\psi'\theta\theta'`. With :math:`\theta = A\cos 2\tau` and the
in-plane motion at 4 Omega, :math:`x = \mathrm{Re}(X e^{4j\tau})`, :math:`\psi = \mathrm{Re}(P e^{4j\tau})`,
averaging over a libration period (:math:`E = 2A^2`) gives

.. math:: \frac{dA}{d\tau} = -A\,\left(2\,\mathrm{Im}\,X + \mathrm{Re}\,P\right).

The ``psi'`` term is not negligible: psi follows x' through the Coriolis coupling
(:math:`\psi'' = -3\psi - 2x'`) and returns about a third of the drain. The PD law's own
weak drain is this formula applied to the response to the second-order theta forcing
(`lincoulomb.tether.nonlinear.residual`, X and P proportional to A^2).

**The law.** From the measured theta and theta' (no model of the phase):

.. math::

    A^2 = \theta^2 + \theta'^2/4, \quad s = \theta\theta'/A^2, \quad c = (\theta'^2/4 - \theta^2)/A^2,
    \qquad x_{ref} = \varepsilon(A)\, s, \quad x_{ref}' = 4\varepsilon c, \quad x_{ref}'' = -16\varepsilon s

(on :math:`\theta = A\cos 2\tau`: s = -sin 4tau, c = -cos 4tau, and A is exact). The reference
enters the charge command through the law's own gains, with a feedforward so that x follows it:

.. math:: Q_c/|Q_{ref}| = q_{eq} - K (z - z_{ref}) + (x_{ref}'' - 9 x_{ref})/3, \qquad z_{ref} = (0, 0, x_{ref}, x_{ref}').

If x followed x_ref exactly (X = j eps, P = 0) the decay would be :math:`dA/d\tau = -2\varepsilon A`,
d ln A per orbit = -4 pi eps. The closed loop's response at 4 Omega (`loop_response`, from
`lincoulomb.tether.linear.closed_loop_matrix`) gives the actual X and P per unit eps, so the
averaged prediction is

.. math:: \frac{d\ln A}{d\tau} = -k_{mod}\,\varepsilon(A) - k_{nat}\,A^2, \qquad
          k_{mod} = 2\,\mathrm{Im}\,X_1 + \mathrm{Re}\,P_1

(`modulation_coefficient`, 1.56 for Natarajan & Schaub's PD law instead of 2;
`natural_coefficient`, 0.19, the PD law's own drain). The opposite sign of eps pumps the
libration.

**The schedule.** A modulation whose amplitude scales as a power p of A, eps = g A^p, gives
A^-p = A_0^-p + p k_mod g tau, so eps -> 1/(p k_mod tau) whatever its gain g (1/(2 p tau) for
perfect tracking): it never dies fast (after 20 orbits eps is still about 0.005/p, 13/p cm of dL). `schedule` is instead the full
amplitude ``amplitude`` (the peak of x_ref) above ``on`` and exactly zero below ``off``, a ramp
between: the modulation ends once the libration is down to ``off``, and the in-plane residual
left is the PD law's own, proportional to A^2. With the linear ramp the amplitude approaches
``off`` exponentially at the rate k_mod eps' A, eps' = amplitude/(on - off); the smoothstep
ramp's zero slope at ``off`` makes the approach algebraic and leaves more modulation.

**Design file.** The keys proposed for a ``[libration]`` section, mapping onto `LibrationLaw`
(``enabled``, ``amplitude``, ``on``, ``off``, ``ramp``; ``pump`` is for tests and stays out of it), with
`libration_damping` run over ``orbits`` and `frontier` over ``bounds`` for the report::

    [libration]
    enabled = true          # false: the law alone
    amplitude = 0.008       # peak x_ref = dL_ref/L_ref of the modulation at full gain
    on_rad = 0.025          # full gain above this libration amplitude [rad]
    off_rad = 0.02          # no modulation below this libration amplitude [rad]
    ramp = "linear"         # or "smoothstep"
    orbits = 40.0           # flight of the comparison with the law alone
    bounds = [1.04, 1.05, 1.1, 1.5]   # charge bounds |q|max/q_ref of the frontier (optional)
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..core.errors import ParameterError, SimulationError
from ..core.fmt import brief
from .linear import IN_PLANE, closed_loop_matrix
from .laws.modulation import (RAMPS, LibrationCommand, LibrationLaw, amplitude_estimate, modulation_command,
                              reference, schedule)
from .nonlinear.simulate import nonlinear_response

if TYPE_CHECKING:
    from ..core.history import TimeHistory
    from .params import TetherDesign

__all__ = ["RAMPS", "LOST_FRACTION", "LibrationLaw", "LibrationCommand", "amplitude_estimate", "schedule", "reference",
           "modulation_command", "loop_response", "modulation_coefficient", "natural_coefficient",
           "decay_per_orbit", "predicted_envelope", "theta_envelope", "dL_residual", "LibrationDamping",
           "libration_damping", "LibrationFrontier", "frontier"]

#: Orbits of the design's comparison flights (`libration_damping`) and the frontier's charge bounds (|q|max/q_ref).
STUDY_ORBITS = 40.0
FRONTIER_BOUNDS = (1.04, 1.05, 1.1, 1.25, 1.5)
#: A flight of `frontier` has lost the formation when |dL| exceeds this fraction of L_ref on its last orbit.
LOST_FRACTION = 0.1


def loop_response(control_law):
    """(X, P): the complex amplitudes of x and psi at 4 Omega per unit eps of the reference x_ref = -eps sin 4tau.

    The steady response of the closed-loop linear model (`lincoulomb.tether.linear.closed_loop_matrix`)
    to the command K z_ref + (x_ref'' - 9 x_ref)/3: x = Re(X e^{4j tau}), psi = Re(P e^{4j tau}). X = j
    would be perfect tracking; the psi' coupling of the x row makes it differ.
    """
    a = closed_loop_matrix(control_law)[IN_PLANE, IN_PLANE]
    k = np.asarray(control_law.gain_nd, dtype=float)
    w = 4j
    x_ref = 1j                                       # -sin 4tau = Re(j e^{4j tau})
    u = (k[2] + w * k[3] + (w**2 - 9.0) / 3.0) * x_ref
    z = np.linalg.solve(w * np.eye(4) - a, np.array([0.0, 0.0, 0.0, 3.0 * u]))
    return complex(z[2]), complex(z[0])


def _drain(x, p):
    return 2.0 * x.imag + p.real


def modulation_coefficient(control_law) -> float:
    """k_mod: -d ln A/d tau per unit eps of the modulation, 2 Im X + Re P of `loop_response` (2 for perfect tracking)."""
    return float(_drain(*loop_response(control_law)))


def natural_coefficient(control_law) -> float:
    """k_nat: the law's own drain, -d ln A/d tau = k_nat A^2, from its response to the theta^2 forcing at 4 Omega.

    The forcing of `lincoulomb.tether.nonlinear.residual` (-2 A^2 sin 4tau on psi'', -4 A^2 cos 4tau on x'').
    """
    a = closed_loop_matrix(control_law)[IN_PLANE, IN_PLANE]
    z = np.linalg.solve(4j * np.eye(4) - a, np.array([0.0, 2j, 0.0, -4.0]))
    return float(_drain(complex(z[2]), complex(z[0])))


def decay_per_orbit(control_law, law, amplitude):
    """The averaged d ln A per orbit at libration amplitude A: -2 pi (k_mod eps(A) + k_nat A^2)."""
    eps = schedule(amplitude, law) if law.active else 0.0 * amplitude
    return -2.0 * np.pi * (modulation_coefficient(control_law) * eps + natural_coefficient(control_law) * amplitude**2)


def predicted_envelope(control_law, law, amplitude, orbits, start=0.0):
    """The averaged libration amplitude at the times ``orbits`` [orbits] from A(``start``) = ``amplitude``.

    Integrates dA/d orbit = `decay_per_orbit` A forward (and backward, for times before ``start``).
    """
    from scipy.integrate import solve_ivp

    k_mod, k_nat = modulation_coefficient(control_law), natural_coefficient(control_law)
    active = law.active

    def rate(_, y):
        a = y[0]
        eps = float(schedule(a, law)) if active else 0.0
        return [-2.0 * np.pi * (k_mod * eps + k_nat * a * a) * a]

    orbits = np.asarray(orbits, dtype=float)
    out = np.empty(orbits.size)
    for side in (orbits >= start, orbits < start):
        if not side.any():
            continue
        times = np.sort(orbits[side]) if orbits[side][0] >= start else np.sort(orbits[side])[::-1]
        sol = solve_ivp(rate, (float(start), float(times[-1])), [float(amplitude)], t_eval=times, rtol=1e-10,
                        atol=1e-14, max_step=0.25)
        out[np.flatnonzero(side)[np.argsort(orbits[side])[::1 if times[0] <= times[-1] else -1]]] = sol.y[0]
    return out


def theta_envelope(history, orbits=None):
    """max |theta| over each whole orbit k-1..k, k = 1..orbits, of a history [rad]."""
    count = int(math.floor(history.t_orbits[-1] + 1e-9)) if orbits is None else int(orbits)
    t = history.t_orbits
    return np.array([np.max(np.abs(history.theta[(t >= k - 1) & (t <= k)])) for k in range(1, count + 1)])


def dL_residual(history, orbit):
    """Half the peak-to-peak of dL over the orbit ``orbit`` (orbit - 1 to orbit) [m]."""
    t = history.t_orbits
    window = history.dL[(t >= orbit - 1) & (t <= orbit)]
    return float(0.5 * np.ptp(window))


def _charge_ratio(history, formation):
    """max |q|/q_ref of a history (its Q in μC²)."""
    return float(np.sqrt(np.max(np.abs(history.Q)) * 1e-12 / abs(formation.reference_charge_product)))


@dataclass(frozen=True, repr=False)
class LibrationDamping:
    """The nonlinear flights of a design with and without the separation modulation (`libration_damping`).

    Attributes
    ----------
    law : LibrationLaw
    damped, undamped : TimeHistory
        The design's law with the modulation, and alone.
    orbits : array
        1, 2, ..., the whole orbits flown.
    envelope_damped, envelope_undamped : array
        max |theta| over each orbit [rad].
    envelope_predicted : array
        The averaged prediction (`predicted_envelope`) at the start of each orbit (where a decaying
        envelope has its largest |theta|) [rad], from the
        amplitude estimate after the first orbit (the in-plane transient of the initial state pumps the
        libration a little over it, for the law alone too).
    peak_dL_damped_m, peak_dL_undamped_m : float
        Largest |dL| over the flight [m].
    max_charge_ratio, max_charge_ratio_undamped : float
        Largest |q|/q_ref, q = sqrt(|Q|) (two craft of equal charge), q_ref = sqrt(|Q_ref|).
    residual_dL_damped_m, residual_dL_undamped_m : float
        Half the peak-to-peak of dL over the last orbit [m].
    theta_20_damped, theta_20_undamped : float
        The theta amplitude after 20 orbits (max |theta| over the 20th) [rad]; None for a shorter flight.
    fitted_decay, predicted_decay : float or None
        d ln A per orbit while the gain is full: the slope of ln ``envelope_damped`` over the orbits 2
        to the last one whose predicted amplitude is above ``law.on``, and the mean slope of the
        prediction over the same orbits; None if fewer than three orbits qualify.
    modulation_coefficient, natural_coefficient : float
        k_mod and k_nat of the prediction (module docstring).
    """

    law: LibrationLaw
    damped: TimeHistory
    undamped: TimeHistory
    orbits: np.ndarray
    envelope_damped: np.ndarray
    envelope_undamped: np.ndarray
    envelope_predicted: np.ndarray
    peak_dL_damped_m: float
    peak_dL_undamped_m: float
    max_charge_ratio: float
    max_charge_ratio_undamped: float
    residual_dL_damped_m: float
    residual_dL_undamped_m: float
    theta_20_damped: float | None
    theta_20_undamped: float | None
    fitted_decay: float | None
    predicted_decay: float | None
    modulation_coefficient: float
    natural_coefficient: float

    def __repr__(self) -> str:
        def rad(v):
            return "—" if v is None else f"{v:.3g}"
        return brief(self, f"θ after 20 orbits {rad(self.theta_20_damped)} rad (law alone {rad(self.theta_20_undamped)})",
                     f"last-orbit δL residual {self.residual_dL_damped_m * 100:.3g} cm "
                     f"(law alone {self.residual_dL_undamped_m * 100:.3g})",
                     f"peak |δL| {self.peak_dL_damped_m:.3g} m, |q|/q_ref ≤ {self.max_charge_ratio:.3g}")

    def to_dict(self) -> dict[str, Any]:
        def opt(v):
            return None if v is None else float(v)
        return {
            "law": dataclasses.asdict(self.law),
            "orbits": [int(k) for k in self.orbits],
            "envelope_damped_rad": [float(v) for v in self.envelope_damped],
            "envelope_undamped_rad": [float(v) for v in self.envelope_undamped],
            "envelope_predicted_rad": [float(v) for v in self.envelope_predicted],
            "peak_dL_damped_m": float(self.peak_dL_damped_m),
            "peak_dL_undamped_m": float(self.peak_dL_undamped_m),
            "max_charge_ratio": float(self.max_charge_ratio),
            "max_charge_ratio_undamped": float(self.max_charge_ratio_undamped),
            "residual_dL_damped_m": float(self.residual_dL_damped_m),
            "residual_dL_undamped_m": float(self.residual_dL_undamped_m),
            "theta_20_damped_rad": opt(self.theta_20_damped),
            "theta_20_undamped_rad": opt(self.theta_20_undamped),
            "fitted_decay_per_orbit": opt(self.fitted_decay),
            "predicted_decay_per_orbit": opt(self.predicted_decay),
            "modulation_coefficient": float(self.modulation_coefficient),
            "natural_coefficient": float(self.natural_coefficient),
        }


def _fly(design, law, orbits, bound=None):
    """The nonlinear flight of the design with ``law`` as its modulation (None: the law alone)."""
    design = dataclasses.replace(design, libration=law)
    if bound is not None:
        design = dataclasses.replace(design, max_abs_charge=bound * math.sqrt(abs(design.formation.reference_charge_product)))
    return nonlinear_response(design, orbits=orbits)


def _amplitude_at(history, formation, orbit):
    """A at the output nearest ``orbit``; theta' = theta_dot/Omega."""
    i = int(np.argmin(np.abs(history.t_orbits - orbit)))
    return float(amplitude_estimate(history.theta[i], history.theta_dot[i] / formation.orbit_rate))


def libration_damping(design: TetherDesign, law: LibrationLaw, orbits: float = 40.0) -> LibrationDamping:
    """Fly the nonlinear plant from the design's initial state with its law plus the modulation, and alone.

    Parameters
    ----------
    design : TetherDesign
        Its law (``design.law``), initial state, simulation settings and charge bound.
    law : LibrationLaw
    orbits : float
        Flight time [orbits].

    Raises
    ------
    SimulationError
        If either flight fails.
    """
    orbits = float(orbits)
    if orbits < 1:
        raise ParameterError("orbits", f"must be at least 1, got {orbits!r}")
    damped = _fly(design, law, orbits)
    undamped = _fly(design, None, orbits)
    count = int(math.floor(orbits + 1e-9))
    k = np.arange(1, count + 1)
    env_d, env_u = theta_envelope(damped, count), theta_envelope(undamped, count)
    formation = design.formation
    # the prediction starts from the amplitude measured after the first orbit's in-plane transient
    start = min(1.0, float(damped.t_orbits[-1]))
    predicted = predicted_envelope(design.law, law, _amplitude_at(damped, design.formation, start), k - 1.0, start)
    fitted = fit = None
    window = (k >= 2) & (predicted > law.on)
    if law.active and np.count_nonzero(window) >= 3:
        fitted = float(np.polyfit(k[window], np.log(env_d[window]), 1)[0])
        fit = float(np.polyfit(k[window], np.log(predicted[window]), 1)[0])
    return LibrationDamping(
        law=law, damped=damped, undamped=undamped, orbits=k, envelope_damped=env_d, envelope_undamped=env_u,
        envelope_predicted=predicted, peak_dL_damped_m=float(np.max(np.abs(damped.dL))),
        peak_dL_undamped_m=float(np.max(np.abs(undamped.dL))),
        max_charge_ratio=_charge_ratio(damped, formation), max_charge_ratio_undamped=_charge_ratio(undamped, formation),
        residual_dL_damped_m=dL_residual(damped, count), residual_dL_undamped_m=dL_residual(undamped, count),
        theta_20_damped=float(env_d[19]) if count >= 20 else None,
        theta_20_undamped=float(env_u[19]) if count >= 20 else None,
        fitted_decay=fitted, predicted_decay=fit,
        modulation_coefficient=modulation_coefficient(design.law), natural_coefficient=natural_coefficient(design.law))


@dataclass(frozen=True, repr=False)
class LibrationFrontier:
    """The libration left after ``orbits`` against the charge bound (`frontier`).

    Attributes
    ----------
    bounds : array
        The charge bounds |q| <= bound x q_ref.
    theta_damped, theta_undamped : array
        max |theta| over the last orbit, with the modulation and with the law alone [rad]; NaN where the
        flight failed or the bound lost the formation (|dL| above `LOST_FRACTION` of L_ref on the last orbit).
    peak_dL_damped_m : array
        Largest |dL| of the modulated flight [m] (NaN where lost).
    orbits : float
    law : LibrationLaw
    """

    bounds: np.ndarray
    theta_damped: np.ndarray
    theta_undamped: np.ndarray
    peak_dL_damped_m: np.ndarray
    orbits: float
    law: LibrationLaw

    def __repr__(self) -> str:
        kept = self.theta_damped[np.isfinite(self.theta_damped)]
        span = f"{kept.min():.3g}–{kept.max():.3g} rad" if kept.size else "every flight lost"
        return brief(self, f"{self.bounds.size} bounds {self.bounds.min():.3g}–{self.bounds.max():.3g} q_ref",
                     f"θ after {self.orbits:.3g} orbits {span}",
                     f"{self.bounds.size - kept.size} lost" if kept.size < self.bounds.size else "")

    def to_dict(self) -> dict[str, Any]:
        def listed(values):
            return [None if not np.isfinite(v) else float(v) for v in values]
        return {"bounds_q_ref": listed(self.bounds), "theta_damped_rad": listed(self.theta_damped),
                "theta_undamped_rad": listed(self.theta_undamped), "peak_dL_damped_m": listed(self.peak_dL_damped_m),
                "orbits": float(self.orbits), "law": dataclasses.asdict(self.law)}


def frontier(design: TetherDesign, law: LibrationLaw, bounds, orbits: float = 20.0) -> LibrationFrontier:
    """The theta amplitude after ``orbits`` against the charge bound |q| <= bound x q_ref, modulated and not.

    Each bound clips the command through the simulator's two-craft allocation (|Q| <= bound^2 |Q_ref|),
    the modulation with it. ``bounds`` are ratios to q_ref = sqrt(|Q_ref|) (> 1: the equilibrium needs 1).
    """
    bounds = np.asarray(bounds, dtype=float).ravel()
    if bounds.size == 0 or not np.all(bounds > 0) or not np.all(np.isfinite(bounds)):
        raise ParameterError("bounds", "must be positive, finite numbers")
    count = int(math.floor(float(orbits) + 1e-9))
    out = np.full((3, bounds.size), np.nan)
    for j, bound in enumerate(bounds):
        for row, modulation in ((0, law), (1, dataclasses.replace(law, enabled=False))):
            try:
                history = _fly(design, modulation, orbits, bound)
            except SimulationError:
                continue
            last = history.t_orbits >= history.t_orbits[-1] - 1.0
            if np.max(np.abs(history.dL[last])) > LOST_FRACTION * design.formation.separation:
                continue                                # the bound lost the formation: the craft drifted apart
            out[row, j] = theta_envelope(history, count)[-1]
            if row == 0:
                out[2, j] = np.max(np.abs(history.dL))
    return LibrationFrontier(bounds=bounds, theta_damped=out[0], theta_undamped=out[1], peak_dL_damped_m=out[2],
                             orbits=float(orbits), law=law)
