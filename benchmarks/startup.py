"""Start-up and end-to-end times of the command line, against ``python -c "import numpy"`` in the same run.

    python benchmarks/startup.py [--repeat 5]

Each command runs in a fresh process, interleaved with the baselines, and the
medians are printed with their ratio to the numpy import (the baseline every
scientific Python tool pays). The targets of the redesign issue are absolute
seconds on the 2-core development machine; the ratios carry across machines.
"""

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DESIGN = ROOT / "designs" / "natarajan2006.toml"

#: command label -> (argv after the interpreter, target seconds on the development machine or None)
def commands(out):
    py = [sys.executable]
    return {
        "python -c pass": (py + ["-c", "pass"], None),
        "python -c 'import numpy'": (py + ["-c", "import numpy"], None),
        "python -c 'import lincoulomb'": (py + ["-c", "import lincoulomb"], None),
        "lincoulomb --version": (py + ["-m", "lincoulomb", "--version"], None),
        "lincoulomb --help": (py + ["-m", "lincoulomb", "--help"], 0.35),
        "lincoulomb check (paper design)": (py + ["-m", "lincoulomb", "check", str(DESIGN)], 0.8),
        "lincoulomb report (paper design)": (py + ["-m", "lincoulomb", "report", str(DESIGN), "--out", str(out),
                                                   "--quiet"], 2.0),
    }


def run(argv):
    start = time.perf_counter()
    done = subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    elapsed = time.perf_counter() - start
    if done.returncode not in (0, 1):
        raise SystemExit(f"{' '.join(argv)} failed: {done.stderr.strip()}")
    return elapsed


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        cmds = commands(Path(tmp) / "report")
        times = {label: [] for label in cmds}
        for _ in range(args.repeat):
            for label, (argv, _) in cmds.items():
                times[label].append(run(argv))
    base = statistics.median(times["python -c 'import numpy'"])
    print(f"{'command':<36} {'median [s]':>10} {'x numpy':>8} {'target [s]':>10} {'target x numpy':>15}")
    for label, (_, target) in cmds.items():
        med = statistics.median(times[label])
        line = f"{label:<36} {med:10.3f} {med / base:8.2f}"
        if target is not None:
            line += f" {target:10.2f} {target / 0.1:15.1f}"
        print(line)
    print("\n'target x numpy' takes the numpy import as 0.1 s, as on the quiet development machine; "
          f"here it took {base:.3f} s")


if __name__ == "__main__":
    main()
