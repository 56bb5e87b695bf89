"""``python -m lincoulomb`` and the ``lincoulomb`` console script.

The entry point first installs handlers of Ctrl-C, SIGTERM and SIGHUP that print
one line and exit at once (130, 143, 129), then imports the command line: a signal
at any moment after the interpreter has started, even in the first milliseconds,
ends the run with one line and no traceback. While a command runs, its own
handlers (`lincoulomb.core.interrupt`) let it clean up and say which results
stand; once it has returned, further signals are ignored and the run exits with
its verdict.
"""

import os
import signal
import sys

#: The signals handled here, and their exit status.
_EXITS = {signal.SIGINT: 130, signal.SIGTERM: 143}
if hasattr(signal, "SIGHUP"):
    _EXITS[signal.SIGHUP] = 129
#: One BLAS thread unless the user says otherwise: lincoulomb's matrices are small (a 6-state DARE), and on a
#: busy machine a threaded BLAS spins its threads and makes each solve tens of times slower.
_BLAS_THREADS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")
_WORDS = {signal.SIGINT: "interrupted", signal.SIGTERM: "terminated"}


def _command():
    """The command named on the command line, if it is a plain word (it is printed)."""
    word = next((a for a in sys.argv[1:] if not a.startswith("-")), "")
    return word if word.isprintable() and word.isascii() and len(word) <= 20 else ""


def _early(signum, frame):
    """Before the command runs, or just after: nothing to clean up, so one line and the exit status, at once
    (once the command line is loaded, the line says which results stand)."""
    command = _command()
    word = _WORDS.get(signum, f"terminated ({signal.Signals(signum).name})")
    name = f"lincoulomb{' ' + command if command else ''}"
    line = f"{name}: {word}"
    stopped = getattr(sys.modules.get(f"{__package__}.cli"), "stopped_line", None)   # None while it loads
    if stopped is not None:
        try:
            line = stopped(name, word)
        except Exception:                   # noqa: BLE001 - the plain line will do
            pass
    try:
        os.write(2, (line + "\n").encode("utf-8", "replace"))
    except OSError:
        pass
    os._exit(_EXITS[signum])


def entry():
    """Run the command line; returns the exit status."""
    for signum in _EXITS:
        signal.signal(signum, _early)
    for name in _BLAS_THREADS:
        os.environ.setdefault(name, "1")
    from .core.interrupt import Terminated

    try:
        from .cli import main

        code = main()
    except KeyboardInterrupt:       # a second Ctrl-C while the first one was being said
        return _leave(130)
    except Terminated as exc:
        return _leave(128 + exc.signum)
    for signum in _EXITS:
        signal.signal(signum, signal.SIG_IGN)       # the verdict is in: nothing may turn it into a traceback
    return _leave(code) if code in _EXITS.values() else code


def _leave(code):
    """Exit at once after an interrupt: everything is cleaned up already, and a signal that arrived in a C
    library must not turn the exit status into a death by the signal during interpreter shutdown."""
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    os._exit(code)


if __name__ == "__main__":
    sys.exit(entry())
