"""Render a `Report` as GitHub Markdown (figures beside it) and as self-contained HTML.

The HTML embeds every figure and equation as a base64 PNG (equations drawn with
matplotlib's mathtext) and has its style inline: it opens offline and fetches nothing.
"""

import base64
import html
import io
import re

from matplotlib import mathtext

from ..core.document import Equation, Figure, Table
from ..core.fmt import markdown_table
from ..core.text import markdown_text

__all__ = ["markdown", "html_page", "equation_png"]


#: The markup a report's text may carry, as `html_page` renders it: code spans and bold; the rest is literal.
_MARKUP = re.compile(r"(`[^`]+`|\*\*[^*]+\*\*)")


def _md_text(text):
    """Text as literal GitHub Markdown but for its code spans and bold (the markup `html_page` renders): no link,
    image, emphasis, heading, raw HTML tag or entity can come from it, whatever user text (a design's name, a
    file name) it holds."""
    out = []
    for k, part in enumerate(_MARKUP.split(str(text))):
        if k % 2 == 0:
            out.append(markdown_text(part))
        elif part.startswith("`"):
            out.append(part)
        else:
            out.append(f"**{markdown_text(part[2:-2])}**")
    return "".join(out)


def _md_cell(value):
    return markdown_text(value, html=False, line_start=False) if isinstance(value, str) else value


def markdown(report):
    """Markdown text of the report; figures are referenced by file name."""
    out = [f"# {_md_text(report.title)}", ""]
    out += [f"- {_md_text(line)}" for line in report.provenance] + [""]
    for section in report.sections:
        out += [f"## {_md_text(section.title)}", ""]
        for block in section.blocks:
            if isinstance(block, Figure):
                out += [f"![{block.name}]({block.name})", "", f"*{_md_text(block.caption)}*", ""]
            elif isinstance(block, Table):
                out += [markdown_table([_md_cell(h) for h in block.headers],
                                       [[_md_cell(c) for c in row] for row in block.rows])]
            elif isinstance(block, Equation):
                out += ["$$", block.latex, "$$", ""]
            else:
                out += [_md_text(block), ""]
    return "\n".join(out).rstrip() + "\n"


def equation_png(latex, dpi=110):
    """PNG bytes of one equation drawn by matplotlib's mathtext."""
    buffer = io.BytesIO()
    mathtext.math_to_image(f"${latex}$", buffer, dpi=dpi, format="png")
    return buffer.getvalue()


def _inline(text):
    text = html.escape(str(text))
    text = re.sub(r"`([^`]+)`", r"<code>\1</code>", text)
    return re.sub(r"\*\*([^*]+)\*\*", r"<strong>\1</strong>", text)


def _img(png, alt):
    data = base64.b64encode(png).decode("ascii")
    return f'<img src="data:image/png;base64,{data}" alt="{html.escape(alt)}">'


STYLE = """body{font-family:system-ui,-apple-system,Segoe UI,Helvetica,Arial,sans-serif;max-width:1100px;
margin:2em auto;padding:0 1em;color:#222;line-height:1.45}h1{border-bottom:2px solid #ccc}
h2{border-bottom:1px solid #ddd;margin-top:2em}table{border-collapse:collapse;margin:1em 0;font-size:.9em}
td,th{border:1px solid #ccc;padding:.3em .6em;text-align:left}th{background:#f3f3f3}
figure{margin:1.5em 0}figure img{max-width:100%}figcaption{font-style:italic;color:#444}
.eq{margin:1em 2em}code{background:#f4f4f4;padding:0 .2em}"""


def html_page(report):
    """A self-contained HTML page of the report."""
    parts = ["<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
             f"<title>{html.escape(report.title)}</title><style>{STYLE}</style></head><body>",
             f"<h1>{html.escape(report.title)}</h1>", "<ul>"]
    parts += [f"<li>{_inline(line)}</li>" for line in report.provenance]
    parts.append("</ul>")
    for section in report.sections:
        parts.append(f"<h2>{html.escape(section.title)}</h2>")
        for block in section.blocks:
            if isinstance(block, Figure):
                parts.append(f"<figure>{_img(block.png, block.name)}<figcaption>{_inline(block.caption)}"
                             "</figcaption></figure>")
            elif isinstance(block, Table):
                parts.append("<table><tr>" + "".join(f"<th>{_inline(h)}</th>" for h in block.headers) + "</tr>")
                parts += ["<tr>" + "".join(f"<td>{_inline(c)}</td>" for c in row) + "</tr>" for row in block.rows]
                parts.append("</table>")
            elif isinstance(block, Equation):
                parts.append(f'<div class="eq">{_img(equation_png(block.latex), block.latex)}</div>')
            else:
                parts.append(f"<p>{_inline(block)}</p>")
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"
