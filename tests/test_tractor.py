"""The electrostatic tractor (issue 22): charges, force, Gauss rate and reorbit time against hand
calculations and independent integrations, the nonlinear drift against Gauss, the hover's Routh–Hurwitz
conditions against eigenvalues, and the design file's errors."""

import dataclasses
import math

import numpy as np
import pytest

import lincoulomb as lc
from lincoulomb.core.errors import DesignFileError
from lincoulomb.tractor import physics
from lincoulomb.tractor.designfile import tractor_from_dict
from lincoulomb.tractor.params import TractorDesign

from conftest import DESIGNS

KC, MU = 8.99e9, 3.986004418e14


@pytest.fixture(scope="module")
def design():
    return lc.load_design(DESIGNS / "geo-tractor.toml")


@pytest.fixture(scope="module")
def hover(design):
    from lincoulomb.tractor.linear import hover_model

    return hover_model(design)


def test_charges_are_the_two_sphere_closed_form(design):
    """q_T = L (L R_T V_T - R_T R_D V_D) / (k_c (L^2 - R_T R_D)) (Basilisk's etSphericalControl test), and
    the potentials they give back are the voltages."""
    L, rt, rd, vt, vd = 15.0, 1.5, 2.0, 20e3, -20e3
    q_t = L * (L * rt * vt - rt * rd * vd) / (KC * (L**2 - rt * rd))
    q_d = L * (L * rd * vd - rt * rd * vt) / (KC * (L**2 - rt * rd))
    got = physics.charges(design)
    assert got == pytest.approx((q_t, q_d), rel=1e-13)
    assert KC * (got[0] / rt + got[1] / L) == pytest.approx(vt, rel=1e-13)
    assert KC * (got[1] / rd + got[0] / L) == pytest.approx(vd, rel=1e-13)
    assert (q_t * 1e6, q_d * 1e6) == pytest.approx((3.83309, -4.96047), abs=1e-5)


def test_force_and_gauss_rate_by_hand(design):
    """F = -k_c q_T q_D / L^2 (1 + L/lambda) e^(-L/lambda); da/dt = 2 a^2 v F / (mu m_D)."""
    q_t, q_d = physics.charges(design)
    rho = 15.0 / 180.0
    F = -KC * q_t * q_d / 15.0**2 * (1 + rho) * math.exp(-rho)
    assert physics.force(design) == pytest.approx(F, rel=1e-14)
    assert F * 1e3 == pytest.approx(0.757215, abs=1e-6)
    a = 42164e3
    v = math.sqrt(MU / a)
    rate = 2 * a**2 * v * F / (MU * 1000.0)
    assert physics.gauss_rate(design) == pytest.approx(rate, rel=1e-13)
    assert rate * 86400 / 1e3 == pytest.approx(1.79435, abs=1e-5)        # km per day
    assert physics.servicer_thrust(design) == pytest.approx(1.5 * F, rel=1e-14)
    assert physics.reorbit_time(design) / 86400 == pytest.approx(166.30, abs=0.01)


def test_reorbit_time_and_propellant_against_integration(design):
    """The closed forms of the reorbit time and the propellant against SciPy integrating the Gauss and mass ODEs."""
    from scipy.integrate import solve_ivp

    F, mt, md, isp = physics.force(design), 500.0, 1000.0, 3000.0

    def rhs(t, y):
        a, m = y
        return [2 * a**1.5 / math.sqrt(MU) * F / md, -F * (1 + m / md) / (physics.G0 * isp)]

    def reached(t, y):
        return y[0] - (42164e3 + 300e3)

    reached.terminal = True
    sol = solve_ivp(rhs, (0, 400 * 86400), [42164e3, mt], events=reached, rtol=1e-11, atol=1e-6)
    t_end = sol.t_events[0][0]
    assert physics.reorbit_time(design) == pytest.approx(t_end, rel=1e-8)
    assert physics.propellant(design, t_end) == pytest.approx(mt - sol.y_events[0][0][1], rel=1e-7)
    assert physics.semi_major_axis(design, t_end) == pytest.approx(42464e3, rel=1e-12)


def test_gauss_rate_against_the_nonlinear_simulation(design):
    """Both craft integrated in inertial space under the law: the debris's osculating drift is Gauss's rate."""
    from lincoulomb.tractor.nonlinear import simulate

    run = simulate(design, 3.0)
    assert run.relative_difference < 1e-5
    assert run.measured_rate * 86400 / 1e3 == pytest.approx(1.79452, abs=1e-4)
    assert np.max(np.abs(run.separation - 15.0)) < 1e-2


def test_leading_raises_and_trailing_lowers(design):
    from lincoulomb.tractor.nonlinear import simulate

    up = simulate(design, 1.0, samples_per_orbit=48)
    down = simulate(dataclasses.replace(design, position="trailing"), 1.0, samples_per_orbit=48)
    assert up.measured_rate > 0 > down.measured_rate
    assert down.measured_rate == pytest.approx(-up.measured_rate, rel=1e-3)
    assert down.relative_difference < 1e-5 and down.hover_error[-1] < 1e-3


def test_hover_from_an_offset_is_captured(design):
    from lincoulomb.tractor.nonlinear import simulate

    run = simulate(design, 3.0, offset=(1.0, 2.0, 0.5))
    assert run.hover_error[0] == pytest.approx(math.sqrt(1 + 4 + 0.25), rel=1e-3)
    assert run.hover_error[-1] < 1e-4


