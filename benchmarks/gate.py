"""Benchmark: how long the CI gate and the reports take, cold and warm, against ``python -c "import numpy"``.

Every command runs as a user runs it (a new process of the installed ``lincoulomb``), with the
cache of compiled functions in a temporary directory: "cold" starts from an empty cache, "warm"
runs again with the cache the cold run filled. CPU time is the children's user + system time
(`resource.getrusage`), wall time the elapsed time; each is also given as a multiple of
``python -c "import numpy"`` measured in the same run, which makes the figures comparable across
machines.

    python benchmarks/gate.py [--designs designs] [--skip-reports] [-j N]

Targets (a 2-core machine): ``check designs/`` at most 20 s CPU cold and 5 s warm; ``check`` of any
shipped design without a Monte Carlo at most 2 s warm; ``check designs/natarajan2006.toml`` at
most 0.8 s warm; ``report designs/natarajan2006.toml`` at most 3 s CPU warm; ``report designs/*.toml``
at most 60 s wall; ``lincoulomb --help`` at most 0.3 s.
"""

import argparse
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _run(command, env, cwd):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    done = subprocess.run(command, env=env, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return cpu, wall, done.returncode


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", default=str(ROOT / "designs"))
    parser.add_argument("--skip-reports", action="store_true")
    parser.add_argument("-j", "--jobs", type=int, default=None, help="pass -j to check designs/ and report designs/*.toml (parallel)")
    args = parser.parse_args()
    lincoulomb = shutil.which("lincoulomb") or sys.exit("lincoulomb is not installed (pip install .)")
    designs = Path(args.designs)
    cache = Path(tempfile.mkdtemp(prefix="lincoulomb-bench-cache-"))
    scratch = Path(tempfile.mkdtemp(prefix="lincoulomb-bench-"))
    env = dict(os.environ, LINCOULOMB_CACHE_DIR=str(cache))
    numpy_cpu = min(_run([sys.executable, "-c", "import numpy"], env, scratch)[0] for _ in range(5))
    numpy_wall = min(_run([sys.executable, "-c", "import numpy"], env, scratch)[1] for _ in range(5))
    rows = []

    def measure(label, command, warm=True):
        shutil.rmtree(cache, ignore_errors=True)
        cpu, wall, code = _run(command, env, scratch)
        rows.append((label + " (cold)", cpu, wall, code))
        if warm:
            cpu, wall, code = _run(command, env, scratch)
            rows.append((label + " (warm)", cpu, wall, code))

    jobs = [] if args.jobs is None else ["-j", str(args.jobs)]
    measure("lincoulomb --help", [lincoulomb, "--help"], warm=False)
    measure("check designs/" + (f" -j {args.jobs}" if jobs else ""),
            [lincoulomb, "check", str(designs), "--quiet", *jobs])
    for path in sorted(designs.glob("*.toml")):
        measure(f"check {path.name}", [lincoulomb, "check", str(path)])
    if not args.skip_reports:
        measure("report natarajan2006.toml", [lincoulomb, "report", str(designs / "natarajan2006.toml"), "--out",
                                               str(scratch / "one"), "--quiet"])
        paths = [str(p) for p in sorted(designs.glob("*.toml"))]
        shutil.rmtree(scratch / "reports", ignore_errors=True)
        measure("report designs/*.toml" + (f" -j {args.jobs}" if jobs else ""),
                [lincoulomb, "report", *paths, "--quiet", *jobs])
    print(f"python -c 'import numpy': {numpy_cpu:.3f} s CPU, {numpy_wall:.3f} s wall")
    print(f"{'command':<48} {'CPU [s]':>9} {'x numpy':>8} {'wall [s]':>9} {'x numpy':>8}  exit")
    for label, cpu, wall, code in rows:
        print(f"{label:<48} {cpu:9.2f} {cpu / numpy_cpu:8.1f} {wall:9.2f} {wall / numpy_wall:8.1f}  {code}")
    shutil.rmtree(cache, ignore_errors=True)
    shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    main()
