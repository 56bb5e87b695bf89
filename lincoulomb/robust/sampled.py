r"""Sampled (zero-order hold) and delayed charge control: the longest stable control period.

The in-plane canonical model z' = A z + B u of Eq. (P6) (`lincoulomb.robust.parametric`; Eq. 43 in
vacuum), with u held over each period T (tau units; T/Omega seconds, T/(2 pi) orbits):

.. math::  z_{k+1} = \Phi z_k + \Gamma u_k, \qquad
   \exp\left(\begin{bmatrix}A & B\\ 0 & 0\end{bmatrix}T\right) = \begin{bmatrix}\Phi & \Gamma\\ 0 & 1\end{bmatrix}  (S1)

(python-control ``sample_system(..., method="zoh")``; the block exponential of SciPy's ``expm`` is
the independent check). Under u_k = -K z_k the loop is :math:`z_{k+1} = (\Phi - \Gamma K) z_k` (S2);
with one sample of computational delay, u_k = -K z_{k-1}, it is
:math:`w_{k+1} = [[\Phi, \Gamma], [-K, 0]]\, w_k` with w_k = (z_k, u_k) (S3). Either is stable iff
its spectral radius is below 1. As T -> 0, rho -> exp(T max Re p) (p the continuous poles) with an
O(T^2) error. The bound T* is the first crossing of rho = 1 from T = 0, found by scanning and
refining the first bracket with SciPy's brentq; later crossings are ignored by construction.

For Table 1 the bound without delay is a flip (a real eigenvalue through -1), with one sample of
delay a complex pair through |z| = 1. Just above T* the nonlinear loop does not collide: the
critical mode grows at the predicted rate and then saturates into a bounded oscillation of
metres, and further above it the craft drift apart; `sampling_analysis` runs the nonlinear model
(`lincoulomb.tether.nonlinear.nonlinear_response`, CVODES restarted at every hold) either side of
each bound and compares the growth per orbit with the prediction rho^(periods per orbit).
"""

import dataclasses
import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..core.errors import ParameterError, SimulationError
from ..core.coulomb import DEFAULT_DEBYE_MODEL
from ..core.fmt import brief
from .parametric import closed_loop_matrix, parametric_matrices

__all__ = ["in_plane", "zoh", "zoh_expm", "zoh_eig", "sampled_closed_loop", "spectral_radius", "max_stable_period",
           "NONLINEAR_FACTORS", "SamplingResult", "sampling_analysis"]

#: Control periods of the nonlinear checks, as fractions of each bound.
NONLINEAR_FACTORS = (0.98, 1.02)
#: Orbits of each nonlinear check and its initial dL (a small departure, so the growth is linear at first).
CHECK_ORBITS = 6.0
CHECK_DL_FRACTION = 4e-4


@lru_cache(maxsize=32)
def _in_plane(r, k, model=DEFAULT_DEBYE_MODEL):
    import casadi as ca

    a, b = parametric_matrices(r, k, model)
    return np.array(ca.DM(ca.evalf(a))), np.array(ca.DM(ca.evalf(b)))


def in_plane(r=0.0, k=1.0, model=DEFAULT_DEBYE_MODEL):
    """Numeric in-plane canonical (A, B) of Eq. (P6) (r = L_ref/lambda, k the actuator gain, ``model`` the
    shielding)."""
    a, b = _in_plane(float(r), float(k), model)
    return a.copy(), b.copy()


@lru_cache(maxsize=32)
def _block_eigen(r, k, model=DEFAULT_DEBYE_MODEL):
    a, b = _in_plane(r, k, model)
    big = np.zeros((5, 5))
    big[:4, :4], big[:4, 4:] = a, b
    w, v = np.linalg.eig(big)
    return w, v, np.linalg.inv(v)


def zoh_eig(r, k, period, model=DEFAULT_DEBYE_MODEL):
    """(Phi, Gamma) of Eq. (S1) through the eigendecomposition of [[A, B], [0, 0]] (computed once per r, k).

    The block matrix is diagonalizable: its eigenvalues are 0 and those of A, which solve
    lambda^4 + (7 - s) lambda^2 - 3 s = 0 with s = s(r) >= 9, four distinct non-zero roots. So
    exp(M T) = V exp(Lambda T) V^-1 at the cost of one small product per period: the fast path of the
    scans and the figure (SciPy's ``expm`` and python-control refine the bounds).
    """
    w, v, vi = _block_eigen(float(r), float(k), model)
    e = ((v * np.exp(w * period)) @ vi).real
    return e[:4, :4], e[:4, 4:]


def zoh(a, b, period):
    """(Phi, Gamma) of Eq. (S1) by python-control's ``sample_system(sys, T, method="zoh")``."""
    import control as ct

    n = a.shape[0]
    sysd = ct.sample_system(ct.ss(a, b, np.eye(n), np.zeros((n, b.shape[1]))), period, method="zoh")
    return np.asarray(sysd.A), np.asarray(sysd.B)


