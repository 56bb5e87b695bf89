"""The three-craft Coulomb tether at GEO: equilibrium family, linear model, stability, LQR, nonlinear proof."""

import json

import numpy as np
import pytest

from conftest import DESIGNS

from lincoulomb.cli import main
from lincoulomb.core.errors import ParameterError
from lincoulomb.trio.control import bryson_weights, check_charge_bound, lqr_law
from lincoulomb.trio.charges import equilibrium, force_balance_residual
from lincoulomb.trio.linear import OUT_OF_PLANE, finite_difference_model, hill_model, mode_table, stability, \
    two_craft_factors
from lincoulomb.trio.nonlinear import initial_state, metrics, nonlinear_model, simulate
from lincoulomb.trio.params import TrioTether

SYMMETRIC = TrioTether((150.0, 150.0, 150.0), (25.0, 25.0))          # Natarajan & Schaub's Table 1 craft, plus one
UNEQUAL = TrioTether((150.0, 100.0, 50.0), (25.0, 15.0))
TEXT = (DESIGNS / "trio-geo.toml").read_text()


def _law(t, steps=200):
    eq = equilibrium(t)
    model = hill_model(t, eq.products)
    weights = bryson_weights(t, eq.charges, model.product_scale, 0.5, 0.5, 0.3)
    return eq, model, lqr_law(model, weights, steps, 1.3 * eq.max_abs_charge)


@pytest.mark.parametrize("t", [SYMMETRIC, UNEQUAL])
def test_equilibrium_family_and_its_least_largest_charge(t):
    e = equilibrium(t)
    assert e.residual < 1e-12                                           # all three craft, independent code
    assert np.allclose(e.products, e.invariant_products, rtol=1e-9)      # Hogan & Schaub at n = sqrt(3) Omega
    assert e.bracketing_max_abs_charge == pytest.approx(e.max_abs_charge, rel=1e-9)
    for gamma in (-1e-12, 3e-12):                                       # the whole line balances the forces
        assert force_balance_residual(t, e.nominal + gamma * e.null) < 1e-10
    assert np.linalg.matrix_rank(e.matrix) == 2


def test_symmetric_tether_charges():
    assert equilibrium(SYMMETRIC).charges * 1e6 == pytest.approx([2.35463, -2.35463, 2.35463], abs=1e-5)


@pytest.mark.parametrize("t", [SYMMETRIC, UNEQUAL])
def test_linear_model_matches_finite_differences(t):
    model = hill_model(t, equilibrium(t).products)
    a, b = model.linearize()
    a_fd, b_fd = finite_difference_model(model)
    assert np.max(np.abs(a - a_fd)) < 1e-8 * np.max(np.abs(a))
    assert np.max(np.abs(b - b_fd)) < 1e-8 * np.max(np.abs(b))


def test_symmetric_characteristic_polynomials_and_what_holds_each_mode():
    """In units of Omega: in plane (l^4 - 2 l^2 - 27)(l^4 - 11 l^2 - 324), two real pairs: unstable (Routh counts 2);
    out of plane (l^2 + 4)(l^2 + 13): the tilt at 2 Omega and the bend at sqrt(13) Omega, uncontrollable."""
    a, b = hill_model(SYMMETRIC, equilibrium(SYMMETRIC).products).linearize()
    s_in = stability(a)
    expected = np.polymul([1, 0, -2, 0, -27], [1, 0, -11, 0, -324])
    assert s_in["characteristic_polynomial"] == pytest.approx(expected, abs=1e-8)
    assert s_in["rhp_eigenvalues"] == s_in["routh_rhp_roots"] == 2 and s_in["routh_verdict"] == "unstable"
    s_out = stability(a, idx=OUT_OF_PLANE)
    assert s_out["characteristic_polynomial"] == pytest.approx([1, 0, 17, 0, 52], abs=1e-9)
    assert s_out["routh_verdict"] == "marginal"
    rows = mode_table(a, b, SYMMETRIC.chi)
    assert all(not r["pbh_controllable"] for r in rows if r["out_of_plane"] > 0.99)
    assert all(r["pbh_controllable"] for r in rows if r["out_of_plane"] < 0.01)
    tilt = [r for r in rows if r["mode"].startswith("tilt")]
    assert len(tilt) == 2 and all(abs(abs(r["eigenvalue"].imag) - 2.0) < 1e-9 for r in tilt)
    unstable = [r for r in rows if r["eigenvalue"].real > 1e-9]
    assert sorted(r["eigenvalue"].real for r in unstable) == pytest.approx([np.sqrt(1 + np.sqrt(28)),
                                                                          np.sqrt((11 + np.sqrt(1417)) / 2)])


