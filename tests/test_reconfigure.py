"""Reconfiguration 25 m -> 30 m in 2 orbits: the NMPC and the PD tracker on the nonlinear plant, the open-loop plan."""

import dataclasses
import json

import numpy as np
import pytest

import lincoulomb as lc
from lincoulomb.core.errors import DesignFileError, ParameterError
from lincoulomb.tether.reconfigure import Manoeuvre, equilibrium_charge_product, plan, reconfigure

from conftest import DESIGNS

TARGET = 30.0
#: 1 % of the 5 m change
TOLERANCE_M = 0.05
#: a few hundred seconds would do; 1200 s keeps the flight's 163 NLP solves within the test budget
MANOEUVRE = Manoeuvre(TARGET, 2.0, control_period_s=1200.0, horizon_orbits=0.3, settle_orbits=0.25)


@pytest.fixture(scope="module")
def design():
    return lc.load_tether_design(DESIGNS / "natarajan2006.toml")


@pytest.fixture(scope="module")
def flown(design):
    return reconfigure(design, MANOEUVRE)


@pytest.fixture(scope="module")
def planned(design):
    return plan(design, MANOEUVRE)


def _within_bound(history, q_max):
    return bool(np.all(np.abs(history.q1) <= q_max * 1e6 * (1 + 1e-12))
                and np.all(np.abs(history.Q) <= (q_max * 1e6) ** 2 * (1 + 1e-12)))


def test_the_nmpc_reaches_the_target_with_bounded_charges(design, flown):
    assert abs(flown.nmpc_metrics.final_error_m) < TOLERANCE_M
    last = flown.nmpc.t_orbits >= flown.nmpc.t_orbits[-1] - MANOEUVRE.settle_orbits
    assert np.max(np.abs(flown.nmpc.L[last] - TARGET)) < TOLERANCE_M
    assert abs(flown.nmpc_metrics.final_psi_rad) < 0.01
    assert _within_bound(flown.nmpc, flown.max_abs_charge)
    assert flown.nmpc_metrics.peak_abs_charge <= flown.max_abs_charge
    assert flown.failed_steps == 0 and flown.steps == flown.solve_times_s.size
    # the equilibrium charge at the target is held at the end
    q_end = equilibrium_charge_product(design.formation, TARGET)
    assert flown.nmpc.Q[-1] * 1e-12 == pytest.approx(q_end, rel=0.01)


def test_the_pd_tracker_also_ends_at_the_target(flown):
    assert abs(flown.pd_metrics.final_error_m) < TOLERANCE_M
    assert abs(flown.pd_metrics.final_psi_rad) < 0.01
    assert _within_bound(flown.pd, flown.max_abs_charge)
    # both flights start at rest at L_ref and follow the same reference
    assert flown.pd.L[0] == pytest.approx(25.0) and flown.nmpc.L[0] == pytest.approx(25.0)
    np.testing.assert_array_equal(flown.pd.L_reference, flown.nmpc.L_reference)


def test_the_nmpc_costs_less_than_the_pd_tracker(flown):
    # the cost the NMPC minimizes over its horizon, summed over the whole flight for both
    assert 0 < flown.nmpc_metrics.cost < flown.pd_metrics.cost


def test_the_plan_agrees_with_an_independent_cvodes_integration(design, planned):
    from lincoulomb.core.integrate import integrator
    from lincoulomb.tether.nonlinear.equations import tether_model

    assert planned.converged
    assert abs(planned.final_error_m) < 1e-6 and abs(planned.hill[1, -1]) < 1e-6
    q_scale = abs(design.formation.reference_charge_product)
    assert np.all(np.abs(planned.charge_product) <= planned.max_abs_charge**2 * (1 + 1e-9))
    # each shooting interval (RK4 in the NLP) again with CVODES from its node under its held charge
    model = tether_model(design.formation)
    h = planned.t[1] * design.formation.orbit_rate
    flow = integrator("check", {"x": model.x, "p": model.q, "ode": model.ode}, tf=h, rel_tol=1e-12, abs_tol=1e-14)
    n = planned.charge_product.size
    ends = np.asarray(flow.map(n)(x0=planned.states[:, :n], p=planned.charge_product / q_scale)["xf"])
    defect = np.max(np.abs(ends - planned.states[:, 1:]))
    assert defect < 1e-7                      # in canonical units: L_ref and r_c
    # and the Hill coordinates of the plan follow the reference's ends: L_ref to the target
    assert planned.hill[0, 0] == pytest.approx(1.0) and planned.hill[0, -1] == pytest.approx(TARGET / 25.0)


