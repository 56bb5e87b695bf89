"""Pages of the documentation generated from lincoulomb itself, so that they cannot drift from it.

Directives:

``lincoulomb-readme-commands``
    The README's ``sh`` blocks (the install-and-report and the install-and-test commands), as `.ci/run`
    reads them.
``lincoulomb-cli``
    Every command of ``lincoulomb.cli.build_parser()``: its description, usage and arguments.
``lincoulomb-design-kinds``
    Every kind of ``lincoulomb.design.KINDS``: its commented template (every key, unit and default), the keys
    its loader accepts per section (recorded from the loader while it reads the template), the documented
    ranges (the loaders' ``BOUNDS``), and what ``lincoulomb check`` prints about a few bad files, run while
    the page is built.
``lincoulomb-exports``
    The names a package exports, each linked to where it is defined, with the first line of its docstring.

And two autodoc hooks: the docstrings write ``|x|`` for an absolute value, as text, where reStructuredText
would read a substitution, so bars are escaped outside code; and only lincoulomb's own members are
documented (a matplotlib `Figure` subclass would otherwise document matplotlib's generated ``set``).
"""

from __future__ import annotations

import argparse
import importlib
import inspect
import re
import tempfile
from pathlib import Path

from docutils import nodes
from docutils.parsers.rst import directives
from sphinx.util.docutils import SphinxDirective

ROOT = Path(__file__).resolve().parents[2]


def _paragraph(text):
    """A paragraph of plain text in which `code` spans become literals."""
    para = nodes.paragraph()
    for i, piece in enumerate(re.split(r"`([^`]+)`", text)):
        if piece:
            para += nodes.literal(piece, piece) if i % 2 else nodes.Text(piece)
    return para


def _section(directive, title, anchor):
    section = nodes.section(ids=[nodes.make_id(anchor)], names=[nodes.fully_normalize_name(anchor)])
    section += nodes.title(title, title)
    directive.state.document.note_implicit_target(section, section)
    return section


def _literal(text, language="text"):
    block = nodes.literal_block(text, text)
    block["language"] = language
    return block


def _table(headers, rows, widths=None):
    """A docutils table of text cells (`code` spans become literals)."""
    table = nodes.table()
    group = nodes.tgroup(cols=len(headers))
    table += group
    for width in widths or [1] * len(headers):
        group += nodes.colspec(colwidth=width)
    head = nodes.thead()
    group += head
    body = nodes.tbody()
    group += body
    for target, cells in ((head, [headers]), (body, rows)):
        for cells_of_row in cells:
            row = nodes.row()
            for cell in cells_of_row:
                entry = nodes.entry()
                entry += _paragraph(str(cell))
                row += entry
            target += row
    return table


class ReadmeCommands(SphinxDirective):
    """The README's ``sh`` code blocks, in order, each as a console block."""

    def run(self):
        readme = ROOT / "README.md"
        self.env.note_dependency(str(readme))
        blocks = re.findall(r"^```sh\n(.*?)^```$", readme.read_text(encoding="utf-8"), flags=re.S | re.M)
        if len(blocks) < 2:
            raise self.error("README.md has fewer than two ```sh blocks")
        return [_literal(block.rstrip("\n"), "sh") for block in blocks]


def _subcommands(parser):
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            yield from action.choices.items()


def _usage(parser):
    formatter = parser.formatter_class(prog=parser.prog, width=88)
    formatter.add_usage(parser.usage, parser._actions, parser._mutually_exclusive_groups)
    return formatter.format_help().strip()


def _argument_rows(parser):
    formatter = parser.formatter_class(prog=parser.prog, width=88)
    rows = []
    for action in parser._actions:
        if action.help == argparse.SUPPRESS or isinstance(action, argparse._HelpAction):
            continue
        if action.option_strings:
            names = ", ".join(action.option_strings)
            if action.nargs != 0:
                names += " " + formatter._format_args(action, formatter._get_default_metavar_for_optional(action))
        else:
            names = formatter._format_args(action, formatter._get_default_metavar_for_positional(action))
        text = formatter._expand_help(action) if action.help else ""
        if action.choices and not isinstance(action, argparse._SubParsersAction):
            text += f" (one of: {', '.join(f'`{c}`' for c in action.choices)})"
        rows.append((f"`{names}`", text))
    return rows


