"""``lincoulomb invariant``: paper designs, JSON keys, figures, bounds and bad input."""

import json

import pytest

from lincoulomb.cli import main

from conftest import DESIGNS

CIRCULAR = (DESIGNS / "hogan2010-circular.toml").read_text()
ELLIPTIC = (DESIGNS / "hogan2010-elliptic.toml").read_text()


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_circular_design_reproduces_table2(capsys):
    code, out, _ = run(capsys, "invariant", DESIGNS / "hogan2010-circular.toml", "--json")
    d = json.loads(out)
    assert code == 0 and d["passed"] is True and d["orbit"] == "circular"
    assert d["charges_uC"] == pytest.approx([13.794, -13.794, 2.249], abs=5e-4)
    assert d["gamma"] == pytest.approx(-1.093e-11, rel=5e-4)
    assert d["charge_products_nominal_C2"] == pytest.approx([-1.4654e-10, -6.7361e-11, -2.0090e-11], rel=5e-5)
    assert len(d["charge_products_C2"]) == 3
    v = d["verification"]
    assert set(v) >= {"max_ratio_error", "max_collinearity_error_m", "max_separation_error_m"}
    assert v["max_ratio_error"] < 1e-5 and v["max_separation_error_m"] < 1e-3
    assert v["stability"]["unstable"] is True
    assert d["gamma_check"]["candidates_missed"] is False