def test_the_equilibrium_charge_is_eq7_at_the_new_separation(design):
    from lincoulomb.tether.nonlinear.equations import tether_model
    from lincoulomb.tether.nonlinear.equilibrium import linearized_equilibrium
    from lincoulomb.tether.nonlinear.kinematics import initial_state

    f = design.formation
    q = equilibrium_charge_product(f, TARGET)
    assert q == pytest.approx(f.reference_charge_product * (TARGET / f.separation) ** 3, rel=1e-14)
    # Eq. 7 of a formation flown at the target separation, derived on its own
    moved = dataclasses.replace(f, separation=TARGET)
    assert q == pytest.approx(linearized_equilibrium(moved).charge_product, rel=1e-12)
    # and the nonlinear model holds the craft there: rho's acceleration is the centripetal one of the nadir
    import casadi as ca

    model = tether_model(f)
    x = initial_state(f, lc.InitialState(dL=TARGET - f.separation), linearized_equilibrium(f))
    xdot = np.asarray(ca.Function("f", [model.x, model.q], [model.ode])(x, q / abs(f.reference_charge_product))).ravel()
    rho = x[6:9]
    np.testing.assert_allclose(xdot[9:12], -rho, atol=1e-5)


def test_a_failed_solve_holds_the_previous_plan_and_is_counted(design, monkeypatch):
    from lincoulomb.tether import reconfigure as module

    solve = module._Shooting.solve
    calls = {"n": 0}

    def failing(self, *args, **kwargs):
        out = solve(self, *args, **kwargs)
        calls["n"] += 1
        if calls["n"] % 4 == 0:
            return (out[0], np.full_like(out[1], np.nan), False, out[3], "Forced_Failure", out[5])
        return out

    monkeypatch.setattr(module._Shooting, "solve", failing)
    short = Manoeuvre(26.0, 0.5, control_period_s=1200.0, horizon_orbits=0.25, settle_orbits=0.25)
    result = reconfigure(design, short)
    assert result.failed_steps == calls["n"] // 4 > 0
    assert abs(result.nmpc_metrics.final_error_m) < 0.05             # 5 % of the 1 m change, 0.25 orbit after it
    assert _within_bound(result.nmpc, result.max_abs_charge)


def test_the_result_is_json_safe_and_brief(flown):
    text = json.dumps(flown.to_dict())
    assert json.loads(text)["nmpc"]["final_error_m"] == flown.nmpc_metrics.final_error_m
    line = repr(flown)
    assert "\n" not in line and line.startswith("<Reconfiguration:") and "NMPC" in line


@pytest.mark.parametrize("kwargs, key", [
    ({"target_separation_m": -30.0}, "target_separation_m"),
    ({"target_separation_m": float("nan")}, "target_separation_m"),
    ({"duration_orbits": 0.0}, "duration_orbits"),
    ({"control_period_s": -1.0}, "control_period_s"),
    ({"horizon_orbits": 0.0}, "horizon_orbits"),
    ({"settle_orbits": -0.5}, "settle_orbits"),
    ({"reference": "linear"}, "reference"),
    ({"max_abs_charge_uC": 0.0}, "max_abs_charge_uC"),
    ({"weight_charge": 0.0}, "weight_charge"),
    ({"weight_angle": -1.0}, "weight_angle"),
])
def test_bad_manoeuvres_name_the_key(kwargs, key):
    values = {"target_separation_m": TARGET, "duration_orbits": 2.0, **kwargs}
    with pytest.raises(ParameterError) as err:
        Manoeuvre(**values)
    assert err.value.field == key


@pytest.mark.parametrize("kwargs, key", [
    ({"target_separation_m": 100.0}, "target_separation_m"),         # beyond a factor 3 of L_ref
    ({"control_period_s": 60000.0}, "control_period_s"),             # not 4 periods in the manoeuvre
    ({"max_abs_charge_uC": 1.5}, "max_abs_charge_uC"),               # 1.9 uC holds the craft at 30 m
])
def test_manoeuvres_that_do_not_suit_the_design_name_the_key(design, kwargs, key):
    with pytest.raises(ParameterError) as err:
        plan(design, dataclasses.replace(MANOEUVRE, **kwargs))
    assert err.value.field == key


