"""report.html as a page: viewport, captions as alt texts, tables in their own scroll box, a print style."""

import re

from lincoulomb.core.document import Equation, Figure, Report, Section, Table
from lincoulomb.core.figures import new_figure
from lincoulomb.report.render import html_page


def wide_report():
    """A report with what makes a page too wide on a phone: many columns, a long token, an equation, a figure."""
    fig = new_figure(figsize=(11.0, 4.0))
    fig.add_subplot().plot([0, 1, 2], [0, 1, 4])
    columns = [f"column {i} [unit]" for i in range(14)]
    section = Section("Results").add(
        "A paragraph with `code` and **bold**, and a long token `" + "0123456789abcdef" * 4 + "`.",
        Table(tuple(columns), tuple(tuple(f"{-1.23456789e-4 * (i + j):.6e}" for i in range(14)) for j in range(3))),
        Equation(r"\lambda^{4} + C_{2} \lambda^{3} + \left(C_{1} - 2\right) \lambda^{2} + 3 C_{2} \lambda"
                 r" + 3 \left(C_{1} - 9\right) + \frac{a}{b} + \frac{c}{d} + \frac{e}{f} = 0"),
        Figure("wide.png", fig, "A wide figure with `code` and **bold** in its caption: look at the parabola."))
    return Report("Design report: wide", ["design file `wide.toml`", "verdict: **PASSED**"], [section], {})


def test_the_page_has_a_viewport_and_a_print_style():
    page = html_page(wide_report())
    assert '<meta name="viewport" content="width=device-width, initial-scale=1">' in page
    assert "@media print" in page and "@media (max-width:600px)" in page


def test_alt_texts_are_the_captions():
    page = html_page(wide_report())
    alts = re.findall(r'<figure><img src="data:image/png;base64,[^"]+" alt="([^"]*)">', page)
    assert alts == ["A wide figure with code and bold in its caption: look at the parabola."]
    assert "wide.png" not in page


def test_tables_scroll_inside_their_own_box():
    page = html_page(wide_report())
    assert page.count('<div class="table"><table>') == page.count("<table>") == 1
    assert re.search(r"\.table\{overflow-x:auto", page)
    assert re.search(r"figure img\{[^}]*max-width:100%", page)


def test_the_page_stays_self_contained():
    page = html_page(wide_report())
    assert not re.search(r"(src|href)\s*=\s*[\"'](?!data:)", page)
    assert "<script" not in page and "@import" not in page and "url(" not in page
