"""The two-craft design kind: the tether with its actuators and its robustness, as one design.

A two-craft design file holds the tether's tables (`lincoulomb.tether.designfile`),
and optionally ``[actuator]`` (`lincoulomb.actuator.designfile`) and
``[uncertainty]`` (`lincoulomb.robust.designfile`). Those three capabilities
build on one another (the actuator loop and the robustness studies fly the
tether's model), so the kind that joins them lives here, above all three:
`TwoCraftAnalysis` holds the tether's, the actuator's and the robustness
analyses of one design, and its `requirements` are every verdict on it.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..actuator.designfile import BOUNDS as ACTUATOR_BOUNDS, KEYS as ACTUATOR_KEYS, actuator_from_table
from ..core.designfile import Table
from ..core.errors import DesignFileError, ParameterError
from ..core.kind import DesignKind
from ..core.verdict import Requirement, Verdict
from ..robust.designfile import BOUNDS as UNCERTAINTY_BOUNDS, KEYS as UNCERTAINTY_KEYS, uncertainty_from_table
from ..tether import designfile as tether_file
from ..tether.params import TetherDesign
from ..core.text import one_line
from ..flight import report as flight_report
from ..flight.law import flight_law
from ..flight.verify import flight_check
from ..robust.analysis import RobustAnalysis

if TYPE_CHECKING:
    from ..actuator.analysis import ActuatorAnalysis
    from ..robust.analysis import RobustAnalysis
    from ..tether.analysis import TetherAnalysis

__all__ = ["KIND", "BOUNDS", "TOP_KEYS", "TwoCraftAnalysis", "two_craft_from_dict", "ROBUST_REQUIREMENTS"]

#: Every table of a two-craft design file.
TOP_KEYS = tether_file.TOP_KEYS + ("uncertainty", "actuator")
#: The documented range of every numeric key of a two-craft design file.
BOUNDS = {**tether_file.BOUNDS, **ACTUATOR_BOUNDS, **UNCERTAINTY_BOUNDS}
#: The [requirements] keys that `lincoulomb.robust` judges.
ROBUST_REQUIREMENTS = ("min_success_rate", "min_debye_length_m", "min_control_period_s")


def two_craft_from_dict(data: dict, path: Path) -> TetherDesign:
    """Validate a parsed two-craft design file into a `TetherDesign` with its actuator and uncertainty."""
    top = Table(data, "", TOP_KEYS)
    design = tether_file.tether_from_table(top, path)
    uncertainty = uncertainty_from_table(top.table("uncertainty", UNCERTAINTY_KEYS), design.formation,
                                         design.simulation, tether_file.MAX_CONTROL_STEPS)
    actuator = actuator_from_table(top.table("actuator", ACTUATOR_KEYS), design.formation)
    req = design.requirements
    # the Monte Carlo flies the fixed-gain laws alone, the actuator loop those and the model predictive law:
    # refused rather than flown as another law
    special = ("law = \"mpc\"" if design.law.name == "mpc" else
               "[libration]" if design.libration is not None else None)
    if special is not None:
        for section, value in (("uncertainty", uncertainty), ("actuator", actuator)):
            if value is not None and not (section == "actuator" and design.law.name == "mpc"):
                raise DesignFileError(section, f"{special} cannot be combined with [{section}] yet: the "
                                               f"{'Monte Carlo' if section == 'uncertainty' else 'actuator loop'} "
                                               "flies the fixed-gain laws only")
    if actuator is None and req.max_abs_voltage_kV is not None:
        raise DesignFileError("requirements.max_abs_voltage_kV", "needs an [actuator] section (the craft's spheres)")
    if req.min_lag_margin is not None and (actuator is None or actuator.charging_time_constant_s is None):
        raise DesignFileError("requirements.min_lag_margin", "needs [actuator] charging_time_constant_s")
    design = dataclasses.replace(design, uncertainty=uncertainty, actuator=actuator)
    if design.export_c:
        try:
            flight_law(design)
        except ParameterError as exc:
            raise DesignFileError("export.c", f"this design's law has no C export: {exc}") from None
    return design


class TwoCraftAnalysis(Verdict):
    """Every analysis of a two-craft design, each computed lazily and once.

    Parameters
    ----------
    design : TetherDesign
    load : callable, optional
        ``load(path, kind)`` -> a design (`lincoulomb.design.load_design`), to read the ``[report]
        alternatives``; without it none are compared.

    Attributes
    ----------
    tether : TetherAnalysis
        The tether's analyses, with the design's ``[report] alternatives``.
    actuator : ActuatorAnalysis or None
        With an ``[actuator]`` section.
    robust : RobustAnalysis or None
        With an ``[uncertainty]`` section, a sampled control period or a robustness requirement
        (`ROBUST_REQUIREMENTS`).
    """

    def __init__(self, design: TetherDesign, load: Callable[[str, str], Any] | None = None) -> None:
        from ..tether.analysis import TetherAnalysis

        self.design = design
        self.tether: TetherAnalysis = TetherAnalysis(design, load=load)
        self.actuator: ActuatorAnalysis | None = None
        if design.actuator is not None:
            from ..actuator.analysis import ActuatorAnalysis

            self.actuator = ActuatorAnalysis(design)
        self.robust: RobustAnalysis | None = None
        req = design.requirements
        if (design.uncertainty is not None or design.simulation.control_period is not None
                or any(getattr(req, key) is not None for key in ROBUST_REQUIREMENTS)):
            self.robust = RobustAnalysis(design)

    @cached_property
    def flight(self) -> dict[str, Any] | None:
        """With ``[export] c = true``: the law's C export compiled and compared with the Python law
        (`lincoulomb.flight.verify.flight_check`); None otherwise."""
        if not self.design.export_c:
            return None
        return flight_check(self.design)

    def __repr__(self) -> str:
        return (f"<TwoCraftAnalysis {self.design.name!r}, computed: {', '.join(self.computed) or 'nothing yet'}>")

    @property
    def warnings(self) -> tuple[str, ...]:
        """What a report says before it starts: the alternatives that cannot be compared."""
        return tuple(f"alternative not compared: {one_line(reason)}" for reason in self.tether.missing)

    @property
    def computed(self) -> tuple[str, ...]:
        """The analyses computed so far (``nonlinear``, ``actuator.check``, ``robust.sampling``, ...)."""
        out = list(self.tether.computed)
        if self.actuator is not None:
            out += [f"actuator.{n}" for n in ("check", "lag_sweep", "capture", "current_limit", "basilisk")
                    if n in self.actuator.__dict__]
        if self.robust is not None:
            out += [f"robust.{n}" for n in self.robust.computed]
        return tuple(out)

    @cached_property
    def requirements(self) -> tuple[Requirement, ...]:
        """Every verdict: the tether's, the actuator's and the robustness ones (nominal stability once)."""
        rows = self.tether.requirements
        if self.actuator is not None:
            rows += self.actuator.requirements
        if self.robust is not None:
            rows += tuple(r for r in self.robust.requirements if r.name != "asymptotic_stability")
        return rows

    def tables(self) -> list[tuple[str, tuple[str, ...], Any]]:
        """The tether's tables with every verdict."""
        return self.tether.check.tables()[:-1] + Verdict.tables(self)

    def summary(self) -> dict[str, Any]:
        """The check's figures (the JSON of ``lincoulomb check``)."""
        out = self.tether.summary()
        if self.actuator is not None:
            out["actuator"] = self.actuator.check.to_dict()
        return out

    def metrics(self) -> dict[str, Any]:
        """Every figure of the report."""
        out = self.tether.metrics()
        if self.actuator is not None:
            actuator = self.actuator.metrics()
            out["check"]["actuator"] = actuator["check"]
            out["actuator_capture"] = actuator["capture"]
            out["current_limit"] = actuator["current_limit"]
        if self.robust is not None and self.design.uncertainty is not None:
            out["robust"] = self.robust.to_dict()
        if self.flight is not None:
            out["flight_code"] = self.flight
        return out


