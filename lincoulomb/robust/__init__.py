"""Robust design of the two-craft tether: will the design survive reality?

Modules, in the order of the flow: `params` (the uncertain parameters and their distributions),
`designfile` (the ``[uncertainty]`` table), `parametric` (Routh-Hurwitz in the Debye ratio and the
actuator gain), `offset` (the vacuum-designed law in a plasma), `sampled` (zero-order hold and
computational delay), `model` (the nonlinear closed loop with uncertain parameters), `stats`,
`montecarlo` (the study, in process or on Dask through `distributed`), `analysis` (everything
``lincoulomb robust`` reports, with the requirement verdicts) and `plots`.
"""

from typing import TYPE_CHECKING

from ..core.lazy import lazy_exports

if TYPE_CHECKING:     # the names as type checkers see them; at run time each loads on first use
    from .analysis import RobustAnalysis
    from .montecarlo import monte_carlo, sample_run, study
    from .parametric import parametric_analysis
    from .params import Uncertainty
    from .stats import wilson_interval

__all__ = [
    "RobustAnalysis",
    "Uncertainty",
    "parametric_analysis",
    "monte_carlo",
    "study",
    "sample_run",
    "wilson_interval",
]

lazy_exports(__name__, globals(), {
    "RobustAnalysis": "analysis",
    "Uncertainty": "params",
    "parametric_analysis": "parametric",
    "monte_carlo": "montecarlo",
    "study": "montecarlo",
    "sample_run": "montecarlo",
    "wilson_interval": "stats",
})
