r"""What putting the charge bound inside the law buys: the model predictive law against clipped linear laws.

For a design whose law is the model predictive law (`lincoulomb.tether.laws.mpc`), `mpc_study` flies,
on the nonlinear plant at the design's control period and charge bound:

- the design itself, timing every OSQP solve (median and maximum against the control period) and
  counting the steps whose solve stopped short of its tolerance;
- the capture interval of δL(0) (the capture search of `lincoulomb.tether.saturation.capture_limits`,
  ψ(0) and θ(0) at the design's values) of three laws: the MPC, its unconstrained equivalent (the
  discrete LQR u = -K_d z) clipped at the bound, and the paper's PD law (n = 12, α = 2.28, Eq. 18)
  clipped at the bound, at the design's bound and at larger ones (the figure: capture interval
  against the charge bound).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ..core.errors import ParameterError, SimulationError
from ..core.integrate import COLLISION_FRACTION
from ..core.fmt import brief, num
from .laws.pd import PDLaw
from .nonlinear.kinematics import initial_state
from .nonlinear.simulate import _simulator
from .saturation import BISECTION_ORBITS, capture_limits

__all__ = ["MPCStudy", "mpc_study", "LAWS", "BOUND_FACTORS", "ROUNDS"]

#: The laws compared, in the order of the study's tables.
LAWS = ("mpc", "lqr_clipped", "pd_clipped")
#: Charge bounds of the capture curve, relative to the design's.
BOUND_FACTORS = (1.0, 1.25)
#: Bisection rounds of each capture search (the interval is known to 1/2^ROUNDS of its search range).
ROUNDS = 8


@dataclass(frozen=True)
class MPCStudy:
    """The model predictive law against clipped linear laws (`mpc_study`).

    Attributes
    ----------
    control_period_s : float
    max_abs_charge : float
        The design's bound [C].
    solve_stats : dict
        Of the design's own run: ``steps``, ``qp_solves`` (the steps where a bound was active),
        ``not_converged``, ``fallbacks``, ``median_solve_s``, ``max_solve_s``.
    bounds_uC : tuple
        The charge bounds of the capture curve [μC].
    capture : dict
        Law name -> one (smallest, largest) converging δL(0) [m] per bound (None: not even 0 converges).
    rounds : int
        Bisection rounds of the searches.
    """

    control_period_s: float
    max_abs_charge: float
    solve_stats: dict
    bounds_uC: tuple
    capture: dict
    rounds: int = ROUNDS

    def at_design_bound(self, law: str) -> tuple:
        """(smallest, largest) converging δL(0) [m] of ``law`` at the design's bound."""
        return self.capture[law][0]

    def __repr__(self) -> str:
        parts = [f"{name} δL(0) {num(lo, '.3g')} to {num(hi, '.3g')} m"
                 for name, (lo, hi) in ((n, self.at_design_bound(n)) for n in LAWS)]
        med = self.solve_stats.get("median_solve_s")
        return brief(self, f"|q| ≤ {self.max_abs_charge * 1e6:.4g} μC", *parts,
                     f"median solve {num(None if med is None else med * 1e3, '.3g')} ms of "
                     f"{self.control_period_s:g} s")

    def to_dict(self):
        return {"control_period_s": self.control_period_s, "max_abs_uC": self.max_abs_charge * 1e6,
                "solve": dict(self.solve_stats), "bounds_uC": list(self.bounds_uC),
                "capture_dL_m": {name: [list(pair) for pair in pairs] for name, pairs in self.capture.items()},
                "bisection_rounds": self.rounds, "bisection_orbits": BISECTION_ORBITS}


def solve_statistics(design):
    """The solve statistics of the design's own nonlinear run (`MPCStats.to_dict`)."""
    sim, equilibrium, _ = _simulator(design, None, True, COLLISION_FRACTION)
    x0 = initial_state(design.formation, design.initial, equilibrium)
    try:
        sim.run(x0)
    except SimulationError:
        pass
    return sim.policy_used.stats.to_dict()


def _capture(design, rounds):
    separation = design.formation.separation
    (hi, _), (lo, _) = capture_limits(design, [("dL", separation), ("dL", -0.8 * separation)], rounds=rounds)
    return lo, hi


def mpc_study(design, factors=BOUND_FACTORS, rounds=ROUNDS, progress=None, saturation=None):
    """The `MPCStudy` of a design whose law is the model predictive law and that has a charge bound.

    ``progress`` (a callable taking a label) is called before each capture search. ``saturation``, the
    design's `lincoulomb.tether.saturation.SaturationStudy` when the caller has it, gives the MPC's own
    interval at the design's bound (found there to more rounds) instead of a search of its own.

    Raises
    ------
    ParameterError
        If the law is not the model predictive law or the design has no charge bound.
    """
    law = design.law
    if law.name != "mpc":
        raise ParameterError("law", "the MPC study needs a design with law = \"mpc\"")
    if design.max_abs_charge is None:
        raise ParameterError("max_abs_charge", "the MPC study needs a charge bound")
    laws = {"mpc": law, "lqr_clipped": law.linear_equivalent(), "pd_clipped": PDLaw.from_n_alpha(12.0, 2.28)}
    bounds = tuple(float(f) * design.max_abs_charge for f in factors)
    capture = {}
    for name, one in laws.items():
        pairs = []
        for factor, bound in zip(factors, bounds):
            if name == "mpc" and factor == 1.0 and saturation is not None:
                pairs.append((saturation.smallest_dL_m, saturation.largest_dL_m))
                continue
            if progress is not None:
                progress(f"capture of {name} at {bound * 1e6:.4g} μC")
            pairs.append(_capture(dataclasses.replace(design, law=one, max_abs_charge=bound), rounds))
        capture[name] = tuple(pairs)
    return MPCStudy(control_period_s=float(design.simulation.control_period), max_abs_charge=design.max_abs_charge,
                    solve_stats=solve_statistics(design), bounds_uC=tuple(np.asarray(bounds) * 1e6),
                    capture=capture, rounds=int(rounds))
