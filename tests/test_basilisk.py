"""lincoulomb against Basilisk (AVS Lab, ``bsk``): the multi-sphere forces, and the exported scenario.

The cross-check drives Basilisk's ``msmForceTorque`` the way its own unit test does
(``src/simulation/dynamics/msmForceTorque/_UnitTest/test_msmForceTorque.py``): spacecraft state and
voltage messages in, one process step, the force, torque and charge messages read back.  Both sides
use k_c = 8.99e9 N m^2/C^2 (Basilisk hard-codes it in msmForceTorque.cpp; lincoulomb's
``COULOMB_CONSTANT``).
"""

import importlib.util

import numpy as np
import pytest

Basilisk = pytest.importorskip("Basilisk", reason="Basilisk (pip install 'lincoulomb[basilisk]') is not installed")

from lincoulomb.actuator.elastance import K_C, craft_charges_from_voltages, msm_forces  # noqa: E402


def mrp_to_dcm_bn(sigma):
    """[BN] of the modified Rodrigues parameters sigma (Schaub & Junkins, Eq. 3.152), written here
    independently of Basilisk's RigidBodyKinematics."""
    s = np.asarray(sigma, dtype=float)
    s2 = s @ s
    cross = np.array([[0.0, -s[2], s[1]], [s[2], 0.0, -s[0]], [-s[1], s[0], 0.0]])
    return np.eye(3) + (8.0 * cross @ cross - 4.0 * (1.0 - s2) * cross) / (1.0 + s2) ** 2


def basilisk_msm(positions, sigmas, radii, offsets, voltages):
    """Forces (inertial), torques (body, about B) and sphere charges from Basilisk's msmForceTorque."""
    from Basilisk.architecture import messaging
    from Basilisk.simulation import msmForceTorque
    from Basilisk.utilities import SimulationBaseClass, macros, simHelpers

    sim = SimulationBaseClass.SimBaseClass()
    process = sim.CreateNewProcess("process")
    process.addTask(sim.CreateNewTask("task", macros.sec2nano(1.0)))
    module = msmForceTorque.MsmForceTorque()
    sim.AddModelToTask("task", module)
    keep = []                     # the messages must outlive the run
    for r, sigma, rad, off, volt in zip(positions, sigmas, radii, offsets, voltages):
        state = messaging.SCStatesMsgPayload()
        state.r_BN_N = [float(x) for x in r]
        state.sigma_BN = [float(x) for x in sigma]
        state_msg = messaging.SCStatesMsg().write(state)
        volt_msg = messaging.VoltMsg().write(messaging.VoltMsgPayload(voltage=float(volt)))
        keep.append((state_msg, volt_msg))
        module.addSpacecraftToModel(state_msg, messaging.DoubleVector([float(x) for x in rad]),
                                    simHelpers.npList2EigenXdVector([[float(x) for x in o] for o in off]))
    for k, (_, volt_msg) in enumerate(keep):
        module.voltInMsgs[k].subscribeTo(volt_msg)
    sim.InitializeSimulation()
    sim.TotalSim.SingleStepProcesses()
    n = len(voltages)
    forces = np.array([module.eForceOutMsgs[k].read().forceRequestInertial for k in range(n)])
    torques = np.array([module.eTorqueOutMsgs[k].read().torqueRequestBody for k in range(n)])
    charges = [np.array(simHelpers.columnToRowList(module.chargeMsmOutMsgs[k].read().q)).ravel() for k in range(n)]
    return forces, torques, charges


def lincoulomb_msm(positions, sigmas, radii, offsets, voltages):
    """The same through lincoulomb: sphere centres in the inertial frame, torques rotated into the body."""
    dcm_nb = [mrp_to_dcm_bn(s).T for s in sigmas]
    spheres = [(np.asarray(p) + np.asarray(o, dtype=float) @ c.T, np.asarray(r, dtype=float))
               for p, o, r, c in zip(positions, offsets, radii, dcm_nb)]
    forces, torques = msm_forces(spheres, voltages, origins=positions)
    _, charges = craft_charges_from_voltages(spheres, voltages)
    return forces, np.array([c.T @ t for c, t in zip(dcm_nb, torques)]), charges


