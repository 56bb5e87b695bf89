"""The example notebooks run top to bottom in a fresh Jupyter kernel, and their figures display as images.

A figure is a matplotlib `Figure` made without pyplot: with no backend to show it, Jupyter would print
``<Figure size ... with N Axes>`` unless the figure offers its PNG itself (`_repr_png_`). No cell uses
a magic, so what shows here shows in a user's notebook.
"""

import base64
import re

import pytest

from conftest import ROOT

nbformat = pytest.importorskip("nbformat", reason="nbformat is not installed (pip install '.[test]')")
nbclient = pytest.importorskip("nbclient", reason="nbclient is not installed (pip install '.[test]')")

EXAMPLES = ROOT / "examples"
NOTEBOOKS = sorted(EXAMPLES.glob("*.ipynb"))


def test_there_are_example_notebooks():
    assert len(NOTEBOOKS) >= 3, NOTEBOOKS


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_runs_and_shows_its_figures(path):
    notebook = nbformat.read(path, as_version=4)
    assert not any(line.lstrip().startswith(("%", "!")) for cell in notebook.cells if cell.cell_type == "code"
                   for line in cell.source.splitlines()), "a magic or a shell escape"
    assert all(not cell.get("outputs") for cell in notebook.cells), "shipped with outputs: strip them"
    client = nbclient.NotebookClient(notebook, timeout=600, kernel_name="python3",
                                     resources={"metadata": {"path": str(EXAMPLES)}})
    client.execute()                                    # raises CellExecutionError, with the cell, on any error
    images = 0
    for cell in notebook.cells:
        for output in cell.get("outputs", []):
            assert output.output_type != "error"
            data = output.get("data", {})
            if data.get("text/plain", "").startswith("<Figure size"):
                assert "image/png" in data, f"a figure shown as text only: {cell.source}"
            if "image/png" in data:
                assert base64.b64decode(data["image/png"])[:8] == b"\x89PNG\r\n\x1a\n"
                images += 1
    # a cell whose value is a figure: its last line calls a *_figure function or picks from a dict of figures
    figure_cells = [c for c in notebook.cells
                    if c.cell_type == "code" and re.search(r"_figure\(|figures\[", c.source.splitlines()[-1])]
    assert figure_cells and images == len(figure_cells)
