"""The CI gate: many designs, one summary line each, the worst status, JUnit XML; one margin convention."""

import json
import xml.etree.ElementTree as ET

import pytest

from lincoulomb.cli import main
from lincoulomb.report.junit import xml_text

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


# --- the walk: the gate never passes what it did not read -----------------------------------------------------

FAILING = PAPER.split("[report]")[0].replace('"natarajan2006"', '"failing"').replace(
    "n = 12.0\nalpha = 2.28", "c1 = 8.0\nc2 = 3.0").replace("[requirements]\nmin_decay_rate_nd = 0.5\n"
                                                            "max_settling_orbits = 1.5\n", "")
PASSING = PAPER.split("[report]")[0].replace("[requirements]\nmin_decay_rate_nd = 0.5\nmax_settling_orbits = 1.5\n", "")


def _tree(folder):
    import hostile_cases as hc

    return hc.snapshot(folder)


@pytest.mark.parametrize("entry, make, words", [
    ("dangling.toml", lambda p: p.symlink_to("nowhere.toml"), "is a dangling symbolic link (to nowhere.toml)"),
    ("device.toml", lambda p: p.symlink_to("/dev/null"), "is not a regular file (a pipe, socket or device)"),
    ("pipe.toml", lambda p: __import__("os").mkfifo(p), "is not a regular file (a pipe, socket or device)"),
    ("loop.toml", lambda p: p.symlink_to("loop.toml"), "is a symbolic link loop"),
])
def test_an_entry_that_cannot_be_read_is_an_error_line_and_exit_2(tmp_path, capsys, entry, make, words):
    folder = tmp_path / "designs"
    folder.mkdir()
    (folder / "ok.toml").write_text(PASSING)
    make(folder / entry)
    before = _tree(tmp_path)
    assert main(["check", str(folder), "--junit", str(tmp_path / "r.xml")]) == 2
    out, err = capsys.readouterr()
    assert f"ERROR   {folder / entry}: {words}" in out.splitlines()
    assert err == "2 design(s): 1 passed, 0 failed, 1 bad input\n"
    root = ET.parse(tmp_path / "r.xml").getroot()
    assert (root.get("tests"), root.get("errors")) == ("3", "1")
    after = _tree(tmp_path)
    assert after.pop("r.xml")[0] == "file" and after == before


def test_a_linked_folder_is_followed_once_and_its_failing_design_fails_the_gate(tmp_path, capsys):
    (tmp_path / "elsewhere").mkdir()
    (tmp_path / "elsewhere" / "failing.toml").write_text(FAILING)
    folder = tmp_path / "designs"
    folder.mkdir()
    (folder / "ok.toml").write_text(PASSING)
    (folder / "shared").symlink_to("../elsewhere")
    (folder / "again").symlink_to(".")                    # a loop back to the folder: walked once
    (folder / "twice").symlink_to("../elsewhere")         # a second link to a folder: walked once
    assert main(["check", str(folder)]) == 1
    out, err = capsys.readouterr()
    lines = out.splitlines()
    assert sum(line.startswith("FAILED  failing (tether): asymptotic_stability") for line in lines) == 1
    assert f"SKIPPED {folder / 'again'}: leads to {folder}, walked already" in lines
    assert any(line.startswith(f"SKIPPED {folder / 'twice'}: leads to ") for line in lines)
    assert err == "2 design(s): 1 passed, 1 failed, 0 bad input; 2 skipped (not designs, hidden folders, " \
                  "virtualenvs, folders reached twice)\n"


@pytest.mark.slow              # the corpus case gate-deep-1000 is the default suite's
def test_a_tree_1000_folders_deep_is_walked(tmp_path, capsys):
    import hostile_cases as hc

    folder = tmp_path / "designs"
    folder.mkdir()
    deep = folder
    for _ in range(1000):
        deep = deep / "d"
        deep.mkdir()
    (deep / "failing.toml").write_text(FAILING)
    try:
        assert main(["check", str(folder), "--quiet"]) == 1
        out, _ = capsys.readouterr()
        assert out.startswith("FAILED  failing (tether)")
    finally:
        hc.remove_tree(folder)


