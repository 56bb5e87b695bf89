r"""Choice of the null-space parameter gamma: smallest largest charge (L-infinity norm).

Hogan & Schaub (2010), Sec. III.C. Along the solution line
:math:`Q(\gamma) = \hat Q + \gamma N` (Eq. 25) the charges are real where the
cubic :math:`Q_{12}Q_{13}Q_{23}` is positive (Eq. 26): with :math:`N` of Eq. (24)
its leading coefficient :math:`-(1+\chi)^2/\chi^4` is negative, so the admissible
set is :math:`(-\infty, \rho_1) \cup (\rho_2, \rho_3)` with :math:`\rho_k = -\hat Q_k / N_k`
the sorted roots (each root is where one product vanishes). The first root is
always that of Q13: where Q13 = 0 the mu1 row gives :math:`Q_{12} = -\mu_1 M^2 m_1 /
(k_c (m_2 + (1+\chi) m_3)^2) < 0` and the shape row :math:`Q_{23} = -A Q_{12}/C < 0`
(A > 0 > C in Eq. 18); both grow with gamma, so they vanish later. On
:math:`(-\infty, \rho_{13})` craft 2 carries the odd sign (it attracts both others) and
:math:`|q_2| \to \infty` at the right end; on the bounded interval craft 1 or craft 3
does, and the charge of the craft whose products vanish at an end grows without bound there.

Two independent ways to find the gamma minimizing :math:`\max_i |q_i|`:

* `candidate_minimum`: the paper's method. Minima of a maximum of smooth
  functions sit where two of them cross, :math:`|q_i| = |q_j|` (Eq. 28), i.e.
  :math:`Q_a = \pm Q_b` for one pair of products: six values of gamma (Eq. 29),
  kept if admissible, best one chosen.
* `bracketing_minimum`: a search that uses none of that structure. A reference
  value :math:`L` at any admissible point bounds the search window, because
  :math:`\max(|q_i|, |q_j|)^2 \ge |q_i q_j| = |Q_{ij}|`, so a better gamma has
  :math:`|Q_{ij}(\gamma)| \le L^2` for all pairs. Each admissible interval of that
  window is sampled on a grid refined geometrically towards its ends, and every
  local minimum of the samples is refined with bounded Brent
  (`scipy.optimize.minimize_scalar`).

`eq29_gammas` writes the six candidates in the closed forms printed in Eq. (29)
(unshielded null vector only); `equal_magnitude_gammas` solves the same six
linear equations for any null vector (used with Debye shielding factors). All
six closed forms of Eq. (29) check out against the derivation.

Edge case outside the paper: when :math:`\chi = m_1/m_3` craft 2 sits at the centre
of mass, and the line passes through :math:`Q_{12} = Q_{23} = 0` (a double root).
There :math:`q_2 = 0` and any split :math:`q_1 q_3 = Q_{13}` holds the shape; the
best, :math:`|q_1| = |q_3| = \sqrt{|Q_{13}|}`, is excluded by the strict inequality of
Eq. (26) yet is a real solution. Both searches consider it (`degenerate_solution`).
"""

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from .shape import charge_magnitudes, products_on_line

__all__ = [
    "GammaCandidate",
    "GammaChoice",
    "EQUAL_MAGNITUDE_PAIRS",
    "admissible_intervals",
    "max_abs_charge",
    "eq29_gammas",
    "equal_magnitude_gammas",
    "degenerate_solution",
    "candidate_minimum",
    "least_largest_charge",
    "bracketing_minimum",
    "bound_intervals",
    "interval_minima",
    "random_study",
]

#: (craft i, craft j, product a, product b): |q_i| = |q_j| exactly when |Q_a| = |Q_b| (Eq. 28).
EQUAL_MAGNITUDE_PAIRS = ((1, 2, 1, 2), (1, 3, 0, 2), (2, 3, 0, 1))

_DEGENERATE_RTOL = 1e-9
_REFINED_MINIMA = 6


@dataclass(frozen=True)
class GammaCandidate:
    """One candidate gamma of Eq. (29): where ``|q_i| = |q_j|`` with ``Q_a = sign * Q_b``."""

    gamma: float
    craft: tuple
    sign: int
    admissible: bool
    max_abs_charge: float

    @property
    def label(self):
        i, j = self.craft
        return f"|q{i}| = |q{j}|" if self.craft != (2, 2) else "q2 = 0"

    def to_dict(self):
        return {"gamma_C2": self.gamma, "condition": self.label, "sign": self.sign,
                "admissible": self.admissible,
                "max_abs_charge_uC": self.max_abs_charge * 1e6 if self.admissible else None}


