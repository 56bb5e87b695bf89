"""The nonlinear loop with real actuators, the [actuator] section and what check reports (issue 15)."""

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from lincoulomb.actuator.closedloop import actuator_response, reference_voltages
from lincoulomb.actuator.elastance import K_C, msm_forces
from lincoulomb.core.errors import DesignFileError, SimulationError
from lincoulomb.design import load_design

ROOT = Path(__file__).resolve().parents[1]
DESIGN = ROOT / "designs" / "natarajan2006-voltage.toml"


@pytest.fixture(scope="module")
def design():
    return load_design(DESIGN)


def _with(design, **changes):
    return dataclasses.replace(design, actuator=dataclasses.replace(design.actuator, **changes))


def test_reference_voltages_closed_form(design):
    # q1 = -q2 = 1.4419 uC (Eqs. 21-22) between 1 m spheres 25 m apart: V = +-k_c q (1/R - 1/L)
    q = design.formation.reference_charges[0]
    v = reference_voltages(design)
    assert v == pytest.approx([K_C * q * (1 - 1 / 25), -K_C * q * (1 - 1 / 25)], rel=1e-14)


def test_fast_actuator_reproduces_the_charge_loop(design):
    # an unbounded, nearly instantaneous actuator: charges -> voltages -> charges is the identity, and the
    # loop is the charge-commanding nonlinear loop of lincoulomb.tether.nonlinear
    from lincoulomb.tether.nonlinear.simulate import nonlinear_response

    fast = _with(design, charging_time_constant_s=1e-3, max_abs_voltage_kV=None, max_abs_current_uA=None)
    r = actuator_response(fast, orbits=1.0)
    n = nonlinear_response(design, orbits=1.0)
    assert np.max(np.abs(r.dL - n.dL)) < 1e-6 * design.formation.separation
    assert np.max(np.abs(r.q1 - n.q1)) < 1e-4 * abs(n.q1[0])
    assert (r.units["q1"], r.units["V1"], r.units["I1"]) == ("μC", "kV", "μA")
    # the realised voltages are what the elastance gives for the realised charges (the MSM forces agree too)
    k = 37
    L = design.formation.separation + r.dL[k]
    spheres = [(np.array([[L, 0, 0]]), np.array([1.0])), (np.array([[0.0, 0, 0]]), np.array([1.0]))]
    forces, _ = msm_forces(spheres, np.array([r.V1[k], r.V2[k]]) * 1e3)
    assert forces[0][0] == pytest.approx(K_C * r.q1[k] * r.q2[k] * 1e-12 / L**2, rel=1e-9)


def _figures(history, v_max=None, i_max=None):
    from lincoulomb.actuator.closedloop import actuator_figures

    return actuator_figures(history, v_max, i_max)


def test_voltage_limit_clips_and_current_limit_saturates(design):
    clipped = _figures(actuator_response(_with(design, max_abs_voltage_kV=12.6), orbits=1.5), v_max=12.6e3)
    # the realised charges lag the clipped targets by 1 s while L moves: within 1e-5 of the limit
    assert clipped["peak_voltage_kV"] <= 12.6 * (1 + 1e-5)
    assert clipped["peak_commanded_voltage_kV"] > 12.6 and clipped["voltage_saturated_fraction"] > 0
    rate = _figures(actuator_response(_with(design, max_abs_current_uA=1.2e-5), orbits=1.5), i_max=1.2e-11)
    assert rate["peak_current_uA"] <= 1.2e-5 * (1 + 1e-9)
    assert rate["current_saturated_fraction"] > 0


def test_sampled_control_holds_the_voltages_between_control_instants(design):
    """With a control period the voltages the law sets are held (the sampled-data engine), and the loop tends to
    the continuous one as the period shrinks (first order in the period)."""
    continuous = actuator_response(design, orbits=1.0)
    errors = []
    for period in (240.0, 120.0, 60.0):
        held = actuator_response(dataclasses.replace(design, simulation=dataclasses.replace(
            design.simulation, control_period=period)), orbits=1.0)
        assert held.hold and not continuous.hold
        errors.append(np.max(np.abs(held.dL - continuous.dL)))
    assert errors[0] > errors[1] > errors[2]
    assert errors[1] / errors[2] == pytest.approx(2.0, rel=0.25)


