"""The ``lincoulomb`` command line: a thin shell over the library.

Exit codes: 0 success (all requirements hold), 1 a valid design that fails a
requirement or a simulation that fails, 2 bad input (the message names the
field), 3 an internal error (a bug: please report it).
"""

import argparse
import os
import sys

from .. import __version__
from ..core.errors import ParameterError, SimulationError
from . import barycenter, check, compare, invariant, report, rootlocus, simulate

__all__ = ["main"]

COMMANDS = (report, check, simulate, rootlocus, compare, invariant, barycenter)

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT, EXIT_INTERNAL = 0, 1, 2, 3


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def build_parser():
    parser = _Parser(prog="lincoulomb",
                     description="Control design for Coulomb spacecraft formations.")
    parser.add_argument("--version", action="version", version=f"lincoulomb {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for module in COMMANDS:
        module.add_parser(sub)
    return parser


def main(argv=None):
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version and usage errors
        return exc.code
    if args.command is None:
        parser.print_help()
        return EXIT_BAD_INPUT
    try:
        return args.run(args)
    except ParameterError as exc:
        print(f"lincoulomb {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except SimulationError as exc:
        print(f"lincoulomb {args.command}: simulation failed: {exc}", file=sys.stderr)
        return EXIT_FAILED
    except OSError as exc:  # an output path that cannot be written
        where = exc.filename or "output"
        print(f"lincoulomb {args.command}: error: {where}: {exc.strerror or exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print(f"lincoulomb {args.command}: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # a bug: say so in one line, show the traceback on request
        if os.environ.get("LINCOULOMB_DEBUG"):
            raise
        print(f"lincoulomb {args.command}: internal error: {type(exc).__name__}: {exc} "
              "(set LINCOULOMB_DEBUG=1 for the traceback)", file=sys.stderr)
        return EXIT_INTERNAL


if __name__ == "__main__":
    sys.exit(main())
