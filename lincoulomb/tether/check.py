"""Stability check of a tether design against its requirements.

`check_design` gathers the Routh-Hurwitz test of the closed-loop characteristic
polynomial (symbolic in the gains for the PD law), the `stability_figures` and
the requirement verdicts into one `CheckResult`, which `to_dict` turns into the
JSON of ``lincoulomb check --json``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any
import numpy as np
import sympy as sp

from .laws.pd import PDLaw
from ..core.verdict import Requirement, Verdict
from .linear import IN_PLANE, closed_loop_matrix
from .nonlinear.equilibrium import reference_equilibrium
from ..lti.routh import routh_array
from .stability import stability_figures
from ..lti.symbolic import characteristic_polynomial
from .polynomial import pd_routh_array
from ..core.fmt import num

if TYPE_CHECKING:
    from ..lti.routh import RouthArray
    from .params import TetherDesign
    from ..core.history import TimeHistory
    from .stability import StabilityFigures

__all__ = ["CheckResult", "check_design", "closed_loop_polynomial"]


def closed_loop_polynomial(law: Any) -> list[float]:
    """Numeric characteristic polynomial of the coupled closed loop, highest power first.

    Computed in CasADi from det(lambda I - A_cl), independently of the eigenvalues.
    """
    a = closed_loop_matrix(law)[IN_PLANE, IN_PLANE]
    return [float(c) for c in characteristic_polynomial(a)]


@dataclass(frozen=True, repr=False)
class CheckResult(Verdict):
    """Everything ``lincoulomb check`` reports about a design (in a notebook: its poles, margins and verdicts)."""

    design: TetherDesign
    polynomial: list[float]
    routh: RouthArray
    symbolic_routh: RouthArray | None
    figures: StabilityFigures
    requirements: tuple[Requirement, ...]

    def tables(self):
        """Poles, stability figures and requirement verdicts, as in the report."""
        f, m = self.figures, self.figures.margins
        poles = [(f"{mode.pole.real:+.5f} {mode.pole.imag:+.5f}j", f"{mode.damping:.4f}",
                  f"{mode.natural_frequency:.4f}") for mode in f.modes]
        poles += [(f"{p.real:+.5f} {p.imag:+.5f}j", "—", "uncontrollable θ") for p in f.uncontrollable_nd]
        conditions = self.symbolic_routh.reduced_conditions() if self.symbolic_routh is not None else []
        figures = [("Routh–Hurwitz", f"{self.routh.verdict}" + (f" ({', '.join(conditions)})" if conditions else "")),
                   ("slowest decay [Ω]", f"{f.min_decay_rate_nd:.4f}"),
                   ("gain margin [dB]", num(m.gain_margin_db if self.routh.stable else None, ".3f")),
                   ("phase margin [°]", num(m.phase_margin_deg if self.routh.stable else None, ".1f")),
                   ("2 % settling δL, ψ [orbits]", f"{num(f.settling_orbits_dL, '.3f')}, "
                                                   f"{num(f.settling_orbits_psi, '.3f')}")]
        return [("Closed-loop poles [Ω]", ("pole", "damping", "ω_n"), poles),
                ("Stability", ("figure", "value"), figures)] + super().tables()

    def symbolic_conditions(self):
        """Readable Routh-Hurwitz conditions in the gain symbols (PD law), else on the numbers."""
        if self.symbolic_routh is None:
            degree = len(self.routh.first_column) - 1
            return [f"Routh s^{degree - k - 1}: {value:.6g} > 0" for k, value in enumerate(self.routh.conditions)]
        return self.symbolic_routh.readable_conditions()

    def violated_conditions(self):
        """Reduced conditions (e.g. ``C1 > 9``) that the design's gains violate."""
        if self.symbolic_routh is None:
            return []
        law = self.design.law
        c1, c2 = sp.Symbol("C1"), sp.Symbol("C2")
        reduced = self.symbolic_routh.reduced
        return [str(r) for r in reduced if not bool(r.subs({c1: law.c1, c2: law.c2}))]

    def to_dict(self):
        d = self.design
        f = self.figures
        m = f.margins
        formation = d.formation
        q1, q2 = formation.reference_charges
        law = d.law
        out = {
            "design": d.name,
            "law": law.name,
            "reference_charge_product_C2": formation.reference_charge_product,
            "reference_charges_C": [q1, q2],
            "orbit_rate_rad_s": formation.orbit_rate,
            "orbit_radius_m": formation.orbit_radius,
            "gains_nd": {"c1": getattr(law, "c1", None), "c2": getattr(law, "c2", None),
                         "K": [float(k) for k in law.gain_nd]},
            "characteristic_polynomial_nd": self.polynomial,
            "routh_hurwitz": {
                "stable": self.routh.stable,
                "verdict": self.routh.verdict,
                "conditions": self.symbolic_conditions(),
                "reduced_conditions": (self.symbolic_routh.reduced_conditions()
                                       if self.symbolic_routh is not None else None),
                "condition_values": self.routh.conditions,
                "first_column": self.routh.first_column,
                "reasons": self.routh.reasons,
            },
            "closed_loop_poles_nd": [[float(p.real), float(p.imag)] for p in f.poles_nd],
            "closed_loop_poles_rad_s": [[float(p.real), float(p.imag)] for p in f.poles_rad_s],
            "modes": [{"pole_nd": [mode.pole.real, mode.pole.imag],
                       "natural_frequency_nd": mode.natural_frequency,
                       "natural_frequency_rad_s": mode.natural_frequency * formation.orbit_rate,
                       "damping": mode.damping} for mode in f.modes],
            "min_decay_rate_nd": f.min_decay_rate_nd,
            "settling_orbits_dL": f.settling_orbits_dL,
            "settling_orbits_psi": f.settling_orbits_psi,
            "margins_defined": self.routh.stable,
            "margins_note": margin_note(m, self.routh.stable),
            "gain_margin_db": m.gain_margin_db if self.routh.stable else None,
            "gain_margin_interval": ([m.gain_margin_lower, _finite_or_none(m.gain_margin_upper)] if self.routh.stable
                                     else [None, None]),
            "phase_margin_deg": _finite_or_none(m.phase_margin_deg) if self.routh.stable else None,
            "stability_margin": _finite_or_none(m.stability_margin) if self.routh.stable else None,
            "uncontrollable_modes": [
                {"pole_nd": [float(p.real), float(p.imag)],
                 "frequency_rad_s": float(abs(p.imag)) * formation.orbit_rate,
                 "note": "out-of-plane theta libration, uncontrollable by charge (Eq. 41a), undamped at 2 Omega "
                                 "in the linear model"}
                for p in sorted(f.uncontrollable_nd, key=lambda p: p.imag)],
        }
        return out


