"""``lincoulomb export basilisk|c DESIGN.toml [--out PATH]``: the design's closed loop as a Basilisk scenario,
or its controller as dependency-free C99."""

import shlex

from ..core.errors import ParameterError
from ..core.output import OutputDirectory, write_owned_file
from ..core.text import one_line
from ..flight.ccode import export_files

NAME = "export"

#: Export targets: the module that writes each.
TARGETS = ("basilisk", "c")


def add_parser(sub):
    p = sub.add_parser(NAME, help="export a design to another tool (a Basilisk scenario, C99 flight code)",
                       description="basilisk: write a self-contained Basilisk scenario script of a two-craft design's "
                                   "closed loop (its [actuator] spheres in msmForceTorque, its law on voltages every "
                                   "control period, simulation.control_period_s or 60 s), or of an electrostatic "
                                   "tractor ([tractor]: the servicer with etSphericalControl, both craft in "
                                   "msmForceTorque, in vacuum); run it with `python FILE [--step S] [--csv OUT]` "
                                   "(needs pip install bsk). Without --out the script goes to stdout. --out never "
                                   "replaces a file lincoulomb did not write. "
                                   "c: write a two-craft design's charge law (PD, LQR, their clipped forms, MPC with "
                                   "OSQP's embedded solver) as dependency-free C99 into --out DIR: "
                                   "<name>_controller.h/.c, harness.c, Makefile, CMakeLists.txt, README.md; DIR must "
                                   "be empty or written by lincoulomb. Exit 2 on bad input (no [actuator] section or "
                                   "a Debye length for basilisk, a design whose law has no C export).")
    p.add_argument("target", choices=TARGETS, help="the tool to export to")
    p.add_argument("design", help="design file (TOML): two-craft (basilisk needs an [actuator] section) or, for "
                                  "basilisk, a [tractor] file")
    p.add_argument("--out", metavar="PATH", help="basilisk: script to write (default: stdout); c: directory (required)")
    p.add_argument("--wait", action="store_true",
                   help="c: wait for another lincoulomb run writing the same directory instead of refusing")
    p.set_defaults(run=run)


def run(args):
    if args.target == "c":
        return _run_c(args)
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


def _run_c(args):
    import hashlib

    from ..design import read_design

    if args.out is None:
        raise ParameterError("--out", "`export c` writes a directory: give --out DIR")
    loaded = read_design(args.design)
    if loaded.kind.name != "tether":
        raise ParameterError("design", f"{one_line(args.design)} is a {loaded.kind.noun} design; the C export covers "
                                       "the two-craft laws only (the held three-craft shapes and the trio have none "
                                       "yet)")
    files = export_files(loaded.design, hashlib.sha256(loaded.file.raw).hexdigest(), loaded.path.name)
    with OutputDirectory(args.out, "export-c", [loaded.file], wait=args.wait, names=files) as folder:
        path = folder.publish(files)
    prefix = next(name for name in files if name.endswith("_controller.h"))
    print(f"design {loaded.design.name}: wrote {len(files)} files to {one_line(path)} ({prefix}); build with "
          f"`make -C {shlex.quote(one_line(args.out))}`, check with `./harness < states.txt`")
    return 0
