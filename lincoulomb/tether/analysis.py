"""Everything lincoulomb computes about one two-craft design, each piece computed at most once.

`TetherAnalysis` holds the design and, on first use, its check (Routh-Hurwitz,
poles, margins, requirements), its linear and nonlinear responses and their
comparison, the residual study, the root-locus study, the charge-bound study
and the comparison with the alternatives and the built-in candidates. The
report, the CLI and notebooks read its typed results; nothing is recomputed.

>>> import lincoulomb as lc
>>> from lincoulomb.tether.analysis import TetherAnalysis
>>> design = lc.TetherDesign("paper", lc.TwoCraftFormation(150, 150, 25, 7.2915e-5),
...                          lc.PDLaw.from_n_alpha(12, 2.28), lc.InitialState(dL=0.5, psi=0.1, theta=0.1))
>>> a = TetherAnalysis(design)
>>> a.check.passed, round(a.check.figures.min_decay_rate_nd, 4)
(True, 0.8779)
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cached_property
from typing import TYPE_CHECKING

from ..core.errors import SimulationError
from ..core.verdict import RequirementResult, Verdict

if TYPE_CHECKING:
    from .params import TetherDesign

__all__ = ["TetherAnalysis"]


class TetherAnalysis(Verdict):
    """The analyses of a `TetherDesign`, computed lazily and once.

    Parameters
    ----------
    design : TetherDesign
    alternatives : sequence of (name, TetherDesign)
        Other designs to compare with (``[report] alternatives``, loaded by the caller).
    missing : sequence of str
        Alternatives that could not be loaded, with the reason (reported, not fatal).
    """

    def __init__(self, design: TetherDesign, alternatives: Sequence[tuple[str, TetherDesign]] = (),
                 missing: Sequence[str] = ()) -> None:
        self.design = design
        self.alternatives = tuple(alternatives)
        self.missing = tuple(missing)

    def __repr__(self):
        done = [name for name in ("check", "nyquist", "linear", "_nonlinear", "residual", "root_locus", "saturation",
                                  "comparison") if name in self.__dict__]
        return f"<TetherAnalysis {self.design.name!r}, computed: {', '.join(d.strip('_') for d in done) or 'nothing yet'}>"

    def tables(self):
        """The check's tables and, once computed, the comparison (a notebook never starts a long study)."""
        from ..core.fmt import num

        tables = self.check.tables()[:-1] + Verdict.tables(self)
        if "comparison" in self.__dict__:
            rows = [(r.name, num(r.min_decay_rate_nd, ".4f"), num(r.gain_margin_db, ".2f"),
                     num(r.phase_margin_deg, ".1f"), num(r.nonlinear_final_ptp_dL_m, ".3g"), num(r.passed))
                    for r in self.comparison]
            tables.append(("Comparison", ("candidate", "slowest decay [Ω]", "GM [dB]", "PM [°]", "nl residual δL [m]",
                                          "requirements"), rows))
        return tables

    @cached_property
    def linear(self):
        """The linear closed-loop response (`lincoulomb.tether.response.Response`)."""
        from .response import linear_response

        return linear_response(self.design)

    @cached_property
    def _nonlinear(self):
        from .nonlinear import nonlinear_response

        try:
            return nonlinear_response(self.design), None
        except SimulationError as exc:
            return None, str(exc)

    @property
    def nonlinear(self):
        """The nonlinear closed-loop response, or None when the simulation failed (see `nonlinear_error`)."""
        return self._nonlinear[0]

    @property
    def nonlinear_error(self):
        """Why the nonlinear simulation failed (None when it ran)."""
        return self._nonlinear[1]

    @cached_property
    def check(self):
        """The `lincoulomb.tether.check.CheckResult`: Routh-Hurwitz, poles, margins, requirements."""
        from .check import check_design

        return check_design(self.design, self.linear)

    @cached_property
    def nyquist(self):
        """The Nyquist criterion on the loop broken at the charge input (`lincoulomb.tether.stability.NyquistTest`)."""
        from .stability import nyquist_test

        return nyquist_test(self.design.law)

    @cached_property
    def validation(self):
        """Linear against nonlinear (`lincoulomb.tether.validation.Validation`)."""
        from .validation import compare_models

        return compare_models(self.design, self.linear, self.nonlinear)

    @cached_property
    def residual(self):
        """The residual study (`lincoulomb.tether.validation.ResidualStudy`), None if a run failed."""
        from .validation import residual_study

        if self.nonlinear is None:
            return None
        try:
            return residual_study(self.design)
        except SimulationError:
            return None

    @cached_property
    def root_locus(self):
        """The root-locus study of the gains (`lincoulomb.tether.rootlocus.RootLocusStudy`)."""
        from .rootlocus import root_locus_study

        return root_locus_study(self.design.law)

    @cached_property
    def saturation(self):
        """The charge-bound study (`lincoulomb.tether.saturation.SaturationStudy`), None without a bound."""
        if self.design.max_abs_charge is None:
            return None
        from .saturation import saturation_study

        return saturation_study(self.design, linear=self.linear, nonlinear=self._nonlinear)

    @cached_property
    def actuator_capture(self):
        """Largest initial δL the loop with the ``[actuator]`` still captures (`lincoulomb.actuator.closedloop.
        CaptureSearch`), None without the section or when the actuator loop is not simulated."""
        if self.design.actuator is None or self.check.actuator is None or self.check.actuator.nonlinear is None:
            return None
        from ..actuator.closedloop import capture_search

        return capture_search(self.design)

    @cached_property
    def current_limit(self):
        """The current-limit study (`lincoulomb.actuator.closedloop.CurrentLimitStudy`), None without
        ``[actuator]`` or when the actuator loop is not simulated."""
        if self.actuator_capture is None:
            return None
        from ..actuator.closedloop import current_limit_study

        return current_limit_study(self.design)

    @cached_property
    def lag_sweep(self):
        """(tau_c [s], max Re(pole) [Ω]) of the lag-augmented loop over a log grid around the bound, None without
        ``[actuator]`` (`lincoulomb.actuator.lag.lag_sweep`)."""
        if self.design.actuator is None:
            return None
        from ..actuator.lag import lag_sweep

        tau_c = self.design.actuator.charging_time_constant_s
        w = self.design.formation.orbit_rate
        return lag_sweep(self.design.law, w, self.check.actuator.lag.tau_nd, None if tau_c is None else tau_c * w)

    @cached_property
    def basilisk(self):
        """(`lincoulomb.actuator.basilisk.BasiliskComparison`, None) for a design with single-sphere craft in
        ``[actuator]`` when Basilisk is installed, else (None, why not)."""
        import importlib.util

        from ..core.errors import ParameterError, SimulationError
        from ..core.text import one_line

        if self.design.actuator is None:
            return None, "the design has no [actuator] section"
        if importlib.util.find_spec("Basilisk") is None:
            return None, "Basilisk is not installed; `pip install 'lincoulomb[basilisk]'`"
        if not self.design.actuator.single_spheres:
            return None, ("the exported scenario flies one sphere per craft at its centre; this design's craft "
                          "have several or offset spheres")
        from ..actuator.basilisk import basilisk_comparison

        try:
            return basilisk_comparison(self.design), None
        except (ParameterError, SimulationError) as exc:     # e.g. a Debye length: Basilisk's MSM has none
            return None, one_line(str(exc))

    @cached_property
    def comparison(self):
        """Rows of `lincoulomb.tether.compare.compare`: this design, the alternatives, the built-ins."""
        from .compare import compare

        designs = [(self.design.name, self.design)] + list(self.alternatives)
        return compare(designs, analyses={self.design: self})

    @property
    def requirements(self):
        """The check's requirements, the nonlinear simulation, and convergence with bounded charges."""
        rows = self.check.requirements
        if self.nonlinear is None:
            rows += (RequirementResult("nonlinear_simulation", "failed", "runs", False, self.nonlinear_error),)
        if self.saturation is not None:
            ok = self.saturation.converged
            rows += (RequirementResult("converges with bounded charges", "yes" if ok else "no", "yes", ok,
                                       "nonlinear simulation"),)
        return rows