def test_files_that_are_no_design_hidden_folders_and_virtualenvs_are_skipped_and_said(tmp_path, capsys):
    folder = tmp_path / "project"
    folder.mkdir()
    (folder / "design.toml").write_text(PASSING)
    (folder / "pyproject.toml").write_text('[project]\nname = "mine"\n')
    for hidden in (".git", "venv"):
        (folder / hidden).mkdir()
        (folder / hidden / "failing.toml").write_text(FAILING)
    (folder / "venv" / "pyvenv.cfg").write_text("home = /usr/bin\n")
    assert main(["check", str(folder), "--json"]) == 0
    entries = {e["file"]: e for e in json.loads(capsys.readouterr().out)}
    assert entries[str(folder / "design.toml")]["passed"] is True
    for name in (".git", "venv", "pyproject.toml"):
        entry = entries[str(folder / name)]
        assert entry["status"] == 0 and entry["passed"] is False and entry["skipped"]
    assert "none of its top-level keys is one a design kind reads" in entries[str(folder / "pyproject.toml")]["skipped"]
    # named on the command line, the same file is judged as a design
    assert main(["check", str(folder / "pyproject.toml")]) == 2
    assert "name" in capsys.readouterr().err


def test_a_folder_holding_no_design_is_an_error(tmp_path, capsys):
    folder = tmp_path / "project"
    folder.mkdir()
    (folder / "pyproject.toml").write_text('[project]\nname = "mine"\n')
    assert main(["check", str(folder)]) == 2
    out, _ = capsys.readouterr()
    assert f"ERROR   {folder}: holds no design file (1 entry skipped)" in out.splitlines()


def test_the_design_keys_are_every_kinds_top_level_tables():
    """The "not a design" rule reads the registry: every kind's loader declares its top-level keys, and they
    cover its template's tables."""
    import sys
    import tomllib

    from lincoulomb.design import KINDS
    from lincoulomb.design.gate import design_keys

    for kind in KINDS:
        declared = set(sys.modules[kind.load.__module__].TOP_KEYS)
        template = tomllib.loads(kind.template.replace("{name}", "x").replace("{file}", "x.toml"))
        assert set(template) <= declared <= set(design_keys()), kind.name
    assert {"formation", "shape", "chief", "trio", "control"} <= set(design_keys())


def test_design_paths_names_the_entry_it_cannot_read(tmp_path):
    from lincoulomb.core.errors import ParameterError
    from lincoulomb.design import design_paths

    (tmp_path / "ok.toml").write_text(PASSING)
    (tmp_path / "gone.toml").symlink_to("nowhere.toml")
    with pytest.raises(ParameterError, match="gone.toml is a dangling symbolic link"):
        design_paths([tmp_path])


def test_junit_is_well_formed_whatever_the_file_names_hold(tmp_path, capsys):
    import xml.dom.minidom

    folder = tmp_path / "designs"
    folder.mkdir()
    names = ("bad\x1b[2J\x1b[31mRED\x07.toml", "title\x1b]0;pwned\x07.toml", "soh\x01\ufffe.toml")
    for name in names:
        (folder / name).write_text(PAPER.replace("seperation", "x").replace("separation_m = 25.0", "seperation_m = 1"))
    junit = tmp_path / "r.xml"
    assert main(["check", str(folder), "--junit", str(junit)]) == 2
    out, err = capsys.readouterr()
    assert not any(c in out + err for c in "\x1b\x07\x01\r")
    assert "bad\\x1b[2J\\x1b[31mRED\\x07.toml" in out
    document = xml.dom.minidom.parse(str(junit))            # expat: strict XML 1.0
    files = {s.getAttribute("file") for s in document.getElementsByTagName("testsuite")}
    assert files == {xml_text(folder / n) for n in names}
    assert xml_text(folder / names[2]).endswith("soh\\x01\\ufffe.toml")


def test_an_error_line_names_the_file_once(tmp_path, capsys):
    (tmp_path / "ok.toml").write_text(PASSING)
    missing = tmp_path / "missing.toml"
    bad = tmp_path / "bad.toml"
    bad.write_text(PASSING.replace("[formation]", "[formation]\nseperation_m = 1.0", 1))
    assert main(["check", str(tmp_path / "ok.toml"), str(missing), str(bad)]) == 2
    lines = capsys.readouterr().out.splitlines()
    assert f"ERROR   {missing}: no such design file" in lines
    assert any(line.startswith(f"ERROR   {bad}: formation.seperation_m: unknown key") for line in lines)
    assert sum(line.count(str(missing)) for line in lines) == 1
