r"""The separation a fixed-charge law holds in a plasma it was not designed for.

A design's law commands Q = Q_eq + dQ with Q_eq its reference equilibrium: the vacuum Q_ref of
Natarajan & Schaub's Eq. (7) (``q0 = Q_eq/|Q_ref| = -1``) or Q_ref/f for the design's own Debye
length. Flown in a plasma of Debye length lambda (r = L_ref/lambda), a static nadir state
(psi = 0, all rates 0, l = L/L_ref = 1 + x) must satisfy the radial balance of the polar model
(Eq. P2 of `lincoulomb.robust.parametric`), :math:`3\Omega^2 L + k_c Q f(L)/(\mu_r L^2) = 0`; with
:math:`|Q_{ref}| = 3\Omega^2 L_{ref}^3 \mu_r / k_c` and the law's Q/|Q_ref| = k (q0 - K_x x) + b,

.. math::  (1 + x)^3 + \big(k\,(q_0 - K_x x) + b\big)\, f\big(r (1 + x)\big) = 0                 (O1)

(K_x = C~1/3 for the PD law). It depends on r, q0, k K_x and b only, not on C~2, Omega or the
masses. In vacuum with q0 = -1, k = 1, b = 0, x = 0 is a root. In a plasma the root moves to x > 0:
the shielded attraction is weaker and the gravity gradient stretches the pair until the law's
extra |Q| balances it. To first order, from Eq. (P6) about the shielded equilibrium,

.. math::  x_1 = \frac{3\,(1 + f(r)\,q_0)}{3 f(r) K_x - s(r)}
           \;\approx\; \frac{3 r^2}{2(C_1 - 9)} \quad(\text{vacuum law, PD})                     (O2)

An actuator gain error on the whole command (the craft realise k Q, as in the Monte Carlo) moves the
equilibrium too, unlike one on the feedback part alone (k dQ, whose gain interval is Eq. P10 of
`lincoulomb.robust.parametric`). In vacuum (O1) is :math:`(1 + x)^3 = k (K_x x - q_0)`: a root near
nadir exists while k is at least the minimum of :math:`(1 + x)^3/(K_x x - q_0)`, reached at

.. math::  x^* = \frac{K_x + 3 q_0}{2 K_x}, \qquad k^* = \frac{(1 + x^*)^3}{K_x x^* - q_0}          (O3)

(a fold: the stable branch through x = 0 at k = 1 meets an unstable one). For Table 1 (K_x = 4,
q0 = -1) x* = 1/8 and k* = 729/768 = 0.9492: the whole-command gain must stay above 0.949, not the
0.75 of a feedback-only error. `command_gain_fold` is (O3), `min_command_gain` follows the branch
numerically (any plasma).

Following the branch through x = 0 as lambda falls, its equilibrium stays stable until a real
pole of the linearization about it reaches 0: a fold (saddle-node) of (O1), below whose Debye
length the law holds no formation at all and the craft drift apart. `holding_limit` finds it by
continuation and bisection; `offset_study` tabulates (O1) and checks it against nonlinear
simulations (`lincoulomb.robust.montecarlo`, the design's law in the sampled plasma).
"""

import dataclasses
import math
from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from ..core.integrate import quiet
from ..tether.nonlinear.equilibrium import reference_equilibrium
from ..core.coulomb import DEFAULT_DEBYE_MODEL
from ..core.fmt import brief, num
from .parametric import shielding, stiffness
from .params import Uncertainty

__all__ = ["law_charge", "equilibrium_residual", "first_order_offset", "equilibrium_offset", "offset_poles",
           "holding_limit", "command_gain_fold", "min_command_gain", "OffsetResult", "offset_study"]


def law_charge(design):
    """(q0, K_x) of a design: its equilibrium charge product over |Q_ref| and the law's gain on x."""
    f = design.formation
    q0 = reference_equilibrium(f, design.simulation.reference_charge).charge_product / abs(f.reference_charge_product)
    return float(q0), float(design.law.gain_nd[2])


def equilibrium_residual(x, r, q0, kx, k=1.0, b=0.0, model=DEFAULT_DEBYE_MODEL):
    """Left side of Eq. (O1) (floats, arrays or CasADi expressions); ``model`` the shielding f."""
    return (1 + x) ** 3 + (k * (q0 - kx * x) + b) * shielding(r * (1 + x), model)