def test_sampled_control_allocates_within_the_voltage_limit(design):
    """Sampled, the flight computer allocates the command within the voltage limit (the voltage-bounded OSQP
    allocator for unequal spheres, the closed form for equal ones): the held potentials never exceed it, and
    at a limit that binds the potentials sit on it."""
    for radii in (((1.0,), (1.0,)), ((1.0,), (1.3,))):
        act = dataclasses.replace(design.actuator, sphere_radii_m=radii, max_abs_voltage_kV=12.8)
        held = dataclasses.replace(design, actuator=act, simulation=dataclasses.replace(
            design.simulation, control_period=120.0))
        h = actuator_response(held, orbits=0.3)
        peak = _figures(h, v_max=12.8e3)
        # the held potentials stay within the limit up to the lag of the charges (1 s) behind them
        assert peak["peak_voltage_kV"] <= 12.8 * (1 + 1e-3)
        assert peak["peak_commanded_voltage_kV"] > 12.8 and peak["voltage_saturated_fraction"] > 0


def test_check_reports_the_actuator(design):
    from lincoulomb import evaluate

    result = evaluate(design)
    a = result.analysis.actuator.check
    assert a.lag.tau_s == pytest.approx(design.law.c2 / design.law.c1 / design.formation.orbit_rate, rel=1e-12)
    assert a.lag.eigen_below < 0 < a.lag.eigen_above
    assert a.lag_margin == pytest.approx(a.lag.tau_s / 1.0)
    names = [r.name for r in result.requirements]
    assert "max_abs_voltage_kV" in names and "min_lag_margin" in names
    d = json.loads(json.dumps(result.to_dict(), default=float))
    assert d["actuator"]["voltage_margin"] == pytest.approx(1 - a.reference_voltages_V[0] / 30e3)
    # a lag beyond the bound fails min_lag_margin
    slow = evaluate(_with(design, charging_time_constant_s=5000.0))
    assert not {r.name: r for r in slow.requirements}["min_lag_margin"].passed


@pytest.mark.parametrize("section,message_key", [
    ("sphere_radii_m = [1.0]", "actuator.sphere_radii_m"),
    ("sphere_radii_m = [1.0, -1.0]", "actuator.sphere_radii_m"),
    ("sphere_radii_m = [1.0, 24.5]", "actuator.sphere_radii_m"),          # the spheres would touch
    ("sphere_radii_m = [1.0, \"a\"]", "actuator.sphere_radii_m"),
    ("sphere_radii_m = [[0.5, 0.5], 1.0]", "actuator.sphere_offsets_m|actuator.sphere_radii_m"),
    ("sphere_radii_m = [[0.5, 0.5], 1.0]\nsphere_offsets_m = [[[0, 1, 0]], [[0, 0, 0]]]", "actuator.sphere_offsets_m"),
    ("sphere_radii_m = [1.0, 1.0]\nsphere_offsets_m = [[[0, 0]], [[0, 0, 0]]]", "actuator.sphere_offsets_m"),
    ("sphere_radii_m = [1.0, 1.0]\nmax_abs_voltage_kV = 0", "actuator.max_abs_voltage_kV"),
    ("sphere_radii_m = [1.0, 1.0]\ncharging_time_constant_s = -1", "actuator.charging_time_constant_s"),
    ("sphere_radii_m = [1.0, 1.0]\ncharging_time_constant_s = 1e-3", "actuator.charging_time_constant_s"),
    ("sphere_radii_m = [1.0, 1.0]\nmax_abs_current_uA = true", "actuator.max_abs_current_uA"),
    ("sphere_radii_m = [1.0, 1.0]\nvoltage = 3", "actuator.voltage"),
])
def test_bad_actuator_keys_name_the_key(tmp_path, section, message_key):
    base = (ROOT / "designs" / "natarajan2006.toml").read_text().split("[report]")[0]
    path = tmp_path / "bad.toml"
    path.write_text(base + "\n[actuator]\n" + section + "\n")
    with pytest.raises(DesignFileError) as err:
        load_design(path)
    assert any(k == err.value.field for k in message_key.split("|")), err.value