def test_sampled_hover_leaves_the_predicted_sampling_offset(design):
    """The law flown every 60 s through the sampled-data engine captures the hover up to the offset of a thrust
    held fixed in inertial space while the Hill frame turns: T_h n T / 2 / (m_T k_theta)."""
    from lincoulomb.tractor.analysis import analyze_tractor
    from lincoulomb.tractor.nonlinear import simulate_sampled

    run = simulate_sampled(design, 3.0, offset=(1.0, 2.0, 0.5))
    predicted = analyze_tractor(design).sampling_offset
    assert predicted == pytest.approx(1.5 * 0.757215e-3 * 7.2921e-5 * 30.0 / (500.0 * 4e-7), rel=1e-3)
    assert run.hover_error[-1] == pytest.approx(predicted, rel=0.05)


@pytest.mark.slow
def test_the_sampling_offset_halves_with_the_control_period(design):
    from lincoulomb.tractor.analysis import analyze_tractor
    from lincoulomb.tractor.nonlinear import simulate_sampled

    predicted = analyze_tractor(design).sampling_offset
    halved = simulate_sampled(design, 3.0, offset=(1.0, 2.0, 0.5), control_period=30.0)
    assert halved.hover_error[-1] == pytest.approx(predicted / 2, rel=0.05)


def test_closed_loop_poles_are_the_roots_of_s2_plus_ps_plus_k(design, hover):
    """The law cancels CW and the Coulomb force: each spherical axis closes as s^2 + p s + k."""
    from lincoulomb.tractor.linear import hover_model

    varied = dataclasses.replace(design, stiffness_gains=(4e-7, 2e-7, 3e-7), damping_gains=(1e-3, 2e-3, 1.5e-3))
    for d in (design, varied):
        got = hover_model(d).poles if d is varied else hover.poles
        for k, p in zip(d.stiffness_gains, d.damping_gains):
            for root in np.roots([1.0, p, k]):
                assert np.min(np.abs(got - root)) < 1e-7 * abs(root)
    assert hover.coupling == 0.0
    # the hover thrust of the law is T = F (1 + m_T/m_D), pointing away from the debris (+y: the servicer leads)
    assert hover.hover_thrust == pytest.approx([0.0, physics.servicer_thrust(design), 0.0], rel=1e-9, abs=1e-15)
    # the open loop has the unstable pole of the attraction
    assert np.max(hover.open_poles.real) > 1e-4


def test_routh_conditions_against_eigenvalues_over_a_grid(design, hover):
    rng = np.random.default_rng(3)
    scale = np.array(list(design.stiffness_gains) + list(design.damping_gains))
    gains = scale * rng.uniform(-0.5, 2.0, size=(300, 6))
    routh = hover.routh_stable(gains)
    eig = np.array([np.max(np.linalg.eigvals(hover.closed_loop_at(g)).real) < 0 for g in gains])
    assert np.array_equal(routh, eig)
    assert routh.any() and not routh.all()
    assert np.array_equal(eig, np.all(gains > 0, axis=1))
    assert hover.routh["out_of_plane"].reduced_conditions() == ["k_phi > 0", "p_phi > 0"]


def test_the_design_passes_and_reports_its_metrics(design):
    from lincoulomb.design import evaluate

    ev = evaluate(design)
    assert ev.passed
    names = [r.name for r in ev.requirements]
    assert names == ["hover_stability", "nonlinear_reorbit_rate", "hover_capture", "max_reorbit_days",
                     "max_servicer_thrust_mN", "max_propellant_kg"]
    t = ev.analysis.summary()["tractor"]
    assert {"charges_uC", "force_mN", "da_km_per_day", "reorbit_days", "servicer_thrust_mN"} <= set(t)
    assert t["propellant_kg"] == pytest.approx(0.5546, abs=1e-4)


def _data(**tractor):
    base = {"orbit_radius_km": 42164.0, "servicer_mass_kg": 500.0, "debris_mass_kg": 1000.0,
            "servicer_radius_m": 1.5, "debris_radius_m": 2.0, "separation_m": 15.0, "servicer_voltage_kV": 20.0,
            "debris_voltage_kV": -20.0, "reorbit_km": 300.0}
    base.update(tractor)
    return {"name": "t", "tractor": {k: v for k, v in base.items() if v is not None}}


@pytest.mark.parametrize("change, key, words", [
    ({"separation_m": 3.0}, "tractor.separation_m", "sum of the radii"),
    ({"debris_voltage_kV": 5.0}, "tractor.debris_voltage_kV", "opposite"),
    ({"position": "above"}, "tractor.position", "leading"),
    ({"servicer_mass_kg": -1.0}, "tractor.servicer_mass_kg", "positive"),
    ({"seperation_m": 15.0}, "tractor.seperation_m", "did you mean"),
    ({"reorbit_km": None}, "tractor.reorbit_km", "missing"),
    ({"stiffness_gains_per_s2": [1e-7, 1e-7]}, "tractor.stiffness_gains_per_s2", "3"),
])
def test_bad_values_name_their_key(change, key, words):
    with pytest.raises(DesignFileError) as err:
        tractor_from_dict(_data(**change))
    assert err.value.field == key and words in err.value.message


def test_propellant_requirement_needs_an_isp():
    data = _data()
    data["requirements"] = {"max_propellant_kg": 1.0}
    with pytest.raises(DesignFileError) as err:
        tractor_from_dict(data)
    assert err.value.field == "requirements.max_propellant_kg"


def test_cli_exit_2_naming_the_key(tmp_path, capsys):
    from lincoulomb.cli import main

    path = tmp_path / "bad.toml"
    path.write_text((DESIGNS / "geo-tractor.toml").read_text().replace("separation_m = 15.0", "separation_m = 3.0"))
    assert main(["check", str(path)]) == 2
    assert "tractor.separation_m" in capsys.readouterr().err


def test_parameters_reject_what_the_file_would():
    with pytest.raises(lc.ParameterError, match="debris_voltage"):
        TractorDesign("t", 42164e3, 500, 1000, 1.5, 2.0, 15.0, 20e3, 20e3)
