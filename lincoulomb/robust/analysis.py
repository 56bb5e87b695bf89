"""Everything ``lincoulomb robust`` reports about a design, each piece computed once, with the verdicts.

`RobustAnalysis` holds a `lincoulomb.tether.TetherDesign` and computes on first use its
parametric stability (`lincoulomb.robust.parametric`), the offset of its law in plasmas
(`lincoulomb.robust.offset`), its sampled-control bounds (`lincoulomb.robust.sampled`), the Monte
Carlo study of its ``[uncertainty]`` (`lincoulomb.robust.montecarlo`) and the verdicts on the
``[requirements]`` ``min_debye_length_m``, ``min_control_period_s`` and ``min_success_rate``.
"""

import math

from ..core.timing import timed_property
from ..core.verdict import Requirement, Verdict

__all__ = ["RobustAnalysis"]


class RobustAnalysis(Verdict):
    """The robustness analyses of a tether design, computed lazily and once.

    Parameters
    ----------
    design : TetherDesign
    samples, seed : int, optional
        Override ``[uncertainty] samples`` and ``seed``; ``samples`` also runs the Monte Carlo of a design
        without ``[uncertainty]`` (every sample nominal).
    scheduler : str, optional
        A ``dask.distributed`` scheduler address for the Monte Carlo (in process by default).
    progress : callable, optional
        ``progress(done, total)`` after each Monte Carlo chunk.
    """

    #: The analyses' names in the timings of an evaluation (`lincoulomb.core.timing`).
    timing_prefix = "robust."

    def __init__(self, design, samples=None, seed=None, scheduler=None, progress=None):
        self.design = design
        self.samples, self.seed, self.scheduler, self.progress = samples, seed, scheduler, progress

    @property
    def computed(self):
        """The analyses computed so far."""
        return tuple(n for n in ("parametric", "offset", "sampling", "montecarlo") if n in self.__dict__)

    @timed_property
    def parametric(self):
        """The `lincoulomb.robust.parametric.ParametricResult`."""
        from .parametric import parametric_analysis

        return parametric_analysis(self.design)

    @timed_property
    def offset(self):
        """The `lincoulomb.robust.offset.OffsetResult`, None when the nominal loop is unstable."""
        from .offset import offset_study

        return offset_study(self.design) if self.stable else None

    @timed_property
    def sampling(self):
        """The `lincoulomb.robust.sampled.SamplingResult`, None when the continuous loop is unstable."""
        from .sampled import sampling_analysis

        return sampling_analysis(self.design) if self.stable else None

    @timed_property
    def montecarlo(self):
        """The `lincoulomb.robust.montecarlo.MonteCarloResult`; None without ``[uncertainty]`` or ``samples``."""
        if self.design.uncertainty is None and self.samples is None:
            return None
        from .montecarlo import monte_carlo

        return monte_carlo(self.design, self.samples, self.seed, self.scheduler, progress=self.progress)

    @timed_property
    def stable(self):
        """Whether the nominal continuous closed loop is asymptotically stable (Routh-Hurwitz)."""
        from ..lti.routh import routh_array
        from ..tether.check import closed_loop_polynomial

        return routh_array(closed_loop_polynomial(self.design.law)).stable

    @timed_property
    def requirements(self):
        """Verdicts: nominal stability (continuous, and sampled at the design's period), then the
        ``[requirements]`` ``min_debye_length_m``, ``min_control_period_s`` and ``min_success_rate`` set."""
        req = self.design.requirements
        rows = [Requirement("asymptotic_stability", "stable" if self.stable else "unstable", "stable",
                            self.stable, "nominal continuous loop, Routh-Hurwitz", analysis="robust.stable")]
        period = self.design.simulation.control_period
        if period is not None:
            bound = self.sampling.max_period if self.sampling is not None else 0.0
            rows.append(Requirement("sampled_stability", period, bound, self.stable and period < bound,
                                    "the design's control period against the longest stable one "
                                    "(zero-order hold, no delay)", "s", "robust.sampling"))
        if req.min_debye_length_m is not None:
            value, detail = self.min_debye_length()
            rows.append(Requirement("min_debye_length_m", value, req.min_debye_length_m,
                                    value <= req.min_debye_length_m, detail, "m", "robust.parametric"))
        if req.min_control_period_s is not None:
            value = self.sampling.max_period if self.sampling is not None else 0.0
            rows.append(Requirement("min_control_period_s", value, req.min_control_period_s,
                                    value >= req.min_control_period_s,
                                    "longest stable control period, zero-order hold, no delay", "s",
                                    "robust.sampling"))
        if req.min_success_rate is not None:
            mc = self.montecarlo
            if mc is None:
                rows.append(Requirement("min_success_rate", None, req.min_success_rate, False,
                                        "no Monte Carlo: the design has no [uncertainty] section",
                                        analysis="robust.montecarlo"))
            else:
                low = mc.success_rate_ci95[0]
                rows.append(Requirement("min_success_rate", low, req.min_success_rate,
                                        low >= req.min_success_rate,
                                        f"lower end of the Wilson 95 % interval; {mc.successes} of "
                                        f"{mc.samples} samples succeed", analysis="robust.montecarlo"))
        return tuple(rows)

    def min_debye_length(self):
        """(smallest Debye length [m] the design stays stable down to, what limits it).

        The larger of lambda_min of the Routh conditions (the law's equilibrium charge matched to
        the plasma) and the shortest Debye length at which the design's own law, with its fixed
        equilibrium charge, still holds a stable formation (`lincoulomb.robust.offset`).
        """
        if not self.stable:
            return math.inf, "the nominal loop is unstable"
        routh = self.parametric.min_debye_length
        held = self.offset.holding_debye_length
        if held >= routh:
            return held, (f"the law's fixed equilibrium charge holds no stable formation below {held:.4g} m "
                          f"(Routh-Hurwitz with the charge matched to the plasma: {routh:.4g} m)")
        return routh, f"Routh-Hurwitz boundary (P9); the law's fixed charge holds down to {held:.4g} m"

    def to_dict(self):
        mc = self.montecarlo
        return {"design": self.design.name, "passed": self.passed,
                "parametric": self.parametric.to_dict(),
                "plasma_offset": None if self.offset is None else self.offset.to_dict(),
                "sampling": None if self.sampling is None else self.sampling.to_dict(),
                "montecarlo": None if mc is None else mc.to_dict(),
                "requirements": [r.to_dict() for r in self.requirements]}