def _finite_or_none(x):
    return float(x) if x is not None and np.isfinite(x) else None


#: Why margins do not exist for a closed loop that is not asymptotically stable.
MARGINS_UNDEFINED = "margins undefined: the closed loop is not asymptotically stable"


def margin_note(margins, stable):
    """One sentence on what the gain margin means for this loop (the sign convention of `Margins`)."""
    if not stable:
        return MARGINS_UNDEFINED
    lower, upper = margins.gain_margin_lower, margins.gain_margin_upper
    parts = []
    if lower > 0:
        parts.append(f"reducing the loop gain by the factor {lower:.4g} destabilizes, the open loop being unstable")
    if np.isfinite(upper):
        parts.append(f"increasing it by the factor {upper:.4g} destabilizes")
    return "; ".join(parts) if parts else "no change of the loop gain destabilizes"


def gain_margin_distance_db(margins):
    """Distance in dB from unit loop gain to the nearest end of the stable gain interval (inf if none)."""
    lower, upper = margins.gain_margin_lower, margins.gain_margin_upper
    down = -20.0 * np.log10(lower) if lower > 0 else np.inf
    up = 20.0 * np.log10(upper) if np.isfinite(upper) else np.inf
    return float(min(down, up)), (-down if down <= up else up)


def _requirements(design, routh, figures, violated):
    req = design.requirements
    m = figures.margins
    rows = []
    detail = "; ".join(routh.reasons)
    if violated:
        detail = "violates " + ", ".join(violated) + "; " + detail
    rows.append(Requirement("asymptotic_stability", routh.verdict, "stable", routh.stable, detail,
                            analysis="check.routh"))
    if req.min_gain_margin_db is not None:
        limit = req.min_gain_margin_db
        if not routh.stable:
            rows.append(Requirement("min_gain_margin_db", None, limit, False, MARGINS_UNDEFINED, "dB", "check.margins"))
        else:
            distance, signed = gain_margin_distance_db(m)
            finite = np.isfinite(distance)
            rows.append(Requirement(
                "min_gain_margin_db", float(signed) if finite else None, limit, bool(distance >= limit),
                (f"|{signed:.4g} dB| to the nearest destabilizing loop gain must be at least {limit:g} dB "
                 "(negative: a gain reduction)") if finite else "no change of the loop gain destabilizes",
                "dB", "check.margins"))
    if req.min_phase_margin_deg is not None:
        limit = req.min_phase_margin_deg
        pm = _finite_or_none(m.phase_margin_deg)
        if not routh.stable:
            rows.append(Requirement("min_phase_margin_deg", None, limit, False, MARGINS_UNDEFINED, "deg",
                                    "check.margins"))
        else:
            rows.append(Requirement("min_phase_margin_deg", pm, limit, pm is None or pm >= limit,
                                    "" if pm is not None else "no gain crossover", "deg", "check.margins"))
    if req.min_decay_rate_nd is not None:
        rate = figures.min_decay_rate_nd
        rows.append(Requirement("min_decay_rate_nd", rate, req.min_decay_rate_nd, rate >= req.min_decay_rate_nd,
                                "slowest decay rate of the closed-loop poles", "Ω", "check.poles"))
    if design.max_abs_charge is not None:
        q_eq = abs(reference_equilibrium(design.formation, design.simulation.reference_charge).charge_product) ** 0.5
        rows.append(Requirement("charge_bound_holds_equilibrium", design.max_abs_charge * 1e6, q_eq * 1e6,
                                design.max_abs_charge >= q_eq,
                                "the bound must reach the equal-magnitude equilibrium charge", "μC",
                                "check.equilibrium"))
    if req.max_settling_orbits is not None:
        times = [figures.settling_orbits_dL, figures.settling_orbits_psi]
        value = None if None in times else max(times)
        ok = value is not None and value <= req.max_settling_orbits
        rows.append(Requirement("max_settling_orbits", value, req.max_settling_orbits, ok,
                                "2 % settling of δL and ψ, linear simulation"
                                + ("" if value is not None else "; not settled within the run"), "orbits", "linear"))
    return tuple(rows)


def check_design(design: TetherDesign, linear: TimeHistory | None = None) -> CheckResult:
    """Run the stability check of a `lincoulomb.tether.TetherDesign`.

    Parameters
    ----------
    design : TetherDesign
    linear : TimeHistory, optional
        The design's linear response (`lincoulomb.tether.response.linear_response`), if already computed.

    Returns
    -------
    CheckResult
    """
    law = design.law
    polynomial = closed_loop_polynomial(law)
    routh = routh_array(polynomial)
    symbolic = pd_routh_array() if isinstance(law, PDLaw) else None
    figures = stability_figures(design, linear)
    partial = CheckResult(design, polynomial, routh, symbolic, figures, ())
    violated = partial.violated_conditions()
    return CheckResult(design, polynomial, routh, symbolic, figures, _requirements(design, routh, figures, violated))
