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
from ..core.text import markdown_line_starts, markdown_text

__all__ = ["markdown", "html_page", "equation_png"]


#: The markup a report's text may carry, as `html_page` renders it: code spans and bold; the rest is literal.
_CODE = re.compile(r"(`[^`]+`)")
_BOLD = re.compile(r"(\*\*[^*]+\*\*)")


def _user_texts(report):
    """What the user wrote that a report's text may quote: the design's name and file name, the names of the
    designs it is compared with (longest first)."""
    metrics = report.metrics if isinstance(report.metrics, dict) else {}
    texts = {metrics.get("design"), metrics.get("design_file")}
    rows = metrics.get("comparison")
    if isinstance(rows, list):
        texts |= {row.get("name") for row in rows if isinstance(row, dict)}
    return sorted((t for t in texts if isinstance(t, str) and t), key=len, reverse=True)


def _md_text(text, user=()):
    """Text as literal GitHub Markdown but for its code spans and bold (the markup `html_page` renders): no link,
    image, emphasis, heading, raw HTML tag or entity can come from it; the ``user`` texts in it (a design's name,
    a file name) are literal even where they look like bold or code."""
    quoted = re.compile("(" + "|".join(re.escape(t) for t in user) + ")") if user else None
    out = []
    for k, part in enumerate(_CODE.split(str(text))):
        if k % 2:
            out.append(part)                    # a code span: literal as it stands
            continue
        pieces = quoted.split(part) if quoted is not None else [part]
        for j, piece in enumerate(pieces):
            out.append(_literal(piece) if j % 2 else _md_bold(piece))
    return markdown_line_starts("".join(out))


def _literal(text):
    return markdown_text(text, line_start=False)


def _md_bold(text):
    return "".join(f"**{_literal(p[2:-2])}**" if k % 2 else _literal(p) for k, p in enumerate(_BOLD.split(text)))


def _md_cell(value):
    return markdown_text(value, html=False, line_start=False) if isinstance(value, str) else value


def markdown(report):
    """Markdown text of the report; figures are referenced by file name."""
    user = _user_texts(report)
    out = [f"# {markdown_text(report.title)}", ""]
    out += [f"- {_md_text(line, user)}" for line in report.provenance] + [""]
    for section in report.sections:
        out += [f"## {markdown_text(section.title)}", ""]
        for block in section.blocks:
            if isinstance(block, Figure):
                out += [f"![{block.name}]({block.name})", "", f"*{_md_text(block.caption, user)}*", ""]
            elif isinstance(block, Table):
                out += [markdown_table([_md_cell(h) for h in block.headers],
                                       [[_md_cell(c) for c in row] for row in block.rows])]
            elif isinstance(block, Equation):
                out += ["$$", block.latex, "$$", ""]
            else:
                out += [_md_text(block, user), ""]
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
margin:2em auto;padding:0 1em;color:#222;line-height:1.45;overflow-wrap:anywhere}h1{border-bottom:2px solid #ccc}
h2{border-bottom:1px solid #ddd;margin-top:2em}.table{overflow-x:auto;margin:1em 0}
table{border-collapse:collapse;font-size:.9em;overflow-wrap:normal}
td,th{border:1px solid #ccc;padding:.3em .6em;text-align:left;vertical-align:top}th{background:#f3f3f3}
figure{margin:1.5em 0}figure img{display:block;max-width:100%;height:auto}figcaption{font-style:italic;color:#444}
.eq{margin:1em 0 1em 2em;overflow-x:auto}code{background:#f4f4f4;padding:0 .2em}
@media (max-width:600px){body{margin:1em auto;padding:0 .75em}h1{font-size:1.6em}h2{font-size:1.3em}
.eq{margin-left:.5em}td,th{padding:.25em .4em}}
@media print{body{max-width:none;margin:0;padding:0;font-size:10pt;color:#000}h1,h2{break-after:avoid}
figure,.eq,tr{break-inside:avoid}.table,.eq{overflow:visible}table{font-size:8.5pt}
th{background:none}code{background:none}@page{margin:1.5cm}}"""


def _plain(text):
    """Paragraph text without its `code` and **bold** marks: the text of an image's alt attribute."""
    return re.sub(r"\*\*([^*]+)\*\*", r"\1", re.sub(r"`([^`]+)`", r"\1", str(text)))


def html_page(report):
    """A self-contained HTML page of the report."""
    parts = ["<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
             '<meta name="viewport" content="width=device-width, initial-scale=1">',
             f"<title>{html.escape(report.title)}</title><style>{STYLE}</style></head><body>",
             f"<h1>{html.escape(report.title)}</h1>", "<ul>"]
    parts += [f"<li>{_inline(line)}</li>" for line in report.provenance]
    parts.append("</ul>")
    for section in report.sections:
        parts.append(f"<h2>{html.escape(section.title)}</h2>")
        for block in section.blocks:
            if isinstance(block, Figure):
                parts.append(f"<figure>{_img(block.png, _plain(block.caption))}<figcaption>{_inline(block.caption)}"
                             "</figcaption></figure>")
            elif isinstance(block, Table):
                parts.append('<div class="table"><table><tr>' + "".join(f"<th>{_inline(h)}</th>" for h in block.headers)
                             + "</tr>")
                parts += ["<tr>" + "".join(f"<td>{_inline(c)}</td>" for c in row) + "</tr>" for row in block.rows]
                parts.append("</table></div>")
            elif isinstance(block, Equation):
                parts.append(f'<div class="eq">{_img(equation_png(block.latex), block.latex)}</div>')
            else:
                parts.append(f"<p>{_inline(block)}</p>")
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"
