"""The Monte Carlo on the nonlinear model: per-sample seeds, agreement with the nominal run, statistics, Dask."""

import dataclasses
import json

import numpy as np
import pytest
from scipy import stats

from lincoulomb.core.output import dumps
from lincoulomb.robust import montecarlo as M
from lincoulomb.robust.model import run_function
from lincoulomb.robust.params import SLOTS, Uncertainty
from lincoulomb.robust.stats import quantiles, rank_correlations, sample_rng, wilson_interval
from lincoulomb.tether.nonlinear import nonlinear_response

from conftest import DESIGNS


def _with(design, **uncertainty):
    return dataclasses.replace(design, uncertainty=Uncertainty(**uncertainty))


def _equal(a, b):
    assert a.keys() == b.keys()
    for key in a:
        if a[key].dtype == object:
            assert list(a[key]) == list(b[key]), key
        else:
            np.testing.assert_array_equal(a[key], b[key], err_msg=key)


@pytest.fixture
def sampled_design(paper_design):
    # the control period divides the output spacing (200 outputs per orbit): instants in common with the CVODES run
    period = paper_design.formation.orbit_period / 100
    return dataclasses.replace(paper_design, simulation=dataclasses.replace(paper_design.simulation,
                                                                            control_period=period))


def test_zero_uncertainty_samples_equal_the_nominal_nonlinear_run(paper_design):
    design = _with(paper_design, samples=3)
    result = M.monte_carlo(design)
    assert result.success_rate == 1.0
    nominal = nonlinear_response(paper_design)
    for index in range(3):
        run = M.sample_run(M.study(design), index).history
        # RK4 at 200 steps per orbit against CVODES at rel_tol 1e-10: about 1e-5 m
        np.testing.assert_allclose(run.dL, nominal.dL, atol=2e-5, rtol=0)
        np.testing.assert_allclose(run.psi, nominal.psi, atol=1e-6, rtol=0)
        np.testing.assert_allclose(run.Q, nominal.Q, atol=1e-5 * abs(nominal.Q[0]))
        assert run.units["Q"] == nominal.units["Q"] == "μC²"
    peak = np.max(np.abs(nominal.q1))
    assert result.data["peak_abs_q_uC"][0] == pytest.approx(peak, rel=1e-6)


def test_zero_uncertainty_sampled_samples_equal_the_nominal_sampled_run(sampled_design):
    design = _with(sampled_design, samples=2)
    assert M.monte_carlo(design).success_rate == 1.0
    nominal = nonlinear_response(sampled_design)
    run = M.sample_run(M.study(design), 1).history
    common = nominal.dL[::2][:run.dL.size]          # control instants every second output
    # CVODES restarted at every hold keeps an accuracy floor of ~1e-5 m (tether.nonlinear)
    np.testing.assert_allclose(run.dL[:common.size], common, atol=5e-5, rtol=0)


def test_sample_draws_depend_on_seed_and_index_only(paper_design):
    design = _with(paper_design, samples=50, seed=2006, mass_rel_std=(0.05, 0.05), dL=(0.2, 0.8),
                   debye_length=(100.0, 1400.0), noise_L=0.01, control_period=(300.0, 900.0))
    st = M.study(design)
    spawned = np.random.SeedSequence(2006).spawn(50)
    for i in (0, 7, 49):
        child = np.random.default_rng(spawned[i])
        assert sample_rng(2006, i).random() == child.random()
    values, noise = M.draw(st, 7)
    again, noise_again = M.draw(st, 7)
    np.testing.assert_array_equal(values, again)
    np.testing.assert_array_equal(noise, noise_again)
    # adding an uncertain entry does not move the draws of the others
    more = M.study(_with(paper_design, samples=50, seed=2006, mass_rel_std=(0.05, 0.05), dL=(0.2, 0.8),
                         debye_length=(100.0, 1400.0), noise_L=0.01, control_period=(300.0, 900.0),
                         actuator_gain_std=0.02))
    v2, _ = M.draw(more, 7)
    names = [n for n, _ in SLOTS]
    keep = [j for j, n in enumerate(names) if n != "actuator_gain"]
    np.testing.assert_array_equal(values[keep], v2[keep])


def test_distributions_are_the_stated_ones(paper_design):
    st = M.study(_with(paper_design, samples=4000, seed=1, mass_rel_std=(0.05, 0.02),
                       debye_length=(100.0, 1400.0), dL=(0.2, 0.8)))
    values = np.array([M.draw(st, i)[0] for i in range(4000)])
    names = [n for n, _ in SLOTS]
    col = lambda n: values[:, names.index(n)]  # noqa: E731
    assert stats.kstest(col("m1_kg"), stats.norm(150, 7.5).cdf).pvalue > 1e-3
    assert stats.kstest(col("m2_kg"), stats.norm(150, 3.0).cdf).pvalue > 1e-3
    assert stats.kstest(col("debye_length_m"), stats.loguniform(100, 1400).cdf).pvalue > 1e-3
    assert stats.kstest(col("dL_m"), stats.uniform(0.2, 0.6).cdf).pvalue > 1e-3


def test_any_split_into_chunks_gives_bit_identical_results(paper_design):
    design = _with(paper_design, samples=24, seed=5, mass_rel_std=(0.05, 0.05), dL=(0.2, 0.8),
                   actuator_gain_std=0.05, noise_L=0.01, control_period=(500.0, 1500.0), eccentricity=(0, 1e-3))
    whole = M.monte_carlo(design, chunk_size=24, threads=2)
    split = M.monte_carlo(design, chunk_size=5, threads=1)
    _equal(whole.data, split.data)
    alone = M.sample_run(M.study(design), 13)
    for name in M.OUTCOMES:
        assert alone.outcome[name] == whole.data[name][13]
    assert json.dumps(json.loads(dumps(whole.to_dict()))) == json.dumps(json.loads(dumps(split.to_dict())))


