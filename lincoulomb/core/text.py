"""User text in messages: always one line, never unbounded."""

import unicodedata

__all__ = ["one_line", "show"]

_ESCAPES = {"\n": "\\n", "\r": "\\r", "\t": "\\t"}


def one_line(text):
    r"""``text`` with line breaks and other control characters escaped, so it prints as one line.

    >>> one_line("a\nb\x00c")
    'a\\nb\\x00c'
    """
    out = []
    for c in str(text):
        if c in _ESCAPES:
            out.append(_ESCAPES[c])
        elif unicodedata.category(c) in ("Cc", "Cf", "Zl", "Zp", "Cs"):
            out.append(f"\\x{ord(c):02x}" if ord(c) < 0x100 else f"\\u{ord(c):04x}")
        else:
            out.append(c)
    return "".join(out)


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
