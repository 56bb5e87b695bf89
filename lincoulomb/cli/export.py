"""``lincoulomb export basilisk DESIGN.toml [--out scenario.py]``: the design's closed loop as a Basilisk scenario."""

import shlex

from ..core.output import write_owned_file
from ..core.text import one_line

NAME = "export"

#: Export targets: the module that writes each.
TARGETS = ("basilisk",)


def add_parser(sub):
    p = sub.add_parser(NAME, help="export a two-craft or tractor design to another tool (a runnable Basilisk "
                                  "scenario)",
                       description="Write a self-contained Basilisk scenario script of a two-craft design's closed "
                                   "loop (its [actuator] spheres in msmForceTorque, its law on voltages every "
                                   "control period, simulation.control_period_s or 60 s); run it with `python "
                                   "FILE [--step S] [--csv OUT]` (needs pip install bsk). Without --out the "
                                   "script goes to stdout. --out never replaces a file lincoulomb did not write. "
                                   "An electrostatic tractor ([tractor]) becomes its servicer with etSphericalControl and both craft in "
                                   "msmForceTorque (in vacuum). "
                                   "Exit 2 on bad input (no [actuator] section, a Debye length).")
    p.add_argument("target", choices=TARGETS, help="the tool to export to")
    p.add_argument("design", help="two-craft design file (TOML) with an [actuator] section, or a [tractor] file")
    p.add_argument("--out", metavar="FILE", help="script to write (default: stdout)")
    p.set_defaults(run=run)


def run(args):
    import os
    import sys

    from ..actuator.basilisk import MARKER, scenario_script
    from ..design import read_design

    loaded = read_design(args.design, ("tether", "tractor"))
    design = loaded.design
    if loaded.kind.name == "tractor":
        from ..tractor.scenario import scenario_script as tractor_script

        text = tractor_script(design, os.path.basename(args.design))
        usage = "[--step S] [--orbits N] [--csv FILE]"
    else:
        text = scenario_script(design, os.path.basename(args.design))
        usage = "[--step S] [--csv FILE]"
    if args.out is None:
        sys.stdout.write(text)
        return 0
    path = write_owned_file(args.out, text.encode("utf-8"), MARKER)
    print(f"design {design.name}: wrote {one_line(path)}; run it with `python {shlex.quote(one_line(args.out))} "
          f"{usage}` (needs pip install bsk)")
    return 0
