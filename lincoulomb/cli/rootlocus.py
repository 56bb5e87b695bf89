"""``lincoulomb rootlocus DESIGN.toml [--json] [--out DIR]``: the gain study of Sec. IV and Fig. 4."""

import argparse
import math
from pathlib import Path

from .common import add_output_options, add_quiet, output_directory, progress_bar
from ..core.errors import ParameterError
from ..core.figures import png_bytes
from ..core.fmt import symbols
from ..core.output import dumps
from ..core.text import one_line

NAME = "rootlocus"

#: Every file rootlocus writes.
FILES = ("rootlocus.png", "rootlocus.json")


def _alpha(text):
    """One value of ``--alpha``; a word that is no number is most likely the design written after the values."""
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{one_line(repr(text))} is not a number (--alpha takes every value up to the "
                                         "next flag: give the design file before it)") from None


def add_parser(sub):
    p = sub.add_parser(NAME, help="root-locus study of the PD gains and their optimum",
                       description="Loci of the four coupled poles as n sweeps (9, 20] for several alpha "
                                   "and as alpha sweeps at the design's n, the decay-rate map over (n, alpha), "
                                   "and the gains that maximize the slowest decay rate (CasADi NLP). "
                                   "Writes DIR/rootlocus.png and DIR/rootlocus.json.")
    p.add_argument("design", help="design file (TOML)")
    p.add_argument("--alpha", type=_alpha, nargs="+", action="extend", metavar="A",
                   help="alpha of the loci over n, one or more values (--alpha 2 2.28 3; the flag may also be "
                        "repeated; default 2 and 2.28)")
    add_output_options(p, "default: out/<design name>")
    p.add_argument("--json", action="store_true", help="print the study as JSON")
    add_quiet(p)
    p.set_defaults(run=run)


def run(args):
    from ..design import read_design

    for alpha in args.alpha or ():
        if not (math.isfinite(alpha) and abs(alpha) <= 1e3):
            raise ParameterError("--alpha", f"must be finite and at most 1000 in magnitude, got {alpha!r}")
    loaded = read_design(args.design, "tether")
    design = loaded.design
    with output_directory(args, NAME, [loaded.file], Path("out") / design.name, names=FILES) as out:
        from ..tether.plots import rootlocus_figure
        from ..tether.rootlocus import root_locus_study

        bar = progress_bar(args, 2, NAME)
        bar("loci, decay-rate map and optimum")
        study = root_locus_study(design.law, alphas=tuple(args.alpha) if args.alpha else (2.0, 2.28))
        result = study.to_dict()
        bar("figure")
        out.publish({"rootlocus.png": png_bytes(rootlocus_figure(study)),
                     "rootlocus.json": (dumps(result) + "\n").encode()})
        bar.close()
    if args.json:
        print(dumps(result))
        return 0

    sym = symbols()
    d, o = study.design, study.optimum
    print(f"design {design.name}: slowest decay {d.min_decay_rate_nd:.4f} {sym['Omega']}"
          + (f" at n = {d.n:.4g}, alpha = {d.alpha:.4g}" if d.n is not None else ""))
    print(f"optimum: n = {o.n:.6g}, alpha = {o.alpha:.6g} ({sym['C1']} = {o.c1:.6g}, {sym['C2']} = {o.c2:.6g}), "
          f"slowest decay {o.min_decay_rate_nd:.6f} {sym['Omega']}, poles " + ", ".join(f"{p.real:.4f}{p.imag:+.4f}j" for p in o.poles_nd))
    for alpha, rows in result["mode_decay_rates"].items():
        print(f"  alpha = {alpha}: " + "  ".join(f"n={r['n']:g}: {r['slow_decay_rate_nd']:.3f}/{r['fast_decay_rate_nd']:.3f}"
                                           for r in rows))
    print(f"wrote rootlocus.png and rootlocus.json to {one_line(out.path)}")
    return 0
