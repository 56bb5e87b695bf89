r"""The charges that hold an invariant shape (Hogan & Schaub 2010, Sec. III).

`design_charges` turns an `InvariantShape` into a `ChargeDesign`: the linear
system of Eqs. (18)-(24), the gamma of least largest charge (Sec. III.C,
confirmed by an independent search, `lincoulomb.invariant.linf`) and the charges
of Eqs. (11) and (27). `charge_bound` checks a largest-charge limit against it.
"""

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..core.constants import COULOMB_CONSTANT
from ..core.errors import ParameterError
from ..core.fmt import brief, vector
from ..core.validate import check_positive
from . import linf
from .shape import (charge_magnitudes, charges_from_products, nominal_products, null_vector, products_on_line,
                    system_matrix)

__all__ = ["ChargeDesign", "ChargeBound", "GammaSweep", "charge_design", "design_charges", "charge_bound",
           "gamma_sweep", "AGREEMENT_RTOL"]

#: Relative difference in the largest charge below which the two gamma searches agree.
AGREEMENT_RTOL = 1e-6


@dataclass(frozen=True)
class ChargeDesign:
    """Charges that hold an invariant shape, and how they were chosen.

    Attributes
    ----------
    matrix : ndarray
        [X_*] of Eq. (22) (columns scaled by any compensated shielding).
    mu1 : float
        n^2 a1^3 [m^3/s^2], the right-hand side of Eq. (22).
    nominal : ndarray
        Q^ = [X_*]^+ b (Eq. 23) [C^2].
    null : ndarray
        Null vector N (Eq. 24, divided by the shielding factors).
    intervals : list of (lo, hi)
        Admissible gamma intervals (Eq. 26).
    eq29 : linf.GammaChoice
        Best admissible candidate of Eq. (29).
    bracketing : linf.GammaChoice
        Independent bracketing search.
    gamma : float
        The gamma used [C^2]: the Eq. (29) one unless the search found a smaller largest charge.
    products : ndarray
        (Q12, Q13, Q23) at gamma (Eq. 25) [C^2].
    charges : ndarray
        (q1, q2, q3) [C], q1 > 0 (Eqs. 11, 27).
    """

    masses: tuple
    chi: float
    mu1: float
    matrix: np.ndarray
    nominal: np.ndarray
    null: np.ndarray
    intervals: tuple
    eq29: linf.GammaChoice
    bracketing: linf.GammaChoice
    gamma: float
    products: np.ndarray
    charges: np.ndarray

    @property
    def max_abs_charge(self):
        """Largest charge magnitude at the chosen gamma [C]."""
        return float(np.max(np.abs(self.charges)))

    def __repr__(self) -> str:
        return brief(self, f"χ = {self.chi:.6g}, charges q1, q2, q3 = [{vector(np.asarray(self.charges) * 1e6)}] μC "
                           f"(largest {self.max_abs_charge * 1e6:.6g} μC)", f"γ = {self.gamma:.6g} C²")

    @property
    def agreement(self):
        """Relative difference of the largest charge found by Eq. (29) and by the search."""
        return (self.eq29.max_abs_charge - self.bracketing.max_abs_charge) / self.bracketing.max_abs_charge

    @property
    def candidates_missed(self):
        """True when the search found a smaller largest charge than every admissible Eq. (29) candidate."""
        return self.agreement > AGREEMENT_RTOL

    def products_at(self, gamma):
        """Charge products on the solution line at ``gamma`` (Eq. 25) [C^2]."""
        return products_on_line(self.nominal, self.null, gamma)

    @cached_property
    def gamma_sweep(self):
        """The reality cubic and the charges along the solution line (`gamma_sweep`), for a plot."""
        return gamma_sweep(self)


@dataclass(frozen=True)
class GammaSweep:
    """The reality cubic and the charge magnitudes along the solution line, over a range of gamma.

    Attributes
    ----------
    gamma : ndarray (n,)
        [C^2], over the roots of the products, the chosen gamma and 0, padded by 35 %.
    cubic : ndarray (n,)
        Q12 Q13 Q23 [C^6]: the charges are real where it is positive (Eq. 26).
    real : ndarray of bool (n,)
        Where the cubic is positive.
    magnitudes : ndarray (3, n)
        |q1|, |q2|, |q3| [C] (Eq. 27), nan where the charges are imaginary.
    linf : ndarray (n,)
        Their L-infinity norm [C], nan where imaginary.
    """

    gamma: np.ndarray
    cubic: np.ndarray
    real: np.ndarray
    magnitudes: np.ndarray
    linf: np.ndarray

    def __repr__(self) -> str:
        return brief(self, f"{self.gamma.size} values of γ from {self.gamma[0]:.4g} to {self.gamma[-1]:.4g} C², real "
                           f"charges at {int(np.count_nonzero(self.real))}")