def test_elliptic_design_reproduces_table4_and_writes_figures(capsys, tmp_path):
    out_dir = tmp_path / "out"
    code, out, _ = run(capsys, "invariant", DESIGNS / "hogan2010-elliptic.toml", "--json", "--out", out_dir)
    d = json.loads(out)
    assert code == 0 and d["orbit"] == "elliptic"
    assert d["charges_uC"] == pytest.approx([11.777, -11.777, 1.920], abs=5e-4)
    assert d["gamma"] == pytest.approx(-7.969e-12, rel=1e-4)
    assert d["semi_major_axes_m"] == pytest.approx([30.0, 15.0, 37.5])
    assert d["verification"]["separation_range_m"]["r12"] == pytest.approx([40.0, 50.0], abs=1e-3)
    for name in ("gamma.png", "trajectories.png", "separations.png", "deviations.png"):
        assert (out_dir / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    saved = json.loads((out_dir / "result.json").read_text())
    assert saved["charges_uC"] == d["charges_uC"] and "gamma.png" in saved["files"]


def test_text_summary(capsys):
    code, out, _ = run(capsys, "invariant", DESIGNS / "hogan2010-circular.toml")
    assert code == 0 and "13.7937" in out and "PASSED" in out and "Floquet" in out


def test_bound_below_optimum_exits_1_with_required_bound(capsys, write_design):
    path = write_design(CIRCULAR + "\n[charge]\nmax_abs_uC = 10.0\n")
    code, out, err = run(capsys, "invariant", path, "--json")
    d = json.loads(out)
    assert code == 1 and d["passed"] is False
    assert d["charge_bound"]["satisfied"] is False
    assert d["charge_bound"]["shortfall_uC"] == pytest.approx(3.7937, abs=1e-3)
    assert "cannot be held" in err and "13.79" in err
    assert len(err.strip().splitlines()) == 1


def test_text_writes_units_and_symbols_alike(capsys, write_design):
    """The charge bound's own words (an analysis's message) in μC like every other charge of the summary."""
    code, out, _ = run(capsys, "invariant", write_design(CIRCULAR + "\n[charge]\nmax_abs_uC = 10.0\n"))
    lines = out.splitlines()
    assert code == 1 and "  charges q1, q2, q3 = [13.7937, -13.7937, 2.24898] μC (largest 13.7937 μC)" in lines
    assert ("  charge bound: the shape cannot be held with |q| ≤ 10 μC: the smallest possible largest charge is "
            "13.7937 μC; raise the bound by 3.79372 μC (37.9 %)") in lines
    assert lines[0].startswith("design hogan2010-circular: circular collinear shape, χ = 0.5, masses [100, 75, 50] kg")
    assert "uC" not in out and "C^2" not in out and "chi" not in out


def test_bound_above_optimum_passes(capsys, write_design):
    path = write_design(CIRCULAR + "\n[charge]\nmax_abs_uC = 15.0\n")
    code, out, _ = run(capsys, "invariant", path, "--json")
    d = json.loads(out)
    assert code == 0 and d["charge_bound"]["satisfied"] is True
    lo, hi = d["charge_bound"]["gamma_intervals_C2"][0]
    assert lo < d["gamma"] < hi


def test_failed_verification_exits_1(capsys, write_design):
    path = write_design(ELLIPTIC.replace("masses_kg = [100.0, 75.0, 50.0]",
                                         "masses_kg = [100.0, 75.0, 50.0]\ndebye_length_m = 100.0")
                        .replace("periods = 3.0", "periods = 1.0"))
    code, out, err = run(capsys, "invariant", path)
    assert code == 1 and "FAILED" in out and "r23/r12" in err


@pytest.mark.parametrize("old, new, field", [
    ("masses_kg = [100.0, 75.0, 50.0]", "masses_kg = [100.0, 75.0]", "formation.masses_kg"),
    ("masses_kg = [100.0, 75.0, 50.0]", "masses_kg = [100.0, 75.0, -50.0]", "formation.masses_kg"),
    ("separations_m = [50.0, 25.0]", "separations_m = [50.0, 0.0]", "shape.separations_m"),
    ("periapsis_separations_m = [40.0, 20.0]", "periapsis_separations_m = [60.0, 30.0]",
     "shape.periapsis_separations_m"),
    ("periapsis_separations_m = [40.0, 20.0]", "periapsis_separations_m = [40.0, 25.0]",
     "shape.periapsis_separations_m"),
    ("period_s = 14400.0", "period_s = 0.0", "shape.period_s"),
    ("period_s = 14400.0", "period_s = -3.0", "shape.period_s"),
    ("period_s = 14400.0", "", "shape.period_s"),
    ("periods = 3.0", "periods = 3.0\nsteps = 2", "simulation.steps"),
    ("[formation]", "[formation]\ndebye_length_m = -1.0", "formation.debye_length_m"),
])
def test_bad_input_exits_2_naming_the_field(capsys, write_design, old, new, field):
    assert old in ELLIPTIC
    code, out, err = run(capsys, "invariant", write_design(ELLIPTIC.replace(old, new)))
    assert code == 2 and out == ""
    assert field in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_other_design_kind_is_bad_input(capsys):
    code, _, err = run(capsys, "invariant", DESIGNS / "natarajan2006.toml")
    assert code == 2 and "not a three-craft invariant shape" in err


def test_simulation_failure_exits_1(capsys, monkeypatch):
    import lincoulomb.invariant.analysis as analysis
    from lincoulomb.core.errors import SimulationError

    def failing(*args, **kwargs):
        raise SimulationError("craft collide at t = 1 s")

    monkeypatch.setattr(analysis, "verify_design", failing)
    code, out, err = run(capsys, "invariant", DESIGNS / "hogan2010-circular.toml")
    assert code == 1 and out == "" and "simulation failed: craft collide" in err


def test_long_window_fails_on_the_instability_not_the_integrator(capsys, write_design):
    """40 periods: the unstable shape drifts away (exit 1), and the message says why."""
    code, _, err = run(capsys, "invariant", write_design(CIRCULAR.replace("periods = 3.0", "periods = 40.0")))
    assert code == 1 and "open-loop unstable" in err and "Floquet multiplier" in err


def test_highly_eccentric_shape_is_verified_against_a_converged_kepler_solution(tmp_path, capsys):
    # e = 0.984: the reference separations need a Kepler solver that converges there
    path = tmp_path / "ecc.toml"
    path.write_text('name = "ecc"\n[formation]\nmasses_kg = [1.0, 1000.0, 0.01]\n[shape]\n'
                    'separations_m = [50.0, 25.0]\nperiapsis_separations_m = [0.4, 0.2]\nperiod_s = 14400.0\n')
    assert main(["invariant", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["eccentricity"] == pytest.approx(0.984, abs=1e-3)
    assert out["verification"]["max_separation_error_m"] < 1e-3
