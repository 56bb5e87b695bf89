"""What reaches a terminal, a Markdown file or stderr from a user's text: escaped, literal, one line."""

import io

import pytest

from lincoulomb.core.progress import Progress
from lincoulomb.core.text import markdown_text, one_line, terminal_text

HOSTILE = "bad\x1b[2J\x1b[31mRED\x07 \x1b]0;pwned\x07 a\rb \u202eevil"


def test_one_line_and_terminal_text_escape_every_control_character():
    assert one_line(HOSTILE) == "bad\\x1b[2J\\x1b[31mRED\\x07 \\x1b]0;pwned\\x07 a\\rb \\u202eevil"
    assert terminal_text(HOSTILE + "\nnext\tline") == one_line(HOSTILE) + "\nnext\tline"
    assert one_line("plain μC² — ok") == "plain μC² — ok"


def test_the_progress_bar_shows_a_file_name_escaped():
    stream = io.StringIO()
    bar = Progress(2, enabled=True, stream=stream, desc="check")
    bar(HOSTILE + ".toml")
    bar.warn("alternative not compared: " + HOSTILE)
    bar.close()
    text = stream.getvalue()
    assert "bad\\x1b[2J" in text and "\\x07" in text
    assert "\x1b[2J" not in text and "\x07" not in text and "\u202e" not in text


@pytest.mark.parametrize("name", ["[click](javascript:alert(1))", "![t](x.png)", "**bold** _x_ #h", "`code`",
                                  "~~gone~~", "$x^2$", "<img src=x>", "&amp;"])
def test_markdown_text_is_literal_as_github_renders_it(name):
    from markdown_it import MarkdownIt

    tokens = MarkdownIt("commonmark").enable("table").enable("strikethrough").parse(markdown_text(name))
    (inline,) = [t for t in tokens if t.type == "inline"]
    assert [c.type for c in inline.children] == ["text"] and inline.children[0].content == name


def test_casadi_messages_are_kept_off_stderr_and_other_text_passes(capsys):
    """CasADi prints through sys.stderr a fragment at a time; the command line's stderr drops the message."""
    import sys

    from lincoulomb.cli.streams import guarded_streams

    with guarded_streams():
        for fragment in ("CasADi - ", "2026-12-22 11:42:20", " WARNING(\"", "KeyboardInterruptException", "\") [",
                         ".../ipopt_nlp.cpp:95", "]\n"):
            sys.stderr.write(fragment)
        sys.stderr.write("lincoulomb report: interrupted\n")
        print("wrote x to out\x1b[2J")
    captured = capsys.readouterr()
    assert captured.err == "lincoulomb report: interrupted\n"
    assert captured.out == "wrote x to out\\x1b[2J\n"
