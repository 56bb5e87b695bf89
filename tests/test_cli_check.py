import json
import subprocess
import sys

import pytest

from lincoulomb.cli import main

from conftest import DESIGNS

PAPER = (DESIGNS / "natarajan2006.toml").read_text()


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_check_paper_design_passes(capsys):
    code, out, _ = run(capsys, "check", str(DESIGNS / "natarajan2006.toml"))
    assert code == 0
    assert "C1 > 9, C2 > 0" in out and "PASSED" in out


def test_check_json_keys(capsys):
    code, out, _ = run(capsys, "check", str(DESIGNS / "natarajan2006.toml"), "--json")
    d = json.loads(out)
    assert code == 0 and d["passed"] is True
    assert d["reference_charge_product_C2"] * 1e12 == pytest.approx(-2.07911, abs=5e-6)
    assert d["gains_nd"]["c1"] == 12.0
    assert d["gains_nd"]["c2"] == pytest.approx(2.28 * 3**0.5)
    c2 = d["gains_nd"]["c2"]
    assert d["characteristic_polynomial_nd"] == pytest.approx([1, c2, 10, 3 * c2, 9])
    rh = d["routh_hurwitz"]
    assert rh["stable"] is True and rh["reduced_conditions"] == ["C1 > 9", "C2 > 0"]
    assert len(rh["first_column"]) == 5 and all(v > 0 for v in rh["first_column"])
    assert len(d["closed_loop_poles_nd"]) == 4 and all(len(p) == 2 for p in d["closed_loop_poles_nd"])
    assert d["gain_margin_db"] == pytest.approx(20 * __import__("math").log10(9 / 12), rel=1e-5)
    assert d["phase_margin_deg"] > 0
    assert {r["name"] for r in d["requirements"]} >= {"asymptotic_stability"}
    assert all(set(r) >= {"name", "value", "limit", "passed"} for r in d["requirements"])
    assert d["uncontrollable_modes"][0]["frequency_rad_s"] == pytest.approx(2 * 7.2915e-5)


def test_unstable_design_exits_1_and_names_condition(capsys, write_design):
    text = PAPER.replace("n = 12.0\nalpha = 2.28", "c1 = 8.0\nc2 = 2.0")
    code, out, _ = run(capsys, "check", str(write_design(text)), "--json")
    d = json.loads(out)
    assert code == 1 and d["passed"] is False
    row = d["requirements"][0]
    assert row["name"] == "asymptotic_stability" and not row["passed"]
    assert "C1 > 9" in row["detail"]
    code, out, _ = run(capsys, "check", str(write_design(text)))
    assert code == 1 and "C1 > 9" in out


def test_failing_requirement_exits_1(capsys, write_design):
    text = PAPER.replace("min_decay_rate_nd = 0.5", "min_decay_rate_nd = 2.0")
    code, out, _ = run(capsys, "check", str(write_design(text)), "--json")
    d = json.loads(out)
    assert code == 1
    assert [r["name"] for r in d["requirements"] if not r["passed"]] == ["min_decay_rate_nd"]


def test_requirements_all_kinds(capsys, write_design):
    text = PAPER.replace("[requirements]\n", "[requirements]\nmin_gain_margin_db = 2.0\nmin_phase_margin_deg = 30.0\n")
    code, out, _ = run(capsys, "check", str(write_design(text)), "--json")
    d = json.loads(out)
    status = {r["name"]: r["passed"] for r in d["requirements"]}
    assert status == {"asymptotic_stability": True, "min_gain_margin_db": True, "min_phase_margin_deg": False,
                      "min_decay_rate_nd": True, "max_settling_orbits": True, "nonlinear_simulation": True}
    assert code == 1