def _sections(analysis: TwoCraftAnalysis, progress: Any) -> list:
    from ..tether import report as tether_report

    sections = tether_report.sections(analysis.tether, progress)
    if analysis.actuator is not None:
        from ..actuator import report as actuator_report

        progress.step("actuator study")
        sections.append(actuator_report.section(analysis.actuator))
    if analysis.robust is not None and analysis.design.uncertainty is not None:
        from ..robust import report as robust_report

        progress.step("robustness study")
        sections.append(robust_report.section(analysis.robust))
    if analysis.flight is not None:
        progress.step("flight code")
        sections.append(flight_report.section(analysis.flight))
    tether = analysis.tether
    sections.append(tether_report.comparison_section(analysis.design, tether.comparison, tether.missing))
    return sections


def _steps(design: TetherDesign) -> int:
    from ..tether.report import steps

    return steps(design) + (design.actuator is not None) + (design.uncertainty is not None) + design.export_c


#: The two-craft tether: the default kind, so the registry lists it last.
KIND = DesignKind(name="tether", noun="two-craft tether", detect=lambda data: True, load=two_craft_from_dict,
                  design_type=TetherDesign, analyze=TwoCraftAnalysis, sections=_sections, steps=_steps,
                  template=tether_file.TEMPLATE, command="check")
