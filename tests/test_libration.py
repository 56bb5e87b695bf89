"""Libration damping by separation modulation (`lincoulomb.tether.libration`): the law, its averaged
prediction against the nonlinear flights, and the goals on Natarajan & Schaub's formation."""

import dataclasses
import json

import casadi as ca
import numpy as np
import pytest

import lincoulomb as lc
from lincoulomb.core.errors import DesignFileError, ParameterError
from lincoulomb.core.plot import Plot
from lincoulomb.tether.libration import (LibrationCommand, LibrationLaw, amplitude_estimate, dL_residual, frontier,
                                         libration_damping, loop_response, modulation_coefficient,
                                         modulation_command, natural_coefficient, predicted_envelope, reference,
                                         schedule, theta_envelope)
from lincoulomb.tether.nonlinear.residual import libration_residual
from lincoulomb.tether.nonlinear.simulate import nonlinear_response

from conftest import DESIGNS


@pytest.fixture(scope="module")
def paper():
    from lincoulomb import load_tether_design

    return load_tether_design(DESIGNS / "natarajan2006.toml")


@pytest.fixture(scope="module")
def damping(paper):
    """The default law on the paper's formation from its initial state (theta 0.1, dL 0.5 m, psi 0.1), 40 orbits."""
    return libration_damping(paper, LibrationLaw(), orbits=40.0)


def _hill(theta, rate):
    return (1.0, 0.0, theta, 0.0, 0.0, rate)


def test_the_amplitude_estimate_is_exact_on_a_free_libration():
    tau = np.linspace(0.0, 7.0, 301)
    for amplitude, phase in ((0.1, 0.0), (0.03, 1.1), (1e-4, -2.5)):
        theta = amplitude * np.cos(2 * tau + phase)
        rate = -2 * amplitude * np.sin(2 * tau + phase)
        assert np.allclose(amplitude_estimate(theta, rate), amplitude, rtol=1e-13, atol=0)
    th, dth = ca.SX.sym("th"), ca.SX.sym("dth")
    f = ca.Function("a", [th, dth], [amplitude_estimate(th, dth)])
    assert float(f(0.06, -0.16)) == pytest.approx(0.1, rel=1e-14)


def test_the_reference_is_minus_sin_4tau_and_its_derivatives_are_exact():
    """On theta = A cos 2tau at full gain: x_ref = -eps sin 4tau, x_ref' and x_ref'' its tau-derivatives."""
    law = LibrationLaw(amplitude=0.01, on=0.05, off=0.04)
    tau = np.linspace(0.0, 3.0, 3001)
    a = 0.08
    x, dx, ddx = reference(_hill(a * np.cos(2 * tau), -2 * a * np.sin(2 * tau)), law)
    assert np.allclose(x, -0.01 * np.sin(4 * tau), atol=1e-15)
    assert np.allclose(dx, -0.04 * np.cos(4 * tau), atol=1e-15)
    assert np.allclose(ddx, 0.16 * np.sin(4 * tau), atol=1e-15)
    h = tau[1] - tau[0]
    assert np.allclose(np.gradient(x, h)[2:-2], dx[2:-2], atol=1e-6)


def test_the_schedule_is_full_above_on_and_exactly_zero_below_off():
    law = LibrationLaw(amplitude=0.008, on=0.025, off=0.02)
    a = np.array([0.0, 0.01, 0.02, 0.0225, 0.025, 0.1])
    assert list(schedule(a, law)) == [0.0, 0.0, 0.0, pytest.approx(0.004), 0.008, 0.008]
    smooth = dataclasses.replace(law, ramp="smoothstep")
    assert schedule(0.0225, smooth) == pytest.approx(0.004)
    assert schedule(0.021, smooth) == pytest.approx(0.008 * (0.04 * 3 - 0.008 * 2) / 1.0, rel=1e-12)
    assert schedule(0.05, dataclasses.replace(law, pump=True)) == -0.008
    step = LibrationLaw(amplitude=0.005, on=0.0, off=0.0)
    assert list(schedule(np.array([0.0, 1e-6]), step)) == [0.0, 0.005]


