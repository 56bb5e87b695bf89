"""``lincoulomb barycenter``: design loading, JSON rows, figures, bad input."""

import json

import pytest

from lincoulomb.barycenter.designfile import BarycenterDesign
from lincoulomb.cli import main
from lincoulomb.design import load_design
from lincoulomb.core.errors import DesignFileError

from conftest import DESIGNS

DESIGN = DESIGNS / "schaub-kim-table1.toml"
TEXT = DESIGN.read_text()
NO_MOMENTUM = TEXT[:TEXT.index("[momentum]")]


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_design_loads_as_barycenter():
    design = load_design(DESIGN, "barycenter")
    assert isinstance(design, BarycenterDesign)
    assert design.chief[0] == 6739.6e3 and design.masses == (1.0, 1.0)
    assert design.momentum is not None and design.momentum.size == 3 and design.momentum.j2
    with pytest.raises(DesignFileError, match="not a two-craft tether design"):
        load_design(DESIGN, "tether")


def test_json_rows_beside_the_paper(capsys, write_design):
    code, out, _ = run(capsys, "barycenter", str(write_design(NO_MOMENTUM)), "--json")
    d = json.loads(out)
    assert code == 0 and d["passed"] is True and d["momentum"] is None
    assert [r["element"] for r in d["rows"]] == ["a", "e", "i", "raan", "argp", "M"]
    keys = {"dR_m", "dR_dot_m_s", "eps_dR_pct", "eps_dR_dot_pct", "paper_dR_m", "paper_dR_dot_m_s",
            "paper_eps_dR_pct", "paper_eps_dR_dot_pct"}
    assert all(keys <= set(r) for r in d["rows"])
    argp = d["rows"][4]
    assert argp["dR_m"] == pytest.approx(7.4125e-2, rel=2e-5) and argp["paper_dR_m"] == 7.4125e-2
    assert d["rows"][0]["dR_m"] == 0.0 and d["rows"][0]["eps_dR_pct"] == 0.0
    assert d["conventions"]["sizing"] == "paper" and d["conventions"]["eval_M_deg"] == pytest.approx(-19.0)
    assert len(d["sweeps"]) == 6 and len(d["sweeps"][1]["dR_m"]) == 10


def test_full_design_writes_figures_and_passes_checks(capsys, tmp_path):
    out_dir = tmp_path / "out"
    code, out, _ = run(capsys, "barycenter", str(DESIGN), "--out", str(out_dir))
    assert code == 0 and "check oeb_sum_second_order: pass" in out
    for name in ("fig1_deviations.png", "fig2_dRdot_vs_dR.png", "momentum_oeb.png"):
        assert (out_dir / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    d = json.loads((out_dir / "barycenter.json").read_text())
    assert {c["name"] for c in d["checks"]} == {"momentum_changes_only_by_gravity_torque", "oeb_sum_second_order"}
    assert all(c["passed"] for c in d["checks"])
    assert d["momentum"]["scaling"]["oeb_sum_exponents"]["i"] == pytest.approx(2.0, abs=0.02)


@pytest.mark.parametrize("old, new, field", [
    ("e = 9.0e-4", "e = 1.0", "chief.e"),
    ("e = 9.0e-4", "e = 1.5", "chief.e"),
    ("a_m = 6739.6e3", "a_m = -6739.6e3", "chief.a_m"),
    ("a_m = 6739.6e3", "a_m = 0.0", "chief.a_m"),
    ("masses_kg = [1.0, 1.0]", "masses_kg = [1.0]", "craft.masses_kg"),
    ("masses_kg = [50.0, 75.0, 100.0]", "masses_kg = [50.0]", "momentum.masses_kg"),
    ("i_deg = 51.7", "i_deg = 200.0", "chief.i_deg"),
    ('sizing = "paper"', 'sizing = "rms"', "study.sizing"),
    ("j2 = true", "j2 = 1", "momentum.j2"),
    ("steps = 10", "stepz = 10", "study.stepz"),
])
def test_bad_input_exits_2_naming_the_field(capsys, write_design, old, new, field):
    assert old in TEXT
    code, out, err = run(capsys, "barycenter", str(write_design(TEXT.replace(old, new, 1))))
    assert code == 2 and out == ""
    assert err.startswith(f"lincoulomb barycenter: error: {field}") and err.count("\n") == 1
    assert "Traceback" not in err


def test_missing_chief_is_not_a_barycenter_design(capsys):
    code, _, err = run(capsys, "barycenter", str(DESIGNS / "natarajan2006.toml"))
    assert code == 2 and "is a two-craft tether design" in err and "orbit-element barycenter design" in err


def test_uncharged_equatorial_formation_is_no_internal_error(tmp_path, capsys):
    # zero charges leave no Coulomb impulse to compare with; an equatorial chief leaves i, raan and argp
    # singular: neither is a bug in the design, and neither may crash or fail the physics checks
    text = (DESIGNS / "schaub-kim-table1.toml").read_text().replace("i_deg = 51.7", "i_deg = 0.0")
    text = text.replace("charges_C = [4.0e-6, -3.0e-6, 3.6e-6]", "charges_C = [0.0, 0.0, 0.0]")
    path = tmp_path / "flat.toml"
    path.write_text(text)
    code = main(["barycenter", str(path), "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0, out["checks"]
    assert "raan" in out["checks"][1]["detail"]


def test_duplicate_scales_exit_2(tmp_path, capsys):
    text = (DESIGNS / "schaub-kim-table1.toml").read_text().replace("scales = [0.5, 1.0, 2.0, 4.0]", "scales = [1.0, 1.0]")
    path = tmp_path / "dup.toml"
    path.write_text(text)
    assert main(["barycenter", str(path)]) == 2
    assert "scales" in capsys.readouterr().err
