"""``lincoulomb init KIND NAME [--out FILE]``: a commented template to start a design from (every kind of the
design registry)."""

from ..core.designfile import Table
from ..core.errors import ParameterError
from ..core.text import one_line

NAME = "init"


def _kinds():
    from ..design.registry import KINDS

    return {kind.name: kind for kind in KINDS}


def add_parser(sub):
    p = sub.add_parser(NAME, help="write a commented template design file to start from",
                       description="Write a design file with every key, its unit, its default and its meaning as "
                                   "comments. As written it is the paper's design of that kind and passes its "
                                   "command. It never overwrites an existing file. Exit 2 on bad input.")
    p.add_argument("kind", choices=tuple(_kinds()), help="the kind of design")
    p.add_argument("name", help="the design's name (also the default file name, NAME.toml)")
    p.add_argument("--out", metavar="FILE", help="file to write (default: NAME.toml)")
    p.set_defaults(run=run)


def run(args):
    import os

    Table({"name": args.name}, "", ("name",)).design_name()        # the same rule as in a design file
    kind = _kinds()[args.kind]
    target = args.out if args.out is not None else f"{args.name}.toml"
    if not target.strip():
        raise ParameterError("--out", "is empty; give a file name")
    text = kind.template.format(name=args.name, file=os.path.basename(target))
    try:
        with open(target, "x", encoding="utf-8") as handle:       # never replaces anything
            handle.write(text)
    except FileExistsError:
        raise ParameterError("--out", f"{one_line(target)} exists; lincoulomb init never overwrites a file") from None
    print(f"wrote {target}: {kind.article} {kind.noun} design; edit it, then run `lincoulomb {kind.command} {target}`")
    return 0