def first_order_offset(r, q0, kx, k=1.0, model=DEFAULT_DEBYE_MODEL):
    """x_1 of Eq. (O2), the linear-model offset (x = dL/L_ref)."""
    f = shielding(r, model)
    return 3.0 * (1.0 + f * q0) / (3.0 * k * f * kx - stiffness(r, model))


@lru_cache(maxsize=2)
def _offset_solver(model=DEFAULT_DEBYE_MODEL):
    x, par = ca.SX.sym("x"), ca.SX.sym("par", 5)      # r, q0, K_x, k, b
    residual = equilibrium_residual(x, par[0], par[1], par[2], par[3], par[4], model)
    fun = ca.Function("o1", [x, par], [residual])
    solver = ca.rootfinder("offset", "newton", fun, {"abstol": 1e-14, "abstolStep": 1e-16, "max_iter": 60,
                                                     "error_on_fail": True, "show_eval_warnings": False})
    return fun, solver


def equilibrium_offset(r, q0, kx, k=1.0, b=0.0, guess=None, model=DEFAULT_DEBYE_MODEL):
    """Root x of Eq. (O1) near ``guess`` (default the first-order offset), CasADi Newton; None if none.

    >>> round(equilibrium_offset(25 / 100, -1.0, 4.0) * 25, 6)      # Table 1, vacuum law, lambda = 100 m
    0.91155
    """
    fun, solver = _offset_solver(model)
    par = [r, q0, kx, k, b]
    if guess is None:
        guess = first_order_offset(r, q0, kx, k, model)
        guess = guess if math.isfinite(guess) and abs(guess) < 1.0 else 0.0
    try:
        with quiet():
            root = float(solver(guess, par))
    except RuntimeError:
        return None
    return root if abs(float(fun(root, par))) < 1e-12 and root > -1.0 else None


@lru_cache(maxsize=2)
def _pole_jacobian(model=DEFAULT_DEBYE_MODEL):
    s, par, gain = ca.SX.sym("s", 4), ca.SX.sym("par", 4), ca.SX.sym("K", 4)    # par: x_eq, r, q0, k; then b
    b = ca.SX.sym("b")
    psi, dpsi, ell, dell = s[0], s[1], s[2], s[3]
    r, q0, k = par[1], par[2], par[3]
    q = k * (q0 - ca.dot(gain, ca.vertcat(psi, dpsi, ell - 1, dell))) + b
    acc_l = ell * dpsi**2 + 2 * ell * dpsi + 3 * ell * ca.cos(psi) ** 2 + 3 * q * shielding(r * ell, model) / ell**2
    acc_psi = -3 * ca.sin(psi) * ca.cos(psi) - 2 * dell * (dpsi + 1) / ell
    rhs = ca.vertcat(dpsi, acc_psi, dell, acc_l)
    jac = ca.substitute(ca.jacobian(rhs, s), s, ca.vertcat(0, 0, 1 + par[0], 0))
    return ca.Function("offset_jacobian", [par, gain, b], [jac])


def offset_poles(x_eq, r, q0, gain, k=1.0, b=0.0, model=DEFAULT_DEBYE_MODEL):
    """Closed-loop in-plane poles (tau units) about an equilibrium of Eq. (O1).

    CasADi jacobian of the polar model of Eqs. (P2)-(P3) in canonical units,
    l'' = l psi'^2 + 2 l psi' + 3 l cos^2 psi + 3 q f(r l)/l^2,
    psi'' = -3 sin psi cos psi - 2 l'(psi' + 1)/l, with q = k (q0 - K z) + b, z = (psi, psi', l - 1, l').
    """
    return np.linalg.eigvals(np.array(_pole_jacobian(model)([x_eq, r, q0, k], list(gain), b)))


def _holds(r, q0, gain, guess, model=DEFAULT_DEBYE_MODEL):
    x = equilibrium_offset(r, q0, float(gain[2]), guess=guess, model=model)
    if x is None or np.max(offset_poles(x, r, q0, gain, model=model).real) >= 0:
        return None
    return x


def holding_limit(r0, q0, gain, r_max=50.0, steps=400, model=DEFAULT_DEBYE_MODEL):
    """Largest Debye ratio r the law holds a stable equilibrium at, following the branch from r0.

    Continuation in r on a logarithmic grid from ``r0`` (the design's nominal plasma), Newton from
    the previous root, then bisection (50 halvings) between the last holding and the first failing r.

    Returns
    -------
    (r_limit, x_limit) : float, float
        r_limit is inf (and x_limit None) if the branch holds up to ``r_max``; 0.0 if it does not
        hold even at r0.
    """
    x = _holds(r0, q0, gain, 0.0, model)
    if x is None:
        return 0.0, None
    start = max(r0, 1e-4)
    previous = r0
    for r in np.geomspace(start, r_max, steps)[1:]:
        found = _holds(r, q0, gain, x, model)
        if found is None:
            good, bad = previous, r
            for _ in range(50):
                mid = 0.5 * (good + bad)
                trial = _holds(mid, q0, gain, x, model)
                if trial is None:
                    bad = mid
                else:
                    good, x = mid, trial
            return good, x
        previous, x = r, found
    return math.inf, None


