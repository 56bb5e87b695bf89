"""``lincoulomb invariant`` with a [control] section: the controller's JSON, figures, exit codes and bad input."""

import json

import pytest

from lincoulomb.cli import main

from conftest import DESIGNS

HELD = (DESIGNS / "hogan2010-circular-held.toml").read_text()
# a short proof keeps the test cheap: 3 periods already take the in-plane errors down by 1e-4 (the law decays
# at 0.745 n, a factor 110 per period in its slowest mode)
SHORT = HELD.replace("periods = 20.0", "periods = 3.0").replace("capture = true", "capture = false")
# the capture search ends where the charges saturate (~20 ms of OSQP per saturated step): 2-period runs at
# P/25 with a 1 cm allowance keep it to a few seconds
CAPTURE = (HELD.replace("periods = 20.0", "periods = 3.0").replace("capture_periods = 5.0", "capture_periods = 2.0")
           .replace("control_period_s = 144.0", "control_period_s = 576.0")
           .replace("max_separation_error_m = 0.05 ", "max_separation_error_m = 0.01 ")
           .replace("out_of_plane_bend_rad = 1e-3", "out_of_plane_bend_rad = 3e-4"))


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_held_design_reports_the_controller(capsys, write_design, tmp_path):
    path = write_design(SHORT)
    code, out, _ = run(capsys, "invariant", path, "--json", "--out", tmp_path / "out")
    d = json.loads(out)
    assert code == 0 and d["passed"] is True
    c = d["control"]
    assert {"law", "gain", "uncontrollable", "closed_loop_eigenvalues", "floquet_multipliers",
            "max_abs_floquet_multiplier", "nonlinear", "capture"} <= set(c)
    assert len(c["gain"]) == 3 and len(c["gain"][0]) == 6
    assert {m["direction"] for m in c["uncontrollable"]} == {"angular-momentum level H_z", "out-of-plane bending",
                                                            "tilt of the spin plane (H_x, H_y)"}
    assert all(re < 0 for re, _ in c["closed_loop_eigenvalues"])
    assert c["max_abs_floquet_multiplier"] == pytest.approx(0.00925, abs=2e-4)
    assert c["continuous_lqr"]["stable_when_sampled"] is False
    nl = c["nonlinear"]
    assert {"periods", "max_ratio_error", "max_separation_error_m", "max_collinearity_error_m", "max_abs_charge_uC",
            "saturated_fraction"} <= set(nl)
    assert nl["periods"] == 3.0 and [k["name"] for k in nl["cases"]] == ["in-plane", "out-of-plane",
                                                                        "angular momentum", "combined"]
    assert nl["max_separation_error_m"] < 1e-3 and nl["max_abs_charge_uC"] <= 15.173
    assert c["capture"] is None
    names = [r["name"] for r in d["requirements"]]
    assert {"max_floquet_multiplier", "hold_max_separation_error_m", "hold_max_collinearity_error_m"} <= set(names)
    for name in ("hold_errors.png", "hold_charges.png"):
        assert (tmp_path / "out" / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    code, text, _ = run(capsys, "invariant", path)
    assert code == 0 and "discrete LQR" in text and "diverges" in text and "out-of-plane" in text


def test_capture_search(capsys, write_design):
    """The bisection through the batch runner brackets the largest multiple of the in-plane case still held."""
    code, out, _ = run(capsys, "invariant", write_design(CAPTURE), "--json")
    d = json.loads(out)
    assert code == 0, [r for r in d["requirements"] if not r["passed"]]
    cap = d["control"]["capture"]
    assert 0.05 < cap["largest_perturbation_m"] < cap["smallest_failed_m"] < 1.05 * cap["largest_perturbation_m"]
    assert cap["limited_by_search"] is False and cap["runs"] >= 5


def test_held_shape_failing_its_limit_exits_1(capsys, write_design):
    """The out-of-plane bend is not controllable at first order: a limit tighter than what it keeps fails."""
    text = SHORT.replace("capture = true", "capture = false") + "\n[requirements]\nhold_max_collinearity_error_m = 1e-4\n"
    code, out, err = run(capsys, "invariant", write_design(text), "--json")
    d = json.loads(out)
    assert code == 1 and d["passed"] is False
    failed = [r for r in d["requirements"] if not r["passed"]]
    assert [r["name"] for r in failed] == ["hold_max_collinearity_error_m"]
    assert "out-of-plane" in failed[0]["detail"] or "combined" in failed[0]["detail"]
    assert "FAILED" in err


def test_bound_below_the_equilibrium_charges_exits_1_with_the_reason(capsys, write_design):
    code, out, _ = run(capsys, "invariant", write_design(SHORT.replace("max_abs_uC = 15.173", "max_abs_uC = 12.0")),
                       "--json")
    d = json.loads(out)
    assert code == 1 and d["control"]["designed"] is False
    assert "raise the bound by 1.79372 μC" in d["control"]["error"]
    assert any(r["name"] == "hold_law" and not r["passed"] for r in d["requirements"])


@pytest.mark.parametrize("old, new, key", [
    ('law = "lqr"', 'law = "pd"', "control.law"),
    ("control_period_s = 144.0", "control_period_s = 145.0", "control.control_period_s"),
    ("control_period_s = 144.0", "control_period_s = 1.0", "control.control_period_s"),
    ("charge_margin = 0.1 ", "charge_margin = -0.1 ", "control.charge_margin"),
    ("bending_damper = 0.5", "bending_damper = 1.5", "control.bending_damper"),
    ("bending_damper = 0.5", "bending_damper = 0.5\nq_diag = [1, 1, 1, 0, 0, 0]\nr_diag = [1, 1, 1]",
     "control.max_separation_error_m"),
    ("momentum_feedforward = true", "momentum_feedforward = 1", "control.momentum_feedforward"),
    ("periods = 20.0", "periods = -1.0", "hold.periods"),
    ("separation_errors_m = [0.05, -0.03]", "separation_errors_m = [0.05]", "hold.separation_errors_m"),
    ("capture_periods = 5.0", "capture_periods = 5.0\ncaptur = true", "hold.captur"),
])
def test_bad_control_input_exits_2_naming_the_key(capsys, write_design, old, new, key):
    assert old in HELD
    code, _, err = run(capsys, "invariant", write_design(HELD.replace(old, new, 1)))
    assert code == 2 and err.count("\n") == 1 and key in err


def test_hold_needs_a_control_section(capsys, write_design):
    plain = (DESIGNS / "hogan2010-circular.toml").read_text()
    code, _, err = run(capsys, "invariant", write_design(plain + "\n[hold]\nperiods = 3.0\n"))
    assert code == 2 and "hold" in err and "[control]" in err
    code, _, err = run(capsys, "invariant", write_design(plain + "\n[requirements]\nmin_capture_m = 1.0\n"))
    assert code == 2 and "requirements.min_capture_m" in err
