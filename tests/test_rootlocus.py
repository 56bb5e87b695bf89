import json

import control as ct
import numpy as np
import pytest

from lincoulomb import PDLaw, closed_loop
from lincoulomb.cli import main
from lincoulomb.tether.rootlocus import (decay_rate_grid, gain_point, loci_over_alpha, loci_over_n, max_real_part_quartic,
                                  mode_decay_rates, optimal_pd_gains, pd_poles)

from conftest import DESIGNS

RNG = np.random.default_rng(11)


def control_max_re(coeffs):
    """python-control poles of the companion system, the independent method."""
    a = np.zeros((4, 4))
    a[0, :] = -np.asarray(coeffs)
    a[1, 0] = a[2, 1] = a[3, 2] = 1.0
    return ct.ss(a, np.zeros((4, 1)), np.eye(4), 0).poles().real.max()


def test_closed_form_quartic_matches_python_control_poles():
    cases = RNG.normal(scale=3.0, size=(3000, 4))
    got = max_real_part_quartic(*cases.T)
    expected = np.array([control_max_re(c) for c in cases])
    np.testing.assert_allclose(got, expected, rtol=1e-10, atol=1e-10)


@pytest.mark.parametrize("coeffs, exact", [
    ([0, 5, 0, 4], 0.0),          # (s^2 + 1)(s^2 + 4): biquadratic
    ([0, -5, 0, 4], 2.0),         # roots +-1, +-2
    ([4, 10, 12, 9], -1.0),       # (s^2 + 2s + 3)^2, the optimum
    ([4, 6, 4, 1], -1.0),         # (s + 1)^4: eigenvalue solvers lose 3/4 of the digits here
    ([0, 0, 0, 0], 0.0),          # s^4
    ([3, 1, -3, -2], 1.0),        # (s - 1)(s + 1)^2 (s + 2)
])
def test_closed_form_quartic_on_degenerate_cases(coeffs, exact):
    assert max_real_part_quartic(*np.array(coeffs, dtype=float)) == pytest.approx(exact, abs=1e-7)


def test_decay_rate_grid_matches_pole_loop():
    n = np.linspace(9.0, 20.0, 201)[1:]
    alpha = np.linspace(0.0, 4.0, 101)[1:]
    grid = decay_rate_grid(n, alpha)
    for _ in range(300):
        i, j = RNG.integers(0, alpha.size), RNG.integers(0, n.size)
        law = PDLaw(n[j], alpha[i] * np.sqrt(n[j] - 9.0))
        rate = -np.linalg.eigvals(closed_loop(law).A[:4, :4]).real.max()
        assert grid[i, j] == pytest.approx(rate, abs=1e-10)


def test_optimum_is_a_double_pair_at_unit_decay():
    law = optimal_pd_gains()
    assert law.c1 == pytest.approx(12.0, abs=1e-6)
    assert law.c2 == pytest.approx(4.0, abs=1e-6)
    assert law.alpha == pytest.approx(4 / np.sqrt(3), abs=1e-6)
    point = gain_point(law)
    assert point.min_decay_rate_nd == pytest.approx(1.0, abs=1e-6)
    np.testing.assert_allclose(sorted(p.imag for p in point.poles_nd), [-2**0.5] * 2 + [2**0.5] * 2, atol=1e-4)
    # no grid point beats it, and the finest grid comes close
    n = np.linspace(9.0, 20.0, 1101)[1:]
    alpha = np.linspace(0.0, 4.0, 801)[1:]
    grid = decay_rate_grid(n, alpha)
    assert grid.max() <= point.min_decay_rate_nd + 1e-9
    assert grid.max() > 0.99


def test_paper_point_and_reasoning():
    paper = gain_point(PDLaw.from_n_alpha(12, 2.28))
    assert paper.min_decay_rate_nd == pytest.approx(0.877925, abs=1e-6)
    # "as the n value increases beyond 12 the rate of convergence of one of the modes increases
    # and the other decreases"
    n = np.linspace(12.0, 20.0, 81)
    for alpha in (2.0, 2.28):
        rates = mode_decay_rates(alpha, n)
        assert np.all(np.diff(rates[5:, 1]) > 0)     # the fast mode speeds up
        assert np.all(np.diff(rates[5:, 0]) < 0)     # the slow mode slows down


def test_alpha_loci_from_python_control_equal_direct_poles():
    alpha = np.linspace(0.05, 4.0, 60)
    for n in (10.0, 12.0, 17.5):
        got = np.sort_complex(loci_over_alpha(n, alpha))
        expected = np.sort_complex(pd_poles(np.full(alpha.size, n), alpha * np.sqrt(n - 9.0)))
        np.testing.assert_allclose(got, expected, atol=1e-7)
    assert loci_over_n(2.28, np.array([12.0])).shape == (1, 4)


def test_rootlocus_cli_json(tmp_path, capsys):
    code = main(["rootlocus", str(DESIGNS / "natarajan2006.toml"), "--json", "--out", str(tmp_path)])
    d = json.loads(capsys.readouterr().out)
    assert code == 0
    for key in ("design", "optimum"):
        assert set(d[key]) >= {"n", "alpha", "c1", "c2", "min_decay_rate_nd", "poles_nd"}
    assert d["optimum"]["c1"] == pytest.approx(12.0, abs=1e-6)
    assert d["design"]["alpha"] == 2.28
    assert (tmp_path / "rootlocus.png").stat().st_size > 10000
    assert json.loads((tmp_path / "rootlocus.json").read_text()) == d


def test_one_alpha_flag_takes_several_values_as_the_repeated_flag_does(tmp_path, capsys):
    design = str(DESIGNS / "natarajan2006.toml")
    assert main(["rootlocus", design, "--alpha", "2", "2.28", "3", "--json", "--out", str(tmp_path / "a")]) == 0
    one = json.loads(capsys.readouterr().out)
    assert main(["rootlocus", design, "--alpha", "2", "--alpha", "2.28", "--alpha", "3", "--json", "--out",
                 str(tmp_path / "b")]) == 0
    repeated = json.loads(capsys.readouterr().out)
    assert one["alphas"] == repeated["alphas"] == [2.0, 2.28, 2.309401, 3.0]   # and the optimum's, 4/sqrt(3)
    assert one["mode_decay_rates"] == repeated["mode_decay_rates"]


def test_the_design_after_the_alpha_values_is_named_in_the_error(tmp_path, capsys):
    code = main(["rootlocus", "--alpha", "2", "3", str(DESIGNS / "natarajan2006.toml"), "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and err.startswith("lincoulomb rootlocus: error: argument --alpha: '")
    assert "natarajan2006.toml' is not a number" in err and "give the design file before it" in err
    assert not (tmp_path / "o").exists()


def test_closed_form_quartic_on_nearly_repeated_pairs():
    # two pole pairs with nearly equal real parts and frequencies: the ill-conditioned corner
    n = 3000
    sigma = RNG.uniform(-3, 3, n)
    omega = RNG.uniform(0.1, 3, n)
    d_omega = 10 ** RNG.uniform(-8, 0, n)
    d_sigma = 10 ** RNG.uniform(-9, -1, n) * RNG.choice([-1, 1, 0], n)
    coeffs = np.array([np.real(np.poly([complex(s, w), complex(s, -w), complex(s + ds, w + dw),
                                        complex(s + ds, -w - dw)]))[1:]
                       for s, w, ds, dw in zip(sigma, omega, d_sigma, d_omega)])
    got = max_real_part_quartic(*coeffs.T)
    np.testing.assert_allclose(got, np.maximum(sigma, sigma + d_sigma), atol=1e-6)