def gamma_sweep(design, samples=4001):
    """The `GammaSweep` of a `ChargeDesign` at ``samples`` values of gamma."""
    roots = -design.nominal / design.null
    points = np.concatenate([roots, [design.gamma, 0.0]])
    lo, hi = points.min(), points.max()
    pad = 0.35 * (hi - lo if hi > lo else abs(hi) or 1e-12)
    g = np.linspace(lo - pad, hi + pad, samples)
    q = products_on_line(design.nominal, design.null, g)
    cubic = q[0] * q[1] * q[2]
    real = cubic > 0
    return GammaSweep(gamma=g, cubic=cubic, real=real, magnitudes=np.where(real, charge_magnitudes(q), np.nan),
                      linf=np.where(real, linf.max_abs_charge(design.nominal, design.null, g), np.nan))


def _charges(products, degenerate):
    if degenerate:
        q = math.sqrt(abs(products[1]))
        return np.array([q, 0.0, products[1] / q])
    return charges_from_products(products)


def charge_design(masses, chi, a1, mean_motion, coulomb_constant=COULOMB_CONSTANT, shielding=(1.0, 1.0, 1.0)):
    """Charges of least largest magnitude for a collinear shape chi and an orbit (a1, n) of craft 1.

    The pure core of `design_charges` (Hogan & Schaub 2010, Sec. III.B-C).

    Parameters
    ----------
    masses : (m1, m2, m3) [kg]
    chi : float
        r23 / r12.
    a1 : float
        Semi-major axis of craft 1 about the centre of mass [m].
    mean_motion : float
        n [rad/s].
    coulomb_constant : float, optional
    shielding : (g12, g13, g23), optional
        Constant Debye factors at the design separations (circular shapes).

    Returns
    -------
    ChargeDesign

    Examples
    --------
    Table 2 (circular case):

    >>> d = charge_design((100, 75, 50), 0.5, 100 / 3, math.pi / 7200)
    >>> (d.charges * 1e6).round(3).tolist()
    [13.794, -13.794, 2.249]
    """
    masses = tuple(float(m) for m in masses)
    mu1 = mean_motion**2 * a1**3
    matrix = system_matrix(masses, chi, coulomb_constant, shielding)
    nominal = nominal_products(matrix, mu1)
    null = null_vector(chi, shielding)
    by_eq29 = linf.candidate_minimum(nominal, null)
    by_search = linf.bracketing_minimum(nominal, null)
    # trust Eq. (29) unless the independent search found a clearly smaller largest charge
    best = by_search if by_search.max_abs_charge < by_eq29.max_abs_charge * (1.0 - AGREEMENT_RTOL) else by_eq29
    products = products_on_line(nominal, null, best.gamma)
    if best.degenerate:
        products[0] = products[2] = 0.0
    return ChargeDesign(masses=masses, chi=chi, mu1=mu1, matrix=matrix, nominal=nominal, null=null,
                        intervals=tuple(linf.admissible_intervals(nominal, null)), eq29=by_eq29,
                        bracketing=by_search, gamma=best.gamma, products=products,
                        charges=_charges(products, best.degenerate))


def design_charges(shape):
    """The `ChargeDesign` of an `InvariantShape` (craft 1's orbit from the separations and period)."""
    with np.errstate(all="ignore"):
        try:
            design = charge_design(shape.masses, shape.chi, shape.semi_major_axes[0], shape.mean_motion,
                                   shape.coulomb_constant, shape.design_shielding)
        except (OverflowError, ValueError, ZeroDivisionError):
            design = None
    if design is None or not np.all(np.isfinite(design.charges)) or not np.all(np.isfinite(design.products)):
        raise ParameterError("shape", "these masses, separations and period give no finite charges "
                                      "(values far outside any formation)")
    return design


@dataclass(frozen=True)
class ChargeBound:
    """A charge limit checked against a design.

    ``required`` is the smallest bound that holds the shape (the optimum largest
    charge); ``gamma_intervals`` are the gammas whose charges all respect the bound.
    """

    bound: float
    required: float
    gamma_intervals: tuple

    @property
    def satisfied(self):
        return self.required <= self.bound

    @property
    def shortfall(self):
        """How far the bound must rise to hold the shape [C] (0 when satisfied)."""
        return max(0.0, self.required - self.bound)

    def message(self):
        if self.satisfied:
            return (f"all charges within {self.bound * 1e6:.6g} μC for γ in "
                    + ", ".join(f"[{lo:.6g}, {hi:.6g}]" for lo, hi in self.gamma_intervals) + " C²")
        return (f"the shape cannot be held with |q| ≤ {self.bound * 1e6:.6g} μC: the smallest possible "
                f"largest charge is {self.required * 1e6:.6g} μC; raise the bound by "
                f"{self.shortfall * 1e6:.6g} μC ({100 * self.shortfall / self.bound:.3g} %)")

    def to_dict(self):
        return {"max_abs_uC": self.bound * 1e6, "required_uC": self.required * 1e6, "satisfied": self.satisfied,
                "shortfall_uC": self.shortfall * 1e6,
                "gamma_intervals_C2": [list(iv) for iv in self.gamma_intervals], "message": self.message()}


def charge_bound(design, bound):
    """Check a largest-charge limit ``bound`` [C] against a `ChargeDesign`."""
    bound = check_positive("max_abs_charge", bound)
    required = design.max_abs_charge
    intervals = tuple(linf.bound_intervals(design.nominal, design.null, bound)) if required <= bound else ()
    return ChargeBound(bound, required, intervals)
