"""Compare your own candidate PD gains on the paper's formation, against the paper's law and an LQR.

    python examples/gain_comparison.py [--orbits 3]

For each (C~1, C~2) pair the script checks Routh-Hurwitz stability, the margins
and the slowest decay (linear model), then flies the nonlinear closed loop and
prints one table: the numbers a design review asks for.
"""

import argparse
import dataclasses
from pathlib import Path

import lincoulomb as lc
from lincoulomb.core.fmt import num
from lincoulomb.tether.analysis import compare

CANDIDATES = [(12.0, 3.949), (12.0, 4.0), (15.0, 4.0), (20.0, 6.0), (10.0, 1.0)]   # your (C~1, C~2)
DESIGN = Path(__file__).resolve().parents[1] / "designs" / "natarajan2006.toml"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--orbits", type=float, default=3.0)
    args = parser.parse_args()
    paper = lc.load_tether_design(DESIGN)
    paper = dataclasses.replace(paper, simulation=dataclasses.replace(paper.simulation, orbits=args.orbits))
    designs = [("paper", paper)] + [(f"C1={c1:g}, C2={c2:g}", dataclasses.replace(
        paper, name=f"C1={c1:g}, C2={c2:g}", law=lc.PDLaw(c1, c2))) for c1, c2 in CANDIDATES]
    rows = compare(designs, builtin=False)
    print(f"{'candidate':<22} {'decay':>6} {'GM dB':>7} {'PM deg':>7} {'settle psi':>10} {'residual m':>10}  verdict")
    for r in rows:
        print(f"{r.name:<22} {num(r.min_decay_rate_nd, '.3f'):>6} {num(r.gain_margin_db, '.2f'):>7} "
              f"{num(r.phase_margin_deg, '.1f'):>7} {num(r.settling_orbits_nonlinear_psi, '.2f'):>10} "
              f"{num(r.nonlinear_final_ptp_dL_m, '.3f'):>10}  "
              + ("pass" if r.passed else "FAIL: " + ", ".join(f.name for f in r.failures)))
    best = max((r for r in rows if r.passed), key=lambda r: r.min_decay_rate_nd, default=None)
    print(f"\nfastest passing candidate: {best.name if best else 'none'}")


if __name__ == "__main__":
    main()
