"""Flight code (`lincoulomb export c`): the exported C compiled with the system compiler, against the Python law.

Two independent implementations agree: the compiled C (CasADi's and OSQP's generated code, called
through ctypes and through the harness program) and lincoulomb's Python law
(`lincoulomb.flight.law.python_step`: `charge_command`, `two_craft_charges`, `MPCPolicy`), on 1000
random states spanning the saturated and unsaturated regions, and in the loop on the nonlinear plant.
"""

import dataclasses
import hashlib
import json
import re
from pathlib import Path

import numpy as np
import pytest

from lincoulomb.cli import main
from lincoulomb.core.codegen import compiler
from lincoulomb.design import load_design
from lincoulomb.flight.build import CompiledLaw, compile_export, run_harness, static_size
from lincoulomb.flight.ccode import export_files
from lincoulomb.flight.law import flight_law, mpc_policy, python_step, python_steps
from lincoulomb.flight.loop import flown_response
from lincoulomb.tether.nonlinear.simulate import nonlinear_response

ROOT = Path(__file__).resolve().parents[1]
DESIGNS = ROOT / "designs"
needs_cc = pytest.mark.skipif(compiler() is None, reason="no C compiler (cc, gcc or $CC) to build the export")


def _design(name, period=None):
    design = load_design(DESIGNS / f"{name}.toml")
    if period is not None:
        design = dataclasses.replace(design, simulation=dataclasses.replace(design.simulation, control_period=period))
    return design


def _write(folder, files):
    folder.mkdir(parents=True, exist_ok=True)
    for name, data in files.items():
        (folder / name).write_bytes(data)
    return folder


_BUILT = {}


def _built(tmp_path_factory, name, period=None):
    key = (name, period)
    if key not in _BUILT:
        design = _design(name, period)
        files = export_files(design, "0" * 64, f"{name}.toml")
        _BUILT[key] = (design, compile_export(_write(tmp_path_factory.mktemp(name), files)))
    return _BUILT[key]


def _random_states(design, count=1000, seed=21):
    """States from near the equilibrium to well past the charge bound: δL to ±2 m, angles to ±0.2 rad."""
    rng = np.random.default_rng(seed)
    f = design.formation
    scale = np.array([2.0, 0.2, 0.2, 2e-3 * f.separation * f.orbit_rate, 0.2 * f.orbit_rate, 0.2 * f.orbit_rate])
    return rng.uniform(-1.0, 1.0, (count, 6)) * scale


@needs_cc
@pytest.mark.parametrize("name", ["natarajan2006", "natarajan2006-saturated", "natarajan2006-lqr"])
def test_fixed_gain_laws_equal_the_python_law(tmp_path_factory, name):
    design, built = _built(tmp_path_factory, name)
    law = flight_law(design)
    states = _random_states(design)
    expected = python_steps(law, states)
    compiled = CompiledLaw(built).steps(states)
    assert np.max(np.abs(compiled - expected) / np.abs(expected)) < 1e-12
    # the harness prints 17 significant digits: it reads back to the same doubles as the ctypes call
    assert np.array_equal(run_harness(built, states), compiled)
    saturated = np.mean([python_step(law, s)["saturated"] for s in states[:300]])
    if law.bound is not None:
        assert 0.2 < saturated < 0.8            # both regions are covered
        assert np.max(np.abs(compiled)) == pytest.approx(law.max_abs_charge_C * 1e6, rel=1e-15)
    else:
        assert saturated == 0.0


@needs_cc
def test_the_clipped_allocation_is_the_closed_form(tmp_path_factory):
    from lincoulomb.core.allocation import two_craft_charges

    design, built = _built(tmp_path_factory, "natarajan2006-saturated")
    c = CompiledLaw(built)
    for state in _random_states(design, 200, seed=3):
        out = c.step(state)
        q1, q2 = two_craft_charges(out["commanded_C2"], design.max_abs_charge)
        assert out["charges_uC"] == pytest.approx((q1 * 1e6, q2 * 1e6), rel=1e-12)
        assert out["saturated"] == (out["code"] == 1)
        if abs(abs(out["commanded_C2"]) / design.max_abs_charge**2 - 1) > 1e-12:
            assert out["saturated"] == (abs(out["commanded_C2"]) > design.max_abs_charge**2)


@needs_cc
def test_mpc_equals_the_python_policy_to_the_solver_tolerance(tmp_path_factory):
    design, built = _built(tmp_path_factory, "natarajan2006-mpc")
    law = flight_law(design)
    policy, c = mpc_policy(law), CompiledLaw(built)
    errors, solved = [], 0
    for state in _random_states(design):
        p, q = python_step(law, state, policy), c.step(state)
        errors.append(abs(p["applied_C2"] - q["applied_C2"]) / law.q_scale_C2)
        solved += q["qp_solved"]
    assert 200 < solved < 900                     # the rollout and the QP are both exercised
    assert solved == policy.stats.solves          # the same steps call OSQP
    assert max(errors) < 1e-8                     # OSQP's eps_abs = eps_rel = 1e-9