def relative(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def test_coulomb_constant_is_basilisks():
    """Basilisk's msmForceTorque.cpp sets kc = 8.99e9; lincoulomb uses the same value."""
    assert K_C == 8.99e9


def test_basilisk_unit_test_case():
    """Basilisk's own unit-test configuration (three craft, 2-3 spheres each, MRP attitudes)."""
    positions = [[10.0, 2.0, 3.0], [-10.0, -2.0, 3.0], [1.0, 1.0, 0.0]]
    sigmas = [[0.1, 0.2, 0.3], [-0.1, 0.2, 0.3], [0.1, 0.2, -0.3]]
    offs = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [14.0, 5.0, 6.0]]
    rads = [1.0, 2.0, 1.5]
    radii, offsets = [rads[:2], rads, rads[:2]], [offs[:2], offs, offs[:2]]
    voltages = [30e3, -10e3, 20e3]
    fb, tb, qb = basilisk_msm(positions, sigmas, radii, offsets, voltages)
    fl, tl, ql = lincoulomb_msm(positions, sigmas, radii, offsets, voltages)
    assert relative(fl, fb) < 1e-9
    assert relative(tl, tb) < 1e-9
    assert relative(np.concatenate(ql), np.concatenate(qb)) < 1e-9
    # and Basilisk's Mathematica truth value of the first force (6 digits)
    assert fb[0] == pytest.approx([6.48179e-05, 0.00147205, 0.000924806], rel=1e-5)


@pytest.mark.parametrize("separation_radii", [2.01, 2.5, 4.0, 25.0, 60.0])
def test_one_sphere_per_craft(separation_radii):
    """One 1 m sphere per craft, from just apart (centres 2.01 R: the surfaces 1 cm apart) to 60 m."""
    radius = 1.0
    rng = np.random.default_rng(int(separation_radii * 100))
    direction = rng.normal(size=3)
    direction /= np.linalg.norm(direction)
    base = np.array([4.2164e7, 0.0, 0.0])           # at GEO, as the tether flies
    positions = [base, base + separation_radii * radius * direction]
    sigmas = [[0.0, 0.0, 0.0], [0.2, -0.1, 0.3]]
    for voltages in ([30e3, -30e3], [12e3, 5e3]):
        fb, _, qb = basilisk_msm(positions, sigmas, [[radius], [0.8]], [[[0, 0, 0]], [[0, 0, 0]]], voltages)
        fl, _, ql = lincoulomb_msm(positions, sigmas, [[radius], [0.8]], [[[0, 0, 0]], [[0, 0, 0]]], voltages)
        assert relative(fl, fb) < 1e-9
        assert relative(np.concatenate(ql), np.concatenate(qb)) < 1e-9
        assert np.allclose(fb[0], -fb[1], rtol=1e-12, atol=0)       # action and reaction


@pytest.mark.parametrize("separation", [3.0, 8.0, 25.0, 50.0])
def test_several_spheres_per_craft(separation):
    """Three and two spheres per craft with body-frame offsets and non-identity attitudes, 3 to 50 m apart."""
    positions = [[7.0e6, -1.0e5, 2.0e4], [7.0e6 + separation * 0.6, -1.0e5 + separation * 0.8, 2.0e4]]
    sigmas = [[0.1, -0.25, 0.3], [-0.3, 0.1, 0.05]]
    radii = [[0.5, 0.3, 0.3], [0.6, 0.25]]
    offsets = [[[0.0, 0.0, 0.0], [0.9, 0.0, 0.0], [-0.9, 0.1, 0.0]], [[0.0, 0.0, 0.2], [0.0, 1.0, -0.1]]]
    voltages = [25e3, -18e3]
    fb, tb, qb = basilisk_msm(positions, sigmas, radii, offsets, voltages)
    fl, tl, ql = lincoulomb_msm(positions, sigmas, radii, offsets, voltages)
    assert relative(fl, fb) < 1e-9
    assert relative(tl, tb) < 1e-9
    assert relative(np.concatenate(ql), np.concatenate(qb)) < 1e-9
    assert np.all(np.abs(tb) > 0)          # the offsets make torques: the check is not of zeros


# --------------------------------------------------------------------------------------------------
# The exported scenario: `lincoulomb export basilisk` and the comparison with lincoulomb's nonlinear loop
# --------------------------------------------------------------------------------------------------

import csv  # noqa: E402
import dataclasses  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402

from conftest import DESIGNS  # noqa: E402

from lincoulomb.cli import main  # noqa: E402

VOLTAGE_DESIGN = DESIGNS / "natarajan2006-voltage.toml"


def _export(capfd, *argv):
    code = main(["export", *map(str, argv)])
    out, err = capfd.readouterr()
    return code, out, err


def _one_line_error(code, err, *names):
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err and "internal error" not in err
    for name in names:
        assert name in lines[0]


