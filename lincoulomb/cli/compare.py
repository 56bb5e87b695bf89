"""``lincoulomb compare DESIGN.toml [DESIGN.toml ...]``: one table of candidate charge laws."""

from pathlib import Path

from .common import add_output_options, add_quiet, output_directory, progress_bar
from ..core.errors import DesignFileError
from ..core.fmt import num, symbols, verdict
from ..core.output import dumps, table_csv, table_markdown
from ..core.text import markdown_text, one_line

NAME = "compare"

#: Every file compare writes.
FILES = ("compare.md", "compare.csv")


def add_parser(sub):
    p = sub.add_parser(NAME, help="compare charge laws: the paper's PD, the root-locus optimum, LQR, your designs",
                       description="Poles, decay, damping, margins, linear and nonlinear settling, peak charge, "
                                   "charge effort, LQ cost and requirement verdicts of each candidate. The "
                                   "built-in candidates use the first design's formation and settings; every row "
                                   "is simulated over the first design's horizon and judged against one set of "
                                   "requirements (the first design's, or --requirements). Writes DIR/compare.md "
                                   "and DIR/compare.csv. Exit 1 if a design file given fails those requirements.")
    p.add_argument("designs", nargs="+", help="design files (TOML)")
    p.add_argument("--no-builtin", action="store_true", help="compare only the design files given")
    p.add_argument("--requirements", metavar="FILE",
                   help="judge every row against this tether design file's [requirements] (default: the first "
                        "design's)")
    add_output_options(p, "default: out/<first design name>")
    p.add_argument("--json", action="store_true", help="print the rows as a JSON list")
    add_quiet(p)
    p.set_defaults(run=run)


#: The columns of the terminal table (the full table is in compare.md and compare.csv).
TERMINAL = (("name", "candidate", "s"), ("min_decay_rate_nd", "decay", ".3f"), ("min_damping", "zeta", ".3f"),
            ("gain_margin_db", "GM dB", ".2f"), ("phase_margin_deg", "PM", ".1f"),
            ("settling_orbits_nonlinear_psi", "settle", ".2f"), ("nonlinear_final_ptp_dL_m", "resid m", ".3f"),
            ("peak_abs_q_uC", "peak q", ".3f"), ("lq_cost", "LQ", ".3g"), ("passed", "req", "s"))


def terminal_table(rows, width=28):
    """The comparison as fixed-width text: a few columns, long names shortened (about 100 characters)."""
    sym = symbols()
    widths = [width, 6, 5, 6, 5, 6, 7, 6, 6, 4]
    head = list(h for _, h, _ in TERMINAL)
    head[4] = "PM" + sym["deg"].strip()
    head[7] = f"|q| {sym['uC']}"
    lines = ["  ".join(h.rjust(w) if i else h.ljust(w) for i, (h, w) in enumerate(zip(head, widths)))]
    for row in rows:
        cells = []
        for i, ((key, _, spec), w) in enumerate(zip(TERMINAL, widths)):
            value = row.get(key)
            text = (row["name"] if len(row["name"]) <= w else row["name"][:w - 1] + "…") if key == "name" else (
                verdict(value) if key == "passed" else num(value, spec, none=sym["none"]))
            cells.append(text.ljust(w) if i == 0 else text.rjust(w))
        lines.append("  ".join(cells))
    return "\n".join(lines)


def run(args):
    from ..design import load_design, read_design

    loaded = [read_design(path, "tether") for path in args.designs]
    designs = [(path, item.design) for path, item in zip(args.designs, loaded)]
    requirements = None
    judged = designs[0][1].name
    if args.requirements is not None:
        try:
            requirements = load_design(args.requirements, "tether").requirements
        except DesignFileError as exc:
            raise DesignFileError("--requirements", str(exc)) from None
        judged = args.requirements
    with output_directory(args, NAME, [item.file for item in loaded], Path("out") / designs[0][1].name,
                          names=FILES) as out:
        from ..tether.analysis import compare
        from ..tether.compare import COLUMNS

        bar = progress_bar(args, len(designs) + (0 if args.no_builtin else 6), NAME)
        rows = [row.to_dict() for row in compare(designs, builtin=not args.no_builtin, requirements=requirements,
                                                 progress=bar)]
        bar.close()
        for row in rows:
            row["judged_against"] = judged
        horizon = designs[0][1].simulation.orbits
        note = f"Every row simulated over {horizon:g} orbits and judged against the requirements of {{}}."
        markdown = note.format(markdown_text(one_line(judged))) + "\n\n" + table_markdown(rows, COLUMNS)
        out.publish({"compare.csv": table_csv(rows, COLUMNS).encode(), "compare.md": markdown.encode()})
    if args.json:
        print(dumps(rows))
    else:
        print(terminal_table(rows))
        print(f"\n{note.format(one_line(judged))} Full table: {one_line(out.path / 'compare.md')} and compare.csv")
    return 0 if all(row["passed"] for row in rows[:len(designs)]) else 1
