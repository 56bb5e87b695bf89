"""Table 2 of Schaub & Kim (2004): CB-OEB deviations of two craft sized to 1000 m."""

import numpy as np
import pytest

from lincoulomb.barycenter.elements import elements_to_state
from lincoulomb.barycenter.table2_study import (PAPER_TABLE2, DeviationStudy, difference_for_separation, max_separation,
                                          table2)
from lincoulomb.core.errors import ParameterError

DEG = np.pi / 180
TABLE1 = np.array([6739.6e3, 9e-4, 51.7 * DEG, 14.6 * DEG, -33.0 * DEG, -19.0 * DEG])


@pytest.fixture(scope="module")
def at_epoch():
    return table2(TABLE1)


def _rel(row):
    p_dRdot, _, p_dR, _ = PAPER_TABLE2[row.element]
    return (row.dR / p_dR - 1 if p_dR else row.dR), row.dR_dot / p_dRdot - 1


def test_table2_a_argp_M_rows_at_table1_epoch(at_epoch):
    for name in ("a", "argp", "M"):
        d_r, d_v = _rel(at_epoch.row(name))
        assert abs(d_r) < 2e-5 and abs(d_v) < 2e-5, name
    assert at_epoch.row("a").dR == 0.0


def test_table2_i_raan_e_rows_at_table1_epoch_within_half_a_percent(at_epoch):
    # the paper's i and Omega rows are consistent with f = -19.133 deg, 0.1 deg before the epoch
    # (see test_table2_reproduced_at_M_minus_19_1); its e row carries its own error
    for name in ("i", "raan", "e"):
        d_r, d_v = _rel(at_epoch.row(name))
        assert abs(d_r) < 5e-3 and abs(d_v) < 5e-3, name
    worst = max(abs(d) for name in ("i", "raan") for d in _rel(at_epoch.row(name)))
    assert worst == pytest.approx(2.2e-3, abs=1e-4)                 # the README's "i and Omega rows to 0.23 %"


def test_table2_reproduced_at_M_minus_19_1():
    res = table2(TABLE1, study=DeviationStudy(eval_M=-19.1 * DEG))
    for name in ("a", "i", "raan", "argp", "M"):
        d_r, d_v = _rel(res.row(name))
        assert abs(d_r) < 4e-5 and abs(d_v) < 4e-5, name
    d_r, d_v = _rel(res.row("e"))
    assert abs(d_r) < 3e-3 and abs(d_v) < 3e-3


def test_paper_sizing_rule(at_epoch):
    a, e = TABLE1[0], TABLE1[1]
    deltas = {r.element: r.delta for r in at_epoch.rows}
    assert deltas["a"] == 1000.0
    assert deltas["i"] == deltas["raan"] == deltas["argp"] == pytest.approx(1000.0 / a, rel=1e-15)
    assert deltas["M"] == pytest.approx(1000.0 / (a * np.sqrt((1 + e) / (1 - e))), rel=1e-15)
    assert deltas["e"] == pytest.approx(1000.0 / (np.sqrt(5) * a), rel=1e-15)


def test_exact_remainder_is_fourth_order_for_a_symmetric_pair(at_epoch):
    # odd orders cancel for +-delta: for the rotations (i, raan, argp) eps = -delta^2/12 exactly,
    # for a, V ~ a^-1/2: [(1+x)^-1/2 + (1-x)^-1/2]/2 - 1 = 3/8 x^2 + 35/128 x^4 + ..., x = da/a
    for name in ("i", "raan", "argp"):
        row = at_epoch.row(name)
        assert row.eps_dR_pct == pytest.approx(-100 * row.delta**2 / 12, rel=5e-3)
        assert row.eps_dR_dot_pct == pytest.approx(-100 * row.delta**2 / 12, rel=5e-3)
    x = 1000.0 / TABLE1[0]
    remainder = 35 / 128 * x**4 + 231 / 1024 * x**6
    assert at_epoch.row("a").eps_dR_dot_pct == pytest.approx(100 * remainder / (3 / 8 * x**2 + remainder), rel=1e-4)
    # and nowhere near the paper's e row (2.07e-2 % and 5.39e-3 %)
    assert abs(at_epoch.row("e").eps_dR_pct) < 1e-5 and abs(at_epoch.row("e").eps_dR_dot_pct) < 1e-5


