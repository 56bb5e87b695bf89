"""The CI gate: many designs, one summary line each, the worst status, JUnit XML; one margin convention."""

import json
import xml.etree.ElementTree as ET

import pytest

from lincoulomb.cli import main

from conftest import DESIGNS

PAPER = (DESIGNS / "natarajan2006.toml").read_text()


def gate_folder(tmp_path):
    folder = tmp_path / "designs"
    folder.mkdir()
    no_limits = "[requirements]\nmin_decay_rate_nd = 0.5\nmax_settling_orbits = 1.5\n"     # stability only
    (folder / "a-passing.toml").write_text(PAPER.split("[report]")[0].replace('"natarajan2006"', '"passing"')
                                           .replace(no_limits, ""))
    (folder / "b-failing.toml").write_text(PAPER.split("[report]")[0].replace('"natarajan2006"', '"failing"')
                                           .replace("n = 12.0\nalpha = 2.28", "c1 = 8.0\nc2 = 3.0")
                                           .replace(no_limits, ""))
    (folder / "c-malformed.toml").write_text(PAPER.replace("separation_m", "seperation_m"))
    return folder


def test_check_over_a_folder_reports_each_design_and_the_worst_status(tmp_path, capsys):
    folder = gate_folder(tmp_path)
    junit = tmp_path / "results.xml"
    code = main(["check", str(folder), "--junit", str(junit)])
    out, err = capsys.readouterr()
    lines = out.strip().splitlines()
    assert code == 2 and len(lines) == 3
    assert lines[0].startswith("PASSED  passing (tether)")
    assert lines[1].startswith("FAILED  failing (tether): asymptotic_stability")
    assert lines[2].startswith("ERROR   ") and "formation.seperation_m: unknown key; did you mean 'separation_m'" in lines[2]
    assert "3 design(s): 1 passed, 1 failed, 1 bad input" in err
    root = ET.parse(junit).getroot()
    # each tether design: its stability and its nonlinear run (the unstable one drifts, yet runs its 3 orbits)
    assert root.tag == "testsuites" and (root.get("tests"), root.get("failures"), root.get("errors")) == ("5", "1", "1")
    cases = root.findall("testsuite/testcase")
    assert len(cases) == 5
    assert [c.find("failure") is not None for c in cases] == [False, False, True, False, False]
    assert [c.find("error") is not None for c in cases] == [False, False, False, False, True]
    for suite in root.findall("testsuite"):
        assert int(suite.get("tests")) == len(suite.findall("testcase"))
    code = main(["check", str(folder), "--json"])
    entries = json.loads(capsys.readouterr().out)
    assert code == 2 and [e["status"] for e in entries] == [0, 1, 2]


def test_the_junit_file_is_never_written_over_a_foreign_file(tmp_path, capsys):
    foreign = tmp_path / "results.xml"
    foreign.write_text("<mine/>")
    assert main(["check", str(DESIGNS / "natarajan2006.toml"), "--junit", str(foreign)]) == 2
    assert foreign.read_text() == "<mine/>" and "--junit" in capsys.readouterr().err


def _check(capsys, tmp_path, text):
    path = tmp_path / "d.toml"
    path.write_text(text)
    code = main(["check", str(path), "--json"])
    data = json.loads(capsys.readouterr().out)
    main(["check", str(path)])
    return code, data, capsys.readouterr().out


@pytest.mark.parametrize("gains, stable", [("n = 12.0\nalpha = 2.28", True), ("c1 = 9.0\nc2 = 3.0", False),
                                          ("c1 = 8.0\nc2 = 3.0", False)])
def test_one_margin_convention_in_text_json_and_requirements(tmp_path, capsys, gains, stable):
    """A reduction margin is a negative dB number everywhere; an unstable or marginal loop has no margins."""
    text = PAPER.split("[report]")[0].replace("n = 12.0\nalpha = 2.28", gains).replace(
        "[requirements]\n", "[requirements]\nmin_gain_margin_db = 2.0\nmin_phase_margin_deg = 15.0\n")
    code, data, out = _check(capsys, tmp_path, text)
    rows = {r["name"]: r for r in data["requirements"]}
    if stable:
        assert data["margins_defined"] and data["gain_margin_db"] == pytest.approx(20 * __import__("math").log10(0.75))
        assert rows["min_gain_margin_db"]["value"] == pytest.approx(data["gain_margin_db"])      # the same signed number
        assert rows["min_gain_margin_db"]["passed"] and rows["min_phase_margin_deg"]["passed"]
        assert f"gain margin {data['gain_margin_db']:.4g} dB (reducing the loop gain" in out
    else:
        assert data["routh_hurwitz"]["verdict"] in ("marginal", "unstable") and code == 1
        assert not data["margins_defined"] and data["gain_margin_db"] is None and data["phase_margin_deg"] is None
        for key in ("min_gain_margin_db", "min_phase_margin_deg"):
            assert rows[key]["value"] is None and not rows[key]["passed"]
            assert "not asymptotically stable" in rows[key]["detail"]
        assert "margins undefined: the closed loop is not asymptotically stable" in out


def test_the_gate_judges_the_robustness_requirements_as_lincoulomb_robust_does(tmp_path, capsys):
    """A design that `lincoulomb robust` fails (min_success_rate) must not pass `check`; both give the same rows."""
    from lincoulomb.robust.analysis import RobustAnalysis
    from lincoulomb import load_tether_design

    path = tmp_path / "robust.toml"
    path.write_text((DESIGNS / "natarajan2006-robust.toml").read_text().replace("samples = 1000", "samples = 60"))
    code = main(["check", str(path), "--json"])
    d = json.loads(capsys.readouterr().out)
    rows = {r["name"]: r for r in d["requirements"]}
    robust = {r.name: r for r in RobustAnalysis(load_tether_design(path)).requirements}
    assert {"sampled_stability", "min_debye_length_m", "min_control_period_s", "min_success_rate"} <= set(rows)
    for name in ("min_success_rate", "min_control_period_s"):
        assert rows[name]["value"] == pytest.approx(robust[name].value, rel=1e-12)
        assert rows[name]["passed"] == bool(robust[name].passed)
    assert rows["min_success_rate"]["passed"] is False and d["passed"] is False and code == 1
    assert rows["min_control_period_s"]["value"] > 1800.0            # the sampled bound holds (about 7777 s)
