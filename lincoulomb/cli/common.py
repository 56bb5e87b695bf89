"""Shared pieces of the command modules: output-directory options and claiming."""

from pathlib import Path

__all__ = ["add_output_options", "output_directory"]


def add_output_options(parser, default):
    """``--out DIR`` (``default`` describes where it goes otherwise) and ``--wait``."""
    parser.add_argument("--out", metavar="DIR", help=f"output directory ({default})")
    parser.add_argument("--wait", action="store_true",
                        help="wait for another lincoulomb run writing the same directory instead of refusing")


def output_directory(args, command, designs, default=None):
    """The `OutputDirectory` of a command, to claim with ``with``: ``--out``, else ``default``.

    With neither (``default`` None and no ``--out``) the command writes nothing and
    the context manager yields None.
    """
    import contextlib

    from ..core.output import OutputDirectory

    target = args.out if args.out is not None else default
    if target is None:
        return contextlib.nullcontext(None)
    return OutputDirectory(Path(target) if target else target, command, designs, wait=args.wait)
