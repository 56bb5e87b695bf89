"""The shipped reports' figures are the ones lincoulomb draws today, byte for byte.

Each design is reported in a fresh process, as ``lincoulomb report DESIGN.toml`` runs. A PNG depends on the
matplotlib that drew it (renderer, fonts, layout): every shipped report records the versions that rendered it (``metrics.json``, ``software``). Where the installed matplotlib is the one that
drew the shipped figures, a fresh report of the same design must reproduce every figure file exactly;
where it is another, the figures cannot match and the test says so and skips. The main dependencies cap
matplotlib where the Basilisk extra does, so that `pip install .` and `pip install '.[test]'` draw the
same figures.
"""

import hashlib
import importlib.util
import json
import subprocess
import sys

import pytest

from conftest import DESIGNS, ROOT

REPORTS = ROOT / "reports"
FAST = ("natarajan2006", "schaub-kim-table1")


def _params():
    names = sorted(p.name for p in REPORTS.iterdir() if (p / "metrics.json").exists())
    return [pytest.param(n, id=n) if n in FAST else pytest.param(n, id=n, marks=pytest.mark.slow) for n in names]


def _sha(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.mark.parametrize("name", _params())
def test_shipped_figures_are_what_lincoulomb_draws(name, tmp_path):
    import matplotlib

    shipped = REPORTS / name
    metrics = json.loads((shipped / "metrics.json").read_text())
    drawn_with = metrics["software"]["matplotlib"]
    if drawn_with != matplotlib.__version__:
        pytest.skip(f"reports/{name} was drawn with matplotlib {drawn_with}, this is {matplotlib.__version__}: "
                    "the PNG bytes differ between versions")
    figures = sorted(p.name for p in shipped.glob("*.png"))
    if "basilisk.png" in figures and importlib.util.find_spec("Basilisk") is None:
        pytest.skip(f"reports/{name} has the Basilisk comparison, and Basilisk is not installed")
    out = tmp_path / name
    # in a fresh process, as a user runs it: what another test imported (Basilisk changes matplotlib's
    # rcParams on import) must not draw these figures
    run = subprocess.run([sys.executable, "-m", "lincoulomb", "report", str(DESIGNS / f"{name}.toml"), "--out",
                          str(out), "--quiet"], capture_output=True, text=True, timeout=1800)
    assert run.returncode == (0 if metrics["passed"] else 1), run.stderr
    assert sorted(p.name for p in out.glob("*.png")) == figures
    differ = [f for f in figures if _sha(out / f) != _sha(shipped / f)]
    installed = {k: v for k, v in json.loads((out / "metrics.json").read_text())["software"].items()
                 if metrics["software"].get(k) != v}
    assert not differ, (f"reports/{name}: {differ} differ from what lincoulomb draws now (versions that differ "
                        f"from the shipped report's: {installed or 'none'}); regenerate with "
                        f"`lincoulomb report designs/{name}.toml`")
