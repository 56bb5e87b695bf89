"""Linear against nonlinear: the validation of a tether design (Natarajan & Schaub, Sec. V, Fig. 5).

`validate` simulates a design with the linear model and with the nonlinear
CasADi model and puts numbers on the comparison: settling, the residual
oscillation of the nonlinear dL, the theta frequency, the charges, and the
second-order prediction of the residual (`lincoulomb.nonlinear.residual`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..core.fmt import brief, num
from .nonlinear.equilibrium import exact_equilibrium, reference_equilibrium
from .nonlinear.residual import libration_residual, theta_amplitude
from .nonlinear.simulate import nonlinear_response
from .response import linear_response
from .stability import coupled_poles

if TYPE_CHECKING:
    from .params import TetherDesign
    from ..core.history import TimeHistory

__all__ = ["MODELS", "Validation", "validate", "compare_models", "model_metrics", "oscillation_frequency",
           "ResidualRun", "ResidualStudy", "residual_study"]

MODELS = ("linear", "nonlinear")


def oscillation_frequency(t, y):
    """Mean angular frequency [rad/(unit of t)] of an oscillation, from its upward zero crossings.

    Returns None with fewer than two crossings.
    """
    y = np.asarray(y, dtype=float)
    idx = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0))
    if idx.size < 2:
        return None
    crossings = t[idx] - y[idx] * (t[idx + 1] - t[idx]) / (y[idx + 1] - y[idx])
    period = (crossings[-1] - crossings[0]) / (crossings.size - 1)
    return float(2 * np.pi / period)


def model_metrics(response):
    """Figures of one simulated history (SI units, times in orbits)."""
    last = response.t_orbits >= response.t_orbits[-1] - 1.0
    theta_rate = oscillation_frequency(response.t, response.theta)
    return {
        "settling_orbits_dL": response.settling_orbits("dL"),
        "settling_orbits_psi": response.settling_orbits("psi"),
        "final_orbit_ptp_dL_m": float(np.ptp(response.dL[last])),
        "final_orbit_mean_dL_m": float(np.mean(response.dL[last])),
        "final_orbit_ptp_psi_rad": float(np.ptp(response.psi[last])),
        "max_abs_q_C": float(np.max(np.maximum(np.abs(response.q1), np.abs(response.q2)))) * 1e-6,
        "theta_frequency_rad_s": theta_rate,
    }


@dataclass(frozen=True)
class Validation:
    """Linear and nonlinear responses of a design and the figures comparing them."""

    design: TetherDesign
    linear: TimeHistory | None
    nonlinear: TimeHistory | None
    metrics: dict

    def __repr__(self) -> str:
        parts = []
        for model in ("linear", "nonlinear"):
            m = self.metrics.get(model)
            if m:
                parts.append(f"{model}: settling δL {num(m.get('settling_orbits_dL'), '.3g')}, ψ "
                             f"{num(m.get('settling_orbits_psi'), '.3g')} orbits, final-orbit δL peak-to-peak "
                             f"{num(m.get('final_orbit_ptp_dL_m'), '.3g', ' m')}")
        return brief(self, *parts, title=self.design.name)


def validate(design: TetherDesign, models: Sequence[str] = MODELS, orbits: float | None = None) -> Validation:
    """Simulate ``design`` with the chosen models and compare them.

    Parameters
    ----------
    design : TetherDesign
    models : sequence of {"linear", "nonlinear"}
    orbits : float, optional
        Overrides ``design.simulation.orbits``.

    Returns
    -------
    Validation
        ``metrics`` holds ``reference_charge_product_C2`` (Eq. 7), the charge
        product the nonlinear loop runs about, the exact equilibrium, per-model
        figures (`model_metrics`), ``max_abs_diff_dL_m`` between the models and
        the predicted libration residual.

    Raises
    ------
    SimulationError
        If the nonlinear simulation fails.
    """
    lin = linear_response(design, orbits) if "linear" in models else None
    nl = nonlinear_response(design, orbits) if "nonlinear" in models else None
    return compare_models(design, lin, nl, orbits)


def compare_models(design, linear=None, nonlinear=None, orbits=None):
    """The `Validation` of already simulated histories (either may be None: that model was not run)."""
    formation = design.formation
    used = reference_equilibrium(formation, design.simulation.reference_charge)
    exact = exact_equilibrium(formation)
    q_ref = formation.reference_charge_product
    amplitude = theta_amplitude(design.initial, formation.orbit_rate)
    # the steady forced response exists only for a stable loop
    residual = libration_residual(design.law, amplitude) if coupled_poles(design.law).real.max() < 0 else None
    metrics = {
        "design": design.name,
        "models": [m for m, r in (("linear", linear), ("nonlinear", nonlinear)) if r is not None],
        "orbits": float(design.simulation.orbits if orbits is None else orbits),
        "reference_charge": design.simulation.reference_charge,
        "reference_charge_product_C2": q_ref,
        "reference_charge_product_used_C2": used.charge_product,
        "exact_equilibrium": {
            "charge_product_C2": exact.charge_product,
            "formation_rate_rad_s": exact.formation_rate,
            "relative_difference_from_Q_ref": (exact.charge_product - q_ref) / abs(q_ref),
            "relative_rate_difference": (exact.formation_rate - formation.orbit_rate) / formation.orbit_rate,
        },
        "libration_residual": {
            "theta_amplitude_rad": amplitude,
            "predicted_ptp_dL_m": None if residual is None else residual.dL_peak_to_peak(formation.separation),
            "predicted_amplitude_psi_rad": None if residual is None else residual.psi_amplitude,
            "frequency_rad_s": 4.0 * formation.orbit_rate,
        },
    }
    for name, response in (("linear", linear), ("nonlinear", nonlinear)):
        if response is not None:
            metrics[name] = model_metrics(response)
    if linear is not None and nonlinear is not None:
        with np.errstate(invalid="ignore", over="ignore"):
            metrics["max_abs_diff_dL_m"] = float(np.max(np.abs(linear.dL - nonlinear.dL)))
            metrics["max_abs_diff_psi_rad"] = float(np.max(np.abs(linear.psi - nonlinear.psi)))
            metrics["max_abs_diff_theta_rad"] = float(np.max(np.abs(linear.theta - nonlinear.theta)))
    return Validation(design=design, linear=linear, nonlinear=nonlinear, metrics=metrics)


@dataclass(frozen=True)
class ResidualRun:
    """One nonlinear run of the residual study: the last-orbit ptp of dL, measured and predicted."""

    theta: float
    reference_charge: str
    measured_ptp_dL: float
    predicted_ptp_dL: float | None

    def to_dict(self):
        return {"theta_rad": self.theta, "reference_charge": self.reference_charge,
                "final_orbit_ptp_dL_m": self.measured_ptp_dL, "predicted_ptp_dL_m": self.predicted_ptp_dL}


@dataclass(frozen=True)
class ResidualStudy:
    """Why the nonlinear dL does not settle: the residual against theta(0) and the reference charge.

    Attributes
    ----------
    runs : tuple of ResidualRun
        theta(0) in {0, |theta0|/2, |theta0|} (rates zero), each about the linearized
        (Eq. 7) and the exact equilibrium.
    exact_reference : dict
        `model_metrics` of the design's own initial state run about the exact equilibrium.
    """

    runs: tuple
    exact_reference: dict

    @property
    def law_coefficient(self):
        """k [m/rad²] of the second-order law ptp δL = k θ0², through the prediction at the largest θ0 > 0;
        None without a prediction (an unstable loop)."""
        predicted = [r for r in self.runs if r.predicted_ptp_dL is not None and r.theta > 0]
        if not predicted:
            return None
        anchor = max(predicted, key=lambda r: r.theta)
        return anchor.predicted_ptp_dL / anchor.theta**2

    def to_dict(self):
        return [run.to_dict() for run in self.runs]

    def __repr__(self) -> str:
        runs = [r for r in self.runs if r.reference_charge == "linearized"]
        return brief(self, "final-orbit δL peak-to-peak per θ(0): " + ", ".join(
            f"{r.theta:g} rad -> {r.measured_ptp_dL:.3g} m (predicted {num(r.predicted_ptp_dL, '.3g')})" for r in runs))


def residual_study(design: TetherDesign) -> ResidualStudy:
    """Run the residual study of a design (`ResidualStudy`): six nonlinear runs, and one more when the
    design's initial pitch rate is not zero.

    The measured residual is the last-orbit peak-to-peak of the nonlinear dL; the
    prediction is the closed-loop response to the second-order theta forcing
    (`lincoulomb.tether.nonlinear.residual.libration_residual`), None for an unstable loop.

    Raises
    ------
    SimulationError
        If a nonlinear run fails.
    """
    stable = coupled_poles(design.law).real.max() < 0
    runs, exact_metrics = [], None
    for theta in sorted({0.0, 0.5 * abs(design.initial.theta), abs(design.initial.theta)}):
        for reference in ("linearized", "exact"):
            trial = dataclasses.replace(
                design, initial=dataclasses.replace(design.initial, theta=theta, theta_dot=0.0),
                simulation=dataclasses.replace(design.simulation, reference_charge=reference))
            measured = model_metrics(nonlinear_response(trial))
            predicted = (libration_residual(design.law, theta).dL_peak_to_peak(design.formation.separation)
                         if stable else None)
            runs.append(ResidualRun(theta, reference, measured["final_orbit_ptp_dL_m"], predicted))
            if reference == "exact" and theta == abs(design.initial.theta) and design.initial.theta_dot == 0:
                exact_metrics = measured
    if exact_metrics is None:
        exact_metrics = model_metrics(nonlinear_response(dataclasses.replace(
            design, simulation=dataclasses.replace(design.simulation, reference_charge="exact"))))
    return ResidualStudy(tuple(runs), exact_metrics)
