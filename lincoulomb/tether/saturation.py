r"""What a charge bound does to a tether design: histories and the region of convergence.

With every |q_i| <= q_max the two craft can make at most |Q| = q_max^2. On the
nadir the largest attraction then balances the (linearized) gravity gradient
only up to the capture separation

.. math:: k_c \frac{q_{max}^2}{L^2} = 3\Omega^2 \mu_r L
   \quad\Rightarrow\quad L_{max} = L_{ref} \left(\frac{q_{max}^2}{|Q_{ref}|}\right)^{1/3}

(Natarajan & Schaub Eq. 7 solved for L); beyond it the craft drift apart
whatever the law does. `saturation_study` measures the largest initial dL (and
psi) from which the saturated loop still converges, by bisection over nonlinear
simulations (the capture search of `lincoulomb.core.capture`), and compares it with this static limit.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..core.errors import ParameterError, SimulationError
from ..core.fmt import brief, num
from .nonlinear.residual import libration_residual, theta_amplitude
from .nonlinear.simulate import nonlinear_response, nonlinear_responses
from .response import linear_response

if TYPE_CHECKING:
    from ..core.history import TimeHistory

__all__ = ["capture_separation", "converges", "capture_limits", "SaturationStudy", "saturation_study"]

#: Orbits each bisection simulation runs before convergence is judged on its last orbit.
BISECTION_ORBITS = 4.0


def capture_separation(formation, max_abs_charge):
    """Largest separation L_max [m] at which charges bounded by ``max_abs_charge`` [C] hold the craft."""
    return formation.separation * (max_abs_charge**2 / abs(formation.reference_charge_product)) ** (1.0 / 3.0)


def _tolerances(design):
    residual = libration_residual(design.law, theta_amplitude(design.initial, design.formation.orbit_rate))
    return max(3.0 * residual.dL_peak_to_peak(design.formation.separation), 0.01 * design.formation.separation), 0.02


def converges(design, response):
    """Whether a nonlinear history has converged: on its last orbit |dL| and |psi| stay small.

    |dL| must stay within max(3 x the predicted libration residual, 1 % of L_ref)
    and |psi| within 0.02 rad: the theta libration keeps the nonlinear dL from
    settling to zero (`lincoulomb.nonlinear.residual`), so "converged" means
    "back to the unsaturated steady state".
    """
    tol_dl, tol_psi = _tolerances(design)
    last = response.t_orbits >= response.t_orbits[-1] - 1.0
    return bool(np.max(np.abs(response.dL[last])) <= tol_dl and np.max(np.abs(response.psi[last])) <= tol_psi)


def _converge(design, probes):
    """Whether the loop converges from each (field, value) departure of the design's initial state.

    All probes run at once through the batch runner (`nonlinear_responses`); a
    failed simulation (the craft drift apart or collide) does not converge.
    """
    trials = [dataclasses.replace(design, initial=dataclasses.replace(design.initial, **{field: value}))
              for field, value in probes]
    responses = nonlinear_responses(design, [t.initial for t in trials], orbits=BISECTION_ORBITS)
    return [not isinstance(r, SimulationError) and converges(t, r) for t, r in zip(trials, responses)]


def capture_limits(design, searches, rounds=24, progress=None):
    """How far each initial error may go and the loop still converge: (value, bracket) per (field, limit) search.

    The capture search (`lincoulomb.core.capture.capture_search`, bisection: every round halves each
    bracket, all searches' probes run together through the batch runner) from 0 towards ``limit`` in the
    field ``design.initial.<field>``. A result is (limit, None) when even ``limit`` converges, (None, None)
    when not even 0 does, else (the last converging value, (it, the first failing value)).
    ``progress`` (a callable taking a label) is called before each of the ``rounds + 1`` rounds.
    """
    from ..core.capture import capture_search

    searches = list(searches)

    def held(probes):
        return _converge(design, [(searches[k][0], value) for k, value in probes])

    found = capture_search(held, [(0.0, limit) for _, limit in searches], rounds=rounds, progress=progress)
    return [(c.captured, c.bracket) for c in found]


@dataclass(frozen=True)
class SaturationStudy:
    """Histories and limits of a design with bounded charges."""

    max_abs_charge: float
    linear: TimeHistory
    nonlinear: TimeHistory | None
    nonlinear_error: str | None
    converged: bool
    saturated_fraction_linear: float
    saturated_fraction_nonlinear: float | None
    capture_dL_m: float
    largest_dL_m: float | None
    largest_dL_bracket: tuple | None
    smallest_dL_m: float | None
    smallest_dL_bracket: tuple | None
    largest_psi_rad: float | None
    largest_psi_bracket: tuple | None

    def __repr__(self) -> str:
        return brief(self, f"|q| ≤ {self.max_abs_charge * 1e6:.4g} μC, the design " +
                     ("converges" if self.converged else "does not converge"),
                     f"converges from δL(0) {num(self.smallest_dL_m, '.3g')} to {num(self.largest_dL_m, '.3g')} m, "
                     f"ψ(0) up to {num(self.largest_psi_rad, '.3g')} rad",
                     f"saturated {100 * self.saturated_fraction_linear:.3g} % of the linear run")

    def to_dict(self):
        return {
            "max_abs_uC": self.max_abs_charge * 1e6,
            "design_converges": self.converged,
            "nonlinear_error": self.nonlinear_error,
            "saturated_fraction_linear": self.saturated_fraction_linear,
            "saturated_fraction_nonlinear": self.saturated_fraction_nonlinear,
            "capture_dL_m": self.capture_dL_m,
            "largest_converging_dL_m": self.largest_dL_m,
            "largest_converging_dL_bracket_m": self.largest_dL_bracket,
            "smallest_converging_dL_m": self.smallest_dL_m,
            "smallest_converging_dL_bracket_m": self.smallest_dL_bracket,
            "largest_converging_psi_rad": self.largest_psi_rad,
            "largest_converging_psi_bracket_rad": self.largest_psi_bracket,
            "bisection_orbits": BISECTION_ORBITS,
        }


def _saturated_fraction(response):
    return float(np.mean(~np.isclose(response.Q_cmd, response.Q, rtol=1e-9, atol=0)))


#: Progress steps `saturation_study` announces (one per bisection round).
STUDY_STEPS = 25


def saturation_study(design, orbits=None, linear=None, nonlinear=None, progress=None):
    """Simulate a bounded-charge design and find how far its initial errors may go.

    The positive and negative dL limits are searched with psi and theta at
    their design values, the psi limit with the design's dL. A limit is None
    when the loop does not converge even from a zero error in that variable
    (a bound below the equilibrium charge, or an unstable law).

    ``linear`` and ``nonlinear`` take the design's responses when the caller has
    them already: a `TimeHistory`, and a (TimeHistory or None, error or None) pair.
    ``progress`` (a callable taking a label) is called `STUDY_STEPS` times.

    Raises
    ------
    ParameterError
        If the design has no charge bound (``max_abs_charge``).
    """
    if design.max_abs_charge is None:
        raise ParameterError("max_abs_charge", "a saturation study needs a charge bound")
    formation = design.formation
    lin = linear_response(design, orbits) if linear is None else linear
    if nonlinear is not None:
        nl, error = nonlinear
    else:
        try:
            nl, error = nonlinear_response(design, orbits), None
        except SimulationError as exc:
            nl, error = None, str(exc)
    capture = capture_separation(formation, design.max_abs_charge) - formation.separation
    (largest, largest_bracket), (smallest, smallest_bracket), (psi, psi_bracket) = capture_limits(
        design, [("dL", formation.separation), ("dL", -0.8 * formation.separation), ("psi", 1.2)],
        rounds=STUDY_STEPS - 1, progress=progress)
    return SaturationStudy(
        max_abs_charge=design.max_abs_charge, linear=lin, nonlinear=nl, nonlinear_error=error,
        converged=nl is not None and converges(design, nl),
        saturated_fraction_linear=_saturated_fraction(lin),
        saturated_fraction_nonlinear=None if nl is None else _saturated_fraction(nl),
        capture_dL_m=capture, largest_dL_m=largest, largest_dL_bracket=largest_bracket,
        smallest_dL_m=smallest, smallest_dL_bracket=smallest_bracket, largest_psi_rad=psi,
        largest_psi_bracket=psi_bracket)