def test_export_writes_a_marked_script_and_replaces_only_its_own(tmp_path, capfd):
    out = tmp_path / "scenario.py"
    code, stdout, _ = _export(capfd, "basilisk", VOLTAGE_DESIGN, "--out", out)
    assert code == 0 and str(out) in stdout
    text = out.read_text()
    assert text.startswith("#!/usr/bin/env python3\n# written by lincoulomb export basilisk")
    compile(text, str(out), "exec")                       # valid Python
    assert "import lincoulomb" not in text and "from lincoulomb" not in text       # self-contained
    assert _export(capfd, "basilisk", VOLTAGE_DESIGN, "--out", out)[0] == 0      # its own file: replaced
    code, stdout, _ = _export(capfd, "basilisk", VOLTAGE_DESIGN)              # no --out: stdout
    assert code == 0 and stdout == text


def test_export_refuses_a_foreign_file(tmp_path, capfd):
    foreign = tmp_path / "mine.py"
    foreign.write_text("print('my own scenario')\n")
    code, _, err = _export(capfd, "basilisk", VOLTAGE_DESIGN, "--out", foreign)
    _one_line_error(code, err, "--out", str(foreign))
    assert foreign.read_text() == "print('my own scenario')\n"


@pytest.mark.parametrize("edit, names", [
    (lambda t: (DESIGNS / "natarajan2006.toml").read_text(), ["[actuator]", "sphere_radii_m"]),   # no spheres
    (lambda t: t.replace("orbit_rate_rad_s = 7.2915e-5", "orbit_rate_rad_s = 7.2915e-5\ndebye_length_m = 200.0"),
     ["formation.debye_length_m"]),
    (lambda t: t.replace("orbit_rate_rad_s = 7.2915e-5", "orbit_rate_rad_s = 7.2915e-5\ncoulomb_constant = 8.9875e9"),
     ["formation.coulomb_constant"]),
    (lambda t: t.replace("sphere_radii_m = [1.0, 1.0]", "sphere_radii_m = [1.0, -1.0]"), ["sphere_radii_m"]),
])
def test_export_bad_input_is_one_line_exit_2(tmp_path, capfd, edit, names):
    design = tmp_path / "bad.toml"
    design.write_text(edit(VOLTAGE_DESIGN.read_text()))
    out = tmp_path / "scenario.py"
    code, _, err = _export(capfd, "basilisk", design, "--out", out)
    _one_line_error(code, err, *names)
    assert not out.exists()


@pytest.mark.parametrize("argv, names", [
    (["vizard", VOLTAGE_DESIGN], ["vizard"]),
    (["basilisk", "/no/such/design.toml"], ["/no/such/design.toml"]),
    (["basilisk", DESIGNS / "trio-geo.toml"], ["trio-geo.toml"]),
    (["basilisk", VOLTAGE_DESIGN, "--out", "/no/such/dir/s.py"], ["--out"]),
])
def test_export_bad_arguments(capfd, argv, names):
    code, _, err = _export(capfd, *argv)
    _one_line_error(code, err, *names)


