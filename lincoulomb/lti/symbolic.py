"""Symbolic closed-loop polynomials in CasADi, and their readable forms.

The derivations are done with CasADi SX (``det(lambda I - A_cl)`` and
``poly_coeff``). CasADi does not cancel or factor, so for display only an SX
expression is translated node by node to SymPy, simplified and printed as
plain text or LaTeX. No result is computed from the SymPy form.
"""

import casadi as ca
import numpy as np
import sympy as sp


from ..core.errors import ParameterError

__all__ = ["characteristic_polynomial", "to_sympy", "readable", "latex", "reduce_positivity"]


def characteristic_polynomial(a, variable="lambda"):
    """Coefficients of det(lambda I - A), highest power first, for a CasADi or numeric A.

    Returns a list of SX scalars (numbers when A is numeric are SX constants).
    """
    a = ca.SX(a)
    lam = ca.SX.sym(variable)
    n = a.shape[0]
    poly = ca.det(lam * ca.SX.eye(n) - a)
    coeffs = ca.poly_coeff(poly, lam)
    return [ca.simplify(coeffs[i]) for i in range(coeffs.numel())]


_UNARY = {
    ca.OP_NEG: lambda x: -x, ca.OP_SQ: lambda x: x**2, ca.OP_SQRT: sp.sqrt, ca.OP_EXP: sp.exp,
    ca.OP_LOG: sp.log, ca.OP_SIN: sp.sin, ca.OP_COS: sp.cos, ca.OP_TAN: sp.tan,
    ca.OP_FABS: sp.Abs, ca.OP_INV: lambda x: 1 / x, ca.OP_TWICE: lambda x: 2 * x,
    ca.OP_ATAN: sp.atan, ca.OP_SIGN: sp.sign,
}
_BINARY = {
    ca.OP_ADD: lambda x, y: x + y, ca.OP_SUB: lambda x, y: x - y, ca.OP_MUL: lambda x, y: x * y,
    ca.OP_DIV: lambda x, y: x / y, ca.OP_POW: lambda x, y: x**y, ca.OP_CONSTPOW: lambda x, y: x**y,
    ca.OP_LT: lambda x, y: sp.StrictLessThan(x, y), ca.OP_LE: lambda x, y: sp.LessThan(x, y),
    ca.OP_ATAN2: sp.atan2,
}


def _number(value):
    value = float(value)
    return sp.Integer(int(value)) if value.is_integer() else sp.nsimplify(value, rational=False)


def to_sympy(expr):
    """Translate a scalar CasADi SX expression to SymPy (for display)."""
    expr = ca.SX(expr)
    if expr.numel() != 1:
        raise ParameterError("expr", "to_sympy expects a scalar expression")
    if expr.is_constant():
        return _number(expr)
    if expr.is_symbolic():
        return sp.Symbol(expr.name())
    op = expr.op()
    args = [to_sympy(expr.dep(i)) for i in range(expr.n_dep())]
    if op in _UNARY and len(args) >= 1:
        return _UNARY[op](args[0])
    if op in _BINARY:
        return _BINARY[op](*args[:2])
    raise ParameterError("expr", f"CasADi operation {op} has no SymPy translation")


def _simplified(expr):
    e = to_sympy(expr) if not isinstance(expr, sp.Basic) else expr
    return sp.factor(sp.cancel(e))


def readable(expr):
    """Simplified plain-text form of a CasADi (or SymPy) expression, e.g. ``12*C2/(C1 - 5)``."""
    if isinstance(expr, (int, float, np.floating)):
        return f"{float(expr):.6g}"
    return str(_simplified(expr))


def latex(expr):
    """Simplified LaTeX form of a CasADi (or SymPy) expression."""
    return sp.latex(_simplified(expr))


def reduce_positivity(expressions):
    """Simplest conjunction equivalent to ``all(e > 0 for e in expressions)``, for display.

    Each expression is factored; a condition whose odd-power factors are all
    already known positive is implied and dropped; one with a single unknown
    factor asserts that factor's sign; linear one-symbol conditions on the same
    symbol are merged into the tightest bound; a factor of even power becomes
    "factor != 0". Returns SymPy relationals
    (``[C1 > 9, C2 > 0]`` for Natarajan & Schaub's Eq. 44, i.e. Eq. 45), or
    ``[False]`` when the conditions contradict each other. Each step is an
    equivalence under the earlier conditions, so the result is equivalent to the input.
    """
    known = []          # factors known positive
    kept = []           # conditions that could not be reduced to one factor
    for expr in expressions:
        e = to_sympy(expr) if not isinstance(expr, sp.Basic) else expr
        num, den = sp.fraction(sp.cancel(e))
        const, factors = sp.factor_list(num * den)   # sign(num/den) = sign(num*den)
        odd = [f for f, power in factors if power % 2 == 1]
        # an even power is positive except where it vanishes, which the condition excludes
        kept += [sp.Ne(f, 0) for f, power in factors if power % 2 == 0 and f.free_symbols]
        unknown = [f for f in odd if not any(sp.simplify(f - k) == 0 for k in known)]
        sign = 1 if const > 0 else -1
        if not unknown:
            if sign < 0:
                return [sp.false]
            continue
        if len(unknown) == 1:
            known.append(sign * unknown[0])
        else:
            kept.append(sp.StrictGreaterThan(sign * sp.Mul(*unknown), 0))
    bounds = {}
    out = []
    for k in known:
        syms = sorted(k.free_symbols, key=str)
        if len(syms) == 1 and sp.degree(k, syms[0]) == 1:
            x = syms[0]
            slope, offset = sp.Poly(k, x).all_coeffs()
            lo, hi = bounds.get(x, (None, None))
            edge = -offset / slope
            if slope > 0:
                lo = edge if lo is None else sp.Max(lo, edge)
            else:
                hi = edge if hi is None else sp.Min(hi, edge)
            bounds[x] = (lo, hi)
        else:
            out.append(sp.StrictGreaterThan(k, 0))
    for x in sorted(bounds, key=str):
        lo, hi = bounds[x]
        if lo is not None and hi is not None and bool(lo >= hi):
            return [sp.false]
        if lo is not None:
            out.append(sp.StrictGreaterThan(x, lo))
        if hi is not None:
            out.append(sp.StrictLessThan(x, hi))
    return out + kept