@dataclass(frozen=True)
class GammaChoice:
    """Result of a gamma search: the best gamma, its largest charge magnitude, how it was found."""

    gamma: float
    max_abs_charge: float
    method: str
    candidates: tuple = ()
    local_minima: tuple = ()
    degenerate: bool = False


def admissible_intervals(nominal, null):
    r"""Open gamma intervals on which :math:`Q_{12}Q_{13}Q_{23} > 0` (Eq. 26), as (lo, hi) pairs (+-inf allowed)."""
    nominal = np.asarray(nominal, dtype=float)
    null = np.asarray(null, dtype=float)
    roots = np.sort(-nominal / null)
    if np.prod(null) < 0:
        candidates = [(-math.inf, roots[0]), (roots[1], roots[2])]
    else:
        candidates = [(roots[0], roots[1]), (roots[2], math.inf)]
    return [(float(lo), float(hi)) for lo, hi in candidates if hi > lo]


def max_abs_charge(nominal, null, gamma):
    r"""Largest charge magnitude :math:`\max_i |q_i|` [C] at ``gamma`` (Eqs. 25, 27); inf where not admissible."""
    q = products_on_line(nominal, null, gamma)
    mags = charge_magnitudes(q).max(axis=0)
    ok = q[0] * q[1] * q[2] > 0
    return np.where(ok, mags, np.inf) if np.ndim(gamma) else (float(mags) if ok else math.inf)


def eq29_gammas(nominal, chi):
    r"""The six gamma values of Eq. (29), in the printed order (unshielded null vector of Eq. 24).

    .. math::
        \frac{\chi^2(\hat Q_{13}-\hat Q_{23})}{2\chi^2+2\chi+1},\
        \frac{\chi^2(\hat Q_{13}+\hat Q_{23})}{1+2\chi},\
        \frac{\chi^2(\hat Q_{12}-\hat Q_{23})}{\chi^2-1},\
        -\frac{\chi^2(\hat Q_{12}+\hat Q_{23})}{\chi^2+1},\
        \frac{\chi^2(\hat Q_{13}-\hat Q_{12})}{\chi^2+2\chi+2},\
        \frac{\chi(\hat Q_{12}+\hat Q_{13})}{\chi+2}

    The third is undefined (NaN) for chi = 1, where Q12 - Q23 does not depend on gamma.
    """
    q12, q13, q23 = (float(v) for v in nominal)
    c2 = chi * chi
    third = c2 * (q12 - q23) / (c2 - 1.0) if c2 != 1.0 else math.nan
    return np.array([c2 * (q13 - q23) / (2 * c2 + 2 * chi + 1), c2 * (q13 + q23) / (1 + 2 * chi), third,
                     -c2 * (q12 + q23) / (c2 + 1), c2 * (q13 - q12) / (c2 + 2 * chi + 2),
                     chi * (q12 + q13) / (chi + 2)])


def equal_magnitude_gammas(nominal, null):
    r"""The six candidates of Eq. (29) for any null vector, as `GammaCandidate` objects.

    :math:`|q_i| = |q_j|` reduces to :math:`Q_a = s Q_b` (:math:`s = \pm 1`) for one pair of
    products (Eq. 28), linear in gamma: :math:`\gamma = (s\hat Q_b - \hat Q_a)/(N_a - s N_b)`.
    A vanishing denominator (no crossing) drops that candidate.
    """
    nominal = np.asarray(nominal, dtype=float)
    null = np.asarray(null, dtype=float)
    found = []
    for i, j, a, b in EQUAL_MAGNITUDE_PAIRS:
        for s in (1, -1):
            den = null[a] - s * null[b]
            if den == 0.0 or abs(den) <= 1e-14 * (abs(null[a]) + abs(null[b])):
                continue
            found.append(((i, j), s, float((s * nominal[b] - nominal[a]) / den)))
    if not found:
        return []
    values = max_abs_charge(nominal, null, np.array([g for _, _, g in found]))   # all six at once
    return [GammaCandidate(g, craft, s, math.isfinite(value), float(value))
            for (craft, s, g), value in zip(found, values)]


