"""``lincoulomb init KIND NAME [--out FILE]``: a commented template to start a design from (every kind of the
design registry).

The name is written as a TOML string (quoted and escaped, whatever it holds), the
file name in the template's comments as `lincoulomb.core.text.one_line` shows it,
and the text is loaded as a design of its kind before it is written and once more
after: ``init`` never reports success for a file that does not load.
"""

import errno
import os
import shlex
from pathlib import Path

from ..core.designfile import Table, parse_design_bytes
from ..core.errors import DesignFileError, ParameterError
from ..core.output import OutputError
from ..core.text import one_line

NAME = "init"

#: Errors of the path as given (exit 2), not of writing it.
_PATH_ERRORS = {errno.ENOENT: "is in a folder that does not exist", errno.ENOTDIR: "is under a file, not a folder",
                errno.EISDIR: "is a directory; give a file name", errno.ELOOP: "lies under a symbolic link loop",
                errno.ENAMETOOLONG: "is too long a path"}
_TOML_ESCAPES = {'"': '\\"', "\\": "\\\\", "\b": "\\b", "\t": "\\t", "\n": "\\n", "\f": "\\f", "\r": "\\r"}


def _kinds():
    from ..design.registry import KINDS

    return {kind.name: kind for kind in KINDS}


class _KindNames:
    """The kinds' names as argparse choices, read from the registry only when argparse asks for them (the
    registry imports every kind, and ``--help`` stays light)."""

    def __iter__(self):
        return iter(_kinds())

    def __contains__(self, name):
        return name in _kinds()


def add_parser(sub):
    p = sub.add_parser(NAME, help="write a commented template design file to start from",
                       description="Write a design file with every key, its unit, its default and its meaning as "
                                   "comments. As written it is the paper's design of that kind and passes its "
                                   "command; it is loaded before and after it is written. It never overwrites an "
                                   "existing file. Exit 2 on bad input, 4 if the file cannot be written.")
    p.add_argument("kind", choices=_KindNames(), metavar="KIND", help="the kind of design: %(choices)s")
    p.add_argument("name", help="the design's name (also the default file name, NAME.toml)")
    p.add_argument("--out", metavar="FILE", help="file to write (default: NAME.toml)")
    p.set_defaults(run=run)


def toml_string(text):
    r"""``text`` as a TOML basic string: quoted, with quotes, backslashes and control characters escaped.

    >>> print(toml_string('a"b'))
    "a\"b"
    """
    return '"' + "".join(_TOML_ESCAPES.get(c, f"\\u{ord(c):04x}" if ord(c) < 0x20 or ord(c) == 0x7f else c)
                         for c in str(text)) + '"'


def template_text(kind, name, file):
    """The template of ``kind`` for a design ``name`` written to ``file``: the name quoted by `toml_string`,
    every user text in a comment on one line."""
    line = '"{name}"'
    if line not in kind.template:
        raise RuntimeError(f"the {kind.name} template has no name = {line} line")
    return kind.template.replace(line, "{name_toml}", 1).format(name=one_line(name), name_toml=toml_string(name),
                                                               file=one_line(os.path.basename(file)))


def _check_loads(kind, text, target):
    """The template as a design of its kind, or an internal error: a template must load as written."""
    from ..design.registry import detect

    try:
        data = parse_design_bytes(text.encode("utf-8"), target)
        found = detect(data)
        found.load(data, Path(target))
    except DesignFileError as exc:
        raise RuntimeError(f"the {kind.name} template does not load ({exc}); nothing was written") from None
    if found.name != kind.name:
        raise RuntimeError(f"the {kind.name} template loads as a {found.name} design")


def _write_new(target, text, default=False):
    """Create ``target`` with ``text``; never replaces anything. A partly written file is removed. ``default``:
    the target is the default NAME.toml (no ``--out`` given), and a message about it says so."""
    option, hint = (("output file", "; it is the default (no --out given): choose another with --out FILE")
                    if default else ("--out", ""))
    try:
        handle = open(target, "x", encoding="utf-8")
    except FileExistsError:
        raise ParameterError(option, f"{one_line(target)} exists; lincoulomb init never overwrites a file"
                                     + hint) from None
    except OSError as exc:
        if exc.errno in _PATH_ERRORS:
            raise ParameterError(option, f"{one_line(target)} {_PATH_ERRORS[exc.errno]}{hint}") from None
        raise OutputError(target, exc.strerror or exc) from None
    try:
        with handle:
            handle.write(text)
    except OSError as exc:
        os.unlink(target)
        raise OutputError(target, exc.strerror or exc) from None


def run(args):
    from ..design.registry import read_design

    Table({"name": args.name}, "", ("name",)).design_name()        # the same rule as in a design file
    kind = _kinds()[args.kind]
    target = args.out if args.out is not None else f"{args.name}.toml"
    if not target.strip():
        raise ParameterError("--out", "is empty; give a file name")
    text = template_text(kind, args.name, target)
    _check_loads(kind, text, target)
    _write_new(target, text, default=args.out is None)
    try:
        read_design(target, kind.name)
    except DesignFileError as exc:
        os.unlink(target)
        raise RuntimeError(f"the written template does not load ({exc}); removed it") from None
    shown = one_line(target)
    print(f"wrote {shown}: {kind.article} {kind.noun} design; edit it, then run "
          f"`lincoulomb {kind.command} {shlex.quote(shown)}`")
    return 0
