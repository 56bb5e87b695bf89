import json

import numpy as np
import pytest
from scipy.optimize import minimize

import lincoulomb as lc
from lincoulomb.cli import main
from lincoulomb.tether.laws import LQRLaw, best_pd_gains, lq_cost
from lincoulomb.tether.stability import loop_margins

from conftest import DESIGNS

RNG = np.random.default_rng(5)
PAPER = (DESIGNS / "natarajan2006.toml").read_text()
Z0 = np.array([0.1, 0.0, 0.5 / 25.0, 0.0])


def random_law():
    return LQRLaw.from_weights([10 ** RNG.uniform(-2, 3), 10 ** RNG.uniform(-3, 1), 10 ** RNG.uniform(-1, 4),
                                10 ** RNG.uniform(-3, 1)], 10 ** RNG.uniform(-2, 2))


@pytest.mark.parametrize("trial", range(10))
def test_lqr_guaranteed_margins(trial):
    # single-input LQR: phase margin >= 60 deg and the gain can drop to 1/2 (Kalman's inequality)
    m = loop_margins(random_law())
    assert m.phase_margin_deg >= 60.0 - 1e-6
    assert m.gain_margin_lower <= 0.5 + 1e-9
    assert np.isinf(m.gain_margin_upper)


@pytest.mark.parametrize("trial", range(5))
def test_lqr_cost_is_riccati_and_beats_pd(trial):
    law = random_law()
    z0 = RNG.normal(size=4)
    assert law.cost(z0) == pytest.approx(lq_cost(law, law.q_diag, law.r, z0), rel=1e-8)   # Riccati vs Lyapunov
    assert law.cost(z0) <= lq_cost(lc.PDLaw.from_n_alpha(12, 2.28), law.q_diag, law.r, z0) + 1e-12


def test_best_pd_gains_casadi_matches_scipy():
    f = lc.TwoCraftFormation(150, 150, 25, 7.2915e-5)
    law = LQRLaw.from_bryson(f, 0.5, 0.1, 0.3 * abs(f.reference_charge_product))
    assert law.q_diag == pytest.approx((100.0, 0.0, 2500.0, 0.0))
    assert law.r == pytest.approx(1 / 0.09)
    pd, cost = best_pd_gains(law.q_diag, law.r, Z0)
    res = minimize(lambda g: lq_cost(lc.PDLaw(*g), law.q_diag, law.r, Z0) if g[0] > 9 and g[1] > 0 else 1e9,
                   [12.0, 4.0], method="Nelder-Mead", options={"xatol": 1e-10, "fatol": 1e-14, "maxiter": 4000})
    assert pd.c1 == pytest.approx(res.x[0], rel=1e-5) and pd.c2 == pytest.approx(res.x[1], rel=1e-5)
    assert cost == pytest.approx(res.fun, rel=1e-8)
    assert law.cost(Z0) <= cost <= lq_cost(lc.PDLaw.from_n_alpha(12, 2.28), law.q_diag, law.r, Z0)


LQR_DESIGN = PAPER.replace('law = "pd"\nn = 12.0\nalpha = 2.28', 'law = "lqr"\nmax_dL_m = 0.5\nmax_psi_rad = 0.1\nmax_dQ_C2 = 6e-13')


def test_check_and_simulate_accept_lqr(tmp_path, capsys, write_design):
    path = write_design(LQR_DESIGN.replace("min_decay_rate_nd = 0.5\nmax_settling_orbits = 1.5",
                                           "min_decay_rate_nd = 0.1\nmax_settling_orbits = 3.5"))
    code = main(["check", str(path), "--json"])
    d = json.loads(capsys.readouterr().out)
    assert code == 0 and d["law"] == "lqr"
    law = lc.load_tether_design(path).law
    a = lc.closed_loop(law).A[:4, :4]
    expected = np.sort_complex(np.linalg.eigvals(a))
    got = np.sort_complex(np.array([complex(*p) for p in d["closed_loop_poles_nd"]]))
    np.testing.assert_allclose(got, expected, atol=1e-10)
    assert d["gains_nd"]["c1"] is None and len(d["gains_nd"]["K"]) == 4
    assert main(["simulate", str(path), "--out", str(tmp_path / "s"), "--orbits", "1"]) == 0


@pytest.mark.parametrize("control, field", [
    ('law = "lqr"\nq_diag = [1.0, 2.0]\nr = 1.0', "control.q_diag"),
    ('law = "lqr"\nq_diag = [1.0, 0.0, 1.0, 0.0]\nr = 0.0', "control.r"),
    ('law = "lqr"\nq_diag = [0.0, 0.0, 0.0, 0.0]\nr = 1.0', "control.q_diag"),
    ('law = "lqr"\nmax_dL_m = 0.5\nmax_psi_rad = 0.1', "control.max_dQ_C2"),
    ('law = "lqr"\nmax_dL_m = -0.5\nmax_psi_rad = 0.1\nmax_dQ_C2 = 1e-13', "control.max_dL_m"),
])
def test_bad_lqr_keys_exit_2(capsys, write_design, control, field):
    path = write_design(PAPER.replace('law = "pd"\nn = 12.0\nalpha = 2.28', control))
    code = main(["check", str(path)])
    err = capsys.readouterr().err
    assert code == 2 and field in err and err.count("\n") == 1


@pytest.mark.parametrize("command", ["check", "simulate", "rootlocus", "compare", "report"])
def test_both_lqr_forms_are_refused_naming_both(capsys, write_design, tmp_path, command):
    """Weights and Bryson limits together: one line naming both forms' keys, nothing computed or written."""
    both = 'law = "lqr"\nq_diag = [100.0, 0.0, 2500.0, 0.0]\nr = 11.25\nmax_dL_m = 0.5\nmax_psi_rad = 0.1\n' \
           'max_dQ_C2 = 6.2e-13'
    path = write_design(PAPER.split("[report]")[0].replace('law = "pd"\nn = 12.0\nalpha = 2.28', both))
    args = [] if command == "check" else ["--out", str(tmp_path / "out")]
    assert main([command, str(path), *args]) == 2
    assert capsys.readouterr().err == (f"lincoulomb {command}: error: control.q_diag: give either the weights q_diag "
                                       "and r or the Bryson limits max_dL_m, max_psi_rad and max_dQ_C2, not both\n")
    assert not (tmp_path / "out").exists()