def test_exported_scenario_runs_and_writes_simulates_columns(tmp_path, capfd):
    """`python scenario.py --step S --csv FILE`: the columns of `lincoulomb simulate` plus the voltages; the
    first row is the design's initial state; the charges at the control instants hold the equal magnitudes
    of Eqs. 21-22 (the voltages were solved for them at that geometry)."""
    from lincoulomb import load_tether_design
    from lincoulomb.tether.nonlinear import nonlinear_response

    script = tmp_path / "scenario.py"
    assert _export(capfd, "basilisk", VOLTAGE_DESIGN, "--out", script)[0] == 0
    table = tmp_path / "run.csv"
    done = subprocess.run([sys.executable, str(script), "--step", "30", "--orbits", "0.02", "--csv", str(table)],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    with open(table) as handle:
        rows = list(csv.reader(handle))
    design = load_tether_design(VOLTAGE_DESIGN)
    sampled = dataclasses.replace(design, simulation=dataclasses.replace(design.simulation, control_period=60.0))
    reference = nonlinear_response(sampled, orbits=0.01)
    simulate_columns = reference.csv_text().splitlines()[0].split(",")
    assert rows[0] == simulate_columns + ["V1_kV", "V2_kV"]
    data = np.array(rows[1:], dtype=float)
    first = dict(zip(rows[0], data[0]))
    assert first["dL_m"] == pytest.approx(design.initial.dL, abs=1e-7)       # 4.2e7 m positions: ~1e-8 m
    assert first["psi_rad"] == pytest.approx(design.initial.psi, abs=1e-9)
    assert first["theta_rad"] == pytest.approx(design.initial.theta, abs=1e-9)
    q1, q2 = data[:, rows[0].index("q1_uC")], data[:, rows[0].index("q2_uC")]
    assert np.allclose(q1, -q2, rtol=1e-12, atol=0)
    # the first command: the script's own Hill coordinates and law against lincoulomb's CasADi ones
    assert q1[0] == pytest.approx(reference.q1[0], rel=1e-8)
    assert data.shape[0] == int(0.02 * design.formation.orbit_period // 60.0) + 1        # a row per 60 s period
    from lincoulomb.actuator.basilisk import load_scenario

    with pytest.raises(SystemExit) as stop:                 # a step that does not divide the control period
        load_scenario(script.read_text()).main(["--step", "7", "--orbits", "0.01", "--csv", str(table)])
    assert stop.value.code == 2 and "must divide the control period" in capfd.readouterr().err


def _with_actuator(text, actuator):
    return text.split("[actuator]")[0] + "[actuator]\n" + actuator


def test_voltage_limit_clips_and_charges_follow_voltages(tmp_path):
    """A 10 kV limit on 1 m spheres: the paper's manoeuvre asks 12.9 kV at first, so the voltages clip at
    exactly 10 kV; the charges msmForceTorque solves are then those of the clipped voltages,
    q1 = V (1/R - 1/L)^-1 / k_c for V1 = -V2 = V (two equal spheres)."""
    from lincoulomb import load_tether_design
    from lincoulomb.actuator.basilisk import load_scenario, scenario_script

    path = tmp_path / "clipped.toml"
    path.write_text(_with_actuator(VOLTAGE_DESIGN.read_text(), "sphere_radii_m = [1.0, 1.0]\n"
                                                               "max_abs_voltage_kV = 10.0\n"
                                                               "charging_time_constant_s = 1.0\n"))
    module = load_scenario(scenario_script(load_tether_design(path)))
    columns = module.run(20.0, 1200.0, 20.0)                   # a row every step, two between control instants
    v1, v2 = columns["V1_kV"] * 1e3, columns["V2_kV"] * 1e3
    assert np.max(np.abs(v1)) == 10e3 and np.all(v1 == -v2)
    # at every row, within the control periods too: the held voltage's charge at that row's separation
    length = columns["dL_m"] + 25.0
    np.testing.assert_allclose(columns["q1_uC"] * 1e-6, v1 / (K_C * (1.0 - 1.0 / length)), rtol=1e-10)
    assert not np.all(columns["q1_uC"][:3] == columns["q1_uC"][0])          # they do drift with L


def test_comparison_is_first_order_in_the_step():
    """A short window (0.2 orbit) at 60 and 30 s steps: halving the step halves the difference to lincoulomb
    (Basilisk holds each step's force), and Richardson's zero-step extrapolation leaves less than a tenth."""
    from lincoulomb import load_tether_design
    from lincoulomb.actuator.basilisk import basilisk_comparison

    result = basilisk_comparison(load_tether_design(VOLTAGE_DESIGN), steps_s=(60.0, 30.0), orbits=0.2)
    coarse, fine = result.runs
    assert 1.7 < coarse.max_abs_diff_dL_m / fine.max_abs_diff_dL_m < 2.3
    assert 0.8 < result.order < 1.2
    assert result.extrapolated_diff_dL_m < 0.1 * fine.max_abs_diff_dL_m
    # the held voltages let the charges drift within a control period, but only by parts per million
    assert 0 < fine.max_charge_drift < 30.0 * 1.2e-4 / 600.0        # d ln q/dL = -1/600 per m over 30 s
    assert coarse.max_charge_drift == 0.0          # one step per period: no row between control instants
    from lincoulomb.actuator.basilisk_plots import basilisk_comparison_figure
    from lincoulomb.core.figures import png_bytes

    plot = basilisk_comparison_figure(result)
    assert len(plot.axes) == 3 and len(plot.lines["dL"]) == 3          # lincoulomb and the two steps
    assert png_bytes(plot).startswith(b"\x89PNG")
    assert result.to_dict()["runs"][1]["step_s"] == 30.0


def test_a_basilisk_setup_becomes_an_actuator_section(write_design):
    """Basilisk's unit-test spheres (craft 1: radii 1, 2 at r_SB_B (1,2,3), (4,5,6)) and a 1.5 m single
    sphere, as the [actuator] section lincoulomb reads back unchanged."""
    from lincoulomb import load_tether_design
    from lincoulomb.actuator.basilisk import actuator_section

    radii = [[1.0, 2.0], [1.5]]
    offsets = [[[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]], [[0.0, 0.0, 0.0]]]
    text = actuator_section(radii, offsets, max_abs_voltage_kV=30.0, charging_time_constant_s=2.0)
    design = load_tether_design(write_design((DESIGNS / "natarajan2006.toml").read_text().split("[report]")[0]
                                             + text))
    assert design.actuator.sphere_radii_m == ((1.0, 2.0), (1.5,))
    assert design.actuator.sphere_offsets_m == (((1.0, 2.0, 3.0), (4.0, 5.0, 6.0)), ((0.0, 0.0, 0.0),))
    assert design.actuator.max_abs_voltage_kV == 30.0 and design.actuator.charging_time_constant_s == 2.0


@pytest.mark.slow
def test_comparison_on_the_shipped_voltage_design_over_three_orbits():
    """The paper's manoeuvre (natarajan2006-voltage, 1 m spheres, 30 kV, 60 s control period) over its 3
    orbits at 20, 10 and 5 s Basilisk steps: each halving of the step halves the difference to lincoulomb's
    nonlinear loop (first order); the zero-step extrapolation leaves the charge drift of held voltages, and
    with the charges held (lincoulomb's model) almost nothing."""
    from lincoulomb import load_tether_design
    from lincoulomb.actuator.basilisk import basilisk_comparison

    design = load_tether_design(VOLTAGE_DESIGN)
    result = basilisk_comparison(design, steps_s=(20.0, 10.0, 5.0), drift_effect=True)
    errs = [r.max_abs_diff_dL_m for r in result.runs]
    assert all(1.8 < a / b < 2.2 for a, b in zip(errs, errs[1:]))
    assert 0.9 < result.order < 1.1
    # what does not shrink with the step is the drift of the charges under held voltages (measured:
    # 8.2e-5 m left at a zero step, 7.4e-5 m between holding voltages and holding charges)
    assert result.extrapolated_diff_dL_m < 0.1 * errs[-1]
    assert result.drift_effect_dL_m < 0.1 * errs[-1]
    assert result.extrapolated_diff_dL_m < 1.5 * result.drift_effect_dL_m
    # the drift within a 60 s period: d ln q / dL = -R / (L (L - R)) = -1/600 per m, |dL_dot| < 1.2e-4 m/s
    assert all(0 < r.max_charge_drift < 60.0 * 1.2e-4 / 600.0 for r in result.runs)
    assert max(r.max_abs_voltage_V for r in result.runs) < 30e3       # the limit never bites on this manoeuvre
    # holding the charges instead (lincoulomb's sampled model) leaves only Basilisk's step: exactly first order
    held = basilisk_comparison(design, steps_s=(20.0, 10.0, 5.0), hold="charge")
    assert 0.98 < held.order < 1.02
    assert held.extrapolated_diff_dL_m < 0.01 * held.runs[-1].max_abs_diff_dL_m       # measured 4.4e-6 m


@pytest.mark.parametrize("name", ['a"""b', "c\\d\\", "x$^$", "it's", "ünï"])
def test_any_design_name_gives_a_valid_script(name):
    """The name and file name go into the script's docstring and constants as written: it still compiles
    and keeps them verbatim."""
    from lincoulomb import load_tether_design
    from lincoulomb.actuator.basilisk import scenario_script

    design = dataclasses.replace(load_tether_design(VOLTAGE_DESIGN), name=name)
    text = scenario_script(design, f'{name}.toml')
    namespace: dict = {}
    exec(compile(text.split("\nimport argparse")[0], "scenario", "exec"), namespace)
    assert f"design {name!r} ({name}.toml)." in namespace["__doc__"]
    compile(text, "scenario", "exec")
    assert f"DESIGN_NAME = {name!r}" in text


@pytest.mark.skipif(importlib.util.find_spec("Basilisk") is None, reason="Basilisk is not installed")
def test_loading_a_scenario_leaves_matplotlibs_settings_alone():
    """Importing Basilisk sets matplotlib's global rcParams (autolayout, sizes): a report drawn after a comparison
    must look as it does alone. A fresh interpreter, where Basilisk is not imported yet."""
    probe = ("import matplotlib, sys; before = dict(matplotlib.rcParams); "
             "from lincoulomb import load_tether_design; "
             "from lincoulomb.actuator.basilisk import load_scenario, scenario_script; "
             f"load_scenario(scenario_script(load_tether_design({str(VOLTAGE_DESIGN)!r}))); "
             "assert 'Basilisk' in sys.modules; "
             "print(sorted(k for k in before if before[k] != matplotlib.rcParams[k]))")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"
