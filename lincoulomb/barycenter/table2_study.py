r"""Table 2 and Figs. 1-2 of Schaub & Kim (2004): CB-OEB deviations of a two-craft formation.

For each element in turn, the craft differ from the OEB (the chief of Table 1) in that element
only, by :math:`\delta\alpha_i = c_i\,\delta` with :math:`\sum_i m_i c_i = 0` and
:math:`\max_i |c_i| = 1` (two equal craft: :math:`\pm\delta`), so Eq. (30) holds and the OEB is the
chief. :math:`\delta` is swept in ``steps`` equal steps up to the value that sizes the largest
craft-to-barycenter separation to ``max_separation``. At each step the exact deviation
(Eq. 45, `barycenter_deviation`) is compared with its second-order approximation (Eq. 48 with
the Appendix constants, `approximate_deviation`):

.. math:: \epsilon(\Delta R) = \frac{\Delta R - c_{\Delta R}\frac1{2M}\sum_i m_i\delta\alpha_i^2}{\Delta R}\quad\text{(Eq. 50)}

The paper does not say how a difference is sized, where along the orbit the deviation is
taken, or which masses are used. Inferred from its numbers (see ``SIZING_RULES``):

* equal masses, the deviation evaluated at the epoch of Table 1;
* ``sizing = "paper"``: :math:`\delta a = D`; :math:`a\,\delta i = a\,\delta\Omega = a\,\delta\omega = D`;
  :math:`a\sqrt{(1+e)/(1-e)}\,\delta M = D` (the largest first-order separation, at periapsis);
  :math:`\sqrt5\,a\,\delta e = D` (the half-diagonal of the box enclosing the first-order
  :math:`\delta e` relative orbit, radial :math:`\pm a\delta e`, along-track :math:`\pm 2a\delta e`).
* ``sizing = "max-separation"``: :math:`\delta` such that the largest distance of any craft from the
  CB over one orbit of the OEB (differences frozen, exact mapping) equals D.
"""

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from ..core.constants import MU_EARTH
from ..core.errors import ParameterError
from ..core.fmt import brief
from .deviation import approximate_deviation, barycenter_deviation, deviation_constants
from .params import SIZING_RULES, DeviationStudy, check_masses
from .elements import ELEMENT_NAMES, check_elements, state_offset, true_anomaly

__all__ = ["check_study", "PAPER_TABLE2", "SIZING_RULES", "DeviationStudy", "Table2Row", "DeviationSweep", "Table2Result",
           "difference_pattern", "paper_difference_scale", "max_separation", "difference_for_separation",
           "deviation_sweep", "table2"]

#: Table 2 of Schaub & Kim (2004): (dR_dot [m/s], eps(dR_dot) [%], dR [m], eps(dR) [%]) per element.
PAPER_TABLE2 = {
    "a": (6.3545e-5, 3.2974e-7, 0.0, 0.0),
    "e": (2.7945e-5, 5.3899e-3, 5.5828e-3, 2.0733e-2),
    "i": (5.2028e-5, 7.8786e-7, 5.8517e-2, 1.9257e-7),
    "raan": (7.4239e-5, 2.5434e-7, 5.8184e-2, 7.0776e-8),
    "argp": (8.4727e-5, 5.2788e-7, 7.4125e-2, 1.5317e-6),
    "M": (8.4791e-5, 1.9782e-7, 7.4181e-2, 3.3985e-8),
}

_UNITS = ("m", "1", "rad", "rad", "rad", "rad")


def difference_pattern(masses):
    r"""Weights :math:`c_i` of the craft differences: :math:`\sum_i m_i c_i = 0`, :math:`\max|c_i| = 1`.

    :math:`c_i \propto u_i - \frac1M\sum_j m_j u_j` with :math:`u_i = \cos(2\pi i/N)`; for two craft
    the lighter one has c = 1 and the other :math:`-m_1/m_2`, so the lighter craft is the farthest
    from the barycenter (equal masses: +1, -1).
    """
    m = check_masses(masses)
    u = np.cos(2.0 * np.pi * np.arange(m.size) / m.size)
    c = u - np.dot(m, u) / m.sum()
    c = c / np.max(np.abs(c))
    if m.size == 2 and m[1] < m[0]:
        c = -c
    return c