@pytest.mark.parametrize("key", ["min_lag_margin = 2", "max_abs_voltage_kV = 30.0"])
def test_actuator_requirements_need_the_section(tmp_path, key):
    base = (ROOT / "designs" / "natarajan2006.toml").read_text().split("[report]")[0]
    path = tmp_path / "bad.toml"
    path.write_text(base.replace("max_settling_orbits = 1.5", "max_settling_orbits = 1.5\n" + key))
    with pytest.raises(DesignFileError) as err:
        load_design(path)
    assert err.value.field == "requirements." + key.split(" ")[0]


def test_multi_sphere_craft_load_and_report_voltages(tmp_path):
    base = (ROOT / "designs" / "natarajan2006.toml").read_text().split("[report]")[0]
    path = tmp_path / "multi.toml"
    path.write_text(base + "\n[actuator]\nsphere_radii_m = [[0.5, 0.5], 1.0]\n"
                           "sphere_offsets_m = [[[0, 1.5, 0], [0, -1.5, 0]], [[0, 0, 0]]]\n")
    d = load_design(path)
    v = reference_voltages(d)
    # a two-sphere craft at the same charge holds a lower potential than one 0.5 m sphere would
    assert 0 < v[0] < K_C * d.formation.reference_charges[0] / 0.5


def test_check_cli_prints_the_actuator(capsys):
    from lincoulomb.cli import main

    assert main(["check", str(DESIGN)]) == 0
    out = capsys.readouterr().out
    assert "largest tolerable charging time constant [s]: 4513.3" in out
    assert "voltages at the reference charges [kV]: +12.4443, -12.4443" in out
    assert "min_lag_margin" in out


def test_current_limit_below_the_loops_peak_current_loses_the_manoeuvre(design):
    # the loop without a current limit needs |dq/dt| up to I_peak; with 0.7 I_peak it no longer converges
    # from the design's initial state, with 1.25 I_peak it does (and the charges never change faster)
    from lincoulomb.tether.saturation import converges

    free = _with(design, max_abs_current_uA=None)
    peak = _figures(actuator_response(free, orbits=4.0))["peak_current_uA"] * 1e-6
    for factor, expected in ((0.7, False), (1.25, True)):
        limited = _with(design, max_abs_current_uA=factor * peak * 1e6)
        try:
            r = actuator_response(limited, orbits=4.0)
            ok = converges(limited, r)
            assert _figures(r)["peak_current_uA"] * 1e-6 <= factor * peak * (1 + 1e-9)
        except SimulationError:   # the craft drift apart
            ok = False
        assert ok is expected


@pytest.mark.slow
def test_capture_grows_with_the_current_limit(design):
    from lincoulomb.actuator.closedloop import current_limit_study

    study = current_limit_study(design, factors=(0.9, 1.0, 1.5, 2.0), iterations=8)
    captured = [c.largest_dL_m for _, _, c in study.rows]
    assert all(b >= a for a, b in zip(captured, captured[1:]))
    # well above the peak current the capture is the voltage-limited one of the design's own 10 uA
    from lincoulomb.actuator.closedloop import capture_dL

    assert captured[-1] == pytest.approx(capture_dL(design, iterations=8).largest_dL_m, abs=1e-3)
    # the design's manoeuvre converges exactly when the capture reaches its dL(0)
    for _, ok, c in study.rows:
        assert ok == (c.largest_dL_m is not None and c.largest_dL_m >= design.initial.dL)


