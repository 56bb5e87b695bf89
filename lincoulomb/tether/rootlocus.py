r"""Root-locus study of the PD gains (Natarajan & Schaub 2006, Sec. IV and Fig. 4).

The gains enter the characteristic polynomial (Eq. 44) through C~1 = n and
C~2 = alpha sqrt(n - 9) (Eqs. 46-47), nonlinearly in n, so the loci over n are
swept directly; at fixed n the polynomial is

.. math:: D_n(s) + k\,N(s) = 0,\quad D_n = s^4 + (n-2)s^2 + 3(n-9),\ N = s^3 + 3s,\ k = \alpha\sqrt{n-9}

a classical root locus in k, computed with python-control's `root_locus_map`.

The gains that maximize the slowest decay rate come from a CasADi NLP (IPOPT):
maximize sigma over (C~1, C~2) with the polynomial written as the product of
two quadratics, each of whose roots must lie left of -sigma (for a quadratic
s^2 + b s + g that is b - 2 sigma >= 0 and sigma^2 - b sigma + g >= 0). The
optimum is C~1 = 12, C~2 = 4 (n = 12, alpha = 4/sqrt(3) = 2.3094): the
polynomial becomes (s^2 + 2s + 3)^2, a double pair at -1 +- j sqrt(2), decay
rate 1 Omega. It is forced: the mean real part of the four poles is -C~2/4, so
the slowest decay cannot exceed C~2/4, and equality requires all four poles to
share one real part; matching (s^2 + 2 sigma s + sigma^2 + w^2)^2 to Eq. (44)
gives sigma^2 + w^2 = 3 and C~1 = 12, then sigma = 1. The paper's (12, 2.28)
sits next to it (decay 0.878).

The (n, alpha) grid of slowest decay rates is vectorized with the closed-form
roots of the quartic (`max_real_part_quartic`), checked against python-control
pole computations in the tests and the benchmark.
"""

import itertools
from dataclasses import dataclass
from functools import cached_property, lru_cache

import casadi as ca
import control as ct
import numpy as np

from ..core.errors import SimulationError
from ..core.fmt import brief, num
from .laws.pd import PDLaw
from .stability import coupled_poles, modes
from .polynomial import pd_characteristic_polynomial, pd_gain_symbols

__all__ = [
    "GainPoint", "gain_point", "pd_coefficients", "max_real_part_quartic", "decay_rate", "decay_rate_grid",
    "pd_poles", "loci_over_n", "loci_over_alpha", "mode_decay_rates", "optimal_pd_gains",
    "continuous_branches", "zoom_box", "DecayMap", "RootLocusStudy", "root_locus_study",
]


@lru_cache(maxsize=1)
def _affine_coefficients():
    """Eq. (44) coefficients as base + C1 * d1 + C2 * d2, read off the CasADi derivation."""
    s1, s2 = pd_gain_symbols()
    f = ca.Function("eq44", [s1, s2], [ca.vertcat(*pd_characteristic_polynomial())])
    base = np.asarray(f(0, 0)).ravel()
    d1 = np.asarray(f(1, 0)).ravel() - base
    d2 = np.asarray(f(0, 1)).ravel() - base
    if not np.allclose(np.asarray(f(2.5, -1.5)).ravel(), base + 2.5 * d1 - 1.5 * d2, rtol=0, atol=1e-12):
        raise AssertionError("Eq. (44) is not affine in the gains")
    return base, d1, d2


def pd_coefficients(c1, c2):
    """Characteristic polynomial coefficients (5, ...) of the PD closed loop, vectorized."""
    base, d1, d2 = _affine_coefficients()
    c1, c2 = np.broadcast_arrays(np.asarray(c1, dtype=float), np.asarray(c2, dtype=float))
    return base.reshape((5,) + (1,) * c1.ndim) + np.multiply.outer(d1, c1) + np.multiply.outer(d2, c2)