def test_two_craft_tether_inside_every_three_craft_tether():
    rng = np.random.default_rng(6)
    for _ in range(5):
        t = TrioTether(tuple(10 ** rng.uniform(1, 2.5, 3)), (rng.uniform(10, 40), rng.uniform(10, 40)))
        a, _ = hill_model(t, equilibrium(t).products).linearize()
        f = two_craft_factors(a)
        assert f["in_plane_remainder"] < 1e-9 and f["out_of_plane_remainder"] < 1e-9
        assert f["in_plane_quotient"][4] < 0 and f["out_of_plane_quotient"][2] > 0   # a real pair; a bend


@pytest.mark.parametrize("t", [SYMMETRIC, UNEQUAL])
def test_lqr_stable_by_routh_and_when_sampled(t):
    eq, model, law = _law(t)
    a, b = model.linearize()
    s = stability(a, b, law.continuous_gain)
    assert s["max_real"] < -0.19 and s["routh_verdict"] == "stable"
    assert law.max_abs_multiplier < 0.01 and np.abs(law.discrete_eigenvalues).max() < 1


def test_nonlinear_hold_with_point_mass_gravity():
    """0.5 m, -0.3 m, psi 0.1 rad, bend 10 mrad: held to the point-mass floor (the CW equilibrium charges in the
    point-mass field leave 0.3 um) within the bound; the out-of-plane tilt is not damped and forces the
    separations at second order."""
    eq, model, law = _law(SYMMETRIC)
    nl = nonlinear_model(SYMMETRIC, model.product_scale)
    x0 = np.column_stack([initial_state(SYMMETRIC, dr12=0.5, dr23=-0.3, psi=0.1, bend_in=0.01),
                          initial_state(SYMMETRIC, theta=0.05)])
    held, tilt = (metrics(SYMMETRIC, r, last_orbits=1.0) for r in simulate(nl, law, eq, x0, 5.0))
    assert held["completed"]
    assert held["max_separation_error_m"] < 1e-5 and held["max_pitch_rad"] < 1e-6 and held["max_bend_in_plane_m"] < 1e-6
    assert held["max_abs_charge_uC"] <= law.q_max * 1e6 * (1 + 1e-9) and 0.0 < held["saturated_fraction"] < 0.05
    assert tilt["max_tilt_rad"] == pytest.approx(0.05, rel=0.01)
    assert 0.005 < tilt["max_separation_error_m"] < 0.1


def test_bound_below_the_equilibrium_charges_fails_with_the_reason():
    eq = equilibrium(SYMMETRIC)
    with pytest.raises(ParameterError, match="least largest equilibrium charge is 2.35463 μC"):
        check_charge_bound(eq, 0.95 * eq.max_abs_charge)
    check_charge_bound(eq, 1.001 * eq.max_abs_charge)


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out = capsys.readouterr()
    return code, out.out, out.err


# the CLI plumbing on a cheap proof: 3 orbits of the in-plane case only (the physics is tested above)
SHORT = (TEXT.replace("orbits = 20.0", "orbits = 3.0").replace("capture = true", "capture = false")
         .replace("tilt_rad = 0.05", "tilt_rad = 0.0").replace("out_of_plane_bend_rad = 0.01", "out_of_plane_bend_rad = 0.0"))


