"""Benchmark: the 5-orbit Table 1 nonlinear simulation, lincoulomb against the strongest SciPy a user could write.

The same equations (centre of mass + relative vector in canonical units,
cancellation-free differential gravity, the PD law of Eq. 18 inside) are given
to SciPy's Fortran integrators through `scipy.integrate.ode` with a scalar,
`math`-only right-hand side (no NumPy in the loop), 200 outputs per orbit, and
the same exact Hill-frame post-processing, vectorized in NumPy. Accuracy is
matched: each method gets the loosest tolerance of a ladder whose separation
error against a tight reference (CVODES at rtol 1e-13) stays under 1e-6 m.
Times are medians of interleaved repetitions in one run.

    python benchmarks/nonlinear_speed.py [--repeat 15]

Baselines:
* DOP853, stepping from output to output (its only way to give outputs);
* VODE (Adams), output to output;
* DOP853 straight to the end with no output at all: a lower bound of its cost.
"""

import argparse
import dataclasses
import math
import statistics
import time
from pathlib import Path

import numpy as np
from scipy.integrate import ode as scipy_ode

import lincoulomb as lc
from lincoulomb.tether.nonlinear import initial_state, linearized_equilibrium, nonlinear_response
from lincoulomb.tether.nonlinear.simulate import _tether_simulator

TARGET = 1e-6          # m, largest |dL error| over the run
ORBITS = 5.0
LADDER = [1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9, 3e-10, 1e-10, 3e-11,
          1e-11, 3e-12, 1e-12]
DESIGN = Path(__file__).resolve().parents[1] / "designs" / "natarajan2006.toml"


def scalar_rhs(formation, gain_nd, q_eq=-1.0):
    """Eq. (48) in lincoulomb's canonical variables, PD law inside, `math` only."""
    f = formation
    big_m = f.total_mass
    eps = f.separation / f.orbit_radius
    mu = f.mu / (f.orbit_rate**2 * f.orbit_radius**3)
    a1, a2 = eps * f.m2 / big_m, eps * f.m1 / big_m
    w1, w2 = f.m1 / big_m, f.m2 / big_m
    k2, k3 = float(gain_nd[2]), float(gain_nd[3])
    sqrt = math.sqrt
    out = [0.0] * 12

    def rhs(t, x):
        X, Y, Z, VX, VY, VZ, px, py, pz, vx, vy, vz = x
        r1x, r1y, r1z = X + a1 * px, Y + a1 * py, Z + a1 * pz
        r2x, r2y, r2z = X - a2 * px, Y - a2 * py, Z - a2 * pz
        n1 = sqrt(r1x * r1x + r1y * r1y + r1z * r1z)
        n2 = sqrt(r2x * r2x + r2y * r2y + r2z * r2z)
        c1, c2 = mu / (n1 * n1 * n1), mu / (n2 * n2 * n2)
        cube = -(px * (r1x + r2x) + py * (r1y + r2y) + pz * (r1z + r2z)) * (n1 * n1 + n1 * n2 + n2 * n2) / (n1 + n2)
        cc = mu * cube / (n1 * n1 * n1 * n2 * n2 * n2)
        length = sqrt(px * px + py * py + pz * pz)
        ldot = (px * vx + py * vy + pz * vz) / length
        q = q_eq - (k2 * (length - 1.0) + k3 * ldot)
        cq = 3.0 * q / (length * length * length)
        out[0], out[1], out[2] = VX, VY, VZ
        out[3] = -(w1 * c1 * r1x + w2 * c2 * r2x)
        out[4] = -(w1 * c1 * r1y + w2 * c2 * r2y)
        out[5] = -(w1 * c1 * r1z + w2 * c2 * r2z)
        out[6], out[7], out[8] = vx, vy, vz
        out[9] = -c1 * px - cc * r2x + cq * px
        out[10] = -c1 * py - cc * r2y + cq * py
        out[11] = -c1 * pz - cc * r2z + cq * pz
        return out

    return rhs


def hill_numpy(states, formation):
    """The baseline's post-processing: exact Hill-frame L, psi, theta and their rates, vectorized NumPy."""
    f = formation
    big_m = f.total_mass
    eps = f.separation / f.orbit_radius
    mu = f.mu / (f.orbit_rate**2 * f.orbit_radius**3)
    R, V, rho, rd = states[0:3], states[3:6], states[6:9], states[9:12]
    r1 = R + eps * f.m2 / big_m * rho
    r2 = R - eps * f.m1 / big_m * rho
    n1, n2 = np.sqrt(np.sum(r1 * r1, 0)), np.sqrt(np.sum(r2 * r2, 0))
    acc = -mu * (f.m1 * r1 / n1**3 + f.m2 * r2 / n2**3) / big_m
    nR = np.sqrt(np.sum(R * R, 0))
    o_r = R / nR
    h = np.cross(R, V, axis=0)
    nh = np.sqrt(np.sum(h * h, 0))
    o_h = h / nh
    o_t = np.cross(o_h, o_r, axis=0)
    do_r = V / nR - o_r * np.sum(o_r * V, 0) / nR
    dh = np.cross(R, acc, axis=0)
    do_h = dh / nh - o_h * np.sum(o_h * dh, 0) / nh
    do_t = np.cross(do_h, o_r, axis=0) + np.cross(o_h, do_r, axis=0)
    cx, cy, cz = (np.sum(rho * e, 0) for e in (o_r, o_t, o_h))
    dcx, dcy, dcz = (np.sum(rd * e, 0) + np.sum(rho * de, 0) for e, de in ((o_r, do_r), (o_t, do_t), (o_h, do_h)))
    length = np.sqrt(cx**2 + cy**2 + cz**2)
    rxy = np.sqrt(cx**2 + cy**2)
    ld = (cx * dcx + cy * dcy + cz * dcz) / length
    return np.vstack([length, np.arctan2(cy, cx), np.arctan2(-cz, rxy), ld, (cx * dcy - cy * dcx) / rxy**2,
                      (-dcz * rxy + cz * (cx * dcx + cy * dcy) / rxy) / length**2])


