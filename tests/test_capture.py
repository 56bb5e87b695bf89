"""The one capture-region search (`lincoulomb.core.capture`) against the exact answers of known predicates."""

import math

import pytest

from lincoulomb.core.capture import capture_search


def _threshold(limit):
    return lambda probes: [v <= limit for _, v in probes]


@pytest.mark.parametrize("batch, spacing", [(1, "linear"), (3, "linear"), (4, "auto")])
def test_the_bracket_holds_the_threshold_and_shrinks_by_the_batch_each_round(batch, spacing):
    found = capture_search(_threshold(math.pi), [(0.1, 100.0)], batch=batch, rounds=8, spacing=spacing)[0]
    lo, hi = found.bracket
    assert lo <= math.pi < hi and found.rounds == 8
    if spacing == "linear":      # evenly spaced probes cut the bracket by batch + 1 every round
        assert hi - lo == pytest.approx((100.0 - 0.1) / (batch + 1) ** 8, rel=1e-9)


def test_bisection_towards_negative_values_and_several_searches_in_lockstep():
    calls = []

    def held(probes):
        calls.append(len(probes))
        return [(-2.5 <= v <= 0.7) for _, v in probes]

    up, down = capture_search(held, [(0.0, 10.0), (0.0, -10.0)], rounds=30)
    assert up.captured <= 0.7 < up.failed and down.captured >= -2.5 > down.failed
    assert up.failed - up.captured == pytest.approx(10.0 / 2**30) and calls == [4] + [2] * 30


def test_the_ends_decide_alone_and_a_tolerance_stops_early():
    never, always = capture_search(lambda probes: [k == 1 for k, _ in probes], [(1.0, 5.0), (1.0, 5.0)])
    assert (never.captured, never.failed, never.bracket) == (None, 1.0, None)
    assert (always.captured, always.failed, always.bracket) == (5.0, None, None)
    found = capture_search(_threshold(2.0), [(1.0, 5.0)], rounds=50, rel_tol=1e-3)[0]
    assert found.rounds < 50 and found.failed - found.captured <= 1e-3 * found.captured


def test_a_monotone_predicate_gives_the_same_bracket_as_a_brute_force_scan():
    import numpy as np

    grid = np.linspace(0.0, 1.0, 4097)
    limit = 0.61803
    found = capture_search(_threshold(limit), [(0.0, 1.0)], rounds=12)[0]
    assert found.bracket == (grid[grid <= limit].max(), grid[grid > limit].min())
