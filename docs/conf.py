"""Sphinx configuration of lincoulomb's documentation (build: ``sphinx-build -W -b html docs docs/_build/html``).

Everything is built offline: the API reference from the docstrings (autodoc, with napoleon for the numpydoc
style), the CLI and design-file references from the package itself (``_ext/lincoulomb_docs.py``), and the
example gallery from ``examples/*.ipynb``, executed while the pages are built (myst-nb).
"""

import shutil
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))                  # document this tree's lincoulomb
sys.path.insert(0, str(HERE / "_ext"))

from lincoulomb.core.version import __version__  # noqa: E402

project = "lincoulomb"
author = "the lincoulomb developers"
copyright = "2026, the lincoulomb developers"
release = version = __version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "myst_nb",
    "lincoulomb_docs",
]
exclude_patterns = ["_build", "README.md", "**/.ipynb_checkpoints", "_ext"]

# The example gallery: the notebooks of examples/, copied beside the gallery's index (only when they changed,
# so that an unchanged notebook is not read again) and executed on every build; an error fails the build.
GALLERY = HERE / "gallery"
_notebooks = {path.name: path for path in sorted((ROOT / "examples").glob("*.ipynb"))}
for stale in GALLERY.glob("*.ipynb"):
    if stale.name not in _notebooks:
        stale.unlink()
for name, source in _notebooks.items():
    target = GALLERY / name
    if not target.exists() or target.read_bytes() != source.read_bytes():
        shutil.copyfile(source, target)
nb_execution_mode = "force"
nb_execution_raise_on_error = True
nb_execution_show_tb = True
nb_execution_timeout = 600
nb_merge_streams = True

myst_enable_extensions = ["colon_fence", "deflist"]
myst_heading_anchors = 3

# The API reference: one page per package of lincoulomb, its docstring, its exports, and every module below it
# (autodoc, the module's __all__), written beside api.md when they change. One page per package rather than
# one per module keeps the navigation that every page carries small, and the build fast.
API_PACKAGES = ["core", "lti", "tether", "robust", "actuator", "flight", "invariant", "trio", "tractor", "barycenter",
                "design",
                "report", "cli"]


def _write_api_pages():
    import importlib
    import pkgutil

    folder = HERE / "reference" / "api"
    folder.mkdir(exist_ok=True)
    written = set()
    for name in API_PACKAGES:
        package = importlib.import_module(f"lincoulomb.{name}")
        modules = sorted(m.name for m in pkgutil.walk_packages(package.__path__, f"{package.__name__}.")
                         if not m.name.rsplit(".", 1)[-1].startswith("_"))
        title = f"lincoulomb.{name}"
        lines = [title, "=" * len(title), "", f".. automodule:: {title}", "",
                 f".. lincoulomb-exports:: {title}", ""]
        for module in modules:
            lines += [module, "-" * len(module), "", f".. automodule:: {module}", "   :members:", ""]
        path = folder / f"{name}.rst"
        text = "\n".join(lines)
        if not path.exists() or path.read_text() != text:
            path.write_text(text)
        written.add(path.name)
    for stale in folder.glob("*.rst"):
        if stale.name not in written:
            stale.unlink()


_write_api_pages()
autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_default_options = {"show-inheritance": True}
napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_rtype = False
default_role = "py:obj"           # `name` in a docstring links to it where it can
# ... and a short name that two objects share (`.barycenter`: a package and an attribute) is left unlinked
# rather than failing the build
suppress_warnings = ["ref.python"]

html_theme = "furo"
html_title = f"lincoulomb {release}"
html_static_path = []
html_show_sourcelink = False
