"""Gain comparison: one table of candidate charge laws for the same formation and manoeuvre.

The built-in candidates are the paper's PD law (n = 12, alpha = 2.28), the
root-locus optimum (`lincoulomb.rootlocus.optimal_pd_gains`), two LQR designs
by Bryson's rule and the PD law that is best under the first LQR's cost
(`lincoulomb.laws.best_pd_gains`). They take the formation, initial state,
simulation settings, charge bound and requirements of the first design given;
every further design file is a candidate of its own, with its own settings.
"""

import dataclasses
import math

import numpy as np
from scipy.integrate import trapezoid

from .check import check_design
from ..core.errors import SimulationError
from .laws import LQRLaw, PDLaw, best_pd_gains, lq_cost
from .linear import state_scaling
from .nonlinear.simulate import nonlinear_response
from .response import linear_response
from .rootlocus import optimal_pd_gains
from .validation import model_metrics

__all__ = ["COLUMNS", "candidates", "compare_row", "compare"]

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
    f = design.formation
    q_ref = abs(f.reference_charge_product)
    lim_dl = abs(design.initial.dL) or 0.5
    lim_psi = abs(design.initial.psi) or 0.1
    lqr_a = LQRLaw.from_bryson(f, lim_dl, lim_psi, 0.3 * q_ref)
    lqr_b = LQRLaw.from_bryson(f, lim_dl, lim_psi, 0.1 * q_ref)
    # Bryson's rule on the rates too: |psi'| and |x'| (per 1/Omega) limited like |psi| and |x|
    x_max = lim_dl / f.separation
    lqr_c = LQRLaw.from_weights((1 / lim_psi**2, 1 / lim_psi**2, 1 / x_max**2, 1 / x_max**2), 1 / 0.3**2)
    best_pd, _ = best_pd_gains(lqr_a.q_diag, lqr_a.r, _z0(design))
    laws = [
        ("paper PD (n = 12, α = 2.28)", PDLaw.from_n_alpha(12.0, 2.28)),
        ("root-locus optimum", optimal_pd_gains()),
        ("LQR, Bryson |δQ| ≤ 0.3 |Q_ref|", lqr_a),
        ("LQR, Bryson |δQ| ≤ 0.1 |Q_ref|", lqr_b),
        ("LQR, Bryson with rates, |δQ| ≤ 0.3 |Q_ref|", lqr_c),
        ("PD best for the first LQR cost", best_pd),
    ]
    return [(name, dataclasses.replace(design, name=name, law=law)) for name, law in laws]


def _z0(design):
    z0 = (state_scaling(design.formation) @ np.asarray(design.initial.dimensional_vector()))[:4]
    return z0 if np.any(z0) else np.ones(4)


def _effort(response, q_ref):
    return float(trapezoid(np.abs(response.charge_product - q_ref), response.t))


def compare_row(name, design, cost_weights, source="built-in"):
    """One row of the comparison (a dict; None where a figure does not exist)."""
    check = check_design(design)
    fig = check.figures
    lin = linear_response(design)
    row = {
        "name": name, "source": source, "law": design.law.describe(),
        "poles_nd": [[p.real, p.imag] for p in fig.poles_nd],
        "min_decay_rate_nd": fig.min_decay_rate_nd,
        "min_damping": min(m.damping for m in fig.modes),
        "gain_margin_db": fig.margins.gain_margin_db,
        "phase_margin_deg": fig.margins.phase_margin_deg if math.isfinite(fig.margins.phase_margin_deg) else None,
        "settling_orbits_linear_dL": lin.settling_orbits("dL"),
        "settling_orbits_linear_psi": lin.settling_orbits("psi"),
        "lq_cost": lq_cost(design.law, cost_weights[0], cost_weights[1], _z0(design)),
        "nonlinear_error": None,
    }
    try:
        nl = nonlinear_response(design)
    except SimulationError as exc:
        nl = None
        row["nonlinear_error"] = str(exc)
    metrics = model_metrics(nl) if nl is not None else {}
    row.update({
        "settling_orbits_nonlinear_dL": metrics.get("settling_orbits_dL"),
        "settling_orbits_nonlinear_psi": metrics.get("settling_orbits_psi"),
        "nonlinear_final_ptp_dL_m": metrics.get("final_orbit_ptp_dL_m"),
        "peak_abs_q_uC": None if nl is None else metrics["max_abs_q_C"] * 1e6,
        "charge_effort_C2_s": None if nl is None else _effort(nl, design.formation.reference_charge_product),
    })
    failed = [r.name for r in check.failures] + ([] if nl is not None else ["nonlinear_simulation"])
    row["passed"] = not failed
    row["failed"] = failed
    return row


def compare(designs, builtin=True):
    """Compare the built-in candidates (on the first design) and every design given.

    Parameters
    ----------
    designs : list of (source, TetherDesign)
        Design files and their parameter objects; the first sets the built-ins.
    builtin : bool
        Include the built-in candidates.

    Returns
    -------
    list of dict
        One row per candidate, keys as in `COLUMNS` plus ``source``, ``poles_nd``,
        ``failed`` and ``nonlinear_error``. The LQ cost uses the weights of the
        first built-in LQR for every row.
    """
    first = designs[0][1]
    builtins = candidates(first)
    weights_law = builtins[2][1].law
    weights = (weights_law.q_diag, weights_law.r)
    rows = []
    for source, design in designs:
        rows.append(compare_row(design.name, design, weights, source=str(source)))
    if builtin:
        given = [tuple(np.round(d.law.gain_nd, 12)) for _, d in designs]
        for name, design in builtins:
            if tuple(np.round(design.law.gain_nd, 12)) not in given:   # a design file already has this law
                rows.append(compare_row(name, design, weights))
    return rows
