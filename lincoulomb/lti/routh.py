r"""Routh-Hurwitz stability test for polynomials with numeric or CasADi coefficients.

For :math:`a_0 s^n + a_1 s^{n-1} + \dots + a_n` the Routh array starts with the
rows :math:`(a_0, a_2, \dots)` and :math:`(a_1, a_3, \dots)`; each further row is

.. math:: r_{k+1, j} = \frac{r_{k,0}\, r_{k-1, j+1} - r_{k-1, 0}\, r_{k, j+1}}{r_{k,0}}

and the number of sign changes in the first column is the number of roots in the
open right half-plane. With :math:`a_0 > 0` the polynomial is Hurwitz (all roots in
the open left half-plane) if and only if every first-column entry is positive.

Degenerate arrays are handled explicitly, never by dividing by zero:

* trailing zero coefficients are roots at the origin: not asymptotically stable;
* a row of zeros means roots placed symmetrically about the origin; the row is
  replaced by the derivative of the auxiliary polynomial built from the row above
  and the test goes on. No sign change afterwards means roots on the imaginary
  axis (marginal); a second row of zeros means repeated imaginary roots (unstable);
* a zero leading element in a non-zero row: the polynomial is multiplied by
  (s + a), a > 0, which adds one left-half-plane root and keeps all others, and
  the test restarts (a small positive epsilon is the last resort); sign changes
  then count right-half-plane roots.

Numeric entries whose value is below 1e-10 of the terms that formed them
(`ZERO_RTOL`) count as exact zeros, so roots within about that relative
distance of the imaginary axis are reported as marginal.

Symbolic coefficients (CasADi SX) give the first column as expressions and the
stability conditions ``first_column[k] > 0`` as CasADi expressions and Functions.
Natarajan & Schaub (2006) apply this to Eq. (44) to obtain Eq. (45).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property

import casadi as ca
from typing import Any

import numpy as np

from ..core.errors import ParameterError
from ..core.fmt import brief
from .symbolic import readable, reduce_positivity

__all__ = ["RouthArray", "routh_array", "routh_hurwitz", "count_sign_changes"]

#: Relative size below which a Routh entry counts as an exact zero (cancellation-aware).
ZERO_RTOL = 1e-10
#: Epsilon used in place of a zero leading element (last resort), relative to the smallest non-zero entry.
EPSILON = 1e-12
#: Factors a of (s + a) tried, in order, to remove a zero leading element.
SHIFT_FACTORS = (1.0, 2.718281828459045, 0.5, 7.38905609893065, 0.1)


def _is_symbolic(values):
    return any(isinstance(v, (ca.SX, ca.MX, ca.DM)) and not ca.SX(v).is_constant() for v in values)


@dataclass
class RouthArray:
    """Result of a Routh-Hurwitz test.

    Attributes
    ----------
    rows : list of list
        The Routh array, one list per power of s from s^n down to s^0 (numbers or SX).
    first_column : list
        The first entry of each row.
    verdict : {"stable", "marginal", "unstable"} or None
        Numeric arrays only: "stable" means asymptotically stable. None for a
        symbolic array, whose verdict depends on the symbols.
    reasons : list of str
        What was found: degenerate rows and how they were handled, sign changes.
    rhp_roots : int or None
        Number of roots in the open right half-plane (numeric arrays).
    conditions : list
        Expressions that must all be positive for asymptotic stability (SX for a
        symbolic array, floats for a numeric one).
    symbols : list of casadi.SX
        Free symbols of a symbolic array (in the order of the Functions' inputs).
    """

    rows: list
    first_column: list
    verdict: str | None
    reasons: list = field(default_factory=list)
    rhp_roots: int | None = None
    conditions: list = field(default_factory=list)
    symbols: list = field(default_factory=list)

    @property
    def stable(self):
        """True when the (numeric) polynomial is Hurwitz."""
        return self.verdict == "stable"

    def __repr__(self) -> str:
        degree = f"degree {len(self.rows) - 1}"
        if self.is_symbolic:
            names = ", ".join(s.name() for s in self.symbols)
            return brief(self, f"{degree} in {names}", f"{len(self.conditions)} conditions > 0 (readable_conditions(), "
                                                       "reduced_conditions())")
        reason = self.reasons[0] if self.reasons else ""
        return brief(self, degree, f"{self.verdict}, {self.rhp_roots} right-half-plane roots",
                     reason if len(reason) <= 80 else reason[:77] + "...")

    @property
    def is_symbolic(self):
        return bool(self.symbols)

    def conditions_function(self, name="routh_conditions"):
        """CasADi Function mapping the symbols to the column of condition values (all > 0 for stability)."""
        return ca.Function(name, self.symbols, [ca.vertcat(*self.conditions)],
                           [s.name() for s in self.symbols], ["conditions"])

    def stable_function(self, name: str = "routh_stable") -> Any:
        """CasADi Function mapping the symbols to 1 where every condition holds, else 0.

        At points where a leading entry vanishes the generic conditions are false, so
        the Function never calls such a point stable; use `routh_hurwitz` on the
        numeric coefficients to tell marginal from unstable there.
        """
        ok = ca.SX(1)
        for c in self.conditions:
            ok = ca.logic_and(ok, c > 0)
        return ca.Function(name, self.symbols, [ok], [s.name() for s in self.symbols], ["stable"])

    def readable_conditions(self) -> list[str]:
        """Each condition as text, simplified: ``["C2 > 0", "C1 - 5 > 0", "12*C2/(C1 - 5) > 0", ...]``."""
        return [f"{readable(c)} > 0" for c in self.conditions]

    @cached_property
    def reduced(self):
        """The conjunction of the conditions in its simplest form, as SymPy relationals (computed once).

        See `lincoulomb.symbolic.reduce_positivity`.
        """
        return reduce_positivity(self.conditions)

    def reduced_conditions(self) -> list[str]:
        """`reduced` as text, e.g. ``["C1 > 9", "C2 > 0"]``."""
        return [str(r) for r in self.reduced]


def count_sign_changes(values):
    """Number of sign changes in a sequence of non-zero numbers."""
    signs = np.sign(np.asarray(values, dtype=float))
    signs = signs[signs != 0]
    return int(np.count_nonzero(signs[1:] != signs[:-1]))


def _first_two_rows(coeffs):
    n = len(coeffs) - 1
    width = n // 2 + 1
    top = list(coeffs[0::2]) + [0.0] * (width - len(coeffs[0::2]))
    second = list(coeffs[1::2]) + [0.0] * (width - len(coeffs[1::2]))
    return top, second


def _aux_derivative(row, degree):
    """Derivative of the auxiliary polynomial row[0] s^d + row[1] s^(d-2) + ..."""
    out = [row[j] * (degree - 2 * j) for j in range(len(row)) if degree - 2 * j > 0]
    return out + [0.0] * (len(row) - len(out))


def routh_array(coefficients: Sequence, symbols: Sequence | None = None) -> RouthArray:
    """Build the Routh array of a polynomial, numeric or symbolic.

    Parameters
    ----------
    coefficients : sequence
        Coefficients, highest power first: numbers, or CasADi SX expressions.
    symbols : sequence of casadi.SX, optional
        Order of the inputs of the CasADi Functions of a symbolic array; by
        default the free symbols sorted by name.

    Returns
    -------
    RouthArray

    Examples
    --------
    >>> r = routh_array([1, 3.949, 10, 11.847, 9])
    >>> r.verdict
    'stable'
    >>> routh_array([1, 0, 1]).verdict      # s^2 + 1: roots +-i
    'marginal'
    >>> routh_array([1, 1, -2]).rhp_roots
    1
    """
    coeffs = list(coefficients)
    if _is_symbolic(coeffs):
        return _symbolic_routh([ca.SX(c) for c in coeffs], symbols)
    return _numeric_routh(np.asarray([float(ca.DM(c)) if isinstance(c, (ca.SX, ca.DM)) else float(c)
                                      for c in coeffs]))


def routh_hurwitz(coefficients: Sequence) -> str | None:
    """Numeric Routh-Hurwitz verdict of a polynomial; shorthand for ``routh_array(c).verdict``."""
    return routh_array(coefficients).verdict


@dataclass
class _Table:
    rows: list
    zero_rows: int = 0
    zero_lead: int | None = None      # power of the first row with a zero leading element, if stopped there
    epsilon_used: bool = False
    reasons: list = field(default_factory=list)


def _numeric_table(c, epsilon=False):
    """Routh rows of a polynomial with a non-zero constant term; stops at a zero leading element unless
    ``epsilon``, in which case that element becomes epsilon times the smallest non-zero entry so far."""
    degree = c.size - 1
    if degree == 0:
        return _Table(rows=[[c[0]]])
    table = _Table(rows=list(_first_two_rows(list(c))))
    rows = table.rows
    k = 1
    while True:
        row = rows[k]
        power = degree - k
        if all(v == 0.0 for v in row):
            table.zero_rows += 1
            aux_degree = power + 1
            table.reasons.append(f"row s^{power} is all zeros: roots symmetric about the origin; replaced by "
                                 f"the derivative of the auxiliary polynomial of row s^{aux_degree}")
            row = _aux_derivative(rows[k - 1], aux_degree)
            rows[k] = row
        if row[0] == 0.0:
            if not epsilon:
                table.zero_lead = power
                return table
            table.epsilon_used = True
            smallest = min(abs(v) for r in rows for v in r if v != 0.0)
            row[0] = EPSILON * smallest
        if power == 0:
            return table
        above = rows[k - 1]
        new = []
        for j in range(len(row)):
            a_next = above[j + 1] if j + 1 < len(above) else 0.0
            b_next = row[j + 1] if j + 1 < len(row) else 0.0
            num = row[0] * a_next - above[0] * b_next
            scale = (abs(row[0] * a_next) + abs(above[0] * b_next)) / abs(row[0])
            value = num / row[0]
            new.append(0.0 if abs(value) <= ZERO_RTOL * scale else value)
        rows.append(new)
        k += 1


def _numeric_routh(c):
    if c.size == 0 or not np.all(np.isfinite(c)):
        raise ParameterError("coefficients", "polynomial coefficients must be finite")
    nz = np.flatnonzero(c)
    if nz.size == 0:
        raise ParameterError("coefficients", "the zero polynomial has no Routh array")
    c = c[nz[0]:]
    reasons = []
    if c[0] < 0:
        c = -c
    origin_roots = 0
    while c.size > 1 and c[-1] == 0.0:
        c = c[:-1]
        origin_roots += 1
    if origin_roots:
        reasons.append(f"{origin_roots} root(s) at the origin (zero constant coefficient)")
    table = _numeric_table(c)
    if table.zero_lead is not None:
        # a zero leading element in a non-zero row: multiplying by (s + a), a > 0, adds a root at -a and keeps
        # every other root, and almost always removes the zero; epsilon only if it does not
        power = table.zero_lead
        for a in SHIFT_FACTORS:
            retry = _numeric_table(np.convolve(c, [1.0, a]))
            if retry.zero_lead is None:
                reasons.append(f"zero leading element in row s^{power}: the polynomial was multiplied by "
                               f"(s + {a:g}), which keeps its right-half-plane and imaginary-axis roots")
                table = retry
                break
        else:
            table = _numeric_table(c, epsilon=True)
            reasons.append(f"zero leading element in row s^{power}: replaced by epsilon > 0")
    reasons.extend(table.reasons)
    rows, column, zero_rows = table.rows, [r[0] for r in table.rows], table.zero_rows
    rhp = count_sign_changes(column)
    if rhp:
        verdict = "unstable"
        reasons.append(f"{rhp} sign change(s) in the first column: {rhp} root(s) in the right half-plane")
    elif zero_rows > 1 or origin_roots > 1:
        verdict = "unstable"
        reasons.append("repeated roots on the imaginary axis")
    elif zero_rows or table.epsilon_used or origin_roots:
        verdict = "marginal"
        reasons.append("no right-half-plane roots, but roots on the imaginary axis")
    else:
        verdict = "stable"
        reasons.append("all first-column entries positive")
    rows = [[float(v) for v in r] for r in rows]
    return RouthArray(rows=rows, first_column=[float(v) for v in column], verdict=verdict,
                      reasons=reasons, rhp_roots=rhp, conditions=[float(v) for v in column[1:]])


def _symbolic_routh(c, symbols):
    if symbols is None:
        symbols = sorted(ca.symvar(ca.vertcat(*c)), key=lambda s: s.name())
    symbols = list(symbols)
    while c and c[0].is_zero():
        c = c[1:]
    if not c:
        raise ParameterError("coefficients", "the zero polynomial has no Routh array")
    degree = len(c) - 1
    reasons = []
    if c[-1].is_zero():
        reasons.append("zero constant coefficient: a root at the origin for every value of the symbols")
        return RouthArray(rows=[c], first_column=[c[0]], verdict=None, reasons=reasons,
                          conditions=[ca.SX(0)], symbols=symbols)
    if degree == 0:
        return RouthArray(rows=[c], first_column=[c[0]], verdict=None, reasons=reasons,
                          conditions=[], symbols=symbols)
    rows = [list(r) for r in _first_two_rows(c)]
    rows = [[ca.SX(v) for v in r] for r in rows]
    k = 1
    while True:
        row = rows[k]
        power = degree - k
        if all(v.is_zero() for v in row):
            aux_degree = power + 1
            reasons.append(f"row s^{power} is identically zero: replaced by the derivative of the "
                           f"auxiliary polynomial of row s^{aux_degree}; imaginary-axis roots for "
                           "every value of the symbols")
            row = [ca.SX(v) for v in _aux_derivative(rows[k - 1], aux_degree)]
            rows[k] = row
            # roots on the imaginary axis exist whatever the symbols: never asymptotically stable
            conditions = [ca.SX(0)]
            column = [r[0] for r in rows]
            return RouthArray(rows=rows, first_column=column, verdict=None, reasons=reasons,
                              conditions=conditions, symbols=symbols)
        if row[0].is_zero():
            reasons.append(f"leading element of row s^{power} is identically zero: not asymptotically "
                           "stable for any value of the symbols")
            column = [r[0] for r in rows]
            return RouthArray(rows=rows, first_column=column, verdict=None, reasons=reasons,
                              conditions=[ca.SX(0)], symbols=symbols)
        if power == 0:
            break
        above = rows[k - 1]
        new = []
        for j in range(len(row)):
            a_next = above[j + 1] if j + 1 < len(above) else ca.SX(0)
            b_next = row[j + 1] if j + 1 < len(row) else ca.SX(0)
            new.append(ca.simplify((row[0] * a_next - above[0] * b_next) / row[0]))
        rows.append(new)
        k += 1
    column = [r[0] for r in rows]
    lead = column[0]
    if lead.is_constant() and float(lead) > 0:
        conditions = column[1:]
    elif lead.is_constant():
        conditions = [-v for v in column[1:]]
    else:
        conditions = [lead * v for v in column[1:]]
    reasons.append("asymptotically stable if and only if every condition is positive")
    return RouthArray(rows=rows, first_column=column, verdict=None, reasons=reasons,
                      conditions=conditions, symbols=symbols)
