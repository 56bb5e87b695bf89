"""Everything lincoulomb computes about one two-craft tether, each piece computed at most once.

`TetherAnalysis` holds the design and, on first use, its check (Routh-Hurwitz,
poles, margins), its linear and nonlinear responses and their comparison, the
residual study, the root-locus study and the charge-bound study, and the
verdicts that read them (`requirements`). The design layer (`lincoulomb.design`)
adds the actuator and robustness analyses of a two-craft design file; the
report, the CLI and notebooks read these typed results, and nothing is recomputed.

>>> import lincoulomb as lc
>>> from lincoulomb.tether.analysis import TetherAnalysis
>>> design = lc.TetherDesign("paper", lc.TwoCraftFormation(150, 150, 25, 7.2915e-5),
...                          lc.PDLaw.from_n_alpha(12, 2.28), lc.InitialState(dL=0.5, psi=0.1, theta=0.1))
>>> a = TetherAnalysis(design)
>>> a.check.passed, round(a.check.figures.min_decay_rate_nd, 4)
(True, 0.8779)
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..core.errors import DesignFileError, SimulationError
from ..core.timing import timed_property
from ..core.verdict import Requirement, Verdict
from .compare import ComparisonRow, candidates, compare_row, on_common_terms
from ..core.fmt import num

if TYPE_CHECKING:
    from ..core.history import TimeHistory
    from .check import CheckResult
    from .constrained import MPCStudy
    from .libration import LibrationDamping, LibrationFrontier
    from .reconfigure import Reconfiguration
    from .params import Requirements
    from .params import TetherDesign
    from .region import StabilityRegion
    from .rootlocus import RootLocusStudy
    from .saturation import SaturationStudy
    from .stability import NyquistTest
    from .validation import ResidualStudy, Validation

__all__ = ["TetherAnalysis", "ANALYSES", "load_alternatives", "compare"]

#: The analyses of a `TetherAnalysis`, in the order a report computes them.
ANALYSES = ("check", "linear", "nonlinear", "nyquist", "validation", "residual", "root_locus", "saturation",
            "mpc", "libration", "libration_frontier", "reconfiguration", "comparison")


def load_alternatives(design: TetherDesign, load: Callable[[str, str], Any]) -> tuple[
        tuple[tuple[str, TetherDesign], ...], tuple[str, ...]]:
    """The ``[report] alternatives`` of a design, read by ``load(path, "tether")``: (loaded, missing).

    ``loaded`` holds (file name, TetherDesign), one per file however it is written (``self.toml``
    and ``./self.toml`` are one file); ``missing`` one line per alternative that cannot be loaded
    (absent, unreadable, invalid, not a two-craft design), which a report states instead of failing:
    a design copied elsewhere keeps working.
    """
    loaded, missing, seen = [], [], set()
    for path in design.alternatives:
        try:
            key = Path(path).resolve()
        except (OSError, RuntimeError):
            key = Path(path)
        if key in seen:
            continue
        seen.add(key)
        try:
            loaded.append((Path(path).name, load(path, "tether")))   # the name keeps metrics path-free
        except DesignFileError as exc:
            missing.append(f"{Path(path).name}: {exc.message}")
    return tuple(loaded), tuple(missing)


class TetherAnalysis(Verdict):
    """The analyses of a `TetherDesign`, computed lazily and once.

    Parameters
    ----------
    design : TetherDesign
    alternatives : sequence of (name, TetherDesign), optional
        Other designs to compare with.
    missing : sequence of str
        Alternatives that could not be loaded, with the reason (reported, not fatal).
    load : callable, optional
        ``load(path, kind)`` -> a design (`lincoulomb.design.load_design`): without ``alternatives``, the
        design's ``[report] alternatives`` are read with it when the comparison needs them.
    """

    def __init__(self, design: TetherDesign, alternatives: Sequence[tuple[str, TetherDesign]] | None = None,
                 missing: Sequence[str] = (), load: Callable[[str, str], Any] | None = None) -> None:
        self.design = design
        self._given = None if alternatives is None else (tuple(alternatives), tuple(missing))
        self._load = load

    @timed_property
    def _alternatives(self) -> tuple[tuple[tuple[str, TetherDesign], ...], tuple[str, ...]]:
        if self._given is not None:
            return self._given
        if self._load is None:
            return (), ()
        return load_alternatives(self.design, self._load)

    @property
    def alternatives(self) -> tuple[tuple[str, TetherDesign], ...]:
        """The designs the comparison adds: (file name, TetherDesign)."""
        return self._alternatives[0]

    @property
    def missing(self) -> tuple[str, ...]:
        """The alternatives that could not be loaded, one line each."""
        return self._alternatives[1]

    @property
    def computed(self) -> tuple[str, ...]:
        """The analyses computed so far."""
        return tuple(name for name in ANALYSES if name in self.__dict__ or f"_{name}" in self.__dict__)

    def __repr__(self) -> str:
        return f"<TetherAnalysis {self.design.name!r}, computed: {', '.join(self.computed) or 'nothing yet'}>"

    def tables(self) -> list[tuple[str, tuple[str, ...], Any]]:
        """The check's tables, the verdicts and, once computed, the comparison (a notebook never starts a long
        study)."""
        tables = self.check.tables()[:-1] + Verdict.tables(self)
        if "comparison" in self.__dict__:
            rows = [(r.name, num(r.min_decay_rate_nd, ".4f"), num(r.gain_margin_db, ".2f"),
                     num(r.phase_margin_deg, ".1f"), num(r.nonlinear_final_ptp_dL_m, ".3g"), num(r.passed))
                    for r in self.comparison]
            tables.append(("Comparison", ("candidate", "slowest decay [Ω]", "GM [dB]", "PM [°]", "nl residual δL [m]",
                                          "requirements"), rows))
        return tables

    @timed_property
    def linear(self) -> TimeHistory:
        """The linear closed-loop response (`lincoulomb.tether.response.linear_response`)."""
        from .response import linear_response

        return linear_response(self.design)

    @timed_property
    def _nonlinear(self) -> tuple[TimeHistory | None, str | None]:
        from .nonlinear.simulate import nonlinear_response

        try:
            return nonlinear_response(self.design), None
        except SimulationError as exc:
            return None, str(exc)

    @property
    def nonlinear(self) -> TimeHistory | None:
        """The nonlinear closed-loop response, or None when the simulation failed (see `nonlinear_error`)."""
        return self._nonlinear[0]

    @property
    def nonlinear_error(self) -> str | None:
        """Why the nonlinear simulation failed (None when it ran)."""
        return self._nonlinear[1]

    @timed_property
    def check(self) -> CheckResult:
        """The `lincoulomb.tether.check.CheckResult`: Routh-Hurwitz, poles, margins and their verdicts."""
        from .check import check_design

        return check_design(self.design, self.linear)

    @timed_property
    def nyquist(self) -> NyquistTest:
        """The Nyquist criterion on the loop broken at the charge input (`lincoulomb.tether.stability.NyquistTest`)."""
        from .stability import nyquist_test

        return nyquist_test(self.design.law)

    @timed_property
    def loop_response(self) -> Any:
        """python-control's frequency response of the loop broken at the charge input, 0.01 to 100 Ω
        (`lincoulomb.tether.stability.loop_frequency_response`), for a Bode plot."""
        from .stability import loop_frequency_response

        return loop_frequency_response(self.design.law)

    @timed_property
    def stability_region(self) -> StabilityRegion:
        """The PD gain plane with the design, the optimum and the compared laws
        (`lincoulomb.tether.region.stability_region`; runs the comparison if it has not run yet)."""
        from .region import stability_region

        return stability_region(self)

    @timed_property
    def validation(self) -> Validation:
        """Linear against nonlinear (`lincoulomb.tether.validation.Validation`)."""
        from .validation import compare_models

        return compare_models(self.design, self.linear, self.nonlinear)

    @timed_property
    def residual(self) -> ResidualStudy | None:
        """The residual study (`lincoulomb.tether.validation.ResidualStudy`), None if a run failed."""
        from .validation import residual_study

        if self.nonlinear is None:
            return None
        try:
            return residual_study(self.design)
        except SimulationError:
            return None

    @timed_property
    def root_locus(self) -> RootLocusStudy:
        """The root-locus study of the gains (`lincoulomb.tether.rootlocus.RootLocusStudy`)."""
        from .rootlocus import root_locus_study

        return root_locus_study(self.design.law)

    @timed_property
    def saturation(self) -> SaturationStudy | None:
        """The charge-bound study with its capture search (`lincoulomb.tether.saturation.SaturationStudy`), None
        without a bound."""
        if self.design.max_abs_charge is None:
            return None
        from .saturation import saturation_study

        return saturation_study(self.design, linear=self.linear, nonlinear=self._nonlinear)

    @timed_property
    def mpc(self) -> MPCStudy | None:
        """The model predictive law against clipped linear laws (`lincoulomb.tether.constrained.MPCStudy`), None
        unless the law is the MPC and the design has a charge bound."""
        if self.design.law.name != "mpc" or self.design.max_abs_charge is None:
            return None
        from .constrained import mpc_study

        return mpc_study(self.design, saturation=self.saturation)

    @timed_property
    def libration(self) -> LibrationDamping | None:
        """The flights with and without the separation modulation (`lincoulomb.tether.libration.LibrationDamping`),
        None without ``[libration]``."""
        if self.design.libration is None:
            return None
        from .libration import STUDY_ORBITS, libration_damping

        return libration_damping(self.design, self.design.libration, orbits=STUDY_ORBITS)

    @timed_property
    def libration_frontier(self) -> LibrationFrontier | None:
        """The libration left after 20 orbits against the charge bound (`lincoulomb.tether.libration.frontier`),
        None without ``[libration]``."""
        if self.design.libration is None:
            return None
        from .libration import FRONTIER_BOUNDS, frontier

        return frontier(self.design, self.design.libration, FRONTIER_BOUNDS)

    @timed_property
    def reconfiguration(self) -> Reconfiguration | None:
        """The design's ``[manoeuvre]`` flown by nonlinear MPC and by the law tracking a reference
        (`lincoulomb.tether.reconfigure.Reconfiguration`), None without one."""
        if self.design.manoeuvre is None:
            return None
        from .reconfigure import reconfigure

        return reconfigure(self.design, self.design.manoeuvre)

    @timed_property
    def comparison(self) -> list[ComparisonRow]:
        """Rows of `lincoulomb.tether.compare.compare`: this design, the alternatives, the built-ins."""
        designs = [(self.design.name, self.design)] + list(self.alternatives)
        return compare(designs, analyses={self.design: self})

    @property
    def converges(self) -> bool | None:
        """Whether the nonlinear run returns to the unsaturated steady state on its last orbit
        (`lincoulomb.tether.saturation.converges`); None without a charge bound."""
        if self.design.max_abs_charge is None:
            return None
        from .saturation import converges

        return self.nonlinear is not None and converges(self.design, self.nonlinear)

    @property
    def requirements(self) -> tuple[Requirement, ...]:
        """The check's verdicts, the nonlinear simulation and, with a charge bound, convergence with bounded
        charges."""
        rows = self.check.requirements
        nl_ok = self.nonlinear is not None
        orbits = self.design.simulation.orbits
        rows += (Requirement("nonlinear_simulation", "runs" if nl_ok else "failed", "runs", nl_ok,
                             f"{orbits:g} orbits of the nonlinear model" if nl_ok else str(self.nonlinear_error),
                             analysis="nonlinear"),)
        if self.design.max_abs_charge is not None:
            ok = bool(self.converges)
            rows += (Requirement("bounded_charge_convergence", "yes" if ok else "no", "yes", ok,
                                 ("the nonlinear loop with bounded charges is back to the unsaturated steady state "
                                  "on its last orbit") if ok else
                                 ("the nonlinear loop with bounded charges is not back to the unsaturated steady "
                                  "state on its last orbit" + ("" if nl_ok else " (the simulation failed)")),
                                 analysis="nonlinear"),)
        limit = self.design.requirements.max_libration_rad
        if limit is not None:
            study = self.libration
            value = None if study is None else study.theta_20_damped
            ok = value is not None and value <= limit
            rows += (Requirement("max_libration_rad", value, limit, ok,
                                 "θ amplitude after 20 orbits with the separation modulation (law alone: "
                                 f"{num(None if study is None else study.theta_20_undamped, '.4g')} rad)",
                                 unit="rad", analysis="libration"),)
        return rows

    def summary(self) -> dict[str, Any]:
        """The check's figures (the JSON of ``lincoulomb check``)."""
        return self.check.to_dict()

    def metrics(self) -> dict[str, Any]:
        """Every figure of the tether's report."""
        residual = self.residual
        saturation = self.saturation
        return {"check": self.check.to_dict(), "nyquist": self.nyquist.to_dict(),
                "simulation": self.validation.metrics,
                "residual_study": None if residual is None else residual.to_dict(),
                "exact_reference": None if residual is None else residual.exact_reference,
                "rootlocus": self.root_locus.to_dict(),
                "comparison": [r.to_dict() for r in self.comparison],
                "saturation": None if saturation is None else saturation.to_dict(),
                **({} if self.mpc is None else {"mpc": self.mpc.to_dict()}),
                **({} if self.libration is None else {"libration": self.libration.to_dict(),
                                                      "libration_frontier": self.libration_frontier.to_dict()}),
                **({} if self.reconfiguration is None else {"reconfiguration": self.reconfiguration.to_dict()})}