def paper_difference_scale(elements):
    r"""Length per unit difference of each element under the ``"paper"`` sizing rule.

    (1, sqrt(5) a, a, a, a, a sqrt((1+e)/(1-e))): the difference that sizes separation D is D
    divided by this (module docstring).
    """
    a, e = float(elements[0]), float(elements[1])
    return np.array([1.0, np.sqrt(5.0) * a, a, a, a, a * np.sqrt((1 + e) / (1 - e))])


def _separations(oeb, element, delta, pattern, masses, anomalies, mu):
    """|R_i - R_CB| for each anomaly (rows) and craft (columns)."""
    base = np.repeat(np.asarray(oeb, dtype=float)[None, :], anomalies.size, axis=0)
    base[:, 5] = anomalies
    d = np.zeros((anomalies.size, pattern.size, 6))
    d[:, :, element] = pattern * delta
    offsets = state_offset(base[:, None, :], d, mu)[..., :3]
    cb = np.einsum("i,kij->kj", masses, offsets) / masses.sum()
    return np.linalg.norm(offsets - cb[:, None, :], axis=-1)


def max_separation(oeb, element, delta, masses, mu=MU_EARTH, samples=360):
    """Largest distance of any craft from the CB over one orbit of the OEB, differences frozen [m].

    The orbit is sampled at ``samples`` mean anomalies; the best sample is refined with
    `scipy.optimize.minimize_scalar` on its bracket.
    """
    m = check_masses(masses)
    pattern = difference_pattern(m)
    grid = np.linspace(-np.pi, np.pi, samples, endpoint=False)
    sep = _separations(oeb, element, delta, pattern, m, grid, mu)
    k, craft = np.unravel_index(np.argmax(sep), sep.shape)
    step = grid[1] - grid[0]

    def negative(M):
        return -_separations(oeb, element, delta, pattern, m, np.array([M]), mu)[0, craft]

    res = minimize_scalar(negative, bounds=(grid[k] - step, grid[k] + step), method="bounded",
                          options={"xatol": 1e-10})
    return max(float(sep[k, craft]), -float(res.fun))


def difference_for_separation(oeb, element, separation, masses, sizing="paper", mu=MU_EARTH):
    """The difference delta (of the farthest craft) that sizes the largest separation to ``separation``.

    Parameters
    ----------
    oeb : array_like, (6,)
    element : int
    separation : float
        D [m].
    masses : array_like
    sizing : {"paper", "max-separation"}
    """
    el = check_elements(oeb)
    if sizing == "paper":
        return separation / paper_difference_scale(el)[element]
    if sizing != "max-separation":
        raise ParameterError("sizing", f"must be one of {', '.join(SIZING_RULES)}, got {sizing!r}")
    guess = separation / paper_difference_scale(el)[element]
    per_unit = max_separation(el, element, guess * 1e-3, masses, mu) / (guess * 1e-3)
    lin = separation / per_unit
    return brentq(lambda d: max_separation(el, element, d, masses, mu) - separation, 0.5 * lin, 2.0 * lin,
                  xtol=1e-14 * lin, rtol=1e-13)


def _eps_pct(exact, approx, floor=0.0):
    """Eq. (50) in percent.

    Where the exact deviation is at round-off level (below ``floor``) the ratio means nothing:
    it is 0 if the second-order term vanishes too (the a row's Delta R, Eq. 58), None otherwise.
    """
    exact, approx = np.asarray(exact, dtype=float), np.asarray(approx, dtype=float)
    floor = np.broadcast_to(floor, exact.shape)
    out = np.full(exact.shape, np.nan)
    ok = np.abs(exact) > floor
    out[ok] = 100.0 * (exact[ok] - approx[ok]) / exact[ok]
    out[~ok & (approx == 0)] = 0.0
    return out


