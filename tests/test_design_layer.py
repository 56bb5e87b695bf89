"""One design, one verdict: the registry of design kinds, and check and report agreeing on every design.

``check`` (text, ``--json``, ``--junit``) and ``report`` (exit status, ``metrics.json``) must give one
verdict for one design: the same requirements with the same values and results, the same exit
status, and as many JUnit failures as failing requirements.
"""

import importlib
import json
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from conftest import DESIGNS
from lincoulomb.cli import main
from lincoulomb.core.kind import DesignKind
from lincoulomb.design import KINDS, evaluate, kind_of, load_design
from lincoulomb.design.registry import detect

PACKAGE = Path(__file__).resolve().parents[1] / "lincoulomb"


def _declared_kinds():
    """Every DesignKind any module of the package declares at module level."""
    found = {}
    for path in PACKAGE.rglob("*.py"):
        if path.name not in ("kind.py", "twocraft.py"):
            continue
        module = importlib.import_module(".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts))
        for value in vars(module).values():
            if isinstance(value, DesignKind):
                found[value.name] = value
    return found


def test_the_registry_lists_every_kind_a_capability_declares_once():
    declared = _declared_kinds()
    names = [k.name for k in KINDS]
    assert len(names) == len(set(names))
    assert set(declared) == set(names), "a DesignKind declared but not in the registry (or the other way)"
    assert all(declared[k.name] is k for k in KINDS)


@pytest.mark.parametrize("kind", KINDS, ids=lambda k: k.name)
def test_every_template_is_a_design_of_its_own_kind(kind, tmp_path):
    import tomllib

    path = tmp_path / "t.toml"
    path.write_text(kind.template.format(name="t", file="t.toml"))
    assert detect(tomllib.loads(path.read_text())) is kind
    design = load_design(path)
    assert isinstance(design, kind.design_type) and kind_of(design) is kind


def test_init_offers_exactly_the_kinds_of_the_registry():
    import argparse

    from lincoulomb.cli import build_parser

    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    init = sub.choices["init"]
    kind = next(a for a in init._actions if a.dest == "kind")
    assert sorted(kind.choices) == sorted(k.name for k in KINDS)


def test_a_kind_of_the_registry_is_shipped_as_a_design():
    shipped = {kind_of(load_design(p)).name for p in DESIGNS.glob("*.toml")}
    assert shipped == {k.name for k in KINDS}


# --- one verdict --------------------------------------------------------------------------------------------

def _verdicts(tmp_path, capsys, path):
    """(check exit, check --json, JUnit failures and tests, report exit, metrics.json) of one design file."""
    junit = tmp_path / f"{path.stem}.xml"
    code = main(["check", str(path), "--json", "--junit", str(junit)])
    checked = json.loads(capsys.readouterr().out)
    root = ET.parse(junit).getroot()
    out = tmp_path / f"report-{path.stem}"
    report_code = main(["report", str(path), "--out", str(out), "--quiet"])
    capsys.readouterr()
    metrics = json.loads((out / "metrics.json").read_text())
    return code, checked, (int(root.get("failures")), int(root.get("tests"))), report_code, metrics


def _assert_one_verdict(tmp_path, capsys, path):
    code, checked, (failures, tests), report_code, metrics = _verdicts(tmp_path, capsys, path)
    failing = [r["name"] for r in checked["requirements"] if not r["passed"]]
    assert code == report_code == (0 if checked["passed"] else 1)
    assert checked["passed"] is metrics["passed"] is (not failing)
    assert (failures, tests) == (len(failing), len(checked["requirements"]))
    assert [(r["name"], r["passed"]) for r in checked["requirements"]] == \
           [(r["name"], r["passed"]) for r in metrics["requirements"]]
    assert [r["value"] for r in checked["requirements"]] == [r["value"] for r in metrics["requirements"]]
    return checked


def _variant(tmp_path, source, name, *replacements):
    text = (DESIGNS / source).read_text().split("[report]")[0]
    for old, new in replacements:
        assert old in text, old
        text = text.replace(old, new)
    path = tmp_path / f"{name}.toml"
    path.write_text(text)
    return path


def test_the_bounded_design_at_1_47_uC_fails_check_and_report_alike(tmp_path, capsys):
    """At 1.47 uC the linear model converges but the nonlinear craft drift apart: both commands fail it."""
    path = _variant(tmp_path, "natarajan2006-saturated.toml", "bounded-147", ("max_abs_uC = 1.49", "max_abs_uC = 1.47"))
    checked = _assert_one_verdict(tmp_path, capsys, path)
    rows = {r["name"]: r for r in checked["requirements"]}
    assert not rows["bounded_charge_convergence"]["passed"] and rows["charge_bound_holds_equilibrium"]["passed"]
    assert checked["passed"] is False


#: (requirement, a limit the paper's design meets, one it fails), values from the paper's numbers:
#: GM -2.499 dB, PM 19.61 deg, slowest decay 0.8779 Omega, settling 1.11 orbits.
LIMITS = [pytest.param("min_gain_margin_db", "2.0", "3.0", marks=pytest.mark.slow),
          ("min_phase_margin_deg", "15.0", "25.0"),       # the default suite: one of them (each is two reports)
          pytest.param("min_decay_rate_nd", "0.8", "0.9", marks=pytest.mark.slow),
          pytest.param("max_settling_orbits", "1.2", "1.0", marks=pytest.mark.slow)]


@pytest.mark.parametrize("key, holds, fails", LIMITS)
def test_each_requirement_tightened_until_it_fails_and_loosened_until_it_holds(tmp_path, capsys, key, holds, fails):
    for limit, passed in ((holds, True), (fails, False)):
        path = _variant(tmp_path, "natarajan2006.toml", f"{key}-{limit}",
                        ("[requirements]\n", f"[requirements]\n{key} = {limit}\n"),
                        ("min_decay_rate_nd = 0.5\n", ""), ("max_settling_orbits = 1.5\n", ""))
        checked = _assert_one_verdict(tmp_path, capsys, path)
        assert {r["name"]: r["passed"] for r in checked["requirements"]}[key] is passed


@pytest.mark.slow
@pytest.mark.parametrize("path", sorted(DESIGNS.glob("*.toml")), ids=lambda p: p.stem)
def test_every_shipped_design_gets_one_verdict(tmp_path, capsys, path):
    _assert_one_verdict(tmp_path, capsys, path)


def test_the_shipped_reports_hold_the_verdict_check_gives(capsys):
    """The committed reports/ were written by `report`; `check` must read the same verdict off the same design."""
    for path in sorted(DESIGNS.glob("natarajan2006*.toml")):
        if "robust" in path.stem:
            continue                                 # a 1000-sample Monte Carlo: under the slow marker above
        metrics = json.loads((DESIGNS.parent / "reports" / path.stem / "metrics.json").read_text())
        evaluation = evaluate(load_design(path))
        assert evaluation.passed is metrics["passed"], path.stem
        assert [r.name for r in evaluation.requirements] == [r["name"] for r in metrics["requirements"]]


def test_the_evaluation_says_which_analyses_the_verdict_needed():
    e = evaluate(load_design(DESIGNS / "natarajan2006.toml"))
    assert set(e.analyses) == {"check", "linear", "nonlinear"}          # no root locus, comparison or residual study
    assert e.to_dict()["analyses"] == list(e.analyses)
    assert all(r.analysis for r in e.requirements)
    units = {r.name: r.unit for r in e.requirements}
    assert units["min_decay_rate_nd"] == "Ω" and units["max_settling_orbits"] == "orbits"
