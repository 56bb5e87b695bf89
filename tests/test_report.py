import io
import json
import re

import numpy as np
import pytest

import lincoulomb as lc
from lincoulomb.cli import main
from lincoulomb.report import build
from lincoulomb.core.progress import Progress

from conftest import DESIGNS

PAPER = DESIGNS / "natarajan2006.toml"


@pytest.fixture(scope="module")
def paper_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("reports") / "natarajan2006"
    assert main(["report", str(PAPER), "--out", str(out), "--quiet"]) == 0
    return out


def test_report_files_and_numbers(paper_report):
    files = {p.name for p in paper_report.iterdir()}
    assert {"report.md", "report.html", "metrics.json", "response.png", "rootlocus.png"} <= files
    metrics = json.loads((paper_report / "metrics.json").read_text())
    design = lc.load_tether_design(PAPER)
    check = lc.check_design(design).to_dict()
    assert metrics["passed"] is True and metrics["kind"] == "tether"
    assert metrics["check"]["reference_charge_product_C2"] * 1e12 == pytest.approx(-2.07911, abs=5e-6)
    np.testing.assert_allclose(metrics["check"]["closed_loop_poles_nd"], check["closed_loop_poles_nd"])
    assert metrics["rootlocus"]["optimum"]["c2"] == pytest.approx(4.0, abs=1e-6)
    assert metrics["simulation"]["nonlinear"]["final_orbit_ptp_dL_m"] == pytest.approx(0.078, abs=0.005)
    names = [r["name"] for r in metrics["comparison"]]
    assert names[:4] == ["natarajan2006", "natarajan2006-optimum", "natarajan2006-lqr", "natarajan2006-saturated"]
    import hashlib
    assert metrics["design_sha256"] == hashlib.sha256(PAPER.read_bytes()).hexdigest()
    assert set(metrics["software"]) >= {"python", "lincoulomb", "casadi", "control", "osqp", "numpy"}


def test_markdown_references_its_figures_with_captions(paper_report):
    text = (paper_report / "report.md").read_text()
    figures = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", text)
    assert set(figures) == {"response.png", "rootlocus.png", "stability_region.png", "poles.png", "loop.png",
                            "residual.png"}
    for name in figures:
        assert (paper_report / name).read_bytes()[:4] == b"\x89PNG"
        assert re.search(rf"\]\({re.escape(name)}\)\n\n\*[^*]+Look at", text)
    assert "C_{1} > 9" in text and "-2.07911 μC²" in text
    # the loop caption states the Nyquist count the metrics hold, and the open loop's unstable pole
    nyquist = json.loads((paper_report / "metrics.json").read_text())["nyquist"]
    assert nyquist["encirclements"] == -1 and nyquist["closed_loop_unstable"] == 0 and nyquist["consistent"]
    assert "N = −1, so Z = N + P = 0" in text and "+2.508" in text and "P = 1" in text


def test_html_is_self_contained(paper_report):
    page = (paper_report / "report.html").read_text()
    assert not re.search(r"(src|href)\s*=\s*[\"'](?!data:)", page)
    assert "<script" not in page and "@import" not in page
    assert page.count('src="data:image/png;base64,') >= 4      # two figures and the equations


def test_same_design_gives_the_same_metrics(paper_report, tmp_path):
    out = tmp_path / "again"
    assert main(["report", str(PAPER), "--out", str(out), "--quiet"]) == 0
    assert (out / "metrics.json").read_bytes() == (paper_report / "metrics.json").read_bytes()


def test_interrupted_report_keeps_the_previous_one(tmp_path, monkeypatch, capsys):
    out = tmp_path / "rep"
    assert main(["report", str(DESIGNS / "schaub-kim-table1.toml"), "--out", str(out), "--quiet"]) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}

    def boom(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(build, "html_page", boom)
    assert main(["report", str(DESIGNS / "schaub-kim-table1.toml"), "--out", str(out), "--quiet"]) == 130
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]          # no half-built directory left


def test_invariant_and_barycenter_reports(tmp_path):
    out = tmp_path / "inv"
    assert main(["report", str(DESIGNS / "hogan2010-circular.toml"), "--out", str(out), "--quiet"]) == 0
    metrics = json.loads((out / "metrics.json").read_text())
    np.testing.assert_allclose(metrics["charges_uC"], [13.794, -13.794, 2.249], atol=5e-4)    # Table 2
    assert "13.7937" in (out / "report.md").read_text()
    out = tmp_path / "bary"
    assert main(["report", str(DESIGNS / "schaub-kim-table1.toml"), "--out", str(out), "--quiet"]) == 0
    metrics = json.loads((out / "metrics.json").read_text())
    rows = {r["element"]: r for r in metrics["rows"]}
    assert rows["argp"]["dR_m"] == pytest.approx(7.4125e-2, rel=1e-4)                         # Table 2
    assert (out / "fig1_deviations.png").exists()


