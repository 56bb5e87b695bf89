"""``lincoulomb compare DESIGN.toml [DESIGN.toml ...]``: one table of candidate charge laws."""

from pathlib import Path

from .common import add_output_options, output_directory

NAME = "compare"


def add_parser(sub):
    p = sub.add_parser(NAME, help="compare charge laws: the paper's PD, the root-locus optimum, LQR, your designs",
                       description="Poles, decay, damping, margins, linear and nonlinear settling, peak charge, "
                                   "charge effort, LQ cost and requirement verdicts of each candidate. The "
                                   "built-in candidates use the first design's formation and settings. Writes "
                                   "DIR/compare.md and DIR/compare.csv. Exit 1 if a design file given fails its "
                                   "requirements.")
    p.add_argument("designs", nargs="+", help="design files (TOML)")
    p.add_argument("--no-builtin", action="store_true", help="compare only the design files given")
    add_output_options(p, "default: out/<first design name>")
    p.add_argument("--json", action="store_true", help="print the rows as a JSON list")
    p.set_defaults(run=run)


def run(args):
    from ..core.output import dumps, table_csv, table_markdown
    from ..designs import load_tether_design

    designs = [(path, load_tether_design(path)) for path in args.designs]
    with output_directory(args, NAME, args.designs, Path("out") / designs[0][1].name) as out:
        from ..tether.compare import COLUMNS, compare

        rows = [row.to_dict() for row in compare(designs, builtin=not args.no_builtin)]
        markdown = table_markdown(rows, COLUMNS)
        out.publish({"compare.csv": table_csv(rows, COLUMNS).encode(), "compare.md": markdown.encode()})
    print(dumps(rows) if args.json else markdown + f"\nwrote compare.md and compare.csv to {out.path}")
    return 0 if all(row["passed"] for row in rows[:len(designs)]) else 1