def test_same_seed_same_json_other_seed_other_samples(paper_design):
    design = _with(paper_design, samples=12, seed=9, dL=(0.1, 0.9), mass_rel_std=(0.05, 0.05))
    a, b = M.monte_carlo(design), M.monte_carlo(design)
    assert dumps(a.to_dict()) == dumps(b.to_dict())
    other = M.monte_carlo(design, seed=10)
    assert not np.array_equal(a.data["values"], other.data["values"])


def test_success_falls_monotonically_as_measurement_noise_grows(paper_design):
    design = dataclasses.replace(paper_design, simulation=dataclasses.replace(paper_design.simulation,
                                                                              control_period=600.0))
    counts = [M.monte_carlo(_with(design, samples=30, seed=3, noise_L=s, noise_L_dot=2e-3 * s)).successes
              for s in (0.0, 0.01, 0.02, 0.03, 0.05)]
    assert counts[0] == 30 and counts[-1] < 10
    assert all(later <= earlier for earlier, later in zip(counts, counts[1:]))


def test_compiled_runs_are_bit_identical_to_the_virtual_machine(paper_design, sampled_design):
    from lincoulomb.core.codegen import compiler

    if compiler() is None:
        pytest.skip("no C compiler")
    for design in (paper_design, sampled_design):
        st = M.study(_with(design, samples=4, dL=(0.2, 0.8), noise_L=0.01 if design is sampled_design else 0.0))
        inputs = [M._inputs(st, *M.draw(st, i)) for i in range(4)]
        spec = st.spec_for(M.draw(st, 0)[0])
        xa, noise = np.array([x for x, _ in inputs]).T, np.array([n for _, n in inputs]).T
        vm = np.asarray(run_function(spec, False).map(4)(xa, noise))
        c = np.asarray(run_function(spec, True).map(4)(xa, noise))
        np.testing.assert_array_equal(vm, c)


def test_short_debye_lengths_drive_failure_and_the_rank_correlation_says_so(paper_design):
    # the vacuum law holds a 0.25 m offset at lambda = 172 m and no formation below 77.9 m (robust.offset)
    result = M.monte_carlo(_with(paper_design, samples=60, seed=4, debye_length=(60.0, 2000.0), dL=(0.3, 0.7)))
    failed = ~result.data["success"].astype(bool)
    lam = result.column("debye_length_m")
    assert failed.any() and not failed.all()
    assert np.all(lam[failed] < 200.0) and np.all(lam[~failed] > 150.0)
    sens = result.sensitivity
    assert sens["most_influential"][0] == "debye_length_m" and sens["failure"]["debye_length_m"] < -0.5
    worst = result.worst(3)
    assert all(not w["success"] for w in worst) and set(worst[0]["parameters"]) == {"debye_length_m", "dL_m"}
    assert worst[0]["parameters"]["debye_length_m"] < 77.9            # drifted apart: the largest |dL|


def test_wilson_interval_matches_scipy_and_its_score_equation():
    z = stats.norm.ppf(0.975)
    for s, n in ((0, 10), (7, 10), (950, 1000), (1000, 1000), (1, 3)):
        lo, hi = wilson_interval(s, n)
        ref = stats.binomtest(s, n).proportion_ci(method="wilson")
        assert lo == pytest.approx(ref.low, abs=1e-12) and hi == pytest.approx(ref.high, abs=1e-12)
        p = s / n
        for bound in (lo, hi):
            if 0 < bound < 1:
                assert (p - bound) ** 2 == pytest.approx(z**2 * bound * (1 - bound) / n, rel=1e-9)


def test_quantiles_are_order_statistics_and_rank_correlations_are_spearman():
    assert quantiles([3.0, 1.0, 2.0, np.inf], (0.5, 0.75, 0.99)) == [2.0, 3.0, np.inf]
    x = np.linspace(1, 2, 50)
    rho = rank_correlations({"x": x, "flat": np.ones(50)}, np.exp(x))
    assert rho["x"] == pytest.approx(1.0) and rho["flat"] is None


def test_local_and_dask_runs_are_bit_identical(paper_design):
    distributed = pytest.importorskip("distributed")
    design = _with(paper_design, samples=20, seed=11, mass_rel_std=(0.05, 0.05), dL=(0.2, 0.8),
                   noise_L=0.01, control_period=(600.0, 1200.0))
    local = M.monte_carlo(design)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        done = []
        remote = M.monte_carlo(design, scheduler=cluster.scheduler_address, chunk_size=6,
                               progress=lambda k, n: done.append((k, n)))
    _equal(local.data, remote.data)
    assert done[-1] == (4, 4)


def test_unreachable_scheduler_is_bad_input(paper_design, monkeypatch):
    pytest.importorskip("distributed")
    from lincoulomb.core.errors import ParameterError
    from lincoulomb.robust import distributed

    monkeypatch.setattr(distributed, "CONNECT_TIMEOUT", "1s")
    with pytest.raises(ParameterError, match="--scheduler"):
        M.monte_carlo(_with(paper_design, samples=2), scheduler="tcp://127.0.0.1:9")


def test_shipped_robust_design_loads(paper_design):
    import lincoulomb as lc

    design = lc.load_tether_design(DESIGNS / "natarajan2006-robust.toml")
    assert design.uncertainty.samples == 1000 and design.uncertainty.mass_rel_std == (0.05, 0.05)
    assert design.requirements.min_success_rate == 0.9
    assert set(M.study(design).varied) == {"m1_kg", "m2_kg", "actuator_gain", "dL_m", "psi_rad", "debye_length_m",
                                           "eccentricity", "control_period_s"}
