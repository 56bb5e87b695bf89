"""Gain comparison: one table of candidate charge laws for the same formation and manoeuvre.

The built-in candidates are the paper's PD law (n = 12, alpha = 2.28), the
root-locus optimum (`lincoulomb.tether.rootlocus.optimal_pd_gains`), two LQR
designs by Bryson's rule and the PD law that is best under the first LQR's cost
(`lincoulomb.tether.laws.best_pd_gains`). They take the formation, initial
state, simulation settings and charge bound of the first design given; every
further design file is a candidate with its own formation, law and initial
state. One comparison judges every row against one set of requirements (the
first design's, or the ones given) and simulates every row over the first
design's horizon, so the rows can be compared. Each row is read off a
`lincoulomb.tether.analysis.TetherAnalysis` (`lincoulomb.tether.analysis.compare`
makes the table), so a design already analysed (the report's own) is not
simulated again.
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING
from dataclasses import dataclass

import numpy as np

from ..core.verdict import Verdict
from .linear import state_scaling
from ..core.fmt import num

if TYPE_CHECKING:
    pass

__all__ = ["COLUMNS", "ComparisonRow", "candidates", "compare_row", "on_common_terms"]

#: Table columns: key, header, format.
COLUMNS = (
    ("name", "candidate", "s"),
    ("law", "law", "s"),
    ("min_decay_rate_nd", "slowest decay [Ω]", ".4f"),
    ("min_damping", "min damping", ".3f"),
    ("gain_margin_db", "GM [dB]", ".2f"),
    ("phase_margin_deg", "PM [deg]", ".1f"),
    ("settling_orbits_linear_dL", "settle δL lin [orb]", ".3f"),
    ("settling_orbits_linear_psi", "settle ψ lin [orb]", ".3f"),
    ("settling_orbits_nonlinear_dL", "settle δL nl [orb]", ".3f"),
    ("settling_orbits_nonlinear_psi", "settle ψ nl [orb]", ".3f"),
    ("nonlinear_final_ptp_dL_m", "nl residual δL [m]", ".3g"),
    ("peak_abs_q_uC", "peak |q| [μC]", ".4f"),
    ("charge_effort_C2_s", "∫|δQ|dt [C² s]", ".3e"),
    ("lq_cost", "LQ cost", ".4g"),
    ("passed", "requirements", "s"),
)


def candidates(design):
    """Built-in (name, design) candidates on the formation and settings of ``design``."""
    from .laws import LQRLaw, PDLaw, best_pd_gains
    from .rootlocus import optimal_pd_gains

    f = design.formation
    q_ref = abs(f.reference_charge_product)
    lim_dl = abs(design.initial.dL) or 0.5
    lim_psi = abs(design.initial.psi) or 0.1
    lqr_a = LQRLaw.from_bryson(f, lim_dl, lim_psi, 0.3 * q_ref)
    lqr_b = LQRLaw.from_bryson(f, lim_dl, lim_psi, 0.1 * q_ref)
    # Bryson's rule on the rates too: |psi'| and |x'| (per 1/Omega) limited like |psi| and |x|
    x_max = lim_dl / f.separation
    lqr_c = LQRLaw.from_weights((1 / lim_psi**2, 1 / lim_psi**2, 1 / x_max**2, 1 / x_max**2), 1 / 0.3**2)
    best_pd, _ = best_pd_gains(lqr_a.q_diag, lqr_a.r, initial_in_plane(design))
    laws = [
        ("paper PD (n = 12, α = 2.28)", PDLaw.from_n_alpha(12.0, 2.28)),
        ("root-locus optimum", optimal_pd_gains()),
        ("LQR, Bryson |δQ| ≤ 0.3 |Q_ref|", lqr_a),
        ("LQR, Bryson |δQ| ≤ 0.1 |Q_ref|", lqr_b),
        ("LQR, Bryson with rates, |δQ| ≤ 0.3 |Q_ref|", lqr_c),
        ("PD best for the first LQR cost", best_pd),
    ]
    return [(name, dataclasses.replace(design, name=name, law=law)) for name, law in laws]


def initial_in_plane(design):
    """The canonical in-plane initial state (psi, psi', x, x') the LQ costs are taken from (ones if zero)."""
    z0 = (state_scaling(design.formation) @ np.asarray(design.initial.dimensional_vector()))[:4]
    return z0 if np.any(z0) else np.ones(4)


def _effort(response, q_ref):
    from scipy.integrate import trapezoid

    return float(trapezoid(np.abs(response.Q * 1e-12 - q_ref), response.t))


@dataclass(frozen=True, repr=False)
class ComparisonRow(Verdict):
    """One candidate of the comparison: its figures (None where a figure does not exist) and verdicts.

    ``gain_nd`` is the law's state-feedback gain K on (psi, psi', x, x'); a law with
    no psi gains is the PD law C~1 = 3 K[2], C~2 = 3 K[3].
    """

    name: str
    source: str
    law: str
    gain_nd: tuple
    poles_nd: tuple
    min_decay_rate_nd: float
    min_damping: float
    gain_margin_db: float | None
    phase_margin_deg: float | None
    settling_orbits_linear_dL: float | None
    settling_orbits_linear_psi: float | None
    settling_orbits_nonlinear_dL: float | None
    settling_orbits_nonlinear_psi: float | None
    nonlinear_final_ptp_dL_m: float | None
    peak_abs_q_uC: float | None
    charge_effort_C2_s: float | None
    lq_cost: float
    nonlinear_error: str | None
    requirements: tuple

    @property
    def title(self):
        return self.name

    def tables(self):
        """This row of the comparison table, as in compare.md."""
        row = self.to_dict()
        return [("Comparison row", tuple(h for _, h, _ in COLUMNS),
                 [tuple(num(row.get(k), spec) if spec != "s" else num(row.get(k)) for k, _, spec in COLUMNS)])]

    def to_dict(self):
        out = {k: getattr(self, k) for k in (
            "name", "source", "law", "gain_nd", "poles_nd", "min_decay_rate_nd", "min_damping", "gain_margin_db",
            "phase_margin_deg", "settling_orbits_linear_dL", "settling_orbits_linear_psi", "lq_cost",
            "nonlinear_error", "settling_orbits_nonlinear_dL", "settling_orbits_nonlinear_psi",
            "nonlinear_final_ptp_dL_m", "peak_abs_q_uC", "charge_effort_C2_s")}
        out["gain_nd"] = list(self.gain_nd)
        out["poles_nd"] = [list(p) for p in self.poles_nd]
        out["passed"] = self.passed
        out["failed"] = [r.name for r in self.failures]
        return out


def compare_row(name, analysis, cost_weights, source="built-in"):
    """The `ComparisonRow` of a `TetherAnalysis` (its check, linear and nonlinear responses)."""
    from ..tether.laws import lq_cost
    from .validation import model_metrics

    design = analysis.design
    check = analysis.check
    fig = check.figures
    lin, nl = analysis.linear, analysis.nonlinear
    metrics = model_metrics(nl) if nl is not None else {}
    requirements = analysis.requirements
    return ComparisonRow(
        name=name, source=source, law=design.law.describe(),
        gain_nd=tuple(float(k) for k in np.ravel(design.law.gain_nd)),
        poles_nd=tuple((float(p.real), float(p.imag)) for p in fig.poles_nd),
        min_decay_rate_nd=fig.min_decay_rate_nd,
        min_damping=min(m.damping for m in fig.modes),
        gain_margin_db=fig.margins.gain_margin_db if check.routh.stable else None,     # undefined when unstable
        phase_margin_deg=(fig.margins.phase_margin_deg if check.routh.stable
                          and math.isfinite(fig.margins.phase_margin_deg) else None),
        settling_orbits_linear_dL=lin.settling_orbits("dL"),
        settling_orbits_linear_psi=lin.settling_orbits("psi"),
        settling_orbits_nonlinear_dL=metrics.get("settling_orbits_dL"),
        settling_orbits_nonlinear_psi=metrics.get("settling_orbits_psi"),
        nonlinear_final_ptp_dL_m=metrics.get("final_orbit_ptp_dL_m"),
        peak_abs_q_uC=None if nl is None else metrics["max_abs_q_C"] * 1e6,
        charge_effort_C2_s=None if nl is None else _effort(nl, design.formation.reference_charge_product),
        lq_cost=lq_cost(design.law, cost_weights[0], cost_weights[1], initial_in_plane(design)),
        nonlinear_error=analysis.nonlinear_error, requirements=requirements)


def on_common_terms(design, reference, requirements):
    """``design`` judged against ``requirements`` and simulated over ``reference``'s horizon."""
    settings = dataclasses.replace(design.simulation, orbits=reference.simulation.orbits,
                                   samples_per_orbit=reference.simulation.samples_per_orbit)
    changed = dataclasses.replace(design, requirements=requirements, simulation=settings)
    return design if changed == design else changed
