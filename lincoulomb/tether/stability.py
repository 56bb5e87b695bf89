"""Stability figures of a tether design: poles, damping, decay, settling, margins.

All figures are computed on the canonical model (time unit 1/Omega) and
reported in those units ("_nd") and, for frequencies, in rad/s as well.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..core.fmt import brief, num
from ..lti.margins import frequency_response, loop_margins as polynomial_margins
from ..lti.routh import routh_array
from .linear import IN_PLANE, canonical_matrices, closed_loop_matrix, uncontrollable_modes
from .response import linear_response

if TYPE_CHECKING:
    from ..core.history import TimeHistory
    from .params import TetherDesign

__all__ = ["Mode", "Margins", "StabilityFigures", "NyquistTest", "loop_matrices", "loop_transfer",
           "loop_frequency_response", "loop_margins",
           "nyquist_test", "coupled_poles", "modes", "stability_figures"]


@dataclass(frozen=True)
class Mode:
    """One closed-loop pole and what it means (nondimensional units, time 1/Omega)."""

    pole: complex
    natural_frequency: float
    damping: float


@dataclass(frozen=True)
class Margins:
    """Loop margins with the loop broken at the charge input.

    Attributes
    ----------
    gain_margin : float
        Factor on the loop gain, nearest to 1 on a log scale, at which the closed
        loop loses stability (python-control ``stability_margins``); below 1 means
        that reducing the gain destabilizes (the open loop is unstable). inf if none.
    phase_margin_deg : float
        Phase margin [deg] at the gain crossover of smallest |margin|; inf if no crossover.
    stability_margin : float
        Smallest distance of the Nyquist curve from -1 (including its limit 1 at
        high frequency).
    phase_crossover_nd, gain_crossover_nd : float
        Frequencies [Omega] of the two margins (nan if absent).
    gain_margin_lower, gain_margin_upper : float
        The stable interval of loop-gain factors around 1 (0 and inf when unbounded),
        from all phase crossovers, each checked by the Routh test; nan when the
        closed loop is not stable at unit gain.
    """

    gain_margin: float
    phase_margin_deg: float
    stability_margin: float
    phase_crossover_nd: float
    gain_crossover_nd: float
    gain_margin_lower: float
    gain_margin_upper: float

    @property
    def gain_margin_db(self):
        """20 log10 of `gain_margin` (None when infinite)."""
        return None if not np.isfinite(self.gain_margin) else float(20 * np.log10(self.gain_margin))


@dataclass(frozen=True)
class StabilityFigures:
    """Figures of merit of a closed-loop design (see `stability_figures`)."""

    orbit_rate: float
    poles_nd: np.ndarray
    modes: tuple
    uncontrollable_nd: np.ndarray
    margins: Margins
    settling_orbits_dL: float | None
    settling_orbits_psi: float | None

    @property
    def poles_rad_s(self):
        return self.poles_nd * self.orbit_rate

    @property
    def min_decay_rate_nd(self):
        """Slowest decay rate of the coupled modes, -max Re(pole) [Omega]; negative if unstable."""
        return float(-np.max(self.poles_nd.real))

    @property
    def asymptotically_stable(self):
        return self.min_decay_rate_nd > 0

    def __repr__(self) -> str:
        gm, pm = self.margins.gain_margin_db, self.margins.phase_margin_deg
        return brief(self, ("stable" if self.asymptotically_stable else "not asymptotically stable")
                     + f", slowest decay {self.min_decay_rate_nd:.4g} Ω",
                     f"min damping {min((m.damping for m in self.modes), default=float('nan')):.3g}",
                     f"gain margin {num(gm, '.3g', ' dB')}, phase margin {num(pm, '.3g', '°')}",
                     f"settling δL {num(self.settling_orbits_dL, '.3g')}, ψ {num(self.settling_orbits_psi, '.3g')} "
                     "orbits")


def loop_matrices(law):
    """(A, B, K) of the loop K (sI - A)^-1 B broken at the charge input (canonical in-plane model)."""
    a, b = canonical_matrices()
    return a[IN_PLANE, IN_PLANE], b[IN_PLANE, :], np.atleast_2d(np.asarray(law.gain_nd, dtype=float))


def loop_transfer(law):
    """Loop transfer function K (sI - A)^-1 B of the canonical in-plane model (python-control).

    Negative-feedback convention: the closed loop is ``feedback(plant, K)``.
    """
    import control as ct

    a, b, k = loop_matrices(law)
    return ct.ss(a, b, k, 0, inputs=["u"], outputs=["u_fb"], name="loop")


def loop_frequency_response(law, omega=None):
    """python-control's frequency response of `loop_transfer` (a ``FrequencyResponseData``).

    ``omega`` [Omega]: 4000 points from 0.01 to 100 by default (the Bode plot of
    `lincoulomb.tether.plots.bode_nyquist_figure`).
    """
    import control as ct

    omega = np.logspace(-2, 2, 4000) if omega is None else np.asarray(omega, dtype=float)
    return ct.frequency_response(loop_transfer(law), omega)


def loop_margins(law):
    """Gain, phase and stability margins of the loop broken at the charge input.

    The crossings come from `lincoulomb.lti.margins` (python-control's polynomial
    method, without python-control; the tests assert both agree).
    """
    a, b, k = loop_matrices(law)
    found = polynomial_margins(a, b, k)
    gm, pm, sm = found.gain_margin, found.phase_margin_deg, found.stability_margin
    wpc, wgc, gms = found.phase_crossover, found.gain_crossover, found.gain_margins
    # det(sI - A + g B K) = a(s) + g (p(s) - a(s)) for a single input: the Routh test
    # of this polynomial tells exactly whether gain factor g is stabilizing.
    open_poly = np.poly(a)
    delta = np.poly(a - b @ k) - open_poly

    def stable(g):
        return routh_array(open_poly + g * delta).verdict == "stable"

    lower, upper = (0.0, np.inf) if stable(1.0) else (np.nan, np.nan)
    if stable(1.0):
        for g in np.sort(np.asarray(gms, dtype=float)):
            if not np.isfinite(g) or g <= 0:
                continue
            step = 1e-6 * g
            if stable(g - step) != stable(g + step):
                if g < 1.0:
                    lower = max(lower, g)
                else:
                    upper = min(upper, g)
    # python-control reports local minima of |1 + L| only; the loop is strictly proper, so |1 + L| -> 1 at
    # high frequency, and a dense sweep catches a minimum between its samples
    w = np.logspace(-3, 4, 4000)
    sweep = np.abs(1.0 + frequency_response(a, b, k, w))
    sm = min(float(sm), float(sweep.min()), 1.0)
    return Margins(gain_margin=float(gm), phase_margin_deg=float(pm), stability_margin=float(sm),
                   phase_crossover_nd=float(wpc), gain_crossover_nd=float(wgc),
                   gain_margin_lower=float(lower), gain_margin_upper=float(upper))


@dataclass(frozen=True)
class NyquistTest:
    """The Nyquist criterion on the loop broken at the charge input (see `nyquist_test`).

    Attributes
    ----------
    encirclements : int
        N, the clockwise encirclements of -1 by the Nyquist curve (python-control's
        ``count``); negative numbers are counterclockwise encirclements.
    open_loop_poles : tuple of complex
        The poles of the loop [Omega]; those on the imaginary axis lie outside the
        Nyquist contour, which python-control indents to their right.
    open_loop_unstable : tuple of complex
        The open-loop poles in the open right half-plane; P is their number.
    closed_loop_unstable : int
        Closed-loop poles in the open right half-plane, counted on the eigenvalues
        (independently of the curve).
    closed_loop_on_axis : int
        Closed-loop poles on the imaginary axis (within 1e-9 of their scale): the
        curve then passes through -1 and the count means nothing.
    response : control.NyquistResponseData
        The curve itself (`lincoulomb.tether.plots.bode_nyquist_figure` draws it).
    """

    encirclements: int
    open_loop_poles: tuple
    open_loop_unstable: tuple
    closed_loop_unstable: int
    closed_loop_on_axis: int
    response: object

    def __repr__(self) -> str:
        return brief(self, f"N = {self.encirclements} encirclements of -1, P = {len(self.open_loop_unstable)} unstable "
                           f"open-loop poles, Z = N + P = {self.predicted_unstable}",
                     f"{self.closed_loop_unstable} unstable closed-loop poles (eigenvalues)")

    @property
    def predicted_unstable(self):
        """Z = N + P: the closed-loop poles in the right half-plane the criterion predicts."""
        return self.encirclements + len(self.open_loop_unstable)

    @property
    def applies(self):
        """Whether the criterion applies: no closed-loop pole on the imaginary axis (the curve misses -1)."""
        return self.closed_loop_on_axis == 0

    @property
    def consistent(self):
        """Whether the criterion applies and Z = N + P equals the count on the closed-loop eigenvalues."""
        return self.applies and self.predicted_unstable == self.closed_loop_unstable

    def to_dict(self):
        return {"encirclements": self.encirclements,
                "open_loop_unstable_poles_nd": [[float(p.real), float(p.imag)] for p in self.open_loop_unstable],
                "predicted_closed_loop_unstable": self.predicted_unstable,
                "closed_loop_unstable": self.closed_loop_unstable, "closed_loop_on_axis": self.closed_loop_on_axis,
                "consistent": self.consistent}


def nyquist_test(law):
    """The `NyquistTest` of a law: python-control's Nyquist curve and encirclement count of its loop.

    The open loop (the in-plane motion at the reference charge) has one unstable
    pole for every law, sqrt(1 + sqrt(28)) = 2.508 Omega, so a stabilizing law
    encircles -1 once counterclockwise: N = -1, P = 1, Z = N + P = 0.
    """
    import control as ct

    a, _, _ = loop_matrices(law)
    poles = np.linalg.eigvals(a)
    tol = 1e-9 * max(1.0, float(np.abs(poles).max()))
    response = ct.nyquist_response(loop_transfer(law), warn_encirclements=False, warn_nyquist=False)
    closed = coupled_poles(law)
    closed_tol = 1e-9 * max(1.0, float(np.abs(closed).max()))
    return NyquistTest(encirclements=int(response.count),
                       open_loop_poles=tuple(complex(p) for p in poles[np.lexsort((poles.imag, poles.real))]),
                       open_loop_unstable=tuple(complex(p) for p in poles if p.real > tol),
                       closed_loop_unstable=int(np.count_nonzero(closed.real > closed_tol)),
                       closed_loop_on_axis=int(np.count_nonzero(np.abs(closed.real) <= closed_tol)),
                       response=response)


def coupled_poles(law):
    """The four closed-loop poles of the coupled psi-dL motion [Omega], sorted by real part."""
    a = closed_loop_matrix(law)[IN_PLANE, IN_PLANE]
    poles = np.linalg.eigvals(a)
    return poles[np.lexsort((poles.imag, poles.real))]


def modes(poles):
    """`Mode` for each pole: natural frequency |p| and damping ratio -Re(p)/|p|."""
    out = []
    for p in poles:
        wn = abs(p)
        out.append(Mode(pole=complex(p), natural_frequency=float(wn),
                        damping=float(-p.real / wn) if wn > 0 else 1.0))
    return tuple(out)


def stability_figures(design: TetherDesign, response: TimeHistory | None = None) -> StabilityFigures:
    """Compute the `StabilityFigures` of a design.

    The settling times come from a linear simulation of the design's initial
    condition over ``design.simulation.orbits`` (``response``, when the caller
    has it already); a history that has not settled by then gives None.
    """
    poles = coupled_poles(design.law)
    response = linear_response(design) if response is None else response
    return StabilityFigures(
        orbit_rate=design.formation.orbit_rate,
        poles_nd=poles,
        modes=modes(poles),
        uncontrollable_nd=uncontrollable_modes(canonical_matrices()),
        margins=loop_margins(design.law),
        settling_orbits_dL=response.settling_orbits("dL"),
        settling_orbits_psi=response.settling_orbits("psi"),
    )
