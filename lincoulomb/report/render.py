"""Render a `Report` as GitHub Markdown (figures beside it) and as self-contained HTML.

The HTML embeds every figure and equation as a base64 PNG (equations drawn with
matplotlib's mathtext) and has its style inline: it opens offline and fetches nothing.
"""

import base64
import html
import io
import re

from matplotlib import mathtext

from ..core.fmt import markdown_table
from ..core.document import Equation, Figure, Table

__all__ = ["markdown", "html_page", "equation_png"]


def _md_text(text):
    """Text safe in GitHub Markdown: no raw HTML tag, comment or entity can come from it (user text included)."""
    text = re.sub(r"&(?=#?\w+;)", "&amp;", str(text))
    return re.sub(r"<(?=[A-Za-z/!?])", "&lt;", text)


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
                out += [markdown_table(block.headers, block.rows)]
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