@pytest.mark.parametrize("change, field", [({"amplitude": -0.01}, "amplitude"), ({"amplitude": 0.5}, "amplitude"),
                                           ({"on": 0.01, "off": 0.02}, "off"), ({"ramp": "cubic"}, "ramp"),
                                           ({"on": float("nan")}, "on"), ({"enabled": 1}, "enabled")])
def test_invalid_laws_name_their_field(change, field):
    with pytest.raises(ParameterError) as info:
        LibrationLaw(**change)
    assert info.value.field == field


def test_the_law_is_zero_without_libration(paper):
    """theta = theta' = 0: the command term is exactly 0, as a number and as a CasADi expression."""
    law = LibrationLaw(amplitude=0.01, on=0.0, off=0.0)        # full gain at any amplitude
    gain = paper.law.gain_nd
    assert modulation_command(gain, _hill(0.0, 0.0), law) == 0.0
    hill = ca.SX.sym("h", 6)
    f = ca.Function("m", [hill], [modulation_command(gain, hill, law)])
    assert float(f([1.02, 0.1, 0.0, 0.01, 0.2, 0.0])) == 0.0


def test_without_libration_or_with_the_law_off_the_flight_is_pd_bit_for_bit(paper):
    planar = dataclasses.replace(paper, initial=dataclasses.replace(paper.initial, theta=0.0))
    gain = tuple(float(k) for k in paper.law.gain_nd)
    alone = nonlinear_response(planar, orbits=3.0)
    with_law = nonlinear_response(planar, orbits=3.0, extra=LibrationCommand(LibrationLaw(on=0.0, off=0.0), gain))
    for name in alone.names:
        assert np.array_equal(alone[name], with_law[name]), name
    for off in (LibrationLaw(enabled=False), LibrationLaw(amplitude=0.0)):
        result = libration_damping(paper, off, orbits=3.0)
        for name in result.undamped.names:
            assert np.array_equal(result.damped[name], result.undamped[name]), name
        assert result.fitted_decay is None


def test_the_loop_response_obeys_the_psi_equation_and_the_natural_drain_the_residual(paper):
    """The PD law has no psi gains: psi'' = -3 psi - 2 x' at 4 Omega gives P (3 - 16) = -8j X."""
    x, p = loop_response(paper.law)
    assert p * (3 - 16) == pytest.approx(-8j * x, rel=1e-12)
    assert modulation_coefficient(paper.law) == pytest.approx(2 * x.imag + p.real, rel=1e-14)
    assert 1.4 < modulation_coefficient(paper.law) < 1.7          # psi' returns ~ a third of the naive 2
    residual = libration_residual(paper.law, 0.05)
    assert 0.1 < natural_coefficient(paper.law) < 0.3
    assert natural_coefficient(paper.law) < 2 * residual.x_amplitude / 0.05**2


def test_the_goals_on_the_papers_formation(damping):
    r = damping
    # the law alone, as the issue measured it
    assert r.theta_20_undamped == pytest.approx(0.084, abs=0.001)
    assert r.residual_dL_undamped_m == pytest.approx(0.021, abs=0.001)
    assert r.envelope_undamped[39] == pytest.approx(0.073, abs=0.001)
    assert r.peak_dL_undamped_m == pytest.approx(0.95, abs=0.01)
    # the goals
    assert r.theta_20_damped <= 0.03
    assert r.max_charge_ratio <= 1.5
    assert r.peak_dL_damped_m <= r.peak_dL_undamped_m + 0.3
    assert r.residual_dL_damped_m < 0.005
    # the modulation has died: the residual is the law's own at the amplitude left (proportional to theta^2)
    left = r.envelope_damped[39]
    assert left < 0.021
    expected = r.residual_dL_undamped_m * (left / r.envelope_undamped[39]) ** 2
    assert r.residual_dL_damped_m == pytest.approx(expected, rel=0.15)
    assert dL_residual(r.damped, 40) == r.residual_dL_damped_m
    assert np.array_equal(theta_envelope(r.damped, 40), r.envelope_damped)