def degenerate_solution(nominal, null):
    r"""The q2 = 0 solution when Q12 and Q23 vanish at the same gamma (chi = m1/m3), else None.

    Returns ``(gamma, q13)``: the charges are :math:`(\sqrt{|Q_{13}|}, 0, -\sqrt{|Q_{13}|})`
    for an attractive :math:`Q_{13} < 0`.
    """
    nominal = np.asarray(nominal, dtype=float)
    null = np.asarray(null, dtype=float)
    r12, r23 = -nominal[0] / null[0], -nominal[2] / null[2]
    scale = max(abs(r12), abs(r23), 1e-300)
    if abs(r12 - r23) > _DEGENERATE_RTOL * scale:
        return None
    gamma = 0.5 * (r12 + r23)
    q13 = float(nominal[1] + gamma * null[1])
    return (gamma, q13) if q13 != 0.0 else None


def _with_degenerate(choice, nominal, null):
    deg = degenerate_solution(nominal, null)
    if deg is None:
        return choice
    gamma, q13 = deg
    value = math.sqrt(abs(q13))
    if value < choice.max_abs_charge:
        return GammaChoice(gamma, value, choice.method, choice.candidates
                           + (GammaCandidate(gamma, (2, 2), 0, True, value),), choice.local_minima, True)
    return choice


def candidate_minimum(nominal, null):
    """Gamma of least largest charge among the admissible candidates of Eq. (29) (the paper's method).

    Returns
    -------
    GammaChoice
        ``method = "eq29"``; ``candidates`` lists all six with their admissibility.
    """
    cands = equal_magnitude_gammas(nominal, null)
    good = [c for c in cands if c.admissible]
    if not good:
        choice = GammaChoice(math.nan, math.inf, "eq29", tuple(cands))
    else:
        best = min(good, key=lambda c: c.max_abs_charge)
        choice = GammaChoice(best.gamma, best.max_abs_charge, "eq29", tuple(cands))
    return _with_degenerate(choice, nominal, null)


def _largest_charge(n, m, gamma):
    """`max_abs_charge` at one gamma in float arithmetic: the same operations in the same order."""
    q12, q13, q23 = n[0] + m[0] * gamma, n[1] + m[1] * gamma, n[2] + m[2] * gamma
    if not q12 * q13 * q23 > 0:
        return math.inf
    mags = (math.sqrt(abs(q12 * q13 / q23)), math.sqrt(abs(q12 * q23 / q13)), math.sqrt(abs(q13 * q23 / q12)))
    return math.nan if any(v != v for v in mags) else max(mags)


def least_largest_charge(nominal, null):
    """``(gamma, max |q|)`` of `candidate_minimum`, bit for bit, without its record of the candidates: the
    allocation's call at every control step. The same six candidates in the same order, the same
    floating-point operations on floats instead of NumPy arrays of three (which cost most of the time)."""
    n = [float(v) for v in nominal]
    m = [float(v) for v in null]
    if m[0] == 0.0 or m[2] == 0.0:                  # no double root to test: the general path says it
        choice = candidate_minimum(nominal, null)
        return choice.gamma, choice.max_abs_charge
    gamma, value = math.nan, math.inf
    for _, _, a, b in EQUAL_MAGNITUDE_PAIRS:
        for s in (1, -1):
            den = m[a] - s * m[b]
            if den == 0.0 or abs(den) <= 1e-14 * (abs(m[a]) + abs(m[b])):
                continue
            g = (s * n[b] - n[a]) / den
            v = _largest_charge(n, m, g)
            if math.isfinite(v) and v < value:      # the first of equal minima, as min() takes it
                gamma, value = g, v
    r12, r23 = -n[0] / m[0], -n[2] / m[2]           # `degenerate_solution`
    if abs(r12 - r23) <= _DEGENERATE_RTOL * max(abs(r12), abs(r23), 1e-300):
        g = 0.5 * (r12 + r23)
        q13 = n[1] + g * m[1]
        if q13 != 0.0 and math.sqrt(abs(q13)) < value:
            gamma, value = g, math.sqrt(abs(q13))
    return gamma, value


def _search_window(nominal, null, level):
    """Gammas where every |Q_ij(gamma)| <= level^2, a necessary condition for max |q| <= level."""
    nominal = np.asarray(nominal, dtype=float)
    null = np.asarray(null, dtype=float)
    lo, hi = -math.inf, math.inf
    for qh, nk in zip(nominal, null):
        ends = sorted(((-qh - level**2) / nk, (-qh + level**2) / nk))
        lo, hi = max(lo, ends[0]), min(hi, ends[1])
    return lo, hi