def test_the_design_bound_applies_when_the_manoeuvre_gives_none():
    # natarajan2006-saturated bounds |q| by 1.49 uC: the craft cannot be held at 30 m (1.90 uC)
    saturated = lc.load_tether_design(DESIGNS / "natarajan2006-saturated.toml")
    with pytest.raises(ParameterError) as err:
        plan(saturated, MANOEUVRE)
    assert err.value.field == "max_abs_charge_uC" and "1.49" in err.value.message


@pytest.mark.slow
def test_the_cosine_blend_at_the_default_control_period(design):
    manoeuvre = Manoeuvre(TARGET, 2.0, reference="cosine")         # 600 s, half-orbit horizon, 360 solves
    result = reconfigure(design, manoeuvre)
    assert abs(result.nmpc_metrics.final_error_m) < TOLERANCE_M and abs(result.pd_metrics.final_error_m) < TOLERANCE_M
    assert _within_bound(result.nmpc, result.max_abs_charge) and _within_bound(result.pd, result.max_abs_charge)
    assert result.failed_steps == 0
    assert result.nmpc_metrics.cost < result.pd_metrics.cost


def test_the_figure_draws_both_flights(flown):
    from matplotlib.figure import Figure

    from lincoulomb.tether.reconfigure_plots import reconfiguration_figure

    drawn = reconfiguration_figure(flown, title="25 m -> 30 m")
    assert drawn.axes.size == 2 and len(drawn.lines["separation"]) >= 3 and len(drawn.lines["charge"]) >= 2
    axes = Figure().subplots(2)
    again = reconfiguration_figure(flown, ax=axes)
    assert again.axes[0] is axes[0] and again.figure is axes[0].figure
    with pytest.raises(ParameterError):
        reconfiguration_figure(flown, ax=Figure().subplots(3))


def test_the_plot_module_computes_nothing():
    # the house rule of every plot module (tests/test_plots.py), applied to this one
    from pathlib import Path

    from test_plots import test_no_plot_module_computes

    test_no_plot_module_computes(Path(lc.__file__).resolve().parent / "tether" / "reconfigure_plots.py")


# -- the [manoeuvre] section of a design file --------------------------------------------------------------


@pytest.mark.parametrize("old, new, key", [
    ("target_separation_m = 30.0", "target_separation_m = 100.0", "manoeuvre.target_separation_m"),
    ("duration_orbits = 2.0", "duration_orbits = -1.0", "manoeuvre.duration_orbits"),
    ("control_period_s = 1200.0", "control_period_s = 90000.0", "manoeuvre.control_period_s"),
    ("horizon_orbits = 0.3", "horizon_orbits = 0.001", "manoeuvre.horizon_orbits"),
    ("settle_orbits = 0.25", "settle_orbits = 0.25\nreference = \"spline\"", "manoeuvre.reference"),
    ("settle_orbits = 0.25", "settle_orbits = 0.25\nmax_abs_charge_uC = 1.5", "manoeuvre.max_abs_charge_uC"),
    ("settle_orbits = 0.25", "settle_orbits = 0.25\nweight_charge = 0.0", "manoeuvre.weight_charge"),
    ("settle_orbits = 0.25", "settle_orbits = 0.25\nweight_sepration = 1.0", "manoeuvre.weight_sepration"),
])
def test_the_manoeuvre_section_names_each_bad_key(tmp_path, old, new, key):
    text = (DESIGNS / "natarajan2006-reconfigure.toml").read_text()
    assert old in text
    path = tmp_path / "m.toml"
    path.write_text(text.replace(old, new, 1))
    with pytest.raises(DesignFileError) as info:
        lc.load_tether_design(path)
    assert str(info.value).startswith(key), str(info.value)


def test_the_shipped_design_carries_its_manoeuvre():
    design = lc.load_tether_design(DESIGNS / "natarajan2006-reconfigure.toml")
    assert design.manoeuvre == Manoeuvre(30.0, 2.0, control_period_s=1200.0, horizon_orbits=0.3, settle_orbits=0.25)
    plain = lc.load_tether_design(DESIGNS / "natarajan2006.toml")
    assert plain.manoeuvre is None and plain.libration is None