def test_the_averaged_prediction_matches_the_flight(paper, damping):
    r = damping
    assert r.fitted_decay == pytest.approx(r.predicted_decay, rel=0.2)
    assert r.fitted_decay == pytest.approx(r.predicted_decay, rel=0.03)     # in fact
    assert np.allclose(r.envelope_damped[1:], r.envelope_predicted[1:], rtol=0.05)
    # the law alone: the natural drain k_nat A^2 from the same start
    natural = predicted_envelope(paper.law, LibrationLaw(enabled=False), r.envelope_undamped[1], r.orbits - 1.0, 1.0)
    assert np.allclose(r.envelope_undamped[1:], natural[1:], rtol=0.05)


def test_a_constant_modulation_decays_at_the_predicted_rate(paper):
    law = LibrationLaw(amplitude=0.005, on=0.0, off=0.0)
    r = libration_damping(paper, law, orbits=10.0)
    assert r.fitted_decay == pytest.approx(r.predicted_decay, rel=0.2)
    # -2 pi (k_mod eps + k_nat A^2) with A about 0.08 in the middle of the window
    k_mod, k_nat = modulation_coefficient(paper.law), natural_coefficient(paper.law)
    assert r.predicted_decay == pytest.approx(-2 * np.pi * (k_mod * 0.005 + k_nat * 0.08**2), rel=0.1)


def test_the_opposite_sign_pumps_the_libration(paper):
    pump = libration_damping(paper, LibrationLaw(amplitude=0.003, on=0.0, off=0.0, pump=True), orbits=8.0)
    assert pump.fitted_decay > 0.005 and pump.predicted_decay > 0.005
    assert pump.fitted_decay == pytest.approx(pump.predicted_decay, rel=0.2)
    assert pump.envelope_damped[-1] > pump.envelope_damped[1] > pump.envelope_undamped[-1]


def test_the_result_serializes_and_prints_on_one_line(damping):
    d = damping.to_dict()
    assert json.loads(json.dumps(d))["theta_20_damped_rad"] == damping.theta_20_damped
    assert len(d["envelope_predicted_rad"]) == 40
    text = repr(damping)
    assert "\n" not in text and text.startswith("<LibrationDamping:")


def test_the_frontier_clips_the_modulation_with_the_charge_bound(paper):
    law = LibrationLaw()
    f = frontier(paper, law, [1.02, 1.045, 1.5])
    assert np.isnan(f.theta_damped[0])                     # the initial transient needs ~ 1.04 q_ref: lost
    assert f.theta_damped[1] <= 0.03 and f.theta_damped[2] <= 0.03
    assert f.theta_damped[1] > f.theta_damped[2]           # the clipped modulation drains a little less
    assert np.allclose(f.theta_undamped[1:], 0.084, atol=0.001)
    assert json.loads(json.dumps(f.to_dict()))["theta_damped_rad"][0] is None
    assert "\n" not in repr(f)
    with pytest.raises(ParameterError):
        frontier(paper, law, [])


def test_the_plots(damping, paper):
    from matplotlib.figure import Figure

    from lincoulomb.tether.libration import LibrationFrontier
    from lincoulomb.tether.libration_plots import libration_figure, libration_frontier_figure

    plot = libration_figure(damping, "natarajan2006")
    assert isinstance(plot, Plot) and plot.axes.size == 3
    assert [len(plot.lines[n]) for n in ("theta", "envelope", "dL")] == [2, 5, 2]         # the envelope panel: 3 series, 2 thresholds
    fig = Figure()
    axes = fig.subplots(3, 1)
    again = libration_figure(damping, ax=list(axes))
    assert again.figure is fig and fig._suptitle is None
    with pytest.raises(ParameterError):
        libration_figure(damping, ax=axes[:2])
    bounds = np.array([1.02, 1.1])
    f = LibrationFrontier(bounds=bounds, theta_damped=np.array([np.nan, 0.02]), theta_undamped=np.array([np.nan, 0.08]),
                          peak_dL_damped_m=np.array([np.nan, 1.1]), orbits=20.0, law=LibrationLaw())
    front = libration_frontier_figure(f)
    assert front.axes.size == 1 and len(front.lines["frontier"]) == 3
    assert front.png()[:4] == b"\x89PNG"


