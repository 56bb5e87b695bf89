"""``python -m lincoulomb`` and the ``lincoulomb`` console script.

The entry point imports the command line inside a handler, so Ctrl-C at any
moment after the interpreter has started prints one line and exits 130.
"""

import os
import sys


def entry():
    """Run the command line; returns the exit status."""
    try:
        from .cli import main
    except KeyboardInterrupt:
        command = next((a for a in sys.argv[1:] if not a.startswith("-")), "")
        print(f"lincoulomb{' ' + command if command else ''}: interrupted", file=sys.stderr)
        return _leave(130)
    code = main()
    return _leave(code) if code in (130, 143) else code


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
