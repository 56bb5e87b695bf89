"""The PD gain plane (C~1, C~2): the Routh-Hurwitz region, the decay-rate map and the laws marked in it.

`stability_region` computes what a stability-region plot draws
(`lincoulomb.tether.plots.stability_region_figure`): the region where CasADi evaluates
every condition of the symbolic Routh array of Eq. (44) positive
(`lincoulomb.tether.polynomial.pd_routh_stable`), which is Eq. (45), C~1 > 9 and
C~2 > 0; the slowest decay rate over it (`lincoulomb.tether.rootlocus.decay_rate`);
the design (when it is a PD law), the root-locus optimum and the compared laws
without psi gains; and, where their markers would overlap, a zoomed map around them.
"""

from dataclasses import dataclass

import numpy as np

from ..core.fmt import brief, num
from .polynomial import pd_routh_stable
from .rootlocus import DecayMap, decay_rate, zoom_box

__all__ = ["pd_point", "region_points", "StabilityRegion", "stability_region", "decay_map"]

#: Decay-rate contours [Omega] of the whole plane and of the zoomed map.
LEVELS = (0.1, 0.25, 0.5, 0.75, 0.9)
ZOOM_LEVELS = (0.8, 0.85, 0.9, 0.95, 0.98)


def pd_point(gain_nd, tol=1e-12):
    """(C~1, C~2) of a state-feedback gain with no psi gains (a PD law), else None."""
    k = np.ravel(np.asarray(gain_nd, dtype=float))
    scale = max(1.0, float(np.abs(k).max()))
    if abs(k[0]) > tol * scale or abs(k[1]) > tol * scale:
        return None
    return 3.0 * float(k[2]), 3.0 * float(k[3])


def region_points(analysis, rows=None):
    """The laws a stability region marks: (design, optimum, PD rows, other rows).

    design and optimum are (C~1, C~2) or None; PD rows a list of (name, (C~1, C~2))
    for the compared laws with no psi gain other than the design and the optimum;
    other rows the names of compared laws that feed back psi as well (LQR), which
    have no point in the plane.

    Parameters
    ----------
    analysis : TetherAnalysis
    rows : sequence of ComparisonRow, optional
        The compared laws; ``analysis.comparison`` by default (which runs the
        comparison if it has not run yet).
    """
    rows = analysis.comparison if rows is None else rows
    design = pd_point(analysis.design.law.gain_nd)
    o = analysis.root_locus.optimum
    optimum = (o.c1, o.c2)
    marked = [p for p in (design, optimum) if p is not None]
    pd_rows, others = [], []
    for row in rows:
        point = pd_point(row.gain_nd)
        if point is None:
            others.append(row.name)
        elif not any(np.allclose(point, m, rtol=1e-9, atol=1e-9) for m in marked):
            pd_rows.append((row.name, point))
            marked.append(point)
    return design, optimum, pd_rows, others


def decay_map(box, size):
    """The `DecayMap` of the PD law over ``box`` (C~1 from x0 to x1, C~2 from y0 to y1) on a ``size`` x
    ``size`` grid, with the Routh-Hurwitz verdict (CasADi, batched with ``map``)."""
    c1, c2 = np.meshgrid(np.linspace(box[0], box[1], size), np.linspace(box[2], box[3], size))
    return DecayMap(box=tuple(box), x=c1, y=c2, rate=decay_rate(c1, c2), stable=pd_routh_stable(c1, c2))


@dataclass(frozen=True)
class StabilityRegion:
    """What a stability-region plot draws (see `stability_region`).

    Attributes
    ----------
    design, optimum : (float, float) or None
        (C~1, C~2) of the design (None unless it is a PD law) and of the root-locus optimum.
    pd_rows : list of (str, (float, float))
        The other compared PD laws.
    others : list of str
        The compared laws that feed back psi as well (no point in the plane).
    requirement : float or None
        The required slowest decay rate [Omega].
    map : DecayMap
        The plane, 401 x 401 over the view (its ``box``).
    levels : tuple of float
        The decay-rate contours of `map` (the requirement left out: it is drawn on its own).
    zoom : DecayMap or None
        161 x 161 around the marked laws that lie close together, None when none do.
    zoom_levels : tuple of float
        The decay-rate contours of `zoom`.
    """

    design: tuple | None
    optimum: tuple | None
    pd_rows: list
    others: list
    requirement: float | None
    map: DecayMap
    levels: tuple
    zoom: DecayMap | None
    zoom_levels: tuple = ZOOM_LEVELS

    def __repr__(self) -> str:
        def point(p):
            return "none" if p is None else f"({p[0]:.5g}, {p[1]:.5g})"

        return brief(self, f"design (C̃1, C̃2) = {point(self.design)}, optimum {point(self.optimum)}",
                     f"{len(self.pd_rows)} other PD laws, {len(self.others)} laws off the plane",
                     f"required decay {num(self.requirement, '.4g', ' Ω')}")

    @property
    def points(self):
        """Every marked point: the design (None if not PD), the optimum, then the PD rows."""
        return [self.design, self.optimum] + [p for _, p in self.pd_rows]


def stability_region(analysis, rows=None):
    """The `StabilityRegion` of a `TetherAnalysis`: the view, the maps and the laws to mark.

    The view spans at least C~1 in [0, 20] and C~2 in [-1.5, 6] and every marked law,
    padded by 6 % and 8 %.

    Parameters
    ----------
    analysis : TetherAnalysis
    rows : sequence of ComparisonRow, optional
        The compared laws to mark; ``analysis.comparison`` by default (which runs the
        comparison if it has not run yet).
    """
    design, optimum, pd_rows, others = region_points(analysis, rows)
    points = [p for p in [design, optimum] + [p for _, p in pd_rows] if p is not None]
    c1s, c2s = [p[0] for p in points], [p[1] for p in points]
    lo1, hi1 = min([0.0] + c1s), max([20.0] + c1s)
    lo2, hi2 = min([-1.5] + c2s), max([6.0] + c2s)
    pad1, pad2 = 0.06 * (hi1 - lo1), 0.08 * (hi2 - lo2)
    xlim, ylim = (lo1 - pad1, hi1 + pad1), (lo2 - pad2, hi2 + pad2)
    requirement = analysis.design.requirements.min_decay_rate_nd
    levels = tuple(v for v in LEVELS if requirement is None or not np.isclose(v, requirement))
    box = zoom_box([design, optimum] + [p for _, p in pd_rows], xlim, ylim)
    return StabilityRegion(design=design, optimum=optimum, pd_rows=pd_rows, others=others, requirement=requirement,
                           map=decay_map(xlim + ylim, 401), levels=levels,
                           zoom=None if box is None else decay_map(box, 161))