def scipy_run(rhs, x0, tau, rtol, formation, name="dop853", **kw):
    """dL [m] at tau: scipy.integrate.ode stepping from output to output, then the Hill map."""
    solver = scipy_ode(rhs).set_integrator(name, rtol=rtol, atol=rtol * 1e-2, nsteps=1000000, **kw)
    solver.set_initial_value(x0, tau[0])
    out = np.empty((12, tau.size))
    out[:, 0] = x0
    for i in range(1, tau.size):
        out[:, i] = solver.integrate(tau[i])
    if not solver.successful():
        raise RuntimeError(f"{name} failed")
    return (hill_numpy(out, formation)[0] - 1.0) * formation.separation


def scipy_end_only(rhs, x0, t_end, rtol, formation):
    """dL [m] at t_end only: DOP853 straight to the end, never stopping for an output."""
    solver = scipy_ode(rhs).set_integrator("dop853", rtol=rtol, atol=rtol * 1e-2, nsteps=1000000)
    solver.set_initial_value(x0, 0.0)
    end = np.asarray(solver.integrate(t_end))[:, None]
    return (hill_numpy(end, formation)[0] - 1.0) * formation.separation


def with_tolerance(design, rtol):
    return dataclasses.replace(design, simulation=dataclasses.replace(design.simulation, rel_tol=rtol,
                                                                      abs_tol=rtol * 1e-2))


def matched(run, reference):
    for rtol in LADDER:
        try:
            err = float(np.max(np.abs(run(rtol) - reference)))
        except (RuntimeError, lc.SimulationError):
            continue
        if err < TARGET:
            return rtol, err
    raise RuntimeError("no tolerance of the ladder reaches the target")


def interleaved(candidates, repeat):
    times = {name: [] for name in candidates}
    for _ in range(repeat):
        for name, fn in candidates.items():
            t0 = time.perf_counter()
            fn()
            times[name].append(time.perf_counter() - t0)
    return {name: statistics.median(t) for name, t in times.items()}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=15)
    args = parser.parse_args()
    design = lc.load_tether_design(DESIGN)
    f = design.formation
    reference = nonlinear_response(with_tolerance(design, 1e-13), orbits=ORBITS).dL
    x0 = initial_state(f, design.initial, linearized_equilibrium(f))
    tau = np.linspace(0.0, 2 * np.pi * ORBITS, reference.size)
    rhs = scalar_rhs(f, design.law.gain_nd)

    def ours(rtol):
        return nonlinear_response(with_tolerance(design, rtol), orbits=ORBITS).dL

    rtol_c, err_c = matched(ours, reference)
    rtol_d, err_d = matched(lambda r: scipy_run(rhs, x0, tau, r, f), reference)
    rtol_v, err_v = matched(lambda r: scipy_run(rhs, x0, tau, r, f, "vode", method="adams"), reference)
    rtol_e, err_e = matched(lambda r: scipy_end_only(rhs, x0, tau[-1], r, f), reference[-1:])
    fast = with_tolerance(design, rtol_c)

    def cold():
        _tether_simulator.cache_clear()
        nonlinear_response(fast, orbits=ORBITS)

    times = interleaved({
        "lincoulomb": lambda: nonlinear_response(fast, orbits=ORBITS),
        "lincoulomb, model and integrator built": cold,
        "DOP853, output to output": lambda: scipy_run(rhs, x0, tau, rtol_d, f),
        "VODE Adams, output to output": lambda: scipy_run(rhs, x0, tau, rtol_v, f, "vode", method="adams"),
        "DOP853 to the end, no output": lambda: scipy_end_only(rhs, x0, tau[-1], rtol_e, f),
    }, args.repeat)
    ours_t = times["lincoulomb"]
    print(f"5-orbit Table 1 case, {tau.size} outputs, |dL error| < {TARGET:g} m against CVODES at rtol 1e-13; "
          f"medians of {args.repeat}")
    print(f"  lincoulomb nonlinear_response, rtol {rtol_c:g}: error {err_c:.2e} m, {ours_t * 1e3:.2f} ms "
          f"({times['lincoulomb, model and integrator built'] * 1e3:.2f} ms with the model and integrator built)")
    for name, rtol, err in (("DOP853, output to output", rtol_d, err_d),
                            ("VODE Adams, output to output", rtol_v, err_v),
                            ("DOP853 to the end, no output", rtol_e, err_e)):
        acc = f"error {err:.2e} m" + (" (final state only)" if rtol == rtol_e and name.endswith("no output") else "")
        print(f"  SciPy {name}, rtol {rtol:g}: {acc}, {times[name] * 1e3:.2f} ms -> lincoulomb is "
              f"{times[name] / ours_t:.1f}x faster")


if __name__ == "__main__":
    main()