BAD = [
    ("missing file", None, "no such design file"),
    ("invalid toml", "name = \n", "invalid TOML"),
    ("unknown key", PAPER.replace("n = 12.0", "n = 12.0\ngain = 3"), "control.gain: unknown key"),
    ("unknown section", PAPER + "\n[extra]\na = 1\n", "extra: unknown key"),
    ("missing key", PAPER.replace("separation_m = 25.0\n", ""), "formation.separation_m: missing"),
    ("missing section", PAPER.replace("[control]\nlaw = \"pd\"\nn = 12.0\nalpha = 2.28\n", ""), "control: missing"),
    ("wrong type", PAPER.replace("separation_m = 25.0", "separation_m = \"25\""), "formation.separation_m: must be a number"),
    ("bool as number", PAPER.replace("dL_m = 0.5", "dL_m = true"), "simulation.dL_m: must be a number"),
    ("negative mass", PAPER.replace("[150.0, 150.0]", "[150.0, -1.0]"), "formation.masses_kg"),
    ("zero mass", PAPER.replace("[150.0, 150.0]", "[0, 150.0]"), "formation.masses_kg"),
    ("three masses", PAPER.replace("[150.0, 150.0]", "[1.0, 2.0, 3.0]"), "formation.masses_kg: must have 2"),
    ("nan length", PAPER.replace("separation_m = 25.0", "separation_m = nan"), "formation.separation_m: must be finite"),
    ("inf rate", PAPER.replace("7.2915e-5", "inf"), "formation.orbit_rate_rad_s: must be finite"),
    ("negative rate", PAPER.replace("7.2915e-5", "-7.2915e-5"), "formation.orbit_rate_rad_s: must be positive"),
    ("two orbit keys", PAPER.replace("orbit_rate_rad_s = 7.2915e-5", "orbit_rate_rad_s = 7.2915e-5\norbit_radius_m = 4.2e7"),
     "conflicting"),
    ("n <= 9", PAPER.replace("n = 12.0", "n = 9.0"), "control.n: must be greater than 9"),
    ("unknown law", PAPER.replace('law = "pd"', 'law = "bang-bang"'), "control.law: must be one of"),
    ("n and c1", PAPER.replace("n = 12.0", "n = 12.0\nc1 = 3.0"), "control.c1"),
    ("alpha missing", PAPER.replace("alpha = 2.28\n", ""), "control.alpha: missing"),
    ("zero orbits", PAPER.replace("orbits = 3.0", "orbits = 0"), "simulation.orbits: must be positive"),
    ("name missing", PAPER.replace('name = "natarajan2006"\n', ""), "name: missing"),
]


@pytest.mark.parametrize("label, text, message", BAD, ids=[b[0] for b in BAD])
def test_bad_input_exits_2_with_one_line(capsys, write_design, tmp_path, label, text, message):
    path = tmp_path / "absent.toml" if text is None else write_design(text)
    code, out, err = run(capsys, "check", str(path), "--json")
    assert code == 2
    assert out == ""
    assert message in err, err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_bad_usage_exits_2(capsys):
    code, _, err = run(capsys, "check")
    assert code == 2 and err.count("\n") == 1


def test_console_script_version_and_help():
    out = subprocess.run([sys.executable, "-m", "lincoulomb", "--version"], capture_output=True, text=True)
    assert out.returncode == 0 and out.stdout.startswith("lincoulomb ")
    out = subprocess.run([sys.executable, "-m", "lincoulomb", "check", "--help"], capture_output=True, text=True)
    assert out.returncode == 0 and "--json" in out.stdout


def test_unreadable_design_files_exit_2(capsys, tmp_path):
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"\xff\xfe\x00name")
    for command, path, message in (("simulate", tmp_path, "is a directory"), ("check", binary, "not UTF-8")):
        code, out, err = run(capsys, command, str(path))
        assert code == 2 and message in err and err.count("\n") == 1


def test_other_kinds_of_design_are_refused_by_two_craft_commands(capsys):
    code, _, err = run(capsys, "simulate", str(DESIGNS / "schaub-kim-table1.toml"))
    assert code == 2 and "not a two-craft tether design" in err