def zoh_expm(a, b, period):
    """(Phi, Gamma) of Eq. (S1) from ``scipy.linalg.expm`` of the block matrix [[A, B], [0, 0]] T."""
    from scipy.linalg import expm

    n, m = a.shape[0], b.shape[1]
    big = np.zeros((n + m, n + m))
    big[:n, :n], big[:n, n:] = a, b
    e = expm(big * period)
    return e[:n, :n], e[:n, n:]


def sampled_closed_loop(gain, period, delay=0, r=0.0, k=1.0, method="control", model=DEFAULT_DEBYE_MODEL):
    """Transition matrix of the sampled loop, Eq. (S2) (``delay`` 0) or (S3) (``delay`` 1).

    Parameters
    ----------
    gain : sequence of 4 floats
        K over (psi, psi', x, x') of u = -K z.
    period : float
        Control period T in tau = Omega t units.
    method : {"control", "expm", "eig"}
        Discretization by python-control, by SciPy's block exponential or by the eigendecomposition
        of the block matrix (`zoh_eig`).
    """
    if method == "eig":
        phi, gam = zoh_eig(r, k, period, model)
    else:
        a, b = in_plane(r, k, model)
        phi, gam = (zoh if method == "control" else zoh_expm)(a, b, period)
    kk = np.asarray(gain, dtype=float).reshape(1, 4)
    if delay == 0:
        return phi - gam @ kk
    if delay == 1:
        return np.block([[phi, gam], [-kk, np.zeros((1, 1))]])
    raise ParameterError("delay", f"must be 0 or 1, got {delay!r}")


def spectral_radius(gain, period, delay=0, r=0.0, k=1.0, method="control", model=DEFAULT_DEBYE_MODEL):
    """Largest |eigenvalue| of the sampled loop (stable iff below 1)."""
    return float(np.max(np.abs(np.linalg.eigvals(sampled_closed_loop(gain, period, delay, r, k, method, model)))))


def max_stable_period(gain, delay=0, r=0.0, k=1.0, method="control", t_max=40.0, model=DEFAULT_DEBYE_MODEL):
    """Longest stable control period T* (tau units): the first crossing of rho = 1 from T = 0.

    rho(T) is scanned upward from 0 in steps of 0.02/max|p| (p the continuous closed-loop poles) up to
    ``t_max`` with the eigendecomposition (`zoh_eig`: python-control's ``sample_system`` and SciPy's
    ``expm`` cost a hundred to a thousand times more per call); the first interval that reaches
    rho >= 1 is refined with brentq (xtol 1e-13) on the discretization ``method``, python-control's
    root bracketed tightly about the block exponential's. Returns inf when rho stays below 1. The
    continuous loop must be stable.
    """
    from scipy.optimize import brentq

    poles = np.linalg.eigvals(closed_loop_matrix(gain, r, k, model))
    if np.max(poles.real) >= 0:
        raise ParameterError("gain", "the continuous closed loop is not asymptotically stable: no sampling bound")
    step = 0.02 / np.max(np.abs(poles))
    lo = 0.0
    for hi in np.arange(step, t_max + step / 2, step):
        if spectral_radius(gain, hi, delay, r, k, "eig", model) >= 1.0:
            break
        lo = hi
    else:
        return math.inf
    scan = "eig" if method == "eig" else "expm"
    scan_rho = lambda t: spectral_radius(gain, t, delay, r, k, scan, model) - 1.0  # noqa: E731
    t_star = brentq(scan_rho, max(lo, 1e-12), hi, xtol=1e-13, rtol=4 * np.finfo(float).eps)
    if method in ("expm", "eig"):
        return float(t_star)
    # python-control's root, bracketed tightly about the block exponential's (wide bracket if it falls outside)
    rho = lambda t: spectral_radius(gain, t, delay, r, k, method, model) - 1.0  # noqa: E731
    near = (t_star * (1 - 1e-8), t_star * (1 + 1e-8))
    if rho(near[0]) < 0 < rho(near[1]):
        lo, hi = near
    return float(brentq(rho, max(lo, 1e-12), hi, xtol=1e-13, rtol=4 * np.finfo(float).eps))


def _critical(gain, period, delay, r, model=DEFAULT_DEBYE_MODEL):
    ev = np.linalg.eigvals(sampled_closed_loop(gain, period, delay, r, model=model))
    z = ev[np.argmin(np.abs(np.abs(ev) - 1.0))]
    return [float(z.real), float(z.imag)]


def _envelope_growth(response, separation, first=1, last=5):
    """Geometric mean of the ratio of successive per-orbit max |dL| over orbits [first, last), stopping
    before the envelope leaves the linear range (2 % of L_ref); None with fewer than two orbits."""
    t = response.t_orbits
    env = []
    for i in range(first, last):
        peak = np.max(np.abs(response.dL[(t >= i) & (t < i + 1)]))
        env.append(peak)
        if peak > 0.02 * separation:
            break
    if len(env) < 2:
        return None
    return float(np.exp(np.mean(np.diff(np.log(np.maximum(env, 1e-300))))))


