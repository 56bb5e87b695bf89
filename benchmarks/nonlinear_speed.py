"""Benchmark: the 5-orbit Table 1 nonlinear simulation, CasADi (CVODES) against scipy's DOP853.

Both integrate the same equations (centre of mass + relative vector, canonical
units, the PD law of Eq. 18 inside the right-hand side); scipy gets a NumPy
right-hand side, as a user would write it. Accuracy is matched: for each method
the loosest tolerance of a ladder whose separation error against a tight
reference (CVODES at rtol 1e-13) stays below TARGET is used, then timed.

Run: python benchmarks/nonlinear_speed.py
"""

import dataclasses
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

import lincoulomb as lc
from lincoulomb.tether.nonlinear import initial_state, linearized_equilibrium, nonlinear_response
from lincoulomb.tether.nonlinear.simulate import _tether_simulator

TARGET = 1e-6          # m, largest |dL error| over 5 orbits
ORBITS = 5.0
LADDER = [1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9, 3e-10, 1e-10, 3e-11, 1e-11, 3e-12, 1e-12]
DESIGN = Path(__file__).resolve().parents[1] / "designs" / "natarajan2006.toml"


def numpy_rhs(formation, law):
    f = formation
    big_m = f.total_mass
    eps = f.separation / f.orbit_radius
    mu = f.mu / (f.orbit_rate**2 * f.orbit_radius**3)
    k = np.asarray(law.gain_nd)
    q_eq = -1.0  # Q_ref / |Q_ref|

    def rhs(tau, x):
        big_r, big_v, rho, rho_dot = x[0:3], x[3:6], x[6:9], x[9:12]
        r1 = big_r + eps * f.m2 / big_m * rho
        r2 = big_r - eps * f.m1 / big_m * rho
        n1, n2 = np.linalg.norm(r1), np.linalg.norm(r2)
        com = -mu * (f.m1 * r1 / n1**3 + f.m2 * r2 / n2**3) / big_m
        cube = -np.dot(rho, r1 + r2) * (n1**2 + n1 * n2 + n2**2) / (n1 + n2)
        grav = -mu * (rho / n1**3 + r2 * cube / (n1**3 * n2**3))
        length = np.linalg.norm(rho)
        x_nd, x_dot = length - 1.0, np.dot(rho, rho_dot) / length
        q = q_eq - (k[2] * x_nd + k[3] * x_dot)     # the PD law uses only L and L'
        return np.concatenate([big_v, com, rho_dot, grav + 3.0 * q * rho / length**3])

    return rhs


def casadi_run(design, rtol):
    d = dataclasses.replace(design, simulation=dataclasses.replace(design.simulation, rel_tol=rtol, abs_tol=rtol * 1e-2))
    return nonlinear_response(d, orbits=ORBITS).dL


def scipy_run(design, rtol, rhs, x0, tau):
    sol = solve_ivp(rhs, (0.0, tau[-1]), x0, method="DOP853", t_eval=tau, rtol=rtol, atol=rtol * 1e-2)
    rho = sol.y[6:9]
    return (np.linalg.norm(rho, axis=0) - 1.0) * design.formation.separation


def best_time(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def matched(run, reference):
    for rtol in LADDER:
        err = np.max(np.abs(run(rtol) - reference))
        if err < TARGET:
            return rtol, err
    raise RuntimeError("no tolerance of the ladder reaches the target")


def main():
    design = lc.load_tether_design(DESIGN)
    design = dataclasses.replace(design, simulation=dataclasses.replace(design.simulation, samples_per_orbit=50))
    f = design.formation
    reference = casadi_run(design, 1e-13)
    x0 = initial_state(f, design.initial, linearized_equilibrium(f))
    tau = np.linspace(0.0, 2 * np.pi * ORBITS, reference.size)
    rhs = numpy_rhs(f, design.law)
    rtol_c, err_c = matched(lambda r: casadi_run(design, r), reference)
    rtol_s, err_s = matched(lambda r: scipy_run(design, r, rhs, x0, tau), reference)
    def cold():
        _tether_simulator.cache_clear()
        casadi_run(design, rtol_c)

    t_cold = best_time(cold, 20)
    t_c = best_time(lambda: casadi_run(design, rtol_c), 20)
    t_s = best_time(lambda: scipy_run(design, rtol_s, rhs, x0, tau), 3)
    print(f"5-orbit Table 1 case, |dL error| < {TARGET:g} m against CVODES at rtol 1e-13")
    print(f"  CasADi CVODES (Adams), rtol {rtol_c:g}: error {err_c:.2e} m, {t_c * 1e3:8.2f} ms "
          f"({t_cold * 1e3:.2f} ms with the model and integrator built)")
    print(f"  scipy DOP853,  rtol {rtol_s:g}: error {err_s:.2e} m, {t_s * 1e3:8.2f} ms")
    print(f"  speed-up: {t_s / t_c:.1f}x ({t_s / t_cold:.1f}x including the build)")


if __name__ == "__main__":
    main()