@dataclass(frozen=True)
class DeviationSweep:
    """Deviations along one element's sweep (Figs. 1-2): arrays of length ``steps``.

    ``separations`` are the sizing separations k D / steps; ``deltas`` the farthest craft's
    differences; ``dR``, ``dR_dot`` exact (Eq. 45) and ``dR_approx``, ``dR_dot_approx`` second
    order (Eq. 48); ``floor`` (steps, 2) the round-off level of the exact values.
    """

    element: str
    separations: np.ndarray
    deltas: np.ndarray
    dR: np.ndarray
    dR_dot: np.ndarray
    dR_approx: np.ndarray
    dR_dot_approx: np.ndarray
    floor: np.ndarray

    @property
    def eps_dR_pct(self):
        return _eps_pct(self.dR, self.dR_approx, self.floor[:, 0])

    @property
    def eps_dR_dot_pct(self):
        return _eps_pct(self.dR_dot, self.dR_dot_approx, self.floor[:, 1])

    def to_dict(self):
        return {"element": self.element, "separation_m": self.separations, "delta": self.deltas,
                "dR_m": self.dR, "dR_dot_m_s": self.dR_dot, "dR_approx_m": self.dR_approx,
                "dR_dot_approx_m_s": self.dR_dot_approx, "eps_dR_pct": self.eps_dR_pct,
                "eps_dR_dot_pct": self.eps_dR_dot_pct}


@dataclass(frozen=True)
class Table2Row:
    """One row of Table 2: the last step of an element's sweep, beside the paper's values."""

    element: str
    delta: float
    delta_unit: str
    dR: float
    dR_dot: float
    dR_approx: float
    dR_dot_approx: float
    eps_dR_pct: float | None
    eps_dR_dot_pct: float | None
    c_dR: float
    c_dR_dot: float

    @property
    def paper(self):
        """(dR_dot, eps_dR_dot_pct, dR, eps_dR_pct) of the paper's Table 2."""
        return PAPER_TABLE2[self.element]

    def to_dict(self):
        p_dRdot, p_eps_dRdot, p_dR, p_eps_dR = self.paper

        def ratio(ours, theirs):
            return ours / theirs - 1.0 if theirs else None

        return {
            "element": self.element, "delta": self.delta, "delta_unit": self.delta_unit,
            "dR_m": self.dR, "dR_dot_m_s": self.dR_dot,
            "eps_dR_pct": self.eps_dR_pct, "eps_dR_dot_pct": self.eps_dR_dot_pct,
            "dR_approx_m": self.dR_approx, "dR_dot_approx_m_s": self.dR_dot_approx,
            "c_dR": self.c_dR, "c_dR_dot": self.c_dR_dot,
            "paper_dR_m": p_dR, "paper_dR_dot_m_s": p_dRdot,
            "paper_eps_dR_pct": p_eps_dR, "paper_eps_dR_dot_pct": p_eps_dRdot,
            "rel_diff_dR": ratio(self.dR, p_dR), "rel_diff_dR_dot": ratio(self.dR_dot, p_dRdot),
        }


@dataclass(frozen=True)
class Table2Result:
    """Table 2 rows and the sweeps behind Figs. 1-2, with the conventions used."""

    chief: np.ndarray
    oeb: np.ndarray
    masses: np.ndarray
    study: DeviationStudy
    rows: tuple
    sweeps: tuple

    def row(self, element):
        return next(r for r in self.rows if r.element == element)

    def __repr__(self) -> str:
        def diff(r):
            paper = r.paper[2]
            return f"{r.element} {r.dR:.6g} m" + (f" ({r.dR / paper - 1:+.1e})" if paper else "")

        return brief(self, f"{len(self.rows)} rows, ΔR (against the paper): " + ", ".join(diff(r) for r in self.rows))

    def conventions(self):
        return {
            "masses_kg": self.masses,
            "difference_pattern": difference_pattern(self.masses),
            "sizing": self.study.sizing,
            "max_separation_m": self.study.max_separation,
            "steps": self.study.steps,
            "eval_M_deg": float(np.degrees(self.oeb[5])),
            "eval_true_anomaly_deg": float(np.degrees(true_anomaly(self.oeb[5], self.oeb[1]))),
            "oeb_elements": dict(zip(ELEMENT_NAMES, self.oeb)),
            "eps_definition": "(exact - second_order) / exact * 100, Eq. (50); signed",
            "eq59_corrected": "leading factor a/(1 + e cos f) instead of p/(1 + e cos f) (factor 1/(1 - e^2))",
        }

    def to_dict(self):
        return {"conventions": self.conventions(), "rows": [r.to_dict() for r in self.rows],
                "sweeps": [s.to_dict() for s in self.sweeps]}


