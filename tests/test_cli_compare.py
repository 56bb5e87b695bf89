import csv
import json

import pytest

from lincoulomb.cli import main

from conftest import DESIGNS

SET = [DESIGNS / "natarajan2006.toml", DESIGNS / "natarajan2006-optimum.toml", DESIGNS / "natarajan2006-lqr.toml"]


def test_compare_design_set(tmp_path, capsys):
    code = main(["compare", *map(str, SET), "--out", str(tmp_path), "--json"])
    rows = json.loads(capsys.readouterr().out)
    assert code == 1                         # the LQR design fails the first design's requirements (settling)
    names = [r["name"] for r in rows]
    assert names[:3] == ["natarajan2006", "natarajan2006-optimum", "natarajan2006-lqr"]
    assert "paper PD (n = 12, α = 2.28)" not in names        # the first design already is the paper's law
    assert "root-locus optimum" not in names                 # and the second the optimum
    by = {r["name"]: r for r in rows}
    assert by["natarajan2006"]["min_decay_rate_nd"] == pytest.approx(0.877925, abs=1e-6)
    assert by["natarajan2006-optimum"]["min_decay_rate_nd"] == pytest.approx(1.0, abs=1e-6)   # a double pair
    # the LQR minimizes its own cost: no candidate has a lower one under the same weights
    lqr = by["LQR, Bryson |δQ| ≤ 0.3 |Q_ref|"]
    assert all(r["lq_cost"] >= lqr["lq_cost"] * (1 - 1e-9) for r in rows)
    assert by["PD best for the first LQR cost"]["lq_cost"] <= by["natarajan2006"]["lq_cost"]
    for r in rows:
        assert set(r) >= {"poles_nd", "min_damping", "gain_margin_db", "phase_margin_deg", "settling_orbits_linear_dL",
                          "settling_orbits_nonlinear_psi", "peak_abs_q_uC", "charge_effort_C2_s", "passed"}
    with open(tmp_path / "compare.csv") as handle:
        table = list(csv.DictReader(handle))
    assert [t["name"] for t in table] == names
    markdown = (tmp_path / "compare.md").read_text()
    assert markdown.startswith("Every row simulated over 3 orbits and judged against the requirements of "
                               "natarajan2006.\n\n| candidate |")
    assert markdown.count("\n") == len(rows) + 4
    assert all(r["judged_against"] == "natarajan2006" for r in rows)
    assert by["natarajan2006-lqr"]["failed"] == ["min_decay_rate_nd", "max_settling_orbits"]   # 0.21 < 0.5, 2.9 > 1.5


def test_compare_judges_every_row_against_one_set_over_one_horizon(tmp_path, capsys):
    """The LQR file asks for 4 orbits and its own limits; in the comparison it gets the first design's."""
    code = main(["compare", str(SET[0]), str(SET[2]), "--no-builtin", "--out", str(tmp_path / "a"), "--json",
                 "--requirements", str(SET[2])])
    rows = json.loads(capsys.readouterr().out)
    assert code == 1 and [r["passed"] for r in rows] == [False, True]
    assert rows[0]["failed"] == ["min_phase_margin_deg"]          # the paper's 19.6 deg against the LQR's 60
    assert rows[0]["judged_against"] == str(SET[2])
    direct = main(["simulate", str(SET[2]), "--orbits", "3", "--out", str(tmp_path / "b"), "--json"])
    simulated = json.loads(capsys.readouterr().out)
    assert direct == 0
    assert rows[1]["nonlinear_final_ptp_dL_m"] == pytest.approx(simulated["nonlinear"]["final_orbit_ptp_dL_m"],
                                                                rel=1e-12)


def test_compare_exit_1_when_a_given_design_fails(tmp_path, capsys, write_design):
    text = SET[0].read_text().replace("min_decay_rate_nd = 0.5", "min_decay_rate_nd = 5.0")
    code = main(["compare", str(write_design(text)), "--no-builtin", "--out", str(tmp_path / "out")])
    assert code == 1
    assert "FAIL" in (tmp_path / "out" / "compare.md").read_text()
