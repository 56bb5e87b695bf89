"""The text view of every result the public API returns: one short line naming what it is and its key numbers,
never a dump of arrays (a notebook shows the tables through ``_repr_markdown_``)."""

import dataclasses

import pytest

import lincoulomb as lc

from conftest import DESIGNS


def _short(obj, *numbers):
    text = repr(obj)
    assert len(text) < 300 and text.count("\n") == 0, text
    assert text.startswith(f"<{type(obj).__name__}") and "array(" not in text, text
    for number in numbers:
        assert number in text, (number, text)
    return text


@pytest.fixture(scope="module")
def tether():
    return lc.evaluate(lc.load_tether_design(DESIGNS / "natarajan2006.toml"))


def test_the_tether_results(tether):
    a = tether.analysis.tether
    _short(tether, "PASSED")
    _short(a.check, "PASSED")
    _short(lc.stability_figures(tether.design), "slowest decay 0.8779 Ω", "gain margin -2.5 dB", "19.6°")
    _short(a.nyquist, "N = -1", "P = 1", "Z = N + P = 0")
    _short(a.root_locus, "slowest decay 0.8779 Ω", "C̃1 = 12, C̃2 = 4), 1.0000 Ω")
    _short(a.root_locus.optimum, "C̃2 = 4", "1.0000 Ω")
    _short(a.stability_region, "(12, 3.9491)", "optimum (12, 4)")
    _short(a.validation, "'natarajan2006'", "settling δL 1.11", "0.078 m")
    _short(a.residual, "0.1 rad -> 0.078 m", "0.05 rad -> 0.0203 m")
    _short(lc.routh_array([1, 3.949, 10, 11.847, 9]), "degree 4", "stable, 0 right-half-plane roots")
    _short(lc.routh_array(lc.pd_characteristic_polynomial()), "degree 4 in C1, C2", "4 conditions")
    _short(lc.routh_array([1, 0, 4]), "marginal")


def test_the_saturation_study():
    study = lc.evaluate(lc.load_tether_design(DESIGNS / "natarajan2006-saturated.toml")).analysis.tether.saturation
    _short(study, "|q| ≤ 1.49 μC", "converges from δL(0) -0.363 to 0.983 m", "0.127 rad")


def test_the_robust_results():
    from lincoulomb.robust.analysis import RobustAnalysis
    from lincoulomb.robust.montecarlo import sample_run, study

    design = lc.load_tether_design(DESIGNS / "natarajan2006-robust.toml")
    robust = RobustAnalysis(design, samples=8)
    _short(robust, "'natarajan2006-robust'")
    _short(robust.parametric, "potential-gradient", "λ_min = 33.653 m", "(0.75, inf)")
    _short(robust.offset, "77.858 m", "k > 0.9492", "100 m -> 0.912 m")
    _short(robust.sampling, "7776.8 s (0.0902 orbit)", "2153.6 s")
    mc = robust.montecarlo
    _short(mc, f"{mc.successes} of 8 samples succeed", "Wilson 95 %")
    _short(study(design), "1000 samples, seed 2006", "debye_length_m")
    _short(sample_run(study(design), 3), "sample 3")


def test_the_actuator_results():
    from lincoulomb.actuator.closedloop import CaptureSearch, CurrentLimitStudy

    a = lc.evaluate(lc.load_tether_design(DESIGNS / "natarajan2006-voltage.toml")).analysis.actuator
    _short(a.check, "+12.4443, -12.4443 kV", "4513.3 s")
    _short(a.check.lag, "4513.3 s", "0.32909")
    capture = CaptureSearch(9.33504, (9.33504, 9.33568), 50.0, 4.0, 19.41)
    _short(capture, "9.335 m", "19.41 m")
    rows = tuple((f * 1.4e-11, True, capture) for f in (0.7, 0.8, 0.85, 0.9, 1.0))
    _short(CurrentLimitStudy(1.4e-11, rows), "1.4e-05 μA", "9.34 m", "...")


def test_the_invariant_results(write_design):
    circular = lc.evaluate(lc.load_design(DESIGNS / "hogan2010-circular.toml"))
    r = circular.analysis
    _short(r, "PASSED")
    _short(r.charges, "13.7937, -13.7937, 2.24898] μC", "γ = -1.09315e-11 C²")
    _short(r.charges.gamma_sweep, "values of γ")
    v = r.verification
    _short(v, f"{v.deviations['max_ratio_error']:.3g}", "3.201e+06")
    _short(v.stability, "3.201e+06")
    text = (DESIGNS / "hogan2010-circular-held.toml").read_text()
    short = text.replace("periods = 20.0", "periods = 3.0").replace("capture = true", "capture = false")
    held = lc.evaluate(lc.load_design(write_design(short))).analysis.control
    _short(held, "discrete LQR every 144 s", f"{held.law.max_abs_multiplier:.4g}", "4 cases")
    _short(held.cases[0], "'in-plane'", "completed")


def test_the_trio_results(write_design):
    text = (DESIGNS / "trio-geo.toml").read_text()
    short = (text.replace("orbits = 20.0", "orbits = 3.0").replace("capture = true", "capture = false")
             .replace("tilt_rad = 0.05", "tilt_rad = 0.0").replace("out_of_plane_bend_rad = 0.01",
                                                                   "out_of_plane_bend_rad = 0.0"))
    result = lc.evaluate(lc.load_design(write_design(short))).analysis
    _short(result, "'trio-geo'", "PASSED")
    _short(result.equilibrium, "2.35463, -2.35463, 2.35463] μC", "γ = -1.84809e-12 C²")
    _short(result.law, "200 steps per orbit", "0.001903")
    _short(result.cases[0], "'in-plane'", "completed")


def test_the_barycenter_results():
    result = lc.evaluate(lc.load_design(DESIGNS / "schaub-kim-table1.toml")).analysis
    _short(result, "PASSED")
    _short(result.table, "6 rows", "argp 0.0741253 m")
    _short(result.scaling, "scales 0.5, 1, 2, 4", "exponent 2.000")


def test_a_design_keeps_its_full_repr_and_a_failed_hold_law_says_why():
    """Designs are inputs: their dataclass repr rebuilds them. A result without a law says why in its line."""
    from lincoulomb.invariant.closedloop import ControlResult

    f = lc.TwoCraftFormation(150, 150, 25, 7.2915e-5)
    assert eval(repr(f), {"TwoCraftFormation": lc.TwoCraftFormation}) == f
    failed = ControlResult(settings=None, hold_settings=None, plant=None, error="the shape cannot be held")
    _short(failed, "no hold law: the shape cannot be held")
    assert dataclasses.is_dataclass(failed)