def deviation_sweep(oeb, element, deltas, masses, mu=MU_EARTH):
    """Exact and second-order (Delta R, Delta Rdot) for the farthest craft's differences ``deltas``.

    Returns
    -------
    exact, approx : ndarray, (len(deltas), 2)
    floor : ndarray, (len(deltas), 2)
        Round-off level of the exact values: 64 eps times the largest craft offset.
    """
    m = check_masses(masses)
    pattern = difference_pattern(m)
    deltas = np.asarray(deltas, dtype=float)
    d = np.zeros((deltas.size, m.size, 6))
    d[:, :, element] = deltas[:, None] * pattern
    dev = barycenter_deviation(oeb, d, m, mu)
    exact = np.stack([np.linalg.norm(dev[:, :3], axis=-1), np.linalg.norm(dev[:, 3:], axis=-1)], -1)
    approx = approximate_deviation(oeb, element, d[:, :, element], m, mu)
    offsets = state_offset(np.asarray(oeb, dtype=float), d, mu)
    floor = 64 * np.finfo(float).eps * np.stack([np.linalg.norm(offsets[..., :3], axis=-1).max(-1),
                                                 np.linalg.norm(offsets[..., 3:], axis=-1).max(-1)], -1)
    return exact, approx, floor


def check_study(chief, masses=(1.0, 1.0), study=DeviationStudy(), mu=MU_EARTH):
    """Check that every row of the Table 2 study stays on elliptic orbits; return what `table2` needs.

    Returns (chief, oeb, masses, largest difference of each element).

    Raises
    ------
    ParameterError
        ``chief.e`` when the e row's differences leave [0, 1) (a near-circular chief),
        ``study.max_separation`` when a row's largest difference leaves the elliptic orbits.
    """
    chief = check_elements(chief, "chief").astype(float)
    m = check_masses(masses)
    oeb = chief.copy()
    if study.eval_M is not None:
        oeb[5] = study.eval_M
    pattern = difference_pattern(m)
    deltas = []
    for k, name in enumerate(ELEMENT_NAMES):
        delta_max = difference_for_separation(oeb, k, study.max_separation, m, study.sizing, mu)
        if name == "e" and not 0 <= oeb[1] + delta_max * pattern.min() < oeb[1] + delta_max * pattern.max() < 1:
            raise ParameterError("chief.e", f"the eccentricity differences +-{delta_max:.3g} of the e row leave "
                                            f"[0, 1) around e = {oeb[1]:.3g}: the e row needs e above "
                                            f"{delta_max * abs(pattern.min()):.3g} (or a smaller maximum "
                                            "separation)")
        for sign in (pattern.min(), pattern.max()):
            offset = oeb.copy()
            offset[k] += sign * delta_max
            try:
                check_elements(offset)
            except ParameterError as exc:
                raise ParameterError("study.max_separation", f"too large for this chief: the {name} row "
                                                             f"{exc.message}") from None
        deltas.append(delta_max)
    return chief, oeb, m, deltas


def table2(chief, masses=(1.0, 1.0), study=DeviationStudy(), mu=MU_EARTH):
    """Table 2 and the Figs. 1-2 sweeps for a chief (OEB) element set.

    Parameters
    ----------
    chief : array_like, (6,)
        OEB elements (a, e, i, raan, argp, M) [m, rad] (Table 1).
    masses : array_like
        Craft masses (only their ratios matter).
    study : DeviationStudy

    Returns
    -------
    Table2Result
    """
    chief, oeb, m, deltas_max = check_study(chief, masses, study, mu)
    consts = deviation_constants(oeb, mu)
    fractions = np.arange(1, study.steps + 1) / study.steps
    rows, sweeps = [], []
    for k, name in enumerate(ELEMENT_NAMES):
        delta_max = deltas_max[k]
        deltas = fractions * delta_max
        exact, approx, floor = deviation_sweep(oeb, k, deltas, m, mu)
        sweep = DeviationSweep(name, fractions * study.max_separation, deltas, exact[:, 0], exact[:, 1],
                               approx[:, 0], approx[:, 1], floor)
        sweeps.append(sweep)
        eps_r, eps_v = sweep.eps_dR_pct[-1], sweep.eps_dR_dot_pct[-1]
        rows.append(Table2Row(name, float(delta_max), _UNITS[k], float(exact[-1, 0]), float(exact[-1, 1]),
                              float(approx[-1, 0]), float(approx[-1, 1]),
                              None if np.isnan(eps_r) else float(eps_r), None if np.isnan(eps_v) else float(eps_v),
                              float(consts[k, 0]), float(consts[k, 1])))
    return Table2Result(chief, oeb, m, study, tuple(rows), tuple(sweeps))
