"""The sdist stands on its own: built without a warning, complete metadata, and what its tests need inside.

It is built as a user or a packager would (setuptools' PEP 517 backend, no build isolation: isolation
would fetch setuptools from an index), unpacked into a temporary folder, and a fast subset of the tests
runs there, on the lincoulomb the sdist holds.
"""

import os
import subprocess
import sys
import tarfile
from email.parser import Parser
from pathlib import Path

import pytest

from conftest import ROOT

setuptools = pytest.importorskip("setuptools", reason="setuptools is not installed (pip install '.[test]')")
if tuple(int(p) for p in setuptools.__version__.split(".")[:2]) < (77, 0):
    pytest.skip(f"setuptools {setuptools.__version__} cannot build an SPDX license expression (needs 77; "
                "pip install '.[test]')", allow_module_level=True)

# What the tests read besides the package: the whole of these folders, less what builds generate.
FOLDERS = ("tests", "designs", "reports", "examples", "docs", "benchmarks")
GENERATED = ("docs/_build/", "docs/reference/api/", "docs/gallery/.*ipynb")
# A fast subset of the suite: Kepler's equation, the templates, the report page, the shipped reports' verdicts
# against the designs, and the hostile-input corpus (its size, and its cases run as a user runs them).
SUBSET = ["tests/test_kepler.py", "tests/test_init.py", "tests/test_report_page.py",
          "tests/test_design_layer.py::test_the_shipped_reports_hold_the_verdict_check_gives",
          "tests/test_hostile.py::test_corpus_size", "tests/test_hostile.py::test_bad_input_subprocess"]


def _generated(relative):
    import re

    return any(re.match(pattern, relative) for pattern in GENERATED)


def _tree_files():
    out = set()
    for folder in FOLDERS:
        for path in (ROOT / folder).rglob("*"):
            relative = path.relative_to(ROOT).as_posix()
            parts = set(path.relative_to(ROOT).parts)
            if (path.is_file() and not parts & {"__pycache__", ".pytest_cache", ".ipynb_checkpoints"}
                    and not _generated(relative)):
                out.add(relative)
    return out


@pytest.fixture(scope="module")
def sdist(tmp_path_factory):
    dist = tmp_path_factory.mktemp("dist")
    build = subprocess.run([sys.executable, "-W", "always", "-c",
                            f"from setuptools import build_meta; print(build_meta.build_sdist({str(dist)!r}))"],
                           cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert build.returncode == 0, build.stderr[-4000:]
    output = build.stdout + build.stderr
    assert "warning" not in output.lower(), [line for line in output.splitlines() if "warn" in line.lower()]
    return dist / build.stdout.strip().splitlines()[-1]


@pytest.fixture(scope="module")
def unpacked(sdist, tmp_path_factory):
    folder = tmp_path_factory.mktemp("unpacked")
    with tarfile.open(sdist) as archive:
        # the "data" filter (no absolute paths, links out of the folder, devices) where this Python has it
        # (3.11.4 on); our own sdist, just built, otherwise
        archive.extractall(folder, **({"filter": "data"} if hasattr(tarfile, "data_filter") else {}))
    (root,) = folder.iterdir()
    return root


def test_the_sdist_holds_what_the_tests_need(sdist):
    with tarfile.open(sdist) as archive:
        names = {name.split("/", 1)[1] for name in archive.getnames() if "/" in name}
    missing = _tree_files() - names
    assert not missing, sorted(missing)[:20]
    assert {"tests/conftest.py", "tests/hostile_cases.py", "tests/run_corpus.py", "designs/natarajan2006.toml",
            "reports/natarajan2006/report.html", "LICENSE", "README.md", "CHANGELOG.md", ".ci/run"} <= names
    assert not [n for n in names if "__pycache__" in n or n.startswith("docs/_build/")]
    assert os.path.getsize(sdist) < 50e6


def test_the_metadata_names_authors_license_classifiers_and_urls(sdist):
    with tarfile.open(sdist) as archive:
        meta = Parser().parsestr(archive.extractfile(f"{Path(sdist).name[:-7]}/PKG-INFO").read().decode())
    assert meta["License-Expression"] == "MIT" and meta["License"] is None
    assert meta["License-File"] == "LICENSE"
    assert meta["Author"] and meta["Maintainer"]
    classifiers = meta.get_all("Classifier")
    assert "Topic :: Scientific/Engineering" in classifiers and "Intended Audience :: Science/Research" in classifiers
    assert "Programming Language :: Python :: 3.11" in classifiers
    assert not [c for c in classifiers if c.startswith("License ::")]   # the SPDX expression says it
    urls = dict(u.split(", ", 1) for u in meta.get_all("Project-URL"))
    assert {"Documentation", "Source", "Changelog"} <= set(urls)
    assert all(u.startswith("https://") for u in urls.values())


def test_one_matplotlib_for_both_installs():
    """`pip install .` and `pip install '.[test]'` (which brings Basilisk, with its own matplotlib cap) must
    resolve the same matplotlib: the main dependency stops where Basilisk's range stops."""
    import importlib.metadata
    import tomllib

    from packaging.requirements import Requirement
    from packaging.version import Version

    ours = next(Requirement(r) for r in tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
                ["dependencies"] if Requirement(r).name == "matplotlib").specifier
    try:
        theirs = next(Requirement(r) for r in importlib.metadata.requires("bsk") or []
                      if Requirement(r).name == "matplotlib").specifier
    except importlib.metadata.PackageNotFoundError:
        pytest.skip("Basilisk (bsk) is not installed: its matplotlib range is unknown here")
    cap = max((Version(s.version) for s in theirs if s.operator in ("<", "<=")), default=None)
    if cap is None:
        assert not [s for s in ours if s.operator in ("<", "<=")], "a cap that Basilisk no longer needs"
        return
    assert not ours.contains(f"{cap.major}.{cap.minor + 1}.0"), (str(ours), str(theirs))
    installed = importlib.metadata.version("matplotlib")
    assert ours.contains(installed) and theirs.contains(installed)


def test_a_fast_subset_of_the_tests_runs_in_the_unpacked_sdist(unpacked):
    where = subprocess.run([sys.executable, "-c", "import lincoulomb; print(lincoulomb.__file__)"], cwd=unpacked,
                           capture_output=True, text=True, check=True).stdout.strip()
    assert Path(where).is_relative_to(unpacked), where          # the sdist's lincoulomb, not the installed one
    run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *SUBSET], cwd=unpacked,
                         capture_output=True, text=True, timeout=900)
    assert run.returncode == 0, run.stdout[-4000:] + run.stderr[-2000:]
    summary = run.stdout.strip().splitlines()[-1]
    assert " passed" in summary and "failed" not in summary and "error" not in summary, summary