class CliReference(SphinxDirective):
    """Every command of the ``lincoulomb`` parser: description, usage, arguments."""

    def run(self):
        from lincoulomb.cli import build_parser

        parser = build_parser()
        out = [_paragraph(parser.description or ""), _literal(_usage(parser), "text")]
        for name, sub in _subcommands(parser):
            section = _section(self, f"lincoulomb {name}", f"cli-{name}")
            section += _paragraph(sub.description or "")
            section += _literal(_usage(sub), "text")
            rows = _argument_rows(sub)
            if rows:
                section += _table(("argument", "meaning"), rows, widths=[2, 5])
            if sub.epilog:
                section += _paragraph(sub.epilog)
            out.append(section)
        return out


_BOUNDS = {"tether": ["lincoulomb.tether.designfile", "lincoulomb.robust.designfile", "lincoulomb.actuator.designfile"]}

# Bad files, each a change to the kind's template: the page shows what the loader says about them.
_BAD = {
    "tether": [("an unknown key", lambda t: t.replace("[formation]\n", "[formation]\nmass_kg = 150.0\n", 1)),
               ("a value out of range", lambda t: t.replace("masses_kg = [150.0, 150.0]", "masses_kg = [150.0, 0.0]")),
               ("a missing section", lambda t: re.sub(r"\n\[simulation\].*?(?=\n\[)", "\n", t, count=1, flags=re.S))],
    "invariant": [("a value out of range", lambda t: t.replace("period_s = 14400.0", "period_s = -1.0"))],
    "trio": [("a list of the wrong length", lambda t: t.replace("separations_m = [25.0, 25.0]",
                                                                "separations_m = [25.0]"))],
    "tractor": [("voltages of the same sign", lambda t: t.replace("debris_voltage_kV = -20.0",
                                                                  "debris_voltage_kV = 20.0"))],
    "barycenter": [("a value out of range", lambda t: t.replace("e = 9.0e-4", "e = 1.5"))],
}


def _accepted_keys(kind):
    """(section, required, keys) of every table the kind's loader reads, recorded while it loads the template.

    The loader declares each table's keys as it reads it (`lincoulomb.core.designfile.Table`); a section the
    file leaves out is still asked for, with its keys, so the template's load lists them all.
    """
    from lincoulomb.core.designfile import Table
    from lincoulomb.design import load_design

    seen = []
    init, table = Table.__init__, Table.table

    def recording_init(self, data, prefix="", keys=()):
        if not prefix:
            seen.append(("(top level)", True, tuple(keys)))
        init(self, data, prefix, keys)

    def recording_table(self, name, keys, required=False):
        seen.append((f"[{self.key(name)}]", required, tuple(keys)))
        return table(self, name, keys, required)

    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "my-design.toml"
        path.write_text(kind.template.format(name="my-design", file="my-design.toml"), encoding="utf-8")
        Table.__init__, Table.table = recording_init, recording_table
        try:
            load_design(path, kind.name)
        finally:
            Table.__init__, Table.table = init, table
    out = []
    for entry in seen:
        if entry not in out:
            out.append(entry)
    return out


def _bad_file_messages(kind):
    """(what is wrong, what ``lincoulomb check`` prints) for the bad files of a kind, run while the page is built."""
    import contextlib
    import io

    from lincoulomb.cli import main

    good = kind.template.format(name="my-design", file="my-design.toml")
    out = []
    with tempfile.TemporaryDirectory() as folder:
        for what, change in _BAD.get(kind.name, []):
            bad = change(good)
            if bad == good:
                raise RuntimeError(f"the {kind.name} template changed: the bad file '{what}' no longer applies")
            path = Path(folder) / "my-design.toml"
            path.write_text(bad, encoding="utf-8")
            stderr = io.StringIO()
            with contextlib.redirect_stderr(stderr), contextlib.redirect_stdout(io.StringIO()):
                status = main(["check", str(path)])
            if status != 2:
                raise RuntimeError(f"lincoulomb check exited {status}, not 2, on a {kind.name} file with {what}")
            out.append((what, stderr.getvalue().strip().replace(folder + "/", "")))
    return out


def _bound(value):
    """A range limit as the loader states it: a number (shortest exact form) or a phrase; blank for none."""
    if value is None:
        return ""
    if isinstance(value, float):
        return f"{value:.10g}"
    return str(value)


