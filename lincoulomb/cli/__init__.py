"""The ``lincoulomb`` command line: a thin shell over the library.

Exit codes (`EXIT_CODES`): 0 success (all requirements hold), 1 a valid design
that fails a requirement or a simulation that fails, 2 bad input (one line naming
the key, the path or the flag), 3 an internal error (a bug: please report it), 4
an output that could not be written (one line naming the path: no space left, a
file too large, permission denied, a read-only file system, a stdout or stderr
that cannot be written), 130 interrupted (Ctrl-C), 143 terminated (SIGTERM), 129
hung up (SIGHUP). An interrupted or failed run leaves the previous results intact
(`lincoulomb.core.output`), and an interrupted one says which results stand.

The command modules import nothing heavy at module level, so ``--help`` and
``--version`` start fast; each command loads its libraries when it runs.
"""

import argparse
import contextlib
import errno
import importlib
import os
import sys
import warnings

from ..core import interrupt
from ..core.errors import ParameterError, SimulationError
from ..core.interrupt import Terminated
from ..core.output import OutputError, destinations, forget_destinations
from ..core.text import one_line
from ..core.version import __version__
from .streams import guarded_streams

__all__ = ["main", "COMMANDS", "EXIT_CODES", "stopped_line"]

#: Command modules, in the order ``--help`` lists them.
COMMANDS = ("report", "check", "simulate", "rootlocus", "compare", "robust", "invariant", "barycenter", "trio",
            "export", "init", "cache")

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT, EXIT_INTERNAL, EXIT_NOT_WRITTEN = 0, 1, 2, 3, 4
EXIT_INTERRUPTED, EXIT_BROKEN_PIPE = 130, 141

#: What every ``--help`` says about the exit status.
EXIT_CODES = ("Exit status: 0 success (every requirement holds); 1 a requirement or a simulation fails; 2 bad "
              "input (one line naming the key, path or flag); 3 an internal error (a bug; LINCOULOMB_DEBUG=1 shows "
              "the traceback); 4 an output could not be written (one line naming the path: no space left, file too "
              "large, permission denied, read-only file system, or stdout/stderr not writable); 129, 130, 143 hung "
              "up (SIGHUP), interrupted (Ctrl-C), terminated (SIGTERM), saying which results stand.")

#: Operating-system errors that mean a write was refused, not that a path was wrong.
_WRITE_ERRORS = {errno.ENOSPC, errno.EFBIG, errno.EDQUOT, errno.EROFS, errno.EIO}


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        kwargs.setdefault("epilog", EXIT_CODES)
        super().__init__(*args, **kwargs)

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
    state = {"command": _command_named(sys.argv[1:] if argv is None else argv)}
    forget_destinations()
    try:
        interrupt.install()
        with guarded_streams():
            code = _parse_and_run(argv, state)
            sys.stdout.flush()
        interrupt.check()                  # a Ctrl-C or SIGTERM that a library swallowed still ends the run as one
        return code
    except KeyboardInterrupt:
        return _stopped(state["command"], "interrupted", EXIT_INTERRUPTED)
    except Terminated as exc:
        return _stopped(state["command"], exc.what, 128 + exc.signum)
    except OutputError as exc:
        _say(f"{state['command']}: error: could not write output: {exc}")
        return EXIT_NOT_WRITTEN
    finally:
        interrupt.uninstall()


def _command_named(argv):
    """``lincoulomb CMD`` for the command the arguments name, before they are parsed (for a Ctrl-C meanwhile)."""
    word = next((a for a in argv if not str(a).startswith("-")), None)
    return f"lincoulomb {word}" if word in COMMANDS else "lincoulomb"


def _parse_and_run(argv, state):
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version and usage errors
        return exc.code
    if args.command is None:
        parser.print_help()
        print(f"lincoulomb: error: no command given; choose one of {', '.join(COMMANDS)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    state["command"] = f"lincoulomb {args.command}"
    if args.no_cache:
        os.environ["LINCOULOMB_NO_CACHE"] = "1"
    return _run(args, state["command"])


def _say(text):
    """Print one line on stderr if stderr can still be written."""
    with contextlib.suppress(OSError, ValueError, OutputError):
        print(text, file=sys.stderr, flush=True)


def stopped_line(command, what):
    """The line of a run a signal ended (``what``: ``interrupted``, ...), saying which results stand: the
    destinations it published, and those it claimed and left as they were."""
    claimed, published = destinations()
    kept = [p for p in claimed if p not in published]
    text = f"{command}: {what}"
    if published:
        text += " after writing the new results to " + ", ".join(one_line(p) for p in published)
    if kept:
        text += "; " + ", ".join(one_line(p) for p in kept) + (" was" if len(kept) == 1 else " were") + \
            " left as " + ("it was" if len(kept) == 1 else "they were")
    return text


def _stopped(command, what, code):
    """Say `stopped_line`; returns ``code``."""
    _say(stopped_line(command, what))
    return code


def _fail(command, text, code):
    """Print one line and return ``code``, unless a signal is pending: a library may have turned a Ctrl-C or a
    SIGTERM into an error, and then the run was interrupted (`lincoulomb.core.interrupt.check` raises)."""
    interrupt.check()
    print(f"{command}: {text}", file=sys.stderr)
    return code


def _origin(filename):
    """The library a warning came from (``matplotlib``), not its path."""
    parts = os.path.normpath(str(filename)).split(os.sep)
    for marker in ("site-packages", "dist-packages"):
        if marker in parts[:-1]:
            return parts[parts.index(marker) + 1].removesuffix(".py")
    return "lincoulomb" if "lincoulomb" in parts else "Python"


def _say_warnings(command, caught):
    """One line per distinct warning a library gave during a run that completed."""
    seen = set()
    for w in caught:
        text = f"{command}: warning from {_origin(w.filename)}: {one_line(w.message)}"
        if text not in seen:
            seen.add(text)
            print(text, file=sys.stderr)


def _run(args, command):
    try:
        with warnings.catch_warnings(record=True) as caught:
            # matplotlib's tick locator overflows on a diverging history (a legal result): not the user's business
            warnings.filterwarnings("ignore", category=RuntimeWarning, module="matplotlib")
            code = args.run(args)
        if code in (EXIT_OK, EXIT_FAILED):
            _say_warnings(command, caught)
        return code
    except ParameterError as exc:
        return _fail(command, f"error: {one_line(exc)}", EXIT_BAD_INPUT)
    except SimulationError as exc:
        return _fail(command, f"simulation failed: {one_line(exc)}", EXIT_FAILED)
    except OutputError as exc:
        return _fail(command, f"error: could not write output: {exc}", EXIT_NOT_WRITTEN)
    except BrokenPipeError:  # the reader of our output went away (``| head``): nothing more to say
        with contextlib.suppress(OSError, ValueError):
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_BROKEN_PIPE
    except OSError as exc:  # a path the library could not use
        where = one_line(exc.filename) + ": " if exc.filename else ""
        if exc.errno in _WRITE_ERRORS:
            return _fail(command, f"error: could not write output: {where}{one_line(exc.strerror or exc)}",
                         EXIT_NOT_WRITTEN)
        return _fail(command, f"error: {where}{one_line(exc.strerror or exc)}", EXIT_BAD_INPUT)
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
