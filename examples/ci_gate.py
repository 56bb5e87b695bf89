"""A CI gate in Python: judge every design under a folder, write JUnit XML, exit with the worst status.

    python examples/ci_gate.py designs/ --junit results.xml

The same as `lincoulomb check designs/ --junit results.xml`, written against the
library so that a project can add its own rules (here: every two-craft design
must also have a phase margin of at least 20 degrees).
"""

import argparse
import sys

from lincoulomb.design import gate_status, run_gate
from lincoulomb.report.junit import junit_xml

MIN_PHASE_MARGIN_DEG = 20.0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("paths", nargs="+")
    parser.add_argument("--junit")
    args = parser.parse_args()
    entries = run_gate(args.paths)
    status = gate_status(entries)
    for entry in entries:
        extra = ""
        if entry.kind == "tether" and entry.evaluation is not None:
            check = entry.evaluation.analysis.tether.check        # Routh-Hurwitz, poles and margins
            pm = check.figures.margins.phase_margin_deg
            if not (check.routh.stable and pm >= MIN_PHASE_MARGIN_DEG):
                status = max(status, 1)
                extra = f"; project rule: phase margin {pm:.1f} deg < {MIN_PHASE_MARGIN_DEG:g}"
        print(f"{['PASSED', 'FAILED', 'ERROR'][entry.status]:<7} {entry.name or entry.path}{extra}")
    if args.junit:
        with open(args.junit, "w", encoding="utf-8") as handle:
            handle.write(junit_xml(entries))
    return status


if __name__ == "__main__":
    sys.exit(main())