def command_gain_fold(kx, q0=-1.0):
    """(k*, x*) of Eq. (O3): the smallest gain on the whole command at which the vacuum law still holds a
    nadir equilibrium, and that equilibrium's x = dL/L_ref; None when the law has no fold (K_x x* - q0 <= 0).

    >>> command_gain_fold(4.0)                 # Table 1, C~1 = 12: K_x = C~1/3
    (0.94921875, 0.125)
    """
    x = (kx + 3.0 * q0) / (2.0 * kx)
    lever = kx * x - q0
    if lever <= 0.0:
        return None
    return (1.0 + x) ** 3 / lever, x


def _holds_at_gain(k, r, q0, gain, guess, model=DEFAULT_DEBYE_MODEL):
    x = equilibrium_offset(r, q0, float(gain[2]), k=k, guess=guess, model=model)
    if x is None or np.max(offset_poles(x, r, q0, gain, k=k, model=model).real) >= 0:
        return None
    return x


def min_command_gain(r, q0, gain, steps=200, model=DEFAULT_DEBYE_MODEL):
    """(k_min, x at k_min): the smallest gain on the whole command (the craft realise k Q) at which the law
    holds a stable equilibrium, following the branch of Eq. (O1) from k = 1 down (Newton from the previous
    root, poles by `offset_poles`) and bisecting (50 halvings) between the last holding and the first failing
    k. (0.0, None) if it holds down to k = 1e-3; (1.0, None) if it does not hold at k = 1.

    It agrees with the closed form `command_gain_fold` in vacuum (a test).
    """
    x = _holds_at_gain(1.0, r, q0, gain, 0.0, model)
    if x is None:
        return 1.0, None
    previous = 1.0
    for k in np.geomspace(1.0, 1e-3, steps)[1:]:
        found = _holds_at_gain(k, r, q0, gain, x, model)
        if found is None:
            good, bad = previous, k
            for _ in range(50):
                mid = 0.5 * (good + bad)
                trial = _holds_at_gain(mid, r, q0, gain, x, model)
                if trial is None:
                    bad = mid
                else:
                    good, x = mid, trial
            return float(good), float(x)
        previous, x = float(k), found
    return 0.0, None


@dataclass(frozen=True)
class OffsetResult:
    """The separation the design's law holds in plasmas it was not designed for (`offset_study`).

    Attributes
    ----------
    law_debye_length : float or None
        The Debye length the law's equilibrium charge assumes [m] (None: vacuum).
    rows : tuple of dict
        Per Debye length: ``debye_length_m``, ``offset_m`` (Eq. O1; None where nothing holds),
        ``first_order_m`` (Eq. O2), ``charge_product_ratio`` (Q/Q_ref held), ``slowest_decay_nd``.
    holding_debye_length : float
        Smallest Debye length at which the law holds a stable equilibrium [m] (0 if every one).
    command_gain, command_gain_offset : float, float or None
        Smallest gain on the whole command (the craft realise k Q) at which the law still holds a stable
        equilibrium in the design's nominal plasma (`min_command_gain`), and that equilibrium's dL [m].
    checks : tuple of dict
        Nonlinear simulations (5 orbits from the nadir, theta = 0) against Eq. (O1).
    curve : dict
        ``debye_length_m``, ``offset_m`` (Eq. O1, NaN where nothing holds), ``first_order_m`` on a dense
        logarithmic grid, for the figure.
    """

    law_debye_length: float | None
    rows: tuple
    holding_debye_length: float
    holding_offset: float | None
    checks: tuple
    curve: dict
    command_gain: float = 0.0
    command_gain_offset: float | None = None
    debye_model: str = DEFAULT_DEBYE_MODEL

    def __repr__(self) -> str:
        law = "vacuum" if self.law_debye_length is None else f"λ = {self.law_debye_length:g} m"
        offsets = ", ".join(f"{r['debye_length_m']:.4g} m -> {num(r['offset_m'], '.3g', ' m', none='none')}"
                            for r in self.rows[:3])
        return brief(self, f"law for {law}, {self.debye_model} shielding",
                     f"no stable formation below λ = {self.holding_debye_length:.5g} m",
                     f"whole-command gain k > {self.command_gain:.4g}", f"offsets {offsets}, ...")

    def to_dict(self):
        return {"debye_model": self.debye_model, "law_debye_length_m": self.law_debye_length, "equation": "(1 + x)^3 + k*(q0 - K_x*x)*f(r*(1 + x)) = 0",
                "offsets": list(self.rows), "min_holding_debye_length_m": self.holding_debye_length,
                "offset_at_min_holding_m": self.holding_offset, "min_command_gain": self.command_gain,
                "offset_at_min_command_gain_m": self.command_gain_offset, "nonlinear_checks": list(self.checks)}