def test_multi_sphere_design_checks_at_the_reference(tmp_path):
    # the nonlinear actuator loop is single-sphere only: check says so and judges the voltage at the reference
    from lincoulomb import evaluate

    base = (ROOT / "designs" / "natarajan2006.toml").read_text().split("[report]")[0]
    path = tmp_path / "multi.toml"
    path.write_text(base.replace("max_settling_orbits = 1.5", "max_settling_orbits = 1.5\nmax_abs_voltage_kV = 30")
                    + "\n[actuator]\nsphere_radii_m = [[0.5, 0.5], 1.0]\n"
                      "sphere_offsets_m = [[[0, 1.5, 0], [0, -1.5, 0]], [[0, 0, 0]]]\n")
    result = evaluate(load_design(path))
    a = result.analysis.actuator.check
    assert a.nonlinear is None and "one sphere per craft" in a.nonlinear_skipped
    row = {r.name: r for r in result.requirements}["max_abs_voltage_kV"]
    assert row.passed and row.value == pytest.approx(max(abs(v) for v in a.reference_voltages_V) / 1e3)


def test_report_section_of_the_actuator(design, monkeypatch):
    # the section's table, equation and figures (the capture and current-limit studies and Basilisk left out)
    from lincoulomb.actuator import report
    from lincoulomb.actuator.analysis import ActuatorAnalysis
    from lincoulomb.core.document import Equation, Figure, Table

    analysis = ActuatorAnalysis(design)
    analysis.__dict__["capture"] = None
    analysis.__dict__["current_limit"] = None
    monkeypatch.setattr(report, "_basilisk_hook", lambda design, analysis: ())
    section = report.section(analysis)
    tables = [b for b in section.blocks if isinstance(b, Table)]
    assert ("largest tolerable charging time constant [s]", "4513.3 (τ̃* = 0.32909, closed form C2/C1)") \
        in tables[0].rows
    assert any(isinstance(b, Equation) for b in section.blocks)
    assert {b.name for b in section.blocks if isinstance(b, Figure)} == {"lag.png", "voltages.png"}


def test_static_voltage_capture_separation_balances_the_gravity_gradient(design):
    from lincoulomb.actuator.closedloop import voltage_capture_separation

    f = design.formation
    L = voltage_capture_separation(design)
    # at L_max the equilibrium charges of Eq. 7 at L, q = sqrt(|Q_ref| (L/L_ref)^3), need exactly V_max
    q = np.sqrt(abs(f.reference_charge_product) * (L / f.separation) ** 3)
    assert K_C * q * (1 / 1.0 - 1 / L) == pytest.approx(30e3, rel=1e-10)
    assert voltage_capture_separation(_with(design, max_abs_voltage_kV=None)) is None
    assert voltage_capture_separation(_with(design, max_abs_voltage_kV=12.0)) is None    # below 12.444 kV


def test_a_fast_lag_reports_the_current_the_charges_need_not_the_integrators_noise():
    """(t - q)/tau amplifies the integrator's error by 1/tau: the fastest allowed lag and a slow one report
    the same peak current (the charges follow the law either way), as a finite difference of the charges does."""
    import dataclasses

    from lincoulomb.actuator.closedloop import actuator_response

    design = load_design(ROOT / "designs" / "natarajan2006-voltage.toml")
    peaks = []
    for tau in (0.01, 1.0):
        act = dataclasses.replace(design.actuator, charging_time_constant_s=tau, max_abs_current_uA=None)
        r = actuator_response(dataclasses.replace(design, actuator=act), orbits=1.0)
        peaks.append(_figures(r)["peak_current_uA"])
    fd = np.max(np.abs(np.gradient(r.q1, r.t)))
    assert peaks[0] == pytest.approx(peaks[1], rel=1e-3) and peaks[1] == pytest.approx(fd, rel=2e-2)


def test_export_refuses_craft_of_several_spheres(tmp_path, capfd):
    from lincoulomb.cli import main

    base = (ROOT / "designs" / "natarajan2006-voltage.toml").read_text()
    path = tmp_path / "multi.toml"
    path.write_text(base.replace("sphere_radii_m = [1.0, 1.0]", "sphere_radii_m = [[1.0, 0.5], 1.0]\n"
                                 "sphere_offsets_m = [[[0.0, 0.0, 0.0], [0.0, 2.0, 0.0]], [[0.0, 0.0, 0.0]]]"))
    assert main(["export", "basilisk", str(path), "--out", str(tmp_path / "s.py")]) == 2
    err = capfd.readouterr().err
    assert err.count("\n") == 1 and "actuator.sphere_radii_m" in err and not (tmp_path / "s.py").exists()