def test_cli_reports_the_tether_and_its_controller(capsys, write_design, tmp_path):
    code, out, _ = run(capsys, "trio", write_design(SHORT), "--json", "--out", tmp_path / "out")
    d = json.loads(out)
    assert code == 0 and d["passed"] and d["kind"] == "trio"
    c = d["control"]
    assert {"law", "gain", "uncontrollable", "closed_loop_eigenvalues", "floquet_multipliers",
            "max_abs_floquet_multiplier", "nonlinear", "capture"} <= set(c)
    assert len(c["uncontrollable"]) == 4 and all(m["mode"].startswith(("tilt", "out-of-plane")) for m in
                                                 c["uncontrollable"])
    assert {"periods", "max_ratio_error", "max_separation_error_m", "max_collinearity_error_m", "max_abs_charge_uC",
            "saturated_fraction"} <= set(c["nonlinear"])
    assert d["equilibrium"]["charges_uC"] == pytest.approx([2.35463, -2.35463, 2.35463], abs=1e-5)
    for name in ("hold_errors.png", "hold_charges.png"):
        assert (tmp_path / "out" / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_cli_text_writes_the_symbols_in_unicode_and_falls_back_to_ascii(capsys, write_design):
    from lincoulomb.cli.trio import render_text
    from lincoulomb.core.fmt import ASCII
    from lincoulomb.design import read_design
    from lincoulomb.trio.analysis import analyze_trio

    path = write_design(SHORT)
    code, out, _ = run(capsys, "trio", path)
    lines = out.splitlines()
    assert code == 0 and lines[0] == ("design trio-geo: three craft on the orbit radial, masses [150, 150, 150] kg, "
                                      "separations [25, 25] m, Ω = 7.2915e-05 rad/s")
    assert lines[4].startswith("    in-plane det(λI − A) = [1, 0, -13, 0, -329, 0, 945, 0, 8748]: unstable")
    assert lines[6] == "    modes [Ω]:"
    assert ("      +0 ± 2j: tilt θ (rigid, the two-craft θ); oscillation, uncontrollable: restored by the gravity "
            "gradient and the line tension, undamped") in lines
    assert "C² (γ = -1.84809e-12 C², least largest charge; invariant shape at n = √3 Ω agrees" in lines[1]
    for ascii_word in ("Omega", "theta", "psi", "uC", "C^2", "lI", "+-", "gamma", "sqrt"):
        assert ascii_word not in out
    ascii = render_text(analyze_trio(read_design(path, "trio").design), ASCII)
    ascii.encode("ascii")
    assert ascii.splitlines()[0].endswith("separations [25, 25] m, Omega = 7.2915e-05 rad/s")
    assert "      +0 +- 2j: tilt theta (rigid, the two-craft theta); oscillation" in ascii
    assert "invariant shape at n = sqrt(3) Omega agrees" in ascii


def test_cli_bound_below_equilibrium_exits_1_with_the_reason(capsys, write_design):
    code, out, err = run(capsys, "trio", write_design(SHORT.replace("max_abs_uC = 3.061", "max_abs_uC = 2.0")),
                         "--json")
    d = json.loads(out)
    assert code == 1 and d["control"]["designed"] is False
    assert "raise the bound by 0.35463 μC" in d["control"]["error"] and "FAILED" in err


@pytest.mark.parametrize("old, new, key", [
    ("masses_kg = [150.0, 150.0, 150.0]", "masses_kg = [150.0, 150.0]", "trio.masses_kg"),
    ("separations_m = [25.0, 25.0]", "separations_m = [25.0, -25.0]", "trio.separations_m"),
    ("orbit_rate_rad_s = 7.2915e-5", "orbit_rate_rad_s = 7.2915e-5\norbit_radius_m = 4.2e7", "trio.orbit_rate_rad_s"),
    ('law = "lqr"', 'law = "pd"', "control.law"),
    ("charge_margin = 0.3", "charge_margin = 0.3\ncontrol_period_s = 433.0", "control.control_period_s"),
    ("tilt_rad = 0.05", "tilt_rad = 5.0", "hold.tilt_rad"),
    ("capture_orbits = 4.0", "capture_orbits = 4.0\nperiods = 3", "hold.periods"),
])
def test_cli_bad_input_exits_2_naming_the_key(capsys, write_design, old, new, key):
    assert old in TEXT
    code, _, err = run(capsys, "trio", write_design(TEXT.replace(old, new, 1)))
    assert code == 2 and err.count("\n") == 1 and key in err


def test_other_kinds_are_refused(capsys):
    code, _, err = run(capsys, "trio", DESIGNS / "natarajan2006.toml")
    assert code == 2 and "three-craft Coulomb tether" in err
