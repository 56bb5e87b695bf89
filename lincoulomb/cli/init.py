"""``lincoulomb init tether|invariant|barycenter|trio NAME [--out FILE]``: a commented template to start a design from."""

NAME = "init"

KINDS = {"tether": "tether", "invariant": "invariant", "barycenter": "barycenter", "trio": "trio"}


def add_parser(sub):
    p = sub.add_parser(NAME, help="write a commented template design file to start from",
                       description="Write a design file with every key, its unit, its default and its meaning as "
                                   "comments. As written it is the paper's design of that kind and passes its "
                                   "command. It never overwrites an existing file. Exit 2 on bad input.")
    p.add_argument("kind", choices=sorted(KINDS), help="the kind of design")
    p.add_argument("name", help="the design's name (also the default file name, NAME.toml)")
    p.add_argument("--out", metavar="FILE", help="file to write (default: NAME.toml)")
    p.set_defaults(run=run)


def run(args):
    import importlib
    import os

    from ..core.designfile import Table
    from ..core.errors import ParameterError
    from ..core.text import one_line

    Table({"name": args.name}, "", ("name",)).design_name()        # the same rule as in a design file
    module = importlib.import_module(f"..{KINDS[args.kind]}.designfile", __package__)
    target = args.out if args.out is not None else f"{args.name}.toml"
    if not target.strip():
        raise ParameterError("--out", "is empty; give a file name")
    text = module.TEMPLATE.format(name=args.name, file=os.path.basename(target))
    try:
        with open(target, "x", encoding="utf-8") as handle:       # never replaces anything
            handle.write(text)
    except FileExistsError:
        raise ParameterError("--out", f"{one_line(target)} exists; lincoulomb init never overwrites a file") from None
    print(f"wrote {target}: {'an' if args.kind[0] in 'aeiou' else 'a'} {args.kind} design; edit it, then run `lincoulomb "
          f"{'check' if args.kind == 'tether' else args.kind} {target}`")
    return 0
