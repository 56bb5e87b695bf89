"""Benchmark: the Monte Carlo of `lincoulomb.robust` against a loop of `nonlinear_response`, and Dask's overhead.

1. 1000 samples of 3 orbits of Table 1, continuous control, initial states drawn uniformly (dL in
   [0.25, 0.75] m, psi in [0.05, 0.15] rad, theta in [0, 0.1] rad): the study (per-sample CasADi RK4
   runs mapped by the batch runner, two threads) against a loop of `nonlinear_response` (CVODES) over
   the same initial states, in one run, with the largest |dL| difference between the two; and against
   the strongest thing a user could write instead: one vectorized NumPy RK4 over all 1000 samples at
   once, at the study's own step, with the same equations (Eq. 48 in the same canonical coordinates,
   the law on the exact Hill coordinates, their rates derived by hand), checked against the study's
   histories.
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


def _cross(a, b):
    return np.stack([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _dot(a, b):
    return np.einsum("i...,i...->...", a, b)


def numpy_rk4_batch(design, x0s, spec, h, n_steps):
    """The closed loop of Table 1 for every column of ``x0s`` (12 x N) at once: ``n_steps`` outputs, each
    ``spec.substeps`` classical RK4 steps of ``h``; returns L/L_ref at the start of every step (n_steps x N).

    The right-hand side is written in NumPy from the paper: centre of mass R and rho = r1 - r2 in canonical
    units, point-mass gravity on each craft (the differential gravity without cancellation), the Coulomb
    term 3 q rho / |rho|^3, and the PD law q = q_eq - K z on the Hill coordinates of rho, whose rates follow
    from differentiating the Hill frame of (R, V) along the motion.
    """
    f = design.formation
    eps = f.separation / f.orbit_radius
    mu = f.mu / (f.orbit_rate ** 2 * f.orbit_radius ** 3)
    w1, w2 = f.m1 / f.total_mass, f.m2 / f.total_mass
    k = np.asarray(spec.gain)
    q_eq = spec.q_eq

    def rhs(x):
        big_r, big_v, rho, rho_dot = x[0:3], x[3:6], x[6:9], x[9:12]
        r1, r2 = big_r + eps * w2 * rho, big_r - eps * w1 * rho
        n1, n2 = np.sqrt(_dot(r1, r1)), np.sqrt(_dot(r2, r2))
        com_acc = -mu * (w1 * r1 / n1 ** 3 + w2 * r2 / n2 ** 3)
        grav = -mu * (rho / n1 ** 3 - r2 * (_dot(rho, r1 + r2) * (n1 * n1 + n1 * n2 + n2 * n2)
                                            / ((n1 + n2) * n1 ** 3 * n2 ** 3)))
        # Hill frame of (R, V) and its rate along the motion
        nr = np.sqrt(_dot(big_r, big_r))
        o_r = big_r / nr
        hv = _cross(big_r, big_v)
        nh = np.sqrt(_dot(hv, hv))
        o_h = hv / nh
        o_t = _cross(o_h, o_r)
        d_or = (big_v - _dot(big_v, o_r) * o_r) / nr
        d_h = _cross(big_r, com_acc)
        d_oh = (d_h - _dot(d_h, o_h) * o_h) / nh
        d_ot = _cross(d_oh, o_r) + _cross(o_h, d_or)
        cx, cy, cz = _dot(rho, o_r), _dot(rho, o_t), _dot(rho, o_h)
        dcx = _dot(rho_dot, o_r) + _dot(rho, d_or)
        dcy = _dot(rho_dot, o_t) + _dot(rho, d_ot)
        length = np.sqrt(cx * cx + cy * cy + cz * cz)
        psi = np.arctan2(cy, cx)
        d_length = (cx * dcx + cy * dcy + cz * (_dot(rho_dot, o_h) + _dot(rho, d_oh))) / length
        d_psi = (cx * dcy - cy * dcx) / (cx * cx + cy * cy)
        q = q_eq - (k[0] * psi + k[1] * d_psi + k[2] * (length - 1.0) + k[3] * d_length)
        coulomb = 3.0 * q * rho / length ** 3
        return np.concatenate([big_v, com_acc, rho_dot, grav + coulomb]), length

    x = np.array(x0s, dtype=float)
    out = np.empty((n_steps, x.shape[1]))
    for step in range(n_steps):
        for sub in range(spec.substeps):
            k1, length = rhs(x)
            if sub == 0:
                out[step] = length
            k2, _ = rhs(x + 0.5 * h * k1)
            k3, _ = rhs(x + 0.5 * h * k2)
            k4, _ = rhs(x + h * k3)
            x = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    return out


def _numpy_baseline(design):
    """(wall and CPU seconds, largest |L| difference [m] against the study's runs): the NumPy batch over the
    study's own initial states and step."""
    from lincoulomb.core.integrate import batch
    from lincoulomb.robust.model import outputs, run_function
    from lincoulomb.robust.montecarlo import _inputs, draw, study

    st = study(design)
    inputs = [_inputs(st, *draw(st, j)) for j in range(st.samples)]
    xa = np.column_stack([xa0 for xa0, _ in inputs])
    x0s, h = xa[:12], float(xa[-1, 0]) / st.spec.substeps
    assert np.all(xa[-1] == xa[-1, 0])                  # one step for every sample (continuous control)
    (lengths, wall, cpu) = _clock(lambda: numpy_rk4_batch(design, x0s, st.spec, h, st.spec.n_steps))
    y = batch(run_function(st.spec, True), {"xa0": xa[:, :50], "noise": np.zeros((4 * st.spec.n_steps, 50))},
              2, capture=False)["y"]
    ours = outputs(y, st.spec.n_steps)["l"]
    return wall, cpu, float(np.max(np.abs(ours - lengths[:, :50]))) * design.formation.separation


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
    numpy_wall, numpy_cpu, numpy_error = _numpy_baseline(design)
    print(f"1b. the same {SAMPLES} samples as one vectorized NumPy RK4 batch at the study's step: "
          f"{numpy_wall:.3f} s wall ({numpy_cpu:.3f} s CPU) against the study's {wall:.3f} s ({cpu:.3f} s CPU): "
          f"ratio {numpy_wall / wall:.2f}x wall, {numpy_cpu / cpu:.2f}x CPU (above 1: lincoulomb is faster); "
          f"largest |L| difference over 50 samples {numpy_error:.2e} m")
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
