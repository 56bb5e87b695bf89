"""The documentation site builds offline with warnings as errors, every example notebook executed in it.

The build is the one docs/README.md gives (``sphinx-build -W -b html docs docs/_build/html``), into a
temporary folder; link checks are off (no network). The pages generated from lincoulomb itself are
checked against it: every command of the parser, every design kind, the API of the public names.
"""

import re
import subprocess
import sys

import pytest

from conftest import ROOT

pytest.importorskip("sphinx", reason="Sphinx is not installed (pip install '.[docs]' or '.[test]')")
pytest.importorskip("myst_nb", reason="myst-nb is not installed (pip install '.[docs]' or '.[test]')")
pytest.importorskip("furo", reason="furo is not installed (pip install '.[docs]' or '.[test]')")


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("docs")
    out = tmp / "html"
    run = subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html",
                          "-d", str(tmp / "doctrees"), str(ROOT / "docs"), str(out)],
                         capture_output=True, text=True, timeout=900)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-6000:]
    return out


def test_every_example_notebook_is_executed_with_its_figures(site):
    notebooks = sorted((ROOT / "examples").glob("*.ipynb"))
    assert notebooks
    for notebook in notebooks:
        page = (site / "gallery" / f"{notebook.stem}.html").read_text(encoding="utf-8")
        images = re.findall(r'<img[^>]+src="\.\./_images/([^"]+\.png)"', page)
        assert images, notebook.name
        for name in images:
            assert (site / "_images" / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert "Traceback" not in page and "Error" not in re.sub(r"<[^>]+>", "", page).split("Examples")[0]


def test_the_cli_reference_has_every_command(site):
    from lincoulomb.cli import build_parser

    page = (site / "reference" / "cli.html").read_text(encoding="utf-8")
    commands = [a for a in build_parser()._actions if a.__class__.__name__ == "_SubParsersAction"][0].choices
    assert len(commands) >= 10
    for name, parser in commands.items():
        assert f'id="cli-{name}"' in page, name
        for action in parser._actions:
            for option in action.option_strings:
                if option not in ("-h", "--help"):
                    assert option in page, (name, option)


def test_the_design_file_reference_has_every_kind_and_its_template(site):
    from lincoulomb.design import KINDS

    page = (site / "reference" / "design-files.html").read_text(encoding="utf-8")
    text = re.sub(r"<[^>]+>", "", page)
    for kind in KINDS:
        assert f'id="kind-{kind.name}"' in page, kind.name
        first_key = next(line for line in kind.template.splitlines() if line.startswith("name ="))
        assert first_key.split("#")[0].split("=")[0].strip() in text
    assert "unknown key; did you mean" in text                 # a bad file, run through the loader


def test_the_api_reference_documents_the_public_names(site):
    import lincoulomb as lc

    pages = "".join(p.read_text(encoding="utf-8") for p in (site / "reference" / "api").glob("*.html"))
    for name in ("TwoCraftFormation", "PDLaw", "TetherDesign", "routh_array", "check_design"):
        obj = getattr(lc, name)
        assert f'id="{obj.__module__}.{obj.__qualname__}"' in pages, name


def test_the_site_fetches_nothing_but_mathjax(site):
    """Theme, styles, scripts, search and figures are local; the docstrings' equations render with MathJax,
    which a page with math loads from its CDN when it is viewed (Sphinx's default)."""
    external = set()
    for page in site.rglob("*.html"):
        external |= set(re.findall(r'<(?:script|link|img)[^>]+(?:src|href)="((?:https?:)?//[^"]+)"',
                                   page.read_text(encoding="utf-8")))
    assert len(external) <= 1 and all(re.match(r"https://cdn\.jsdelivr\.net/npm/mathjax@\d+/", url)
                                       for url in external), external