def test_deviations_grow_quadratically_along_the_sweep(at_epoch):
    k = np.arange(1, 11) / 10
    for sweep in at_epoch.sweeps:
        assert sweep.dR_dot / sweep.dR_dot[-1] == pytest.approx(k**2, rel=1e-6)
        if sweep.element != "a":
            assert sweep.dR / sweep.dR[-1] == pytest.approx(k**2, rel=1e-6)


def test_unequal_masses_cannot_give_the_paper_rows():
    # Sum m delta^2 / M = (m_light/m_heavy) delta^2: with masses 1:2 every Delta R halves, and the
    # cubic terms no longer cancel
    res = table2(TABLE1, masses=(1.0, 2.0))
    assert res.row("argp").dR == pytest.approx(PAPER_TABLE2["argp"][2] / 2, rel=1e-4)
    assert res.row("e").eps_dR_pct > 1e-3


def test_max_separation_sizing_against_dense_sampling():
    for k in (1, 5):
        delta = difference_for_separation(TABLE1, k, 1000.0, [1, 1], "max-separation")
        grid = np.linspace(-np.pi, np.pi, 20001)
        base = np.repeat(TABLE1[None], grid.size, 0)
        base[:, 5] = grid
        plus, minus = base.copy(), base.copy()
        plus[:, k] += delta
        minus[:, k] -= delta
        R1, R2 = elements_to_state(plus)[:, :3], elements_to_state(minus)[:, :3]
        sep = np.linalg.norm(R1 - (R1 + R2) / 2, axis=1).max()
        assert sep == pytest.approx(1000.0, rel=1e-7)
        assert max_separation(TABLE1, k, delta, [1, 1]) == pytest.approx(1000.0, rel=1e-12)


def test_study_settings_are_checked():
    with pytest.raises(ParameterError, match="sizing"):
        DeviationStudy(sizing="rms")
    with pytest.raises(ParameterError, match="max_separation"):
        DeviationStudy(max_separation=0.0)


def test_eps_of_e_and_M_rows_against_40_digit_deviation(at_epoch):
    import mpmath as mp

    from test_barycenter_elements import _gamma_mp

    mp.mp.dps = 40
    mu = 3.986004418e14
    base = [mp.mpf(float(x)) for x in TABLE1]
    for k, name in ((1, "e"), (5, "M")):
        row = at_epoch.row(name)
        d = mp.mpf(float(row.delta))
        plus, minus = list(base), list(base)
        plus[k] += d
        minus[k] -= d
        g0, g1, g2 = _gamma_mp(base, mu), _gamma_mp(plus, mu), _gamma_mp(minus, mu)
        dev = [(g1[j] + g2[j]) / 2 - g0[j] for j in range(6)]
        dR = float(mp.sqrt(sum(x**2 for x in dev[:3])))
        dRdot = float(mp.sqrt(sum(x**2 for x in dev[3:])))
        assert row.dR == pytest.approx(dR, rel=1e-12) and row.dR_dot == pytest.approx(dRdot, rel=1e-12)
        assert row.eps_dR_pct == pytest.approx(100 * (dR - row.dR_approx) / dR, rel=1e-3)
        assert row.eps_dR_dot_pct == pytest.approx(100 * (dRdot - row.dR_dot_approx) / dRdot, rel=1e-3)


def test_circular_chief_has_no_room_for_the_e_row():
    circ = TABLE1.copy()
    circ[1] = 0.0
    with pytest.raises(ParameterError, match="chief.e"):
        table2(circ)
