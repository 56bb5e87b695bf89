"""The L-infinity choice of gamma (Sec. III.C): Eq. (29) candidates against an independent search."""

import math

import numpy as np
import pytest

from lincoulomb.invariant import InvariantShape, charge_bound, design_charges
from lincoulomb.invariant.linf import (admissible_intervals, bound_intervals, bracketing_minimum,
                                       candidate_minimum, interval_minima, max_abs_charge, random_study)
from lincoulomb.invariant.shape import nominal_products, null_vector, system_matrix

CIRCULAR = InvariantShape((100.0, 75.0, 50.0), (50.0, 25.0), 14400.0)


def test_admissible_set_is_two_intervals_with_the_cubic_positive():
    d = design_charges(CIRCULAR)
    intervals = admissible_intervals(d.nominal, d.null)
    assert len(intervals) == 2 and intervals[0][0] == -math.inf
    roots = np.sort(-d.nominal / d.null)
    for lo, hi in intervals:
        mid = hi - 1.0 if lo == -math.inf else 0.5 * (lo + hi)
        assert np.prod(d.nominal + (roots[0] - 1e-12 if lo == -math.inf else mid) * d.null) > 0
    gap = 0.5 * (roots[0] + roots[1])
    assert np.prod(d.nominal + gap * d.null) < 0 and max_abs_charge(d.nominal, d.null, gap) == math.inf


def test_paper_cases_search_agrees_with_eq29():
    for shape in (CIRCULAR, InvariantShape((100.0, 75.0, 50.0), (50.0, 25.0), 14400.0, (40.0, 20.0))):
        d = design_charges(shape)
        assert not d.candidates_missed
        assert d.bracketing.gamma == pytest.approx(d.eq29.gamma, rel=1e-7)
        assert abs(d.agreement) < 1e-9


@pytest.mark.parametrize("cases", [60, pytest.param(1000, marks=pytest.mark.slow)])
def test_random_masses_and_shapes_no_candidate_miss(cases):
    study = random_study(cases, seed=11)
    assert study["misses"] == []
    assert study["max_excess"] < 1e-9       # Eq. (29) never worse than the search
    assert study["max_shortfall"] < 1e-6    # and the search finds the same optimum


def test_search_finds_a_smooth_minimum_that_eq29_cannot():
    """A line on which the largest charge has a smooth minimum, at no crossing |q_i| = |q_j|.

    Q = (1 + g, 1 + g, 0.1 + 0.5 g): |q1|^2 = (1 + g)^2 / (0.1 + 0.5 g) is least at g = 0.6
    (6.4), where |q2| = |q3| = sqrt(0.4) stay below it; no Eq. (29) candidate is admissible.
    """
    nominal, null = np.array([1.0, 1.0, 0.1]), np.array([1.0, 1.0, 0.5])
    assert admissible_intervals(nominal, null) == [(-0.2, math.inf)]
    assert candidate_minimum(nominal, null).max_abs_charge == math.inf
    found = bracketing_minimum(nominal, null)
    assert found.gamma == pytest.approx(0.6, rel=1e-7)
    assert found.max_abs_charge == pytest.approx(math.sqrt(6.4), rel=1e-12)
    assert interval_minima(nominal, null)[0][2] == "smooth"


def test_paper_interval_minima_are_crossings():
    d = design_charges(CIRCULAR)
    assert [k for _, _, k in interval_minima(d.nominal, d.null)] == ["crossing", "crossing"]


def test_bound_below_optimum_says_how_far_to_raise_it():
    d = design_charges(CIRCULAR)
    b = charge_bound(d, 12e-6)
    assert not b.satisfied
    assert b.required == pytest.approx(13.7937e-6, rel=1e-5)
    assert b.shortfall == pytest.approx(b.required - 12e-6, rel=1e-12)
    assert "cannot be held" in b.message() and "13.79" in b.message() and "1.79" in b.message()


def test_bound_above_optimum_gives_gamma_intervals_on_which_it_holds():
    d = design_charges(CIRCULAR)
    b = charge_bound(d, 15e-6)
    assert b.satisfied and b.shortfall == 0.0
    assert len(b.gamma_intervals) >= 1
    lo, hi = b.gamma_intervals[0]
    assert lo < d.gamma < hi
    assert max_abs_charge(d.nominal, d.null, lo) == pytest.approx(15e-6, rel=1e-9)
    assert max_abs_charge(d.nominal, d.null, hi) == pytest.approx(15e-6, rel=1e-9)
    g = np.linspace(lo, hi, 201)[1:-1]
    assert np.all(max_abs_charge(d.nominal, d.null, g) <= 15e-6 * (1 + 1e-12))
    assert bound_intervals(d.nominal, d.null, 13e-6) == []


def test_search_is_independent_of_candidate_list():
    """Drop Eq. (29) entirely: the search alone, from an arbitrary starting level, finds Table 2's gamma."""
    chi = 0.5
    masses = (100.0, 75.0, 50.0)
    nominal = nominal_products(system_matrix(masses, chi), (math.pi / 7200) ** 2 * (100 / 3) ** 3)
    null = null_vector(chi)
    found = bracketing_minimum(nominal, null, samples=801, passes=1)
    assert found.gamma == pytest.approx(-1.093e-11, rel=5e-4)
    assert found.max_abs_charge == pytest.approx(candidate_minimum(nominal, null).max_abs_charge, rel=1e-9)


@pytest.mark.slow
def test_random_study_large():
    study = random_study(5000, seed=2010, mass_decades=4.0, chi_decades=2.0)
    assert study["misses"] == []
    assert study["smooth_global"] == 0


def _same(a, b):
    return a == b or (math.isnan(a) and math.isnan(b))


def test_the_allocators_scalar_choice_is_eq29s_bit_for_bit():
    from lincoulomb.invariant.linf import degenerate_solution, least_largest_charge

    rng = np.random.default_rng(20261222)
    d = design_charges(CIRCULAR)
    cases = [(d.nominal, d.null), (-d.nominal, d.null), (np.zeros(3), d.null)]
    for _ in range(3000):       # commands about a design (the allocator's), and anything at all
        chi = float(rng.uniform(0.2, 5.0))
        null = null_vector(chi) / rng.uniform(0.5, 1.0, 3) ** rng.integers(0, 2)     # with shielding or not
        scale = 10.0 ** rng.uniform(-14, -8)
        cases.append((scale * rng.normal(size=3), null))
        cases.append((d.nominal * (1 + 0.1 * rng.normal(size=3)), d.null))
    # the double root of chi = m1/m3 (Q12 and Q23 vanish together): the q2 = 0 solution
    chi = 2.0
    null = null_vector(chi)
    cases.append((np.array([-null[0], 0.3, -null[2]]) * 1e-10, null))
    assert degenerate_solution(*cases[-1]) is not None
    for nominal, null in cases:
        choice = candidate_minimum(nominal, null)
        gamma, value = least_largest_charge(nominal, null)
        assert _same(gamma, choice.gamma) and _same(value, choice.max_abs_charge), (nominal, null)
