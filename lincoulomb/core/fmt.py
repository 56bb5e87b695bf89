"""One way to write numbers, units and verdicts, for terminal text, Markdown and HTML alike.

* `num` formats a number (``None`` becomes an em dash, a boolean a verdict);
* `vector` a sequence of numbers;
* `verdict` a pass/fail;
* `requirement_rows` the rows of a requirements table (name, value, limit, unit, result, detail);
* `symbols` the unit and variable names: Unicode (μC, Ω, C̃1, ψ, δL, °) where the output
  stream can encode them, ASCII otherwise (uC, Omega, C~1, psi, dL, deg).
"""

import sys
from typing import Any

__all__ = ["NONE", "num", "vector", "verdict", "requirement_rows", "symbols", "in_symbols", "brief", "UNICODE",
           "ASCII", "markdown_table", "html_table"]

#: What an absent value prints as.
NONE = "—"

UNICODE = {"uC": "μC", "uC2": "μC²", "Omega": "Ω", "C1": "C̃1", "C2": "C̃2", "psi": "ψ", "theta": "θ", "dL": "δL",
           "deg": "°", "le": "≤", "none": NONE, "m3": "m³", "s2": "s²", "C^2": "C²", "lambda": "λ", "sqrt": "√",
           "pm": "±", "mu": "μ", "chi": "χ", "gamma": "γ", "minus": "−", "dQ": "δQ"}
ASCII = {"uC": "uC", "uC2": "uC^2", "Omega": "Omega", "C1": "C~1", "C2": "C~2", "psi": "psi", "theta": "theta",
         "dL": "dL", "deg": " deg", "le": "<=", "none": "-", "m3": "m^3", "s2": "s^2", "C^2": "C^2", "lambda": "l",
         "sqrt": "sqrt", "pm": "+-", "mu": "mu", "chi": "chi", "gamma": "gamma", "minus": "-", "dQ": "dQ"}
#: The Unicode names in `in_symbols`' order: the longest first (μC² before μC before μ).
_TO_ASCII = sorted(((UNICODE[k], ASCII[k]) for k in UNICODE), key=lambda pair: -len(pair[0]))


def symbols(stream=None):
    """`UNICODE` names if ``stream`` (stdout by default) can encode them, else `ASCII`."""
    stream = sys.stdout if stream is None else stream
    encoding = getattr(stream, "encoding", None) or "ascii"
    try:
        "".join(UNICODE.values()).encode(encoding)
    except (UnicodeEncodeError, LookupError):
        return ASCII
    return UNICODE


def in_symbols(text, sym):
    """``text`` (an analysis's words, written with `UNICODE` names) in the names ``sym`` of `symbols`: as it is for
    `UNICODE`, with every Unicode name replaced by its ASCII one for `ASCII`.

    >>> in_symbols("tilt θ, peak 2.4 μC, 1.2 μC²", ASCII)
    'tilt theta, peak 2.4 uC, 1.2 uC^2'
    """
    text = str(text)
    if sym is not ASCII:
        return text
    for unicode, ascii in _TO_ASCII:
        text = text.replace(unicode, ascii)
    return text


def brief(obj, *parts, title=None):
    """The short ``repr`` of a result: ``<Type 'title': part; part>``, its key numbers and no arrays.

    >>> class Study: pass
    >>> brief(Study(), "slowest decay 0.8779 Ω", "", title="natarajan2006")
    "<Study 'natarajan2006': slowest decay 0.8779 Ω>"
    """
    head = f"<{type(obj).__name__}" + ("" if title is None else f" {str(title)!r}")
    parts = [str(p) for p in parts if p]
    return head + (": " + "; ".join(parts) if parts else "") + ">"


def verdict(passed):
    """``"pass"`` or ``"FAIL"``."""
    return "pass" if passed else "FAIL"


def num(value: Any, spec: str = ".4g", unit: str = "", none: str = NONE) -> str:
    """A number formatted with ``spec`` (and ``unit``); ``none`` for None, a verdict for a boolean.

    >>> num(0.87791, ".4f"), num(None), num(True), num(1.5, ".3g", " m")
    ('0.8779', '—', 'pass', '1.5 m')
    """
    if value is None:
        return none
    if isinstance(value, bool):
        return verdict(value)
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple)):
        return vector(value, spec)
    return f"{format(value, spec)}{unit}"


def vector(values, spec=".6g", sep=", ", none=NONE):
    """Numbers joined by ``sep``.

    >>> vector([13.7937, -13.7937, 2.24898])
    '13.7937, -13.7937, 2.24898'
    """
    return sep.join(num(v if v is None or isinstance(v, (str, bool)) else float(v), spec, none=none)
                    for v in values)


def requirement_rows(requirements, spec=".4g", none=NONE):
    """(name, value, limit, unit, result, detail) text rows of `lincoulomb.core.verdict.Requirement` objects."""
    return tuple((r.name, num(r.value, spec, none=none), num(r.limit, spec, none=none), r.unit, verdict(r.passed),
                  r.detail) for r in requirements)


def markdown_table(headers, rows):
    """A GitHub Markdown table (cells escaped: ``|`` and raw HTML cannot break it)."""
    import re

    def cell(text):
        text = re.sub(r"&(?=#?\w+;)", "&amp;", str(text))
        return re.sub(r"<(?=[A-Za-z/!?])", "&lt;", text).replace("|", "\\|").replace("\n", " ")

    lines = ["| " + " | ".join(cell(h) for h in headers) + " |", "|" + "|".join("---" for _ in headers) + "|"]
    lines += ["| " + " | ".join(cell(c) for c in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def html_table(headers, rows):
    """An HTML table, every cell escaped."""
    import html

    out = ["<table><tr>" + "".join(f"<th>{html.escape(str(h))}</th>" for h in headers) + "</tr>"]
    out += ["<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in row) + "</tr>" for row in rows]
    return "".join(out) + "</table>"
