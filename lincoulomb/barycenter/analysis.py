"""Everything ``lincoulomb barycenter`` reports about a design, as one result object.

`analyze_barycenter` runs the Table 2 study and, with a ``[momentum]`` section,
the charged-formation integration and its OEB scaling, and checks the physics:
the total momentum changes only by the gravity torque, and the OEB sum of the
CB's osculating elements grows as the square of the separations.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from ..core.verdict import Requirement, Verdict

from .momentum import formation_summary, oeb_scaling
from .plots import fig1_deviations, fig2_rate_against_position, momentum_figure
from .table2_study import table2

if TYPE_CHECKING:
    from .momentum import ScalingResult
    from .params import BarycenterDesign
    from .table2_study import Table2Result

__all__ = ["MOMENTUM_TOLERANCE", "EXPONENT_RANGE", "BarycenterResult", "analyze_barycenter"]

#: The total momentum may change by at most this fraction of one craft's Coulomb angular impulse.
MOMENTUM_TOLERANCE = 1e-3
#: Accepted range of the fitted growth exponent of the OEB sum (2 expected).
EXPONENT_RANGE = (1.8, 2.2)


def _momentum_dict(scaling):
    runs = {f"{s:g}": formation_summary(h) for s, h in zip(scaling.scales, scaling.histories)}
    scale, base = scaling.reference()
    summary = formation_summary(base)
    impulse = summary["max_craft_coulomb_impulse_kg_m2_s"]
    ratio = summary["max_momentum_residual_kg_m2_s"] / impulse if impulse > 0 else None   # None: no charges act
    return {"reference_scale": scale, "reference_run": summary, "runs": runs,
            "momentum_residual_over_craft_coulomb_impulse": ratio, "scaling": scaling.to_dict()}


def _undefined_elements(chief):
    """Elements that are singular for this chief: an equatorial orbit leaves the node undefined (and i is
    the length of a tilt vector, not smooth there); a circular one leaves periapsis undefined (and e is
    the length of the eccentricity vector)."""
    undefined = set()
    if abs(math.sin(chief[2])) < 1e-6:
        undefined |= {"i", "raan", "argp"}
    if chief[1] < 1e-6:
        undefined |= {"e", "argp", "M"}
    return undefined


def _checks(momentum, chief):
    if momentum is None:
        return ()
    ratio = momentum["momentum_residual_over_craft_coulomb_impulse"]
    exps = momentum["scaling"]["oeb_sum_exponents"]
    undefined = _undefined_elements(chief)
    checked = {k: v for k, v in exps.items() if k not in undefined}
    lo, hi = EXPONENT_RANGE
    return (
        Requirement("momentum_changes_only_by_gravity_torque", ratio, MOMENTUM_TOLERANCE,
                          bool(ratio is None or ratio <= MOMENTUM_TOLERANCE),
                          "no Coulomb impulse: the charges are zero" if ratio is None else "",
                          analysis="momentum"),
        Requirement("oeb_sum_second_order", [round(float(v), 6) for v in checked.values()],
                          list(EXPONENT_RANGE), bool(all(lo <= v <= hi for v in checked.values())),
                          "" if not undefined else "not checked (undefined for this chief): "
                          + ", ".join(sorted(undefined)), analysis="momentum.scaling"),
    )


@dataclass(frozen=True, repr=False)
class BarycenterResult(Verdict):
    """The Table 2 study, the momentum study (or None) and the physics checks (`requirements`) of a design."""

    design: BarycenterDesign
    table: Table2Result
    scaling: ScalingResult | None
    momentum: dict | None
    requirements: tuple

    def tables(self):
        """Table 2 beside the paper's, and the physics checks."""
        rows = [(r.element, f"{r.dR_dot:.5e}", f"{r.dR:.5e}", "—" if r.eps_dR_pct is None else f"{r.eps_dR_pct:+.3e}")
                for r in self.table.rows]
        return [("Table 2: CB–OEB deviations", ("δ", "ΔṘ [m/s]", "ΔR [m]", "ε(ΔR) %"), rows)] + super().tables()

    @property
    def computed(self):
        """The analyses computed (all of them, when the result is made)."""
        return ("table2",) + (("momentum",) if self.momentum is not None else ())

    def summary(self):
        """The figures of ``lincoulomb check`` (those of the kind's own command with ``--json``)."""
        return {k: v for k, v in self.to_dict().items() if k not in ("passed", "failures", "requirements", "checks")}

    def metrics(self):
        """Every figure of the report."""
        return self.summary()

    def to_dict(self):
        d = self.design
        return {"design": d.name, "passed": self.passed, "chief": d.chief_dict(), "mu_m3_s2": d.mu,
                **self.table.to_dict(), "momentum": self.momentum,
                "checks": [r.to_dict() for r in self.requirements]}

    def figures(self):
        """Plots by name: Figs. 1 and 2 and, with a momentum study, its plot (`lincoulomb.core.plot.Plot` objects)."""
        out = {"fig1": fig1_deviations(self.table), "fig2": fig2_rate_against_position(self.table)}
        if self.scaling is not None:
            out["momentum"] = momentum_figure(self.scaling)
        return out


def analyze_barycenter(design):
    """Run the studies of a `BarycenterDesign`."""
    table = table2(design.chief_elements, design.masses, design.study, design.mu)
    scaling = None if design.momentum is None else oeb_scaling(design.chief_elements, design.momentum, design.mu)
    momentum = None if scaling is None else _momentum_dict(scaling)
    return BarycenterResult(design=design, table=table, scaling=scaling, momentum=momentum,
                            requirements=_checks(momentum, design.chief_elements))