def _max_re_quadratic(beta, gamma):
    disc = beta**2 - 4 * gamma
    root = np.sqrt(np.maximum(disc, 0.0))
    return np.where(disc >= 0, (-beta + root) / 2, -beta / 2)


def max_real_part_quartic(a, b, c, d):
    r"""Largest real part of the roots of s^4 + a s^3 + b s^2 + c s + d, for arrays of coefficients.

    Descartes' factorization into two real quadratics: with s = y - a/4 the
    quartic is y^4 + p y^2 + q y + r = (y^2 + u^{1/2} y + t)(y^2 - u^{1/2} y + v),
    where u >= 0 is the largest root of the resolvent cubic
    u^3 + 2p u^2 + (p^2 - 4r) u - q^2 (Cardano, polished by two Newton steps).
    All in real arithmetic, so a million quartics take about a second. Where the
    factorization is ill-conditioned (two pole pairs with nearly equal real parts,
    s = u^{1/2} small) those few points come from NumPy eigenvalues instead; q = 0
    is the biquadratic, solved directly. The tests check it against
    python-control's poles on random, structured and degenerate cases.
    """
    a, b, c, d = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (a, b, c, d)))
    shape = a.shape
    a, b, c, d = (np.ravel(v) for v in (a, b, c, d))
    p = b - 3 * a**2 / 8
    q = c - a * b / 2 + a**3 / 8
    r = d - a * c / 4 + a**2 * b / 16 - 3 * a**4 / 256
    big_a, big_b, big_c = 2 * p, p**2 - 4 * r, -q**2
    big_p = big_b - big_a**2 / 3
    big_q = 2 * big_a**3 / 27 - big_a * big_b / 3 + big_c
    disc = big_q**2 / 4 + big_p**3 / 27
    with np.errstate(all="ignore"):
        root = np.sqrt(np.maximum(disc, 0))
        one_real = np.cbrt(-big_q / 2 + root) + np.cbrt(-big_q / 2 - root)
        m = np.sqrt(np.maximum(-big_p / 3, 0))
        arg = np.clip(np.where(m > 0, -big_q / (2 * m**3), 0.0), -1, 1)
        three_real = 2 * m * np.cos(np.arccos(arg) / 3)
    u = np.where(disc > 0, one_real, three_real) - big_a / 3
    for _ in range(2):
        f = ((u + big_a) * u + big_b) * u + big_c
        df = (3 * u + 2 * big_a) * u + big_b
        with np.errstate(all="ignore"):
            u = u - np.where(df != 0, f / df, 0.0)
    u = np.maximum(u, 0)
    s = np.sqrt(u)
    with np.errstate(all="ignore"):
        qs = np.where(s > 0, q / s, 0.0)
    y = np.maximum(_max_re_quadratic(s, (p + u - qs) / 2), _max_re_quadratic(-s, (p + u + qs) / 2))
    scale = np.abs(p) ** 0.5 + np.abs(q) ** (1 / 3) + np.abs(r) ** 0.25 + 1e-300
    exact_biquadratic = np.abs(q) <= 1e-14 * scale**3                  # y^4 + p y^2 + r, solved directly
    if np.any(exact_biquadratic):
        idx = np.nonzero(exact_biquadratic)
        z = np.sqrt((p[idx]**2 - 4 * r[idx]).astype(complex))
        y2 = np.stack([np.sqrt(-(p[idx] + z) / 2 + 0j), np.sqrt(-(p[idx] - z) / 2 + 0j)])
        y[idx] = np.abs(y2.real).max(axis=0)
    # two pairs with nearly equal real parts make q / s ill-conditioned: take those few from eigenvalues
    # (a near-multiple root of the resolvent cubic, i.e. a tiny discriminant, signals the same)
    near_multiple = np.abs(disc) < 1e-6 * (big_q**2 / 4 + np.abs(big_p) ** 3 / 27 + 1e-300)
    ill = ((s <= 1e-3 * scale) | near_multiple) & ~exact_biquadratic
    if np.any(ill):
        idx = np.flatnonzero(ill)
        companion = np.zeros((idx.size, 4, 4))
        companion[:, 0, :] = -np.stack([a[idx], b[idx], c[idx], d[idx]], axis=1)
        companion[:, 1, 0] = companion[:, 2, 1] = companion[:, 3, 2] = 1.0
        y[idx] = np.linalg.eigvals(companion).real.max(axis=1) + a[idx] / 4
    return (y - a / 4).reshape(shape)


