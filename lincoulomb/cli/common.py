"""Shared pieces of the command modules: output-directory options and claiming, the progress bar."""

import contextlib
from pathlib import Path

from ..core.output import OutputDirectory
from ..core.progress import Progress

__all__ = ["add_output_options", "add_quiet", "output_directory", "progress_bar"]


def add_output_options(parser, default):
    """``--out DIR`` (``default`` describes where it goes otherwise) and ``--wait``."""
    parser.add_argument("--out", metavar="DIR", help=f"output directory ({default})")
    parser.add_argument("--wait", action="store_true",
                        help="wait for another lincoulomb run writing the same directory instead of refusing")


def output_directory(args, command, designs, default=None, names=None, complete=True):
    """The `OutputDirectory` of a command, to claim with ``with``: ``--out``, else ``default``.

    ``designs`` are the `lincoulomb.core.designfile.DesignFile` objects the outputs come from, ``names`` the file
    names the command may write (`OutputDirectory`). With neither ``--out`` nor ``default`` the command writes
    nothing and the context manager yields None.
    """
    if args.out is None and default is None:
        return contextlib.nullcontext(None)
    target = args.out if args.out is not None else default
    return OutputDirectory(Path(target) if target else target, command, designs, wait=args.wait, names=names,
                           complete=complete, default=args.out is None)


def add_quiet(parser):
    parser.add_argument("--quiet", action="store_true", help="no progress bar (none is drawn when stderr is piped)")


def progress_bar(args, total, desc):
    """A `lincoulomb.core.progress.Progress` of ``total`` steps, hidden under ``--quiet`` or off a terminal."""
    return Progress(total, enabled=False if getattr(args, "quiet", False) else None, desc=desc)


def jobs_count(text):
    """The ``-j N`` option: a whole number of worker processes, 0 for one per core."""
    import argparse

    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number of worker processes (0: one per core)")
    if value < 0:
        raise argparse.ArgumentTypeError(f"{value} is negative; give a number of worker processes (0: one per core)")
    return value
