"""Everything ``lincoulomb invariant`` reports about a design, as one result object.

`analyze_invariant` runs the charge design (`design_charges`), checks the charge
bound, simulates the design (`verify_design`) and compares the results with the
requirements; with a ``[control]`` section it also designs the feedback that holds
the shape and proves it nonlinearly (`lincoulomb.invariant.closedloop`).
`InvariantResult.to_dict` is the JSON of ``lincoulomb invariant --json``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..core.timing import timed
from ..core.verdict import Requirement, Verdict
from .charges import charge_bound, design_charges
from .shape import effective_mu
from .simulate import initial_state, verify_design
from ..core.fmt import vector

if TYPE_CHECKING:
    from .charges import ChargeBound, ChargeDesign
    from .params import InvariantDesign
    from .simulate import Verification

__all__ = ["InvariantResult", "analyze_invariant"]


@dataclass(frozen=True, repr=False)
class InvariantResult(Verdict):
    """Charge design, bound check and nonlinear verification of an `InvariantDesign`."""

    design: InvariantDesign
    charges: ChargeDesign
    bound: ChargeBound | None
    verification: Verification | None
    requirements: tuple
    initial_positions: np.ndarray
    initial_velocities: np.ndarray
    mean_motion_from_charges: np.ndarray
    control: object = None

    def tables(self):
        """The charge design and the verdicts, as in the report."""
        d = self.charges
        rows = [("charge products Q12, Q13, Q23 [C²]", vector(d.products, ".6e")), ("γ [C²]", f"{d.gamma:.6e}"),
                ("charges q1, q2, q3 [μC]", vector(d.charges * 1e6)),
                ("largest |q| [μC]", f"{d.max_abs_charge * 1e6:.6g}")]
        if self.verification is not None:
            rows.append(("Floquet multiplier per period", f"{self.verification.stability.largest:.4g}"))
        return [("Charge design", ("quantity", "value"), rows)] + super().tables()

    @property
    def computed(self):
        """The analyses computed so far."""
        return ("charges",) + (("bound",) if self.bound is not None else ()) + (
            ("verification",) if self.verification is not None else ()) + (
            tuple(f"control.{n}" for n in self.control.computed) if self.control is not None else ())

    def summary(self):
        """The figures of ``lincoulomb check``: those of ``lincoulomb invariant --json`` but the open loop and the
        capture search, unless a verdict computed them."""
        return {k: v for k, v in self.to_dict(lazy=False).items() if k not in ("passed", "failures", "requirements")}

    def metrics(self):
        """Every figure of the report."""
        return self.summary()

    def to_dict(self, lazy=True):
        shape, d = self.design.shape, self.charges
        radii = np.abs(shape.apoapsis_positions)
        eq29, search = d.eq29, d.bracketing
        return {
            "passed": self.passed,
            "failures": [r.detail for r in self.failures],
            "design": self.design.name,
            "orbit": "elliptic" if shape.elliptic else "circular",
            "masses_kg": list(shape.masses),
            "chi": shape.chi,
            "separations_m": {"apoapsis": list(shape.separations), "periapsis": list(shape.periapsis)},
            "period_s": shape.period,
            "mean_motion_rad_s": shape.mean_motion,
            "eccentricity": shape.eccentricity,
            "semi_major_axes_m": shape.semi_major_axes,
            "periapsis_radii_m": np.abs(shape.periapsis_positions),
            "apoapsis_radii_m": radii,
            "mu_m3_s2": shape.mu,
            "periapsis_speeds_m_s": shape.periapsis_speeds,
            "coulomb_constant": shape.coulomb_constant,
            "debye_length_m": shape.debye_length,
            "shielding_compensated": shape.shielding_compensated,
            "shielding_factors": shape.design_shielding,
            "system_matrix": d.matrix,
            "mu1_m3_s2": d.mu1,
            "charge_products_nominal_C2": d.nominal,
            "null_vector": d.null,
            "admissible_gamma_intervals_C2": [list(iv) for iv in d.intervals],
            "gamma_candidates": [c.to_dict() for c in eq29.candidates],
            "gamma": d.gamma,
            "gamma_check": {"eq29_gamma_C2": eq29.gamma, "eq29_max_abs_uC": eq29.max_abs_charge * 1e6,
                            "bracketing_gamma_C2": search.gamma,
                            "bracketing_max_abs_uC": search.max_abs_charge * 1e6,
                            "relative_difference": d.agreement, "candidates_missed": d.candidates_missed},
            "charge_products_C2": d.products,
            "charges_uC": d.charges * 1e6,
            "max_abs_charge_uC": d.max_abs_charge * 1e6,
            "mean_motion_from_charges_rad_s": self.mean_motion_from_charges,
            "charge_bound": None if self.bound is None else self.bound.to_dict(),
            "initial_state": {"positions_m": self.initial_positions, "velocities_m_s": self.initial_velocities},
            "verification": None if self.verification is None else self.verification.to_dict(),
            **({} if self.control is None else {"control": self.control.to_dict(lazy)}),
            "requirements": [r.to_dict() for r in self.requirements],
        }


def analyze_invariant(design, simulate=True):
    """Design the charges of an `InvariantDesign`, check its bound, and verify it by simulation.

    Parameters
    ----------
    design : InvariantDesign
    simulate : bool
        Run the CasADi verification (and its requirements); True by default.

    Returns
    -------
    InvariantResult

    Raises
    ------
    SimulationError
        If the integration of the centred verification window fails.
    """
    shape = design.shape
    charges = design_charges(shape)
    requirements = []
    bound = None
    if design.max_abs_charge is not None:
        bound = charge_bound(charges, design.max_abs_charge)
        requirements.append(Requirement("max_abs_charge_uC", bound.required * 1e6, bound.bound * 1e6,
                                        bound.satisfied, bound.message(), "μC", "bound"))
    verification = None
    if simulate:
        settings = design.verification
        with timed("verification"):
            verification = verify_design(shape, charges.products, settings.periods, settings.samples_per_period)
        dev = verification.deviations
        stab = verification.stability
        note = (f"; the shape is open-loop unstable (Floquet multiplier {stab.largest:.3g} per period, "
                f"e-folding time {stab.e_folding_time / shape.period:.3g} periods)" if stab.largest > 1 + 1e-6
                else "")
        for key, label, limit in zip(("max_ratio_error", "max_collinearity_error_m", "max_separation_error_m"),
                                     ("|r23/r12 - chi|", "distance of craft 2 from the line 1-3",
                                      "separation error"), settings.limits(shape)):
            ok = dev[key] <= limit
            unit = "" if key == "max_ratio_error" else " m"
            detail = "" if ok else (f"{label} reaches {dev[key]:.3g}{unit} over the {settings.periods:g}-period "
                                    f"window, limit {limit:.3g}{unit}{note}")
            requirements.append(Requirement(key, dev[key], limit, ok, detail, unit.strip(), "verification"))
    positions, velocities = initial_state(shape)
    mu_charges = effective_mu(shape.masses, shape.apoapsis_positions, charges.products, shape.coulomb_constant,
                              shape.debye_length if shape.shielding_compensated else None)
    with np.errstate(invalid="ignore"):
        n_charges = np.sqrt(mu_charges / shape.semi_major_axes**3)      # the mean motion the charges give
    control = None
    if design.control is not None and simulate:
        from .closedloop import analyze_control, hold_requirements

        control = analyze_control(design, charges)
        requirements.extend(hold_requirements(design, control))
    return InvariantResult(design, charges, bound, verification, tuple(requirements), positions, velocities,
                           n_charges, control)