def test_check_judges_other_kinds_by_their_own_requirements(capsys):
    code, out, _ = run(capsys, "check", str(DESIGNS / "schaub-kim-table1.toml"))
    assert code == 0 and out.startswith("PASSED  schaub-kim-table1 (barycenter): 2 requirements hold")


@pytest.mark.parametrize("name", ["", "../x", "a/b", ".hidden", "."])
def test_design_names_that_are_not_plain_file_names_exit_2(capsys, write_design, name):
    code, _, err = run(capsys, "check", str(write_design(PAPER.replace('name = "natarajan2006"', f'name = "{name}"'))))
    assert code == 2 and "name: must be a plain file name" in err


def test_charge_bound_below_the_equilibrium_fails(capsys, write_design):
    code, out, _ = run(capsys, "check", str(write_design(PAPER + "\n[charge]\nmax_abs_uC = 1.0\n")), "--json")
    rows = {r["name"]: r for r in json.loads(out)["requirements"]}
    assert code == 1 and not rows["charge_bound_holds_equilibrium"]["passed"]
    assert rows["charge_bound_holds_equilibrium"]["limit"] == pytest.approx(1.4419, abs=1e-4)


def test_unstable_design_has_no_gain_margin_interval(capsys, write_design):
    text = PAPER.replace("n = 12.0\nalpha = 2.28", "c1 = 12.0\nc2 = -1.0")
    code, out, _ = run(capsys, "check", str(write_design(text)), "--json")
    assert code == 1 and json.loads(out)["gain_margin_interval"] == [None, None]


@pytest.mark.parametrize("args", [["check", "natarajan2006.toml"], ["simulate", "natarajan2006.toml", "--model",
                                  "linear", "--orbits", "0.5"], ["compare", "natarajan2006.toml", "--no-builtin"],
                                  ["barycenter", "schaub-kim-table1.toml"], ["invariant", "hogan2010-circular.toml"],
                                  ["robust", "natarajan2006.toml", "--samples", "8"]])
def test_text_output_falls_back_to_ascii_where_the_terminal_cannot_show_unicode(tmp_path, args):
    import os
    import subprocess
    import sys

    command = [sys.executable, "-m", "lincoulomb", args[0], str(DESIGNS / args[1]), *args[2:]]
    if args[0] in ("simulate", "compare"):
        command += ["--out", str(tmp_path / "out")]
    env = {**os.environ, "PYTHONIOENCODING": "ascii"}
    done = subprocess.run(command, capture_output=True, text=True, env=env, timeout=600)
    assert done.returncode == 0, done.stderr
    done.stdout.encode("ascii")


@pytest.mark.parametrize("command", [None, "check", "simulate", "report", "init"])
def test_help_documents_the_exit_status_including_4_for_output_not_written(capsys, command):
    assert main(([command] if command else []) + ["--help"]) in (0, None)
    text = " ".join(capsys.readouterr().out.split())
    assert "Exit status: 0 success" in text and "2 bad input" in text
    assert "4 an output could not be written (one line naming the path" in text
    assert "129, 130, 143 hung up (SIGHUP), interrupted (Ctrl-C), terminated (SIGTERM)" in text


def test_a_summary_line_escapes_what_the_file_name_holds(capsys, tmp_path):
    folder = tmp_path / "d"
    folder.mkdir()
    (folder / "a\x1b[2J\x1b]0;x\x07.toml").write_text(PAPER.replace("separation_m", "seperation_m"))
    (folder / "ok.toml").write_text(PAPER.split("[report]")[0].replace("max_settling_orbits = 1.5\n", ""))
    code, out, err = run(capsys, "check", str(folder))
    assert code == 2 and "\x1b" not in out + err and "\x07" not in out + err
    assert f"ERROR   {folder}/a\\x1b[2J\\x1b]0;x\\x07.toml: formation.seperation_m: unknown key" in out