def _samples(lo, hi, count):
    """Open-interval samples of (lo, hi): uniform, plus geometric clusters towards each end."""
    width = hi - lo
    frac = np.concatenate([np.linspace(0.0, 1.0, count)[1:-1], np.logspace(-16, -0.3, count // 2)])
    return np.unique(np.concatenate([lo + width * frac, hi - width * frac]))


def _reference_level(nominal, null, intervals):
    """Largest charge at one arbitrary admissible point per interval (midpoint, or a root-scale step out)."""
    scale = max(np.max(np.abs(np.asarray(nominal) / np.asarray(null))), 1e-300)
    levels = []
    for lo, hi in intervals:
        if math.isinf(lo) and math.isinf(hi):
            point = 0.0
        elif math.isinf(lo):
            point = hi - scale
        elif math.isinf(hi):
            point = lo + scale
        else:
            point = 0.5 * (lo + hi)
        levels.append(max_abs_charge(nominal, null, point))
    return min(levels)


def _search_pass(nominal, null, intervals, level, samples):
    """Refined local minima (gamma, max |q|) of one grid pass over the window of ``level``."""
    wlo, whi = _search_window(nominal, null, level)
    minima = []
    for lo, hi in intervals:
        lo, hi = max(lo, wlo), min(hi, whi)
        if not hi > lo:
            continue
        g = _samples(lo, hi, samples)
        f = max_abs_charge(nominal, null, g)
        if not np.isfinite(f).any():
            continue
        inner = np.flatnonzero((f[1:-1] <= f[:-2]) & (f[1:-1] <= f[2:])) + 1
        # near-coincident samples make rounding-noise "minima" on slopes: refine the lowest few only
        picks = sorted(set(inner[np.argsort(f[inner])][:_REFINED_MINIMA].tolist()) | {int(np.argmin(f))})
        for k in picks:
            # refine in a coordinate local to the cell, so that Brent's relative tolerance
            # resolves minima lying very close to a root of the cubic
            a, b = g[max(k - 1, 0)], g[min(k + 1, g.size - 1)]
            centre, half = g[k], 0.5 * (b - a)
            res = minimize_scalar(lambda t: max_abs_charge(nominal, null, centre + t * half) / level,
                                  bounds=((a - centre) / half, (b - centre) / half), method="bounded",
                                  options={"xatol": 1e-12})
            gamma = float(centre + res.x * half)
            value = max_abs_charge(nominal, null, gamma)
            if value > f[k]:
                gamma, value = float(g[k]), float(f[k])
            minima.append((gamma, value))
    return sorted(minima, key=lambda p: p[1])


def bracketing_minimum(nominal, null, samples=4001, passes=2):
    """Global minimum of the largest charge over every admissible gamma interval, found by search.

    Independent of Eq. (29): a grid over each admissible interval, cut to the
    window in which a better point can lie (see the module notes), then
    `scipy.optimize.minimize_scalar` (bounded) between the neighbours of the
    lowest local minima of the grid. The first pass starts from an arbitrary
    admissible point; each further pass narrows the window to the best value found.

    Returns
    -------
    GammaChoice
        ``method = "bracketing"``; ``local_minima`` holds (gamma, max |q|) of the
        refined minima of the last pass, best first.
    """
    intervals = admissible_intervals(nominal, null)
    level = _reference_level(nominal, null, intervals)
    minima = []
    for _ in range(passes):
        found = _search_pass(nominal, null, intervals, level, samples)
        if not found:
            break
        minima = found
        level = min(level, minima[0][1])
    if not minima:
        choice = GammaChoice(math.nan, math.inf, "bracketing")
    else:
        choice = GammaChoice(minima[0][0], minima[0][1], "bracketing", (), tuple(minima))
    return _with_degenerate(choice, nominal, null)


def bound_intervals(nominal, null, bound, samples=4001):
    """Gamma intervals on which every charge satisfies ``|q_i| <= bound`` [C] (empty list if none).

    Crossings of ``max |q_i| = bound`` are bracketed on a grid of each admissible
    interval (within the window where ``|Q_ij| <= bound^2``) and located with
    `scipy.optimize.brentq`.
    """
    def excess(gamma):
        return max_abs_charge(nominal, null, gamma) - bound

    out = []
    wlo, whi = _search_window(nominal, null, bound)
    for lo, hi in admissible_intervals(nominal, null):
        lo, hi = max(lo, wlo), min(hi, whi)
        if not hi > lo:
            continue
        g = np.concatenate([[lo], _samples(lo, hi, samples), [hi]])
        f = np.concatenate([[math.inf], max_abs_charge(nominal, null, g[1:-1]), [math.inf]]) - bound
        inside = f <= 0
        k = 1
        while k < g.size - 1:
            if not inside[k]:
                k += 1
                continue
            start = k
            while k < g.size - 1 and inside[k]:
                k += 1
            left = brentq(excess, g[start - 1], g[start], xtol=1e-30, rtol=1e-14) \
                if math.isfinite(f[start - 1]) else g[start - 1]
            right = brentq(excess, g[k - 1], g[k], xtol=1e-30, rtol=1e-14) if math.isfinite(f[k]) else g[k]
            out.append((float(left), float(right)))
    return out


def interval_minima(nominal, null, samples=4001):
    """Minimum of the largest charge on each admissible interval, and whether it is a crossing.

    Returns a list of ``(gamma, max |q|, kind)``, ``kind`` being ``"crossing"``
    when the two largest magnitudes are equal there (an Eq. 29 point) and
    ``"smooth"`` when a single charge has an interior minimum while largest,
    which no candidate of Eq. (29) can find.
    """
    out = []
    for interval in admissible_intervals(nominal, null):
        level = _reference_level(nominal, null, [interval])
        found = []
        for _ in range(2):
            found = _search_pass(nominal, null, [interval], level, samples) or found
            if found:
                level = min(level, found[0][1])
        if not found:
            continue
        gamma, value = found[0]
        mags = np.sort(charge_magnitudes(products_on_line(nominal, null, gamma)))
        kind = "crossing" if mags[2] - mags[1] <= 1e-6 * mags[2] else "smooth"
        out.append((gamma, value, kind))
    return out


def random_study(count=1000, seed=0, mass_decades=3.0, chi_decades=1.5):
    """Compare the Eq. (29) choice with the bracketing search on random masses and shapes.

    Masses are log-uniform over ``mass_decades`` decades, chi over
    ``[-chi_decades, chi_decades]`` decades. Only mass ratios and chi matter: the
    products scale with mu1 = n^2 a1^3 and 1/k_c, which leaves the choice of gamma unchanged.

    Returns
    -------
    dict
        ``cases``; ``misses`` (cases where the search beats every admissible
        candidate by more than 1e-6, with their parameters); ``max_excess`` (largest
        (eq29 - search) / search); ``max_shortfall`` (largest (search - eq29) /
        eq29, the search's own error); ``smooth_interval_minima`` (cases in which
        one admissible interval has its minimum off every crossing) and
        ``smooth_global`` (cases in which that minimum is the global one).
    """
    from .shape import null_vector, nominal_products, system_matrix

    rng = np.random.default_rng(seed)
    misses, smooth, smooth_global = [], 0, 0
    max_excess, max_shortfall = -math.inf, -math.inf
    for _ in range(count):
        masses = tuple(10.0 ** rng.uniform(0.0, mass_decades, 3))
        chi = float(10.0 ** rng.uniform(-chi_decades, chi_decades))
        nominal = nominal_products(system_matrix(masses, chi), 1.0)
        null = null_vector(chi)
        a = candidate_minimum(nominal, null)
        b = bracketing_minimum(nominal, null)
        excess = (a.max_abs_charge - b.max_abs_charge) / b.max_abs_charge
        max_excess = max(max_excess, excess)
        max_shortfall = max(max_shortfall, -excess * b.max_abs_charge / a.max_abs_charge)
        if excess > 1e-6:
            misses.append({"masses": masses, "chi": chi, "eq29_gamma": a.gamma, "eq29": a.max_abs_charge,
                           "search_gamma": b.gamma, "search": b.max_abs_charge})
        minima = interval_minima(nominal, null)
        if any(kind == "smooth" for _, _, kind in minima):
            smooth += 1
            if min(minima, key=lambda m: m[1])[2] == "smooth":
                smooth_global += 1
    return {"cases": count, "seed": seed, "misses": misses, "max_excess": max_excess,
            "max_shortfall": max_shortfall, "smooth_interval_minima": smooth, "smooth_global": smooth_global}