@needs_cc
@pytest.mark.parametrize("name, period", [("natarajan2006-saturated", 60.0), ("natarajan2006-lqr", 120.0),
                                          ("natarajan2006-mpc", None)])
def test_the_compiled_law_flies_the_nonlinear_plant_like_the_python_law(tmp_path_factory, name, period):
    design, built = _built(tmp_path_factory, name, period)
    python = nonlinear_response(design)
    flown = flown_response(design, CompiledLaw(built).step)
    reference = python.signals["dL"]
    assert np.max(np.abs(flown.signals["dL"] - reference)) < 1e-9 * np.max(np.abs(reference))
    assert np.max(np.abs(flown.signals["Q"] - python.signals["Q"])) < 1e-9 * np.max(np.abs(python.signals["Q"]))


@needs_cc
def test_the_readme_lists_what_the_harness_prints(tmp_path_factory):
    design, built = _built(tmp_path_factory, "natarajan2006-saturated")
    text = (built.folder / "README.md").read_text()
    block = re.split(r"\n\nprint[^\n]*\n\n", text.split("These states\n\n")[1])
    states = np.array([[float(v) for v in line.split()] for line in block[0].splitlines()])
    printed = [line.strip() for line in block[1].strip().splitlines()]
    got = run_harness(built, states)
    listed = np.array([[float(v) for v in line.split()] for line in printed])
    assert np.max(np.abs(listed - got) / np.abs(got)) < 1e-12
    size = static_size(built)
    if size is not None:
        assert sum(size.values()) < 64 * 1024


@pytest.mark.parametrize("name", ["natarajan2006-saturated", "natarajan2006-mpc"])
def test_the_export_is_deterministic(name):
    design = _design(name)
    assert export_files(design, "a" * 64, "x.toml") == export_files(_design(name), "a" * 64, "x.toml")


def test_cli_writes_the_files_and_the_header_constants_equal_metrics_json(tmp_path, capsys):
    out = tmp_path / "lqr"
    assert main(["export", "c", str(DESIGNS / "natarajan2006-lqr.toml"), "--out", str(out)]) == 0
    header = (out / "natarajan2006_lqr_controller.h").read_text()
    macros = dict(re.findall(r"#define NATARAJAN2006_LQR_(\w+) (\S+)", header))
    metrics = json.loads((ROOT / "reports" / "natarajan2006-lqr" / "metrics.json").read_text())
    check = metrics["check"]
    sha = hashlib.sha256((DESIGNS / "natarajan2006-lqr.toml").read_bytes()).hexdigest()
    assert macros["DESIGN_SHA256"] == f'"{sha}"' == f'"{metrics["design_sha256"]}"'
    assert float(macros["REFERENCE_CHARGE_PRODUCT_C2"]) == check["reference_charge_product_C2"]
    assert [float(macros["REFERENCE_CHARGE_1_C"]), float(macros["REFERENCE_CHARGE_2_C"])] == check["reference_charges_C"]
    assert float(macros["ORBIT_RATE_RAD_S"]) == check["orbit_rate_rad_s"]
    assert [float(macros[k]) for k in ("GAIN_PSI", "GAIN_PSI_RATE", "GAIN_X", "GAIN_X_RATE")] == check["gains_nd"]["K"]
    assert float(macros["EQUILIBRIUM_PRODUCT_C2"]) == metrics["simulation"]["reference_charge_product_used_C2"]
    assert sorted(p.name for p in out.iterdir()) == sorted(
        ["CMakeLists.txt", "Makefile", "README.md", "harness.c", "lincoulomb-manifest.json",
         "natarajan2006_lqr_controller.c", "natarajan2006_lqr_controller.h", "natarajan2006_lqr_law.c",
         "natarajan2006_lqr_law.h"])
    first = {p.name: p.read_bytes() for p in out.iterdir()}
    assert main(["export", "c", str(DESIGNS / "natarajan2006-lqr.toml"), "--out", str(out)]) == 0   # its own dir
    assert {p.name: p.read_bytes() for p in out.iterdir()} == first


@pytest.mark.parametrize("name, word", [("trio-geo", "three-craft"), ("hogan2010-circular-held", "two-craft laws"),
                                        ("unequal-spheres", "equal radii"),
                                        ("natarajan2006-libration", "[libration]")])