class DesignKinds(SphinxDirective):
    """One section per design kind: template, keys, ranges and error messages, all from the loaders."""

    def run(self):
        from lincoulomb.design import KINDS

        out = []
        for kind in KINDS:
            section = _section(self, f"{kind.noun.capitalize()} (kind {kind.name})", f"kind-{kind.name}")
            section += _paragraph(f"Written by `lincoulomb init {kind.name} NAME`; run by `lincoulomb {kind.command}`"
                                  f" and `lincoulomb report`. The template, with every key, its unit and its default "
                                  f"(optional keys commented out at their defaults):")
            section += _literal(kind.template.format(name="my-design", file="my-design.toml").rstrip(), "toml")
            keys = [(where, "required" if required else "optional", ", ".join(f"`{k}`" for k in names))
                    for where, required, names in _accepted_keys(kind)]
            section += _paragraph("The keys the loader accepts, per section, as it declares them while it reads "
                                  "the template (any other key is an error that names it):")
            section += _table(("section", "", "keys"), keys, widths=[2, 1, 6])
            bounds = {}
            for module in _BOUNDS.get(kind.name, []):
                bounds.update(getattr(importlib.import_module(module), "BOUNDS"))
            if bounds:
                section += _paragraph("The documented range of the numeric keys (inclusive):")
                section += _table(("key", "from", "to"), [(f"`{key}`", _bound(lo), _bound(hi))
                                                          for key, (lo, hi) in bounds.items()], widths=[3, 2, 2])
            messages = _bad_file_messages(kind)
            if messages:
                section += _paragraph("What `lincoulomb check my-design.toml` prints about a bad file (each the "
                                      "template with one change; it exits with status 2, as every command does):")
                section += _table(("the file has", "message"), [(w, f"`{m}`") for w, m in messages], widths=[1, 4])
            out.append(section)
        return out


class Exports(SphinxDirective):
    """The public names of a package, each linked to its definition."""

    required_arguments = 1
    option_spec = {"exclude": directives.unchanged}

    def run(self):
        package = importlib.import_module(self.arguments[0])
        exclude = set((self.options.get("exclude") or "").split())
        rows = []
        for name in getattr(package, "__all__", ()):
            if name in exclude:
                continue
            obj = getattr(package, name)
            module = getattr(obj, "__module__", None)
            if inspect.isclass(obj) or inspect.isfunction(obj):
                target = f"{module}.{obj.__qualname__}"
                role = "py:class" if inspect.isclass(obj) else "py:func"
                doc = (inspect.getdoc(obj) or "").split("\n\n")[0].replace("\n", " ")
                rows.append((name, role, target, doc))
            else:
                rows.append((name, None, None, type(obj).__name__))
        if not rows:
            return []
        table = _table(("name", "what it is"), [("", "") for _ in rows], widths=[2, 5])
        body = table[0][-1]
        for row, (name, role, target, doc) in zip(body.children, rows):
            name_cell, doc_cell = row.children
            name_cell.children, doc_cell.children = [], []
            para = nodes.paragraph()
            if role:
                refs, messages = self.state.inline_text(f":{role}:`{name} <{target}>`", self.lineno)
                para += refs
                para += messages
            else:
                para += nodes.literal(name, name)
            name_cell += para
            lines = [doc]
            _escape_bars(lines)                          # the first line of a docstring, as autodoc reads it
            text, messages = self.state.inline_text(lines[0], self.lineno)
            doc_para = nodes.paragraph()
            doc_para += text
            doc_para += messages
            doc_cell += doc_para
        return [table]


_SPANS = re.compile(r"(``.+?``|`[^`]+`)")


def _escape_bars(lines):
    """Escape every ``|`` outside inline code, doctests and literal blocks (in place): ``|q|`` is |q|, the
    bars of an absolute value may be on two lines, and an escaped lone bar is just a bar."""
    literal_indent = None          # indentation of the paragraph that opened a literal block with "::"
    doctest = False
    for i, line in enumerate(lines):
        stripped = line.lstrip()
        indent = len(line) - len(stripped)
        if not stripped:
            doctest = False
            continue
        if literal_indent is not None:
            if indent > literal_indent:
                continue
            literal_indent = None
        if stripped.startswith(">>>") or doctest:
            doctest = True
            continue
        pieces = _SPANS.split(line)
        lines[i] = "".join(p if k % 2 else re.sub(r"(?<!\\)\|", r"\\|", p) for k, p in enumerate(pieces))
        if line.rstrip().endswith("::"):
            literal_indent = indent


def _process_docstring(app, what, name, obj, options, lines):
    _escape_bars(lines)


def _skip_foreign_member(app, what, name, obj, skip, options):
    module = getattr(obj, "__module__", None)
    if what == "class" and isinstance(module, str) and not module.startswith("lincoulomb"):
        return True
    return None


def setup(app):
    app.connect("autodoc-process-docstring", _process_docstring)
    app.connect("autodoc-skip-member", _skip_foreign_member)
    app.add_directive("lincoulomb-readme-commands", ReadmeCommands)
    app.add_directive("lincoulomb-cli", CliReference)
    app.add_directive("lincoulomb-design-kinds", DesignKinds)
    app.add_directive("lincoulomb-exports", Exports)
    return {"parallel_read_safe": True, "parallel_write_safe": True, "version": "1"}