def compare(designs: Sequence[tuple[str, TetherDesign]], builtin: bool = True, analyses: dict | None = None,
            requirements: Requirements | None = None,
            progress: Callable[[str], None] | None = None) -> list[ComparisonRow]:
    """Compare the built-in candidates (on the first design) and every design given
    (`lincoulomb.tether.compare`).

    Parameters
    ----------
    designs : list of (source, TetherDesign)
        Design files and their parameter objects; the first sets the built-ins.
    builtin : bool
        Include the built-in candidates.
    analyses : dict, optional
        TetherDesign -> TetherAnalysis already made (the report passes its own).
    requirements : Requirements, optional
        What every row is judged against; the first design's by default.
    progress : callable, optional
        Called with each candidate's name before its row is computed (at most
        ``len(designs) + 6`` times).

    Returns
    -------
    list of ComparisonRow
        One row per candidate. The LQ cost uses the weights of the first built-in
        LQR for every row.
    """
    progress = progress or (lambda label: None)
    analyses = dict(analyses or {})

    def analysis(design):
        if design not in analyses:
            analyses[design] = TetherAnalysis(design)
        return analyses[design]

    first = designs[0][1]
    requirements = first.requirements if requirements is None else requirements
    first = on_common_terms(first, first, requirements)
    builtins = candidates(first)
    weights_law = builtins[2][1].law
    weights = (weights_law.q_diag, weights_law.r)
    rows = []
    for source, design in designs:
        progress(design.name)
        rows.append(compare_row(design.name, analysis(on_common_terms(design, first, requirements)), weights,
                                source=str(source)))
    if builtin:
        given: list[tuple[float, ...]] = [tuple(np.round(d.law.gain_nd, 12).tolist()) for _, d in designs]
        for name, design in builtins:
            if tuple(np.round(design.law.gain_nd, 12).tolist()) not in given:   # a design file already has this law
                progress(name)
                rows.append(compare_row(name, analysis(design), weights))
    return rows