# -- the [libration] section of a design file ---------------------------------------------------------------


def _libration_file(tmp_path, replace=None, append=""):
    text = (DESIGNS / "natarajan2006-libration.toml").read_text()
    for old, new in (replace or {}).items():
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / "lib.toml"
    path.write_text(text + append)
    return path


def test_the_shipped_design_meets_the_libration_goals():
    design = lc.load_tether_design(DESIGNS / "natarajan2006-libration.toml")
    study = libration_damping(design, design.libration)
    assert study.theta_20_damped <= 0.03 < study.theta_20_undamped
    assert study.residual_dL_damped_m < 0.005 < study.residual_dL_undamped_m
    assert study.max_charge_ratio <= 1.5
    assert study.peak_dL_damped_m <= study.peak_dL_undamped_m + 0.3


def test_the_design_flies_the_modulation_and_disabling_it_gives_the_paper_design_bit_for_bit(tmp_path):
    paper = lc.load_tether_design(DESIGNS / "natarajan2006.toml")
    off = lc.load_tether_design(_libration_file(tmp_path, {"enabled = true": "enabled = false",
                                                           "max_libration_rad = 0.03\n": ""}))
    assert off.libration is None
    np.testing.assert_array_equal(nonlinear_response(off).theta, nonlinear_response(paper).theta)
    on = lc.load_tether_design(DESIGNS / "natarajan2006-libration.toml")
    assert not np.array_equal(nonlinear_response(on).dL, nonlinear_response(paper).dL)


def test_the_libration_requirement_is_judged_by_check_and_fails_when_tightened(tmp_path):
    from lincoulomb.design import evaluate, load_design

    rows = {r.name: r for r in evaluate(load_design(DESIGNS / "natarajan2006-libration.toml")).requirements}
    assert rows["max_libration_rad"].passed and rows["max_libration_rad"].value == pytest.approx(0.0224, abs=5e-4)
    tight = evaluate(load_design(_libration_file(tmp_path, {"max_libration_rad = 0.03": "max_libration_rad = 0.02"})))
    assert not {r.name: r for r in tight.requirements}["max_libration_rad"].passed


@pytest.mark.parametrize("replace, append, key", [
    ({"max_libration_rad = 0.03": "max_libration_rad = 0.03"}, "", None),
    ({"off_rad = 0.02": "off_rad = 0.03"}, "", "libration.off_rad"),
    ({"ramp = \"linear\"": "ramp = \"cubic\""}, "", "libration.ramp"),
    ({"amplitude = 0.008": "amplitude = 0.5"}, "", "libration.amplitude"),
    ({"enabled = true": "enabled = \"yes\""}, "", "libration.enabled"),
    ({"on_rad = 0.025": "on_rad = 2.0"}, "", "libration.on_rad"),
    ({"enabled = true": "enabled = false"}, "", "requirements.max_libration_rad"),
    ({}, "\n[uncertainty]\nsamples = 10\n", "uncertainty"),
])
def test_bad_libration_input_names_the_key(tmp_path, replace, append, key):
    path = _libration_file(tmp_path, replace, append)
    if key is None:
        assert lc.load_tether_design(path).libration is not None
        return
    with pytest.raises(DesignFileError) as info:
        lc.load_tether_design(path)
    assert str(info.value).startswith(key), str(info.value)
