"""The ``lincoulomb`` command line: a thin shell over the library.

Exit codes: 0 success (all requirements hold), 1 a valid design that fails a
requirement or a simulation that fails, 2 bad input (one line naming the key
or the flag), 3 an internal error (a bug: please report it), 130 interrupted
(Ctrl-C), 143 terminated (SIGTERM). An interrupted or failed run leaves the
previous results intact (`lincoulomb.core.output`).

The command modules import nothing heavy at module level, so ``--help`` and
``--version`` start fast; each command loads its libraries when it runs.
"""

import argparse
import contextlib
import importlib
import os
import sys

from ..core import interrupt
from ..core.interrupt import Terminated
from ..core.text import one_line
from ..core.errors import ParameterError, SimulationError
from ..core.version import __version__

__all__ = ["main", "COMMANDS"]

#: Command modules, in the order ``--help`` lists them.
COMMANDS = ("report", "check", "simulate", "rootlocus", "compare", "robust", "invariant", "barycenter", "trio",
            "export", "init", "cache")

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT, EXIT_INTERNAL = 0, 1, 2, 3
EXIT_INTERRUPTED, EXIT_TERMINATED, EXIT_BROKEN_PIPE = 130, 143, 141


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {one_line(message)}\n")


class _Version(argparse.Action):
    def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS, help=None):
        super().__init__(option_strings, dest=dest, default=default, nargs=0, help=help)

    def __call__(self, parser, namespace, values, option_string=None):
        print(f"lincoulomb {__version__}")
        parser.exit()


def build_parser():
    """The argument parser of every command (imports only the light command modules)."""
    parser = _Parser(prog="lincoulomb", description="Control design for Coulomb spacecraft formations.")
    parser.add_argument("--version", action=_Version, help="print the version and exit")
    parser.add_argument("--no-cache", action="store_true",
                        help="neither read nor write the cache of compiled functions (LINCOULOMB_NO_CACHE=1)")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in COMMANDS:
        importlib.import_module(f".{name}", __name__).add_parser(sub)
    return parser


def main(argv=None):
    """Run the command line; returns the exit status."""
    interrupt.install()
    command = "lincoulomb"
    try:
        parser = build_parser()
        try:
            args = parser.parse_args(argv)
        except SystemExit as exc:  # --help, --version and usage errors
            return exc.code
        if args.command is None:
            parser.print_help()
            print(f"lincoulomb: error: no command given; choose one of {', '.join(COMMANDS)}", file=sys.stderr)
            return EXIT_BAD_INPUT
        command = f"lincoulomb {args.command}"
        if args.no_cache:
            os.environ["LINCOULOMB_NO_CACHE"] = "1"
        code = _run(args, command)
        interrupt.check()                  # a Ctrl-C or SIGTERM that a library swallowed still ends the run as one
        return code
    except KeyboardInterrupt:
        print(f"{command}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except Terminated:
        print(f"{command}: terminated", file=sys.stderr)
        return EXIT_TERMINATED
    finally:
        interrupt.uninstall()


def _fail(command, text, code):
    """Print one line and return ``code``, unless a signal is pending: a library may have turned a Ctrl-C or a
    SIGTERM into an error, and then the run was interrupted (`lincoulomb.core.interrupt.check` raises)."""
    interrupt.check()
    print(f"{command}: {text}", file=sys.stderr)
    return code


def _run(args, command):
    import warnings

    # matplotlib's tick locator overflows on a diverging history (a legal result): not the user's business
    warnings.filterwarnings("ignore", category=RuntimeWarning, module="matplotlib")
    try:
        return args.run(args)
    except ParameterError as exc:
        return _fail(command, f"error: {one_line(exc)}", EXIT_BAD_INPUT)
    except SimulationError as exc:
        return _fail(command, f"simulation failed: {one_line(exc)}", EXIT_FAILED)
    except BrokenPipeError:  # the reader of our output went away (``| head``): nothing more to say
        with contextlib.suppress(OSError, ValueError):
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_BROKEN_PIPE
    except OSError as exc:  # an output path that cannot be written
        where = exc.filename or "output"
        return _fail(command, f"error: {one_line(where)}: {one_line(exc.strerror or exc)}", EXIT_BAD_INPUT)
    except (KeyboardInterrupt, Terminated):
        raise
    except Exception as exc:  # a bug: say so in one line, show the traceback on request
        if os.environ.get("LINCOULOMB_DEBUG"):
            interrupt.check()
            raise
        return _fail(command, f"internal error: {type(exc).__name__}: {one_line(exc)} "
                              "(set LINCOULOMB_DEBUG=1 for the traceback)", EXIT_INTERNAL)


if __name__ == "__main__":
    sys.exit(main())
