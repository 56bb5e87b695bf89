"""User text in messages: always one line, never unbounded, never a terminal control."""

import re
import unicodedata

__all__ = ["one_line", "terminal_text", "markdown_text", "markdown_line_starts", "show"]

_ESCAPES = {"\n": "\\n", "\r": "\\r", "\t": "\\t"}
#: Unicode categories that can move the cursor, recolour or retitle a terminal, or hide text.
_CONTROL = ("Cc", "Cf", "Zl", "Zp", "Cs")


def _escape(c):
    if c in _ESCAPES:
        return _ESCAPES[c]
    return f"\\x{ord(c):02x}" if ord(c) < 0x100 else f"\\u{ord(c):04x}"


def one_line(text):
    r"""``text`` with line breaks and other control characters escaped, so it prints as one line.

    >>> one_line("a\nb\x00c")
    'a\\nb\\x00c'
    """
    text = str(text)
    if text.isprintable():              # the common case, at C speed
        return text
    return "".join(_escape(c) if unicodedata.category(c) in _CONTROL else c for c in text)


def terminal_text(text):
    r"""``text`` as `one_line` escapes it, but keeping its line breaks and tabs: safe to print on a terminal
    (no escape sequence, bell, carriage return or direction override reaches it).

    >>> terminal_text("ok\n\x1b[2Jred\x07")
    'ok\n\\x1b[2Jred\\x07'
    """
    text = str(text)
    if text.replace("\n", "").replace("\t", "").isprintable():
        return text
    return "".join(c if c in "\n\t" or unicodedata.category(c) not in _CONTROL else _escape(c) for c in text)


#: Characters that make Markdown (GitHub's) links, images, code, strike-through or math anywhere, and an
#: asterisk that can open emphasis (one before a space, as in "T* = 7776 s", cannot).
_MD_ANYWHERE = re.compile(r"[\\`\[\]~$]|\*(?!\s|$)")
#: An underscore that can open or close emphasis (not one inside a word, as in min_decay_rate).
_MD_UNDERSCORE = re.compile(r"(?<![^\W_])_|_(?![^\W_])")
#: What makes a heading, a quote, a list or a rule where a line starts.
_MD_LINE_START = re.compile(r"^([ \t]*)([#>+=-]|\d+(?=[.)](?:\s|$)))", re.M)


def markdown_text(text, html=True, line_start=True):
    r"""``text`` as literal Markdown: no link, image, emphasis, code span, heading, list or raw HTML can come
    from it (the characters that would start one are backslash-escaped, ``<`` and entities written as
    ``&lt;`` and ``&amp;``). ``html=False`` leaves ``<`` and ``&`` alone, for a table cell, which
    `lincoulomb.core.fmt.markdown_table` escapes itself (with ``|``); ``line_start=False`` leaves what only
    counts where a line starts (``#``, ``-``, ``1.``), for a table cell (``-2.5`` stays as written).

    >>> markdown_text("[click](javascript:x) **b** _i_ min_rate")
    '\\[click\\](javascript:x) \\*\\*b\\** \\_i\\_ min_rate'
    """
    text = str(text)
    if html:
        text = re.sub(r"&(?=#?\w+;)", "&amp;", text)
        text = re.sub(r"<(?=[A-Za-z/!?])", "&lt;", text)
    text = _MD_ANYWHERE.sub(lambda m: "\\" + m.group(), text)
    text = _MD_UNDERSCORE.sub(r"\\_", text)
    return markdown_line_starts(text) if line_start else text


def markdown_line_starts(text):
    r"""``text`` with what would start a heading, a quote, a list or a rule where a line starts escaped.

    >>> markdown_line_starts("# not a heading\n1. not a list")
    '\\# not a heading\n1\\. not a list'
    """
    return _MD_LINE_START.sub(lambda m: m.group(1) + ("\\" + m.group(2) if not m.group(2).isdigit()
                                                     else m.group(2) + "\\"), text)


def show(value, limit=60):
    """A short one-line representation of a user's value for an error message.

    >>> show("x" * 100)
    "'xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx... (100 characters)"
    """
    if isinstance(value, str) and len(value) > limit:
        return repr(value[: limit - 4]) [:-1] + f"... ({len(value)} characters)"
    if isinstance(value, (list, dict)) and len(value) > 8:
        kind = "list" if isinstance(value, list) else "table"
        return f"a {kind} of {len(value)} entries"
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) > 10**30:
        return f"an integer of {len(str(abs(value)))} digits"
    text = one_line(repr(value))
    return text if len(text) <= limit else text[: limit - 3] + "..."
