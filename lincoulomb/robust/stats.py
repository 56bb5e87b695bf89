r"""Statistics of a Monte Carlo study: per-sample generators, Wilson intervals, quantiles, rank correlations.

* `sample_rng`: sample i of a study with root ``seed`` draws from
  ``numpy.random.default_rng(SeedSequence(seed, spawn_key=(i,)))``, the i-th child of
  ``SeedSequence(seed).spawn``: its draws depend on (seed, i) only.
* `wilson_interval`: the Wilson score interval of a success rate. With p = s/n and z the (1 + c)/2
  quantile of the standard normal (1.95996 for c = 0.95), it is the set of p0 with
  :math:`|p - p_0| \le z\sqrt{p_0(1 - p_0)/n}`:

  .. math::  \frac{p + z^2/(2n) \pm z\sqrt{p(1 - p)/n + z^2/(4n^2)}}{1 + z^2/n}

  (Wilson 1927; unlike the normal approximation it stays inside [0, 1] and is not empty at s = 0 or n).
* `quantiles`: empirical quantiles as order statistics (NumPy's ``inverted_cdf``): no interpolation,
  so a quantile that falls among unsettled samples (inf) is inf, not a blend.
* `rank_correlations`: Spearman's rank correlation (``scipy.stats.spearmanr``) of an outcome with each
  parameter: invariant under monotone transforms of either, mid-ranks for ties (a 0/1 failure flag).
"""

import math

import numpy as np

__all__ = ["sample_rng", "wilson_interval", "quantiles", "rank_correlations"]


def sample_rng(seed, index):
    """The NumPy Generator of sample ``index`` of a study with root ``seed`` (PCG64, SeedSequence)."""
    return np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(int(index),)))


def wilson_interval(successes, n, confidence=0.95):
    """Wilson score interval (lower, upper) of a success rate ``successes``/``n``.

    >>> [round(v, 4) for v in wilson_interval(0, 10)]
    [0.0, 0.2775]
    >>> [round(v, 4) for v in wilson_interval(95, 100)]
    [0.8882, 0.9785]
    """
    from scipy.stats import norm

    if n < 1 or not 0 <= successes <= n:
        raise ValueError("need n >= 1 and 0 <= successes <= n")
    z = float(norm.ppf(0.5 + confidence / 2.0))
    p = successes / n
    denominator = 1.0 + z**2 / n
    centre = (p + z**2 / (2 * n)) / denominator
    half = z * math.sqrt(p * (1 - p) / n + z**2 / (4 * n**2)) / denominator
    # the bounds at s = 0 and s = n are exactly 0 and 1: set them so that rounding cannot move them
    lower = 0.0 if successes == 0 else max(0.0, centre - half)
    upper = 1.0 if successes == n else min(1.0, centre + half)
    return float(lower), float(upper)


def quantiles(values, levels):
    """Order-statistic quantiles of ``values`` (inf allowed) at ``levels``; None for an empty input.

    >>> quantiles([1.0, 2.0, 3.0, float("inf")], (0.5, 0.9))
    [2.0, inf]
    """
    values = np.asarray(values, dtype=float)
    values = values[~np.isnan(values)]
    if values.size == 0:
        return [None for _ in levels]
    return [float(np.quantile(values, q, method="inverted_cdf")) for q in levels]


def rank_correlations(columns, outcome):
    """Spearman's rho of ``outcome`` with each array of ``columns`` (name -> values); None where undefined.

    Undefined when a column or the outcome is constant. Infinite outcomes (unsettled samples) rank
    above every finite one.
    """
    from scipy.stats import spearmanr

    outcome = np.asarray(outcome, dtype=float)
    out = {}
    for name, values in columns.items():
        values = np.asarray(values, dtype=float)
        if np.ptp(values) == 0 or np.ptp(outcome) == 0 or np.isnan(np.ptp(outcome)):
            out[name] = None
            continue
        rho = float(spearmanr(values, outcome).statistic)
        out[name] = rho if math.isfinite(rho) else None
    return out