def test_a_design_without_an_export_exits_2_naming_why(tmp_path, capsys, name, word):
    path = DESIGNS / f"{name}.toml"
    if name == "unequal-spheres":
        path = tmp_path / "unequal.toml"
        path.write_text((DESIGNS / "natarajan2006-voltage.toml").read_text().replace(
            "sphere_radii_m = [1.0, 1.0]", "sphere_radii_m = [1.0, 0.8]"))
    assert main(["export", "c", str(path), "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert word in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "x").exists()


def test_a_foreign_directory_is_refused(tmp_path, capsys):
    (tmp_path / "mine.c").write_text("int main(void) { return 0; }\n")
    assert main(["export", "c", str(DESIGNS / "natarajan2006.toml"), "--out", str(tmp_path)]) == 2
    assert "not written by lincoulomb" in capsys.readouterr().err
    assert [p.name for p in tmp_path.iterdir()] == ["mine.c"]
    assert main(["export", "c", str(DESIGNS / "natarajan2006.toml")]) == 2


def _with_export(tmp_path, name, extra="[export]\nc = true\n"):
    text = (DESIGNS / f"{name}.toml").read_text()
    path = tmp_path / f"{name}-export.toml"
    path.write_text(text.replace(f'name = "{name}"', f'name = "{name}-export"') + "\n" + extra)
    return path


@pytest.mark.slow
@needs_cc
def test_the_report_gains_the_flight_code_section_only_when_asked(tmp_path):
    from lincoulomb.design import read_design

    loaded = read_design(_with_export(tmp_path, "natarajan2006-lqr"))
    analysis = loaded.kind.analyze(loaded.design)
    figures = analysis.metrics()["flight_code"]
    assert figures["compiled"] and figures["states"] == 1000
    assert figures["max_rel_error_charges"] < 1e-12 and figures["loop_max_rel_error_dL"] < 1e-9
    from lincoulomb.flight.report import section

    text = " ".join(str(b) for b in section(figures).blocks)
    assert "natarajan2006_lqr_export_step" in text
    plain = read_design(DESIGNS / "natarajan2006-lqr.toml")
    assert plain.kind.analyze(plain.design).flight is None


def test_export_c_on_a_law_without_an_export_is_a_design_file_error(tmp_path, capsys):
    path = _with_export(tmp_path, "natarajan2006-libration")
    assert main(["check", str(path)]) == 2
    assert "export.c" in capsys.readouterr().err
    bad = _with_export(tmp_path, "natarajan2006", "[export]\nc = 1\n")
    assert main(["check", str(bad)]) == 2
    assert "export.c" in capsys.readouterr().err


@needs_cc
def test_the_voltage_allocation_equals_the_actuator_loops(tmp_path_factory):
    design, built = _built(tmp_path_factory, "natarajan2006-voltage")
    law, c = flight_law(design), CompiledLaw(built)
    clipped = 0
    states = _random_states(design) * np.array([5.0, 1.0, 1.0, 5000.0, 1.0, 1.0])   # δL ±10 m, δL' ±10 L_ref Ω
    for state in states:                              # commands within and beyond the 30 kV limit
        p, q = python_step(law, state), c.step(state)
        assert q["charges_uC"] == pytest.approx(p["charges_uC"], rel=1e-12)
        assert q["voltages_kV"] == pytest.approx(p["voltages_kV"], rel=1e-12)
        assert q["saturated"] == p["saturated"]
        clipped += p["saturated"]
        assert max(abs(v) for v in q["voltages_kV"]) <= 30.0 * (1 + 1e-15)
    assert 100 < clipped < 900
    assert run_harness(built, _random_states(design, 20)).shape == (20, 4)     # charges, then voltages


@pytest.mark.slow
@needs_cc
def test_the_compiled_voltages_fly_the_actuator_loop_like_python(tmp_path_factory):
    from lincoulomb.actuator.closedloop import actuator_response
    from lincoulomb.flight.loop import flown_actuator_response

    design, built = _built(tmp_path_factory, "natarajan2006-voltage", 60.0)
    # the stiff charging lag amplifies round-off to the integrator's tolerance: at the design's rel_tol = 1e-10
    # a one-ulp change of the voltages alone moves δL by 2.5e-9, so both runs integrate at 1e-12
    design = dataclasses.replace(design, simulation=dataclasses.replace(design.simulation, rel_tol=1e-12,
                                                                        abs_tol=1e-14))
    python = actuator_response(design)
    flown = flown_actuator_response(design, CompiledLaw(built).step)
    reference = python.signals["dL"]
    assert np.max(np.abs(flown.signals["dL"] - reference)) < 1e-9 * np.max(np.abs(reference))