def _nonlinear_check(design, period_tau, delay, gain, r):
    f = design.formation
    dl0 = CHECK_DL_FRACTION * f.separation
    from ..tether.nonlinear import nonlinear_response
    from ..tether.params import InitialState

    # 50 outputs per orbit resolve the per-orbit envelope; each output is one more CVODES restart. A law made
    # for one period (the model predictive law) is flown at the others as its unconstrained fixed gain.
    law = design.law.linear_equivalent() if hasattr(design.law, "linear_equivalent") else design.law
    trial = dataclasses.replace(design, law=law, initial=InitialState(dL=dl0), max_abs_charge=None,
                                simulation=dataclasses.replace(design.simulation, control_period=period_tau / f.orbit_rate,
                                                               orbits=CHECK_ORBITS, samples_per_orbit=50))
    per_orbit = 2.0 * math.pi / period_tau
    predicted = spectral_radius(gain, period_tau, delay, r, model=f.debye_model) ** per_orbit
    out = {"delay_samples": delay, "control_period_s": period_tau / f.orbit_rate, "initial_dL_m": dl0,
           "predicted_growth_per_orbit": predicted}
    try:
        run = nonlinear_response(trial, delay=delay)
    except SimulationError as exc:
        return {**out, "measured_growth_per_orbit": None, "final_orbit_max_abs_dL_m": None,
                "outcome": "diverges", "detail": str(exc)}
    final = float(np.max(np.abs(run.dL[run.t_orbits >= CHECK_ORBITS - 1.0])))
    return {**out, "measured_growth_per_orbit": _envelope_growth(run, f.separation), "final_orbit_max_abs_dL_m": final,
            "outcome": "converges" if final < dl0 else "diverges", "detail": ""}


@dataclass(frozen=True)
class SamplingResult:
    """Longest stable control periods of a design and the nonlinear runs either side (`sampling_analysis`).

    Periods are in seconds; ``curve`` holds the spectral radius against the period for the figure
    (`zoh_eig`; python-control's ZOH agrees to 1e-10).
    """

    orbit_rate: float
    max_period: float
    max_period_delayed: float
    expm_relative_difference: float
    critical: dict
    curve: dict
    checks: tuple
    design_period: float | None

    @property
    def orbit_period(self):
        return 2.0 * math.pi / self.orbit_rate

    def __repr__(self) -> str:
        p = self.orbit_period
        return brief(self, f"longest stable control period {self.max_period:.5g} s ({self.max_period / p:.4f} orbit)",
                     f"with one sample of delay {self.max_period_delayed:.5g} s ({self.max_period_delayed / p:.4f} "
                     "orbit)", f"{len(self.checks)} nonlinear checks")

    def to_dict(self):
        p = self.orbit_period
        return {"max_stable_control_period_s": self.max_period,
                "max_stable_control_period_orbits": self.max_period / p,
                "max_stable_control_period_delayed_s": self.max_period_delayed,
                "max_stable_control_period_delayed_orbits": self.max_period_delayed / p,
                "expm_check_relative_difference": self.expm_relative_difference,
                "critical_eigenvalues": self.critical, "design_control_period_s": self.design_period,
                "nonlinear_checks": list(self.checks)}


@lru_cache(maxsize=8)
def sampling_analysis(design, nonlinear=True):
    """The `SamplingResult` of a design (its nominal plasma, k = 1); ``nonlinear`` runs the checks.

    Computed once per design (a hashable, frozen `TetherDesign`)."""
    f = design.formation
    gain = tuple(float(v) for v in design.law.gain_nd)
    r = 0.0 if f.debye_length is None else f.separation / f.debye_length
    model = f.debye_model
    bounds = {d: max_stable_period(gain, d, r, model=model) for d in (0, 1)}
    independent = max_stable_period(gain, 0, r, method="expm", model=model)
    critical = {name: (_critical(gain, t, d, r, model) if math.isfinite(t) else None)
                for name, d, t in (("no_delay", 0, bounds[0]), ("one_sample_delay", 1, bounds[1]))}
    finite = [t for t in bounds.values() if math.isfinite(t)]
    top = 2.0 * max(finite) if finite else 2.0 * math.pi
    periods = np.linspace(top / 240, top, 240)
    curve = {"period_s": periods / f.orbit_rate,
             "rho": [spectral_radius(gain, t, 0, r, method="eig", model=model) for t in periods],
             "rho_delayed": [spectral_radius(gain, t, 1, r, method="eig", model=model) for t in periods]}
    checks = []
    if nonlinear:
        for delay in (0, 1):
            if math.isfinite(bounds[delay]):
                checks += [{"period_factor": fac, **_nonlinear_check(design, fac * bounds[delay], delay, gain, r)}
                           for fac in NONLINEAR_FACTORS]
    return SamplingResult(orbit_rate=f.orbit_rate, max_period=bounds[0] / f.orbit_rate,
                          max_period_delayed=bounds[1] / f.orbit_rate,
                          expm_relative_difference=abs(independent / bounds[0] - 1.0) if math.isfinite(bounds[0]) else 0.0,
                          critical=critical, curve=curve, checks=tuple(checks),
                          design_period=design.simulation.control_period)