def _lengths(design):
    u = design.uncertainty
    if u is not None and u.debye_length is not None and u.debye_length[0] < u.debye_length[1]:
        return tuple(float(v) for v in np.geomspace(u.debye_length[0], u.debye_length[1], 5))
    return tuple(design.formation.separation * m for m in (4.0, 8.0, 20.0, 40.0, 56.0))


def _simulated_offset(design, debye_length, orbits=5.0):
    """Final dL [m] of the design's law from the nadir state in a plasma of ``debye_length``."""
    from ..tether.params import InitialState
    from .montecarlo import sample_run, study

    trial = dataclasses.replace(design, initial=InitialState(),
                                simulation=dataclasses.replace(design.simulation, orbits=orbits),
                                uncertainty=Uncertainty(samples=1, debye_length=(debye_length, debye_length)))
    run = sample_run(study(trial), 0)
    return float(run.history.dL[-1])


@lru_cache(maxsize=8)
def offset_study(design):
    """The `OffsetResult` of a design: Eq. (O1) over a range of Debye lengths, its holding limit, and
    nonlinear checks at the shortest and longest Debye lengths it holds (computed once per design)."""
    f = design.formation
    q0, kx = law_charge(design)
    gain = tuple(float(v) for v in design.law.gain_nd)
    r0 = 0.0 if f.debye_length is None else f.separation / f.debye_length
    model = f.debye_model
    r_limit, x_limit = holding_limit(r0, q0, gain, model=model)
    k_min, x_k = min_command_gain(r0, q0, gain, model=model)
    holding = 0.0 if r_limit == math.inf else (math.inf if r_limit == 0.0 else f.separation / r_limit)
    rows = []
    for lam in _lengths(design):
        r = f.separation / lam
        x = equilibrium_offset(r, q0, kx, model=model) if r <= r_limit else None
        poles = None if x is None else offset_poles(x, r, q0, gain, model=model)
        rows.append({"debye_length_m": lam, "offset_m": None if x is None else x * f.separation,
                     "first_order_m": float(first_order_offset(r, q0, kx, model=model)) * f.separation,
                     "charge_product_ratio": None if x is None else abs(q0 - kx * x),
                     "slowest_decay_nd": None if poles is None else float(-np.max(poles.real))})
    held = [row for row in rows if row["offset_m"] is not None]
    checks = []
    for row in ([held[0], held[-1]] if len(held) > 1 else held):
        simulated = _simulated_offset(design, row["debye_length_m"])
        checks.append({"debye_length_m": row["debye_length_m"], "predicted_m": row["offset_m"],
                       "simulated_m": simulated, "difference_m": simulated - row["offset_m"]})
    lengths = _lengths(design)
    grid = np.geomspace(max(lengths[0] / 2.0, 1.001 * holding if math.isfinite(holding) else lengths[0]),
                        lengths[-1], 60)
    branch, x = [], 0.0
    for lam in grid[::-1]:        # follow the branch from the long Debye lengths inwards
        r = f.separation / lam
        x = equilibrium_offset(r, q0, kx, guess=x, model=model) if r <= r_limit and x is not None else None
        branch.append(np.nan if x is None else x * f.separation)
    curve = {"debye_length_m": grid, "offset_m": np.array(branch[::-1]),
             "first_order_m": np.array([first_order_offset(f.separation / lam, q0, kx, model=model) * f.separation
                                        for lam in grid])}
    return OffsetResult(law_debye_length=f.debye_length, rows=tuple(rows), holding_debye_length=holding,
                        holding_offset=None if x_limit is None else x_limit * f.separation, checks=tuple(checks),
                        curve=curve, command_gain=k_min, command_gain_offset=None if x_k is None else x_k * f.separation,
                        debye_model=model)
