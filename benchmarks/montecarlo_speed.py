"""Benchmark: the Monte Carlo of `lincoulomb.robust` against a loop of `nonlinear_response`, and Dask's overhead.

1. 1000 samples of 3 orbits of Table 1, continuous control, initial states drawn uniformly (dL in
   [0.25, 0.75] m, psi in [0.05, 0.15] rad, theta in [0, 0.1] rad): the study (per-sample CasADi RK4
   runs mapped by the batch runner, two threads) against a loop of `nonlinear_response` (CVODES) over
   the same initial states, in one run, with the largest |dL| difference between the two.
2. The same study with every uncertainty of `designs/natarajan2006-robust.toml` (sampled control
   every 300-900 s, noise, masses, actuator, plasma, orbit), 1000 samples.
3. 10^4 samples of (1) in process against a `dask.distributed.LocalCluster` of two single-thread
   workers (started before timing), with the results compared bit for bit.

Run: python benchmarks/montecarlo_speed.py [--skip-dask]
"""

import dataclasses
import os
import sys
import time
from pathlib import Path

import numpy as np

import lincoulomb as lc
from lincoulomb.robust.montecarlo import COMPILE_FROM, monte_carlo
from lincoulomb.robust.params import Uncertainty
from lincoulomb.tether.nonlinear import nonlinear_response

DESIGNS = Path(__file__).resolve().parents[1] / "designs"
SAMPLES = 1000
DASK_SAMPLES = 10_000


def _clock(fn):
    t0, c0 = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - t0, time.process_time() - c0


def _initial_design():
    design = lc.load_tether_design(DESIGNS / "natarajan2006.toml")
    return dataclasses.replace(design, uncertainty=Uncertainty(samples=SAMPLES, seed=13, dL=(0.25, 0.75),
                                                               psi=(0.05, 0.15), theta=(0.0, 0.1)))


def _loop(design, result):
    worst = 0.0
    for j in range(result.samples):
        dl, psi, theta = (float(result.column(n)[j]) for n in ("dL_m", "psi_rad", "theta_rad"))
        trial = dataclasses.replace(design, initial=lc.InitialState(dL=dl, psi=psi, theta=theta))
        response = nonlinear_response(trial)
        worst = max(worst, abs(float(np.max(np.abs(response.dL[response.t_orbits >= response.t_orbits[-1] - 1.0]))) -
                               float(result.data["final_orbit_max_abs_dL_m"][j])))
    return worst


def main(skip_dask=False):
    print(f"load average {os.getloadavg()}")
    design = _initial_design()
    _, cold, _ = _clock(lambda: monte_carlo(design, samples=COMPILE_FROM))   # builds and compiles the run
    nonlinear_response(design)
    print(f"0. building and compiling the run Function with a first {COMPILE_FROM} samples: {cold:.3f} s wall")
    result, wall, cpu = _clock(lambda: monte_carlo(design))
    worst, loop_wall, loop_cpu = _clock(lambda: _loop(design, result))
    print(f"1. {SAMPLES} samples x 3 orbits, continuous: study {wall:.3f} s wall ({cpu:.3f} s CPU), loop of "
          f"nonlinear_response {loop_wall:.3f} s wall ({loop_cpu:.3f} s CPU): ratio {loop_wall / wall:.2f}x wall, "
          f"{loop_cpu / cpu:.2f}x CPU; largest |final-orbit max |dL|| difference {worst:.2e} m")
    robust = lc.load_tether_design(DESIGNS / "natarajan2006-robust.toml")
    monte_carlo(robust, samples=COMPILE_FROM)
    full, wall, cpu = _clock(lambda: monte_carlo(robust, samples=SAMPLES))
    print(f"2. {SAMPLES} samples, every uncertainty of natarajan2006-robust (sampled control, noise): "
          f"{wall:.3f} s wall ({cpu:.3f} s CPU), success {full.success_rate:.3f}")
    if skip_dask:
        return
    from distributed import Client, LocalCluster

    local, local_wall, _ = _clock(lambda: monte_carlo(design, samples=DASK_SAMPLES))
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        monte_carlo(design, samples=COMPILE_FROM, scheduler=client)       # workers build and compile theirs
        remote, dask_wall, _ = _clock(lambda: monte_carlo(design, samples=DASK_SAMPLES, scheduler=client,
                                                          chunk_size=256))
    same = all(np.array_equal(local.data[k], remote.data[k]) if local.data[k].dtype != object
               else list(local.data[k]) == list(remote.data[k]) for k in local.data)
    print(f"3. {DASK_SAMPLES} samples: in process {local_wall:.3f} s, LocalCluster (2 workers) {dask_wall:.3f} s: "
          f"overhead {100 * (dask_wall / local_wall - 1):+.1f} %; bit-identical: {same}")
    print(f"load average {os.getloadavg()}")


if __name__ == "__main__":
    main(skip_dask="--skip-dask" in sys.argv)