def test_progress_bar_only_on_a_terminal():
    class Stream(io.StringIO):
        def __init__(self, tty):
            super().__init__()
            self.tty = tty

        def isatty(self):
            return self.tty

    for tty, quiet, drawn in ((True, False, True), (False, False, False), (True, True, False)):
        stream = Stream(tty)
        bar = Progress(3, enabled=False if quiet else None, stream=stream)
        for label in ("a", "b", "c"):
            bar.step(label)
        bar.close()
        assert bool(stream.getvalue()) == drawn
        if drawn:
            assert "/3" in stream.getvalue() and ", c" in stream.getvalue()      # tqdm draws the count and the label


def test_report_bad_input(tmp_path, capsys):
    assert main(["report", str(tmp_path / "missing.toml")]) == 2
    assert main(["report", str(PAPER), str(PAPER), "--out", str(tmp_path / "x")]) == 2
    escaping = PAPER.read_text().replace('"natarajan2006-lqr.toml"', '"../natarajan2006-lqr.toml"')
    bad = tmp_path / "bad.toml"
    bad.write_text(escaping)
    assert main(["report", str(bad), "--out", str(tmp_path / "y"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "report.alternatives" in err and not (tmp_path / "y").exists()


def test_a_missing_alternative_is_a_warning_and_the_report_says_so(tmp_path, capsys):
    """A design file copied elsewhere (without its alternatives) still gets its report."""
    copied = tmp_path / "copy.toml"
    copied.write_text(PAPER.read_text())
    assert main(["report", str(copied), "--out", str(tmp_path / "r"), "--quiet"]) == 0
    err = capsys.readouterr().err
    assert err.count("warning: alternative not compared: natarajan2006-optimum.toml: no such design file") == 1
    text = (tmp_path / "r" / "report.md").read_text()
    assert "**Alternative not compared:** natarajan2006-lqr.toml: no such design file." in text


def test_report_never_replaces_a_directory_that_is_not_a_report(tmp_path, capsys):
    folder = tmp_path / "mine"
    folder.mkdir()
    (folder / "thesis.tex").write_text("precious")
    assert main(["report", str(PAPER), "--out", str(folder), "--quiet"]) == 2
    assert (folder / "thesis.tex").read_text() == "precious"
    assert "was not written by lincoulomb" in capsys.readouterr().err


def _gfm_tables(text):
    """Every table of a Markdown text as GFM parses it: (header cells, [cells of each body row])."""
    from markdown_it import MarkdownIt

    tokens = MarkdownIt("commonmark").enable("table").parse(text)
    tables, current, row = [], None, None
    for tok in tokens:
        if tok.type == "table_open":
            current = {"head": [], "body": []}
        elif tok.type == "tr_open":
            row = []
        elif tok.type in ("th_open", "td_open"):
            row.append(tok.type)
        elif tok.type == "tr_close":
            (current["head"] if row and row[0] == "th_open" else current["body"]).append(len(row))
        elif tok.type == "table_close":
            tables.append(current)
    return tables


def test_report_and_comparison_markdown_are_valid_gfm_tables(paper_report, tmp_path):
    text = (paper_report / "report.md").read_text()
    tables = _gfm_tables(text)
    assert len(tables) == text.count("\n|---")            # every table GFM recognises, and only those
    for table in tables:
        (width,) = table["head"]
        assert table["body"] and all(n == width for n in table["body"])
    assert main(["compare", str(PAPER), "--no-builtin", "--out", str(tmp_path / "c")]) == 0
    (compare_table,) = _gfm_tables((tmp_path / "c" / "compare.md").read_text())
    assert compare_table["head"] == [15] and compare_table["body"] == [15]     # |q| and ∫|δQ| escaped


def test_an_unstable_design_gets_a_report_that_says_why(tmp_path, capsys):
    text = PAPER.read_text().split("[report]")[0].replace("n = 12.0\nalpha = 2.28", "c1 = -200.0\nc2 = -50.0")
    text = text.replace("dL_m = 0.5", "dL_m = -10.0\ndL_dot_m_s = -0.005")
    design = tmp_path / "unstable.toml"
    design.write_text(text)
    assert main(["report", str(design), "--out", str(tmp_path / "r"), "--quiet"]) == 1
    assert capsys.readouterr().err == ""
    md = (tmp_path / "r" / "report.md").read_text()
    assert "**The nonlinear simulation failed:** the craft collided" in md
    assert "The nonlinear simulation failed, so only the linear model is drawn." in md
    row = next(line for line in md.splitlines() if line.startswith("| natarajan2006 |"))
    assert row.split(" | ")[3:5] == ["—", "—"]                     # no margins for an unstable loop
    metrics = json.loads((tmp_path / "r" / "metrics.json").read_text())
    assert metrics["check"]["margins_defined"] is False and metrics["residual_study"] is None