def decay_rate(c1, c2):
    """Slowest decay rate -max Re(pole) [Omega] of the PD closed loop for arrays of gains C~1, C~2.

    Vectorized through `max_real_part_quartic`; negative where the loop is unstable.

    >>> round(float(decay_rate(12.0, 4.0)), 6), round(float(decay_rate(8.0, 4.0)), 4) < 0
    (1.0, True)
    """
    co = pd_coefficients(c1, c2)
    return -max_real_part_quartic(co[1] / co[0], co[2] / co[0], co[3] / co[0], co[4] / co[0])


def decay_rate_grid(n_values, alpha_values):
    """Slowest decay rate -max Re(pole) [Omega] on the (alpha, n) grid, shape (len(alpha), len(n))."""
    n, alpha = np.meshgrid(np.asarray(n_values, dtype=float), np.asarray(alpha_values, dtype=float))
    return decay_rate(n, alpha * np.sqrt(n - 9.0))


def pd_poles(c1, c2):
    """Closed-loop poles (N, 4) for 1-D arrays of gains, sorted by real part (NumPy eigenvalues)."""
    co = pd_coefficients(np.atleast_1d(c1), np.atleast_1d(c2))
    n = co.shape[1]
    companion = np.zeros((n, 4, 4))
    companion[:, 0, :] = -(co[1:] / co[0]).T
    companion[:, 1, 0] = companion[:, 2, 1] = companion[:, 3, 2] = 1.0
    poles = np.linalg.eigvals(companion)
    order = np.lexsort((poles.imag, poles.real), axis=-1)
    return np.take_along_axis(poles, order, axis=-1)


def loci_over_n(alpha, n_values):
    """Poles (len(n), 4) as n sweeps at fixed alpha (Fig. 4)."""
    n_values = np.asarray(n_values, dtype=float)
    return pd_poles(n_values, alpha * np.sqrt(n_values - 9.0))


def loci_over_alpha(n, alpha_values):
    """Poles (len(alpha), 4) as alpha sweeps at fixed n: python-control's root locus in k = alpha sqrt(n - 9)."""
    base, d1, d2 = _affine_coefficients()
    den = base + n * d1               # D_n(s)
    num = d2                          # N(s) multiplies C~2
    loop = ct.tf(num[np.flatnonzero(num)[0]:], den)
    gains = np.asarray(alpha_values, dtype=float) * np.sqrt(n - 9.0)
    loci = np.asarray(ct.root_locus_map(loop, gains).loci)
    order = np.lexsort((loci.imag, loci.real), axis=-1)
    return np.take_along_axis(loci, order, axis=-1)


def mode_decay_rates(alpha, n_values):
    """Decay rates (len(n), 2) of the slow and the fast mode pair as n sweeps (the paper's reasoning)."""
    poles = loci_over_n(alpha, n_values)
    rates = -poles.real
    return np.stack([rates.min(axis=1), rates.max(axis=1)], axis=1)


@dataclass(frozen=True)
class GainPoint:
    """A PD design point and its closed-loop poles (nondimensional)."""

    n: float | None
    alpha: float | None
    c1: float | None
    c2: float | None
    min_decay_rate_nd: float
    poles_nd: tuple
    damping: tuple

    def label(self):
        """The gains as text: n and alpha where they exist, and C~1, C~2."""
        gains = f"C̃1 = {num(self.c1, '.5g')}, C̃2 = {num(self.c2, '.5g')}"
        return gains if self.n is None else f"n = {self.n:.5g}, α = {num(self.alpha, '.5g')} ({gains})"

    def __repr__(self) -> str:
        return brief(self, self.label(), f"slowest decay {self.min_decay_rate_nd:.4f} Ω")

    def to_dict(self):
        return {"n": self.n, "alpha": self.alpha, "c1": self.c1, "c2": self.c2,
                "min_decay_rate_nd": self.min_decay_rate_nd,
                "poles_nd": [[p.real, p.imag] for p in self.poles_nd], "damping": list(self.damping)}


