"""Benchmark: the exported C controller's step against the Python law, and the export's static size.

For each shipped two-craft design with a C export (PD, the clipped PD, LQR, MPC), the design is exported
(`lincoulomb.flight.ccode.export_files`), compiled with the system ``cc`` at the Makefile's flags, and a
small C timing program calls ``<p>_step`` on 1000 random measured states (`lincoulomb.flight.verify.random_states`,
a third to a half saturating) and, for the MPC, on the states of its closed-loop flight, timing every call with
``clock_gettime``; the fixed-gain laws are timed over batches of 1000 calls (a call is shorter than the clock's
resolution). The Python law (`lincoulomb.flight.law.python_step`) is timed on the same states. ``size`` gives
the static memory of the export's objects (the harness excluded). Prints ratios; not a test.

Run: python benchmarks/flight.py
"""

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from lincoulomb.design import load_design
from lincoulomb.flight.build import compile_export, static_size
from lincoulomb.flight.ccode import FLAGS, export_files
from lincoulomb.flight.law import flight_law, mpc_policy, python_step
from lincoulomb.flight.verify import random_states

ROOT = Path(__file__).resolve().parents[1]
DESIGNS = ("natarajan2006", "natarajan2006-saturated", "natarajan2006-lqr", "natarajan2006-voltage",
           "natarajan2006-mpc")

BENCH = r"""
#include <stdio.h>
#include <time.h>
#include "PREFIX_controller.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
    static double s[20000][6];
    double q[2], sink = 0.0;
    int n = 0, i, r, batch = argc > 1;
    (void)argv;
    while (n < 20000 && scanf("%lf %lf %lf %lf %lf %lf", &s[n][0], &s[n][1], &s[n][2], &s[n][3], &s[n][4],
                              &s[n][5]) == 6) {
        ++n;
    }
    for (i = 0; i < n; ++i) {
        if (batch) {
            double t0 = now();
            for (r = 0; r < 1000; ++r) {
                PREFIX_step(s[(i + r) % n], q, 0);
                sink += q[0];
            }
            printf("%.6e\n", (now() - t0) / 1000.0);
        } else {
            double t0 = now();
            PREFIX_step(s[i], q, 0);
            printf("%.6e\n", now() - t0);
            sink += q[0];
        }
    }
    fprintf(stderr, "%g\n", sink);
    return 0;
}
"""


def c_times(built, states, batch):
    source = built.folder / "bench.c"
    source.write_text(BENCH.replace("PREFIX", built.prefix))
    flags = [f for f in FLAGS if f != "-pedantic"]
    subprocess.run(["cc", *flags, "-D_POSIX_C_SOURCE=199309L", "-o", "bench", "bench.c",
                    *built.objects, "-lm"], cwd=built.folder, check=True)
    text = "".join(" ".join(repr(float(v)) for v in row) + "\n" for row in states)
    out = subprocess.run([str(built.folder / "bench")] + (["batch"] if batch else []), input=text,
                         capture_output=True, text=True, check=True)
    return np.array([float(v) for v in out.stdout.split()])


def python_times(law, states):
    """The Python law's time per step, and which steps called OSQP (MPC)."""
    policy = mpc_policy(law) if law.mpc is not None else None
    times, solved = [], []
    for state in states:
        before = policy.stats.solves if policy is not None else 0
        start = time.perf_counter()
        python_step(law, state, policy)
        times.append(time.perf_counter() - start)
        solved.append(policy is not None and policy.stats.solves > before)
    return np.array(times), np.array(solved)


def flown_states(design):
    from lincoulomb.tether.nonlinear.simulate import nonlinear_response

    h = nonlinear_response(design)
    return np.column_stack([h.signals[k] for k in ("dL", "psi", "theta", "dL_dot", "psi_dot", "theta_dot")])


def main():
    print(f"{'design':<26} {'states':<8} {'C median':>10} {'C max':>10} {'Py median':>10} {'Py/C':>8} "
          f"{'period':>8} {'text+data+bss':>16}")
    for name in DESIGNS:
        design = load_design(ROOT / "designs" / f"{name}.toml")
        law = flight_law(design)
        with tempfile.TemporaryDirectory() as scratch:
            folder = Path(scratch)
            for file, data in export_files(design, "0" * 64, f"{name}.toml").items():
                (folder / file).write_bytes(data)
            built = compile_export(folder)
            size = static_size(built)
            sets = [("random", random_states(design))]
            if law.mpc is not None:
                sets.append(("flight", flown_states(design)))
            period = design.simulation.control_period
            for label, states in sets:
                c = c_times(built, states, batch=law.mpc is None)
                py, solved = python_times(law, states)
                print(f"{name:<26} {label:<8} {np.median(c) * 1e6:>8.3f}μs {np.max(c) * 1e6:>8.3f}μs "
                      f"{np.median(py) * 1e6:>8.1f}μs {np.median(py) / np.median(c):>8.0f} "
                      f"{'cont.' if period is None else f'{period:g} s':>8} "
                      f"{size['text']}+{size['data']}+{size['bss']}={sum(size.values())}")
                if solved.any():
                    print(f"{'  steps calling OSQP':<26} {int(solved.sum()):<8} {np.median(c[solved]) * 1e6:>8.1f}μs "
                          f"{np.max(c[solved]) * 1e6:>8.1f}μs {np.median(py[solved]) * 1e6:>8.1f}μs "
                          f"{np.median(py[solved]) / np.median(c[solved]):>8.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
