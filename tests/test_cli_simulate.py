import json

import numpy as np
import pytest

from lincoulomb.cli import main

from conftest import DESIGNS

PAPER = DESIGNS / "natarajan2006.toml"
COLUMNS = "t_s,t_orbits,dL_m,psi_rad,theta_rad,dL_dot_m_s,psi_dot_rad_s,theta_dot_rad_s,q1_uC,q2_uC,Q_uC2"


def test_simulate_writes_csv_metrics_and_plot(tmp_path, capsys):
    out = tmp_path / "sim"
    assert main(["simulate", str(PAPER), "--out", str(out), "--orbits", "2", "--json"]) == 0
    metrics = json.loads(capsys.readouterr().out)
    assert sorted(p.name for p in out.iterdir()) == ["lincoulomb-manifest.json", "linear.csv", "metrics.json", "nonlinear.csv", "response.png"]
    for name in ("linear", "nonlinear"):
        text = (out / f"{name}.csv").read_text().splitlines()
        assert text[0] == COLUMNS
        data = np.loadtxt(out / f"{name}.csv", delimiter=",", skiprows=1)
        assert data.shape == (401, 11)                 # 200 samples per orbit over 2 orbits
        assert data[0, 2] == pytest.approx(0.5) and data[-1, 1] == pytest.approx(2.0)
        np.testing.assert_allclose(data[:, 8], -data[:, 9])
        assert set(metrics[name]) >= {"settling_orbits_dL", "settling_orbits_psi", "final_orbit_ptp_dL_m",
                                      "max_abs_q_C"}
    assert metrics == json.loads((out / "metrics.json").read_text())
    assert metrics["reference_charge_product_C2"] * 1e12 == pytest.approx(-2.07911, abs=5e-6)
    assert metrics["max_abs_diff_dL_m"] > 0
    assert (out / "response.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_simulate_one_model(tmp_path, capsys):
    out = tmp_path / "lin"
    assert main(["simulate", str(PAPER), "--model", "linear", "--out", str(out), "--orbits", "1"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["lincoulomb-manifest.json", "linear.csv", "metrics.json", "response.png"]
    metrics = json.loads((out / "metrics.json").read_text())
    assert "nonlinear" not in metrics and "max_abs_diff_dL_m" not in metrics


def test_failed_simulation_exits_1_and_keeps_earlier_results(tmp_path, capsys, write_design):
    out = tmp_path / "sim"
    assert main(["simulate", str(PAPER), "--out", str(out), "--orbits", "1"]) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    text = PAPER.read_text().replace("n = 12.0\nalpha = 2.28", "c1 = -200.0\nc2 = -50.0").replace(
        "dL_m = 0.5", "dL_m = -10.0\ndL_dot_m_s = -0.005")
    code = main(["simulate", str(write_design(text)), "--out", str(out), "--orbits", "1"])
    err = capsys.readouterr().err
    assert code == 1 and "simulation failed" in err and err.count("\n") == 1
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


@pytest.mark.parametrize("args, text", [
    (["--orbits", "-1"], "--orbits"),
    (["--model", "quadratic"], "invalid choice"),
])
def test_simulate_bad_arguments_exit_2(tmp_path, capsys, args, text):
    code = main(["simulate", str(PAPER), "--out", str(tmp_path / "x"), *args])
    err = capsys.readouterr().err
    assert code == 2 and text in err and err.count("\n") == 1
    assert not (tmp_path / "x").exists()


@pytest.mark.parametrize("replace, field", [
    (("orbits = 3.0", "orbits = 3.0\nreference_charge = \"guess\""), "simulation.reference_charge"),
    (("orbits = 3.0", "orbits = 3.0\ncontrol_period_s = -5"), "simulation.control_period_s"),
    (("orbits = 3.0", "orbits = 3.0\nrel_tol = 2.0"), "simulation.rel_tol"),
    (("separation_m = 25.0", "separation_m = 25.0\ndebye_length_m = 0"), "formation.debye_length_m"),
])
def test_simulate_bad_design_keys_exit_2(tmp_path, capsys, write_design, replace, field):
    path = write_design(PAPER.read_text().replace(*replace))
    code = main(["simulate", str(path), "--out", str(tmp_path / "x")])
    err = capsys.readouterr().err
    assert code == 2 and field in err and err.count("\n") == 1


def test_one_model_after_both_removes_the_other_models_file(tmp_path, capsys):
    out = tmp_path / "sim"
    assert main(["simulate", str(PAPER), "--out", str(out), "--orbits", "1"]) == 0
    assert main(["simulate", str(PAPER), "--model", "linear", "--out", str(out), "--orbits", "1"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["lincoulomb-manifest.json", "linear.csv", "metrics.json", "response.png"]


def test_unstable_design_predicts_no_residual(tmp_path, capsys, write_design):
    text = PAPER.read_text().replace("n = 12.0\nalpha = 2.28", "c1 = 12.0\nc2 = -0.2")
    assert main(["simulate", str(write_design(text)), "--out", str(tmp_path / "u"), "--orbits", "1", "--json"]) == 0
    metrics = json.loads(capsys.readouterr().out)
    assert metrics["libration_residual"]["predicted_ptp_dL_m"] is None


@pytest.mark.parametrize("args", [["--orbits", "inf"], ["--orbits", "nan"]])
def test_non_finite_orbits_exit_2(tmp_path, capsys, args):
    assert main(["simulate", str(PAPER), "--out", str(tmp_path / "x"), *args]) == 2


def test_output_path_that_is_a_file_exits_2(tmp_path, capsys):
    target = tmp_path / "file"
    target.write_text("keep")
    assert main(["simulate", str(PAPER), "--out", str(target), "--orbits", "1"]) == 2
    assert target.read_text() == "keep"