def gain_point(law):
    """The `GainPoint` of any state-feedback law (n, alpha only where the law is PD with C~1 > 9)."""
    poles = coupled_poles(law)
    n = alpha = c1 = c2 = None
    if isinstance(law, PDLaw):
        c1, c2 = law.c1, law.c2
        if c1 > 9:
            n, alpha = c1, c2 / np.sqrt(c1 - 9.0)
    return GainPoint(n=n, alpha=None if alpha is None else float(alpha), c1=c1, c2=c2,
                     min_decay_rate_nd=float(-poles.real.max()),
                     poles_nd=tuple(complex(p) for p in poles),
                     damping=tuple(m.damping for m in modes(poles)))


def optimal_pd_gains():
    """PD gains maximizing the slowest decay rate (CasADi NLP, IPOPT); see the module docstring.

    Returns
    -------
    PDLaw
        With ``n`` and ``alpha`` set.
    """
    x = ca.SX.sym("x", 7)              # C1, C2, b1, g1, b2, g2, sigma
    c1, c2, b1, g1, b2, g2, sigma = (x[i] for i in range(7))
    coeffs = pd_characteristic_polynomial(c1, c2)
    product = [1, b1 + b2, g1 + g2 + b1 * b2, b1 * g2 + b2 * g1, g1 * g2]
    equal = ca.vertcat(*[coeffs[k] - product[k] for k in range(1, 5)])
    left_of = ca.vertcat(b1 - 2 * sigma, sigma**2 - b1 * sigma + g1, b2 - 2 * sigma, sigma**2 - b2 * sigma + g2)
    solver = ca.nlpsol("max_decay", "ipopt", {"x": x, "f": -sigma, "g": ca.vertcat(equal, left_of)},
                       {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes", "ipopt.tol": 1e-12})
    best = None
    for n0, alpha0 in ((12.0, 2.28), (15.0, 2.0), (10.0, 1.5), (19.0, 3.0)):
        c20 = alpha0 * np.sqrt(n0 - 9.0)
        roots = pd_poles(n0, c20)[0]
        roots = roots[np.argsort(roots.imag)]
        q1 = np.real(np.poly(roots[[0, 3]]))
        q2 = np.real(np.poly(roots[[1, 2]]))
        x0 = [n0, c20, q1[1], q1[2], q2[1], q2[2], float(-roots.real.max())]
        sol = solver(x0=x0, lbg=[0] * 8, ubg=[0] * 4 + [np.inf] * 4, lbx=[9, 0] + [-np.inf] * 5,
                     ubx=[np.inf] * 7)
        if solver.stats()["success"]:
            v = np.asarray(sol["x"]).ravel()
            if best is None or v[6] > best[6]:
                best = v
    if best is None:
        raise SimulationError("IPOPT found no optimum of the slowest decay rate")
    c1, c2 = float(best[0]), float(best[1])
    return PDLaw(c1, c2, c1, c2 / float(np.sqrt(c1 - 9.0)))


def continuous_branches(poles):
    """Reorder each row of ``poles`` (steps, k) so that every column is one continuous branch.

    Each step takes the permutation nearest to the previous step's poles, so the loci
    can be drawn as lines (sorting by real part would swap branches where they cross).
    """
    poles = np.asarray(poles)
    k = poles.shape[1]
    perms = np.array(list(itertools.permutations(range(k))))
    out = np.empty_like(poles)
    out[0] = poles[0]
    for i in range(1, poles.shape[0]):
        candidates = poles[i][perms]
        out[i] = candidates[np.argmin(np.abs(candidates - out[i - 1]).sum(axis=1))]
    return out


def zoom_box(points, xlim, ylim, fraction=0.06, factor_cap=40.0):
    """A box (x0, x1, y0, y1) around the ``points`` that lie closer than ``fraction`` of the view
    ``xlim`` x ``ylim`` to one another (their markers would overlap), or None when none do.

    The zoom makes the closest pair a quarter of the view apart, at most ``factor_cap`` times;
    None entries of ``points`` are skipped.
    """
    (x0, x1), (y0, y1) = xlim, ylim
    pts = np.array([p for p in points if p is not None], dtype=float)
    if len(pts) < 2:
        return None
    rel = (pts - [x0, y0]) / [x1 - x0, y1 - y0]
    close = [i for i in range(len(pts)) if any(np.hypot(*(rel[i] - rel[j])) < fraction
                                                    for j in range(len(pts)) if j != i)]
    if not close:
        return None
    cluster = pts[close]
    spread = np.ptp(cluster, axis=0)
    with np.errstate(divide="ignore"):
        zoom = np.min(np.where(spread > 0, [x1 - x0, y1 - y0] / (4.0 * spread), np.inf))
    zoom = min(zoom, factor_cap)
    centre = cluster.mean(axis=0)
    half = 0.5 * np.array([x1 - x0, y1 - y0]) / zoom
    return (float(centre[0] - half[0]), float(centre[0] + half[0]), float(centre[1] - half[1]),
            float(centre[1] + half[1]))


@dataclass(frozen=True)
class DecayMap:
    """The slowest decay rate over a box of a gain plane, on a grid (for contour plots).

    Attributes
    ----------
    box : (float, float, float, float)
        (x0, x1, y0, y1) of the view.
    x, y : ndarray
        The grid (2-D, as from `numpy.meshgrid`): (n, alpha) or (C~1, C~2).
    rate : ndarray
        Slowest decay rate -max Re(pole) [Omega] at each point (negative where unstable).
    stable : ndarray of bool, optional
        The Routh-Hurwitz verdict at each point, where computed.
    """

    box: tuple
    x: np.ndarray
    y: np.ndarray
    rate: np.ndarray
    stable: np.ndarray | None = None


#: n values at which the study tabulates the slow and fast decay rates
TREND_N = (10.0, 11.0, 12.0, 13.0, 14.0, 16.0, 20.0)


@dataclass(frozen=True)
class RootLocusStudy:
    """Everything the root-locus study computes (see `root_locus_study`)."""

    design: GainPoint
    optimum: GainPoint
    n_values: np.ndarray
    alphas: tuple
    loci_n: dict
    fixed_n: float
    alpha_values: np.ndarray
    loci_alpha: np.ndarray
    trends: dict
    grid_n: np.ndarray
    grid_alpha: np.ndarray
    grid_rate: np.ndarray

    @cached_property
    def branches_n(self):
        """`loci_n` with each branch a continuous column (`continuous_branches`), by alpha."""
        return {alpha: continuous_branches(poles) for alpha, poles in self.loci_n.items()}

    @cached_property
    def branches_alpha(self):
        """`loci_alpha` with each branch a continuous column (`continuous_branches`)."""
        return continuous_branches(self.loci_alpha)

    @cached_property
    def mode_rates(self):
        """Decay rates (len(n_values), 2) of the slow and the fast pole pair along `loci_n`, by alpha."""
        return {alpha: np.stack([(-poles.real).min(axis=1), (-poles.real).max(axis=1)], axis=1)
                for alpha, poles in self.loci_n.items()}

    @cached_property
    def zoom(self):
        """The decay-rate map around the design and the optimum where their markers on the (n, alpha)
        map would overlap (`zoom_box` on the map's extent; a 161 x 161 `DecayMap`), else None."""
        points = [(self.design.n, self.design.alpha) if self.design.n is not None else None,
                  (self.optimum.n, self.optimum.alpha)]
        box = zoom_box(points, (self.grid_n[0], self.grid_n[-1]), (self.grid_alpha[0], self.grid_alpha[-1]))
        if box is None:
            return None
        n, alpha = np.meshgrid(np.linspace(max(box[0], 9.0 + 1e-9), box[1], 161), np.linspace(box[2], box[3], 161))
        return DecayMap(box=box, x=n, y=alpha, rate=decay_rate(n, alpha * np.sqrt(n - 9.0)))

    def __repr__(self) -> str:
        return brief(self, f"design {self.design.label()}, slowest decay {self.design.min_decay_rate_nd:.4f} Ω",
                     f"optimum {self.optimum.label()}, {self.optimum.min_decay_rate_nd:.4f} Ω",
                     f"loci over n for α = {', '.join(f'{a:g}' for a in self.alphas)}")

    def grid_best(self):
        i = np.unravel_index(np.argmax(self.grid_rate), self.grid_rate.shape)
        return {"n": float(self.grid_n[i[1]]), "alpha": float(self.grid_alpha[i[0]]),
                "min_decay_rate_nd": float(self.grid_rate[i])}

    def to_dict(self):
        trend_rows = {f"{alpha:g}": [{"n": float(n), "slow_decay_rate_nd": float(slow),
                                      "fast_decay_rate_nd": float(fast)} for n, (slow, fast) in zip(TREND_N, rates)]
                      for alpha, rates in self.trends.items()}
        return {"design": self.design.to_dict(), "optimum": self.optimum.to_dict(),
                "improvement_over_design": self.optimum.min_decay_rate_nd / self.design.min_decay_rate_nd,
                "grid_best": self.grid_best(), "mode_decay_rates": trend_rows,
                "alphas": list(self.alphas), "n_range": [float(self.n_values[0]), float(self.n_values[-1])],
                "fixed_n": self.fixed_n}


def root_locus_study(law, alphas=(2.0, 2.28), n_range=(9.0, 20.0), points=440, fixed_n=None, grid=(400, 400)):
    """The root-locus study of a design's gains.

    Parameters
    ----------
    law : charge law
        The design's law (its point is marked; n and alpha where it is PD).
    alphas : sequence of float
        alpha values of the loci over n (the paper's 2 and 2.28 by default; the
        optimum's alpha is added).
    n_range : (float, float)
        The sweep of n, (9, 20] as in the paper (9 itself excluded).
    fixed_n : float, optional
        n of the loci over alpha; the design's n (12 for the paper) by default.
    grid : (int, int)
        Size of the (n, alpha) decay-rate map (alpha from 0 to 4).
    """
    optimum_law = optimal_pd_gains()
    optimum = gain_point(optimum_law)
    design = gain_point(law)
    alphas = tuple(sorted(set(float(a) for a in alphas) | {round(optimum.alpha, 6)}))
    lo, hi = n_range
    n_values = np.linspace(lo, hi, points + 1)[1:]
    loci_n = {a: loci_over_n(a, n_values) for a in alphas}
    trends = {a: mode_decay_rates(a, np.array(TREND_N)) for a in alphas}
    if fixed_n is None:
        fixed_n = design.n if design.n is not None else optimum.n
    alpha_values = np.linspace(0.0, 4.0, points + 1)
    loci_alpha = loci_over_alpha(fixed_n, alpha_values)
    grid_n = np.linspace(lo, hi, grid[0] + 1)[1:]
    grid_alpha = np.linspace(0.0, 4.0, grid[1] + 1)[1:]
    return RootLocusStudy(design=design, optimum=optimum, n_values=n_values, alphas=alphas, loci_n=loci_n,
                          fixed_n=float(fixed_n), alpha_values=alpha_values, loci_alpha=loci_alpha, trends=trends,
                          grid_n=grid_n, grid_alpha=grid_alpha, grid_rate=decay_rate_grid(grid_n, grid_alpha))
