"""``python -m lincoulomb`` and the ``lincoulomb`` console script.

The entry point imports the command line inside a handler, so Ctrl-C at any
moment after the interpreter has started prints one line and exits 130.
"""

import sys


def entry():
    """Run the command line; returns the exit status."""
    try:
        from .cli import main
    except KeyboardInterrupt:
        command = next((a for a in sys.argv[1:] if not a.startswith("-")), "")
        print(f"lincoulomb{' ' + command if command else ''}: interrupted", file=sys.stderr)
        return 130
    return main()


if __name__ == "__main__":
    sys.exit(entry())
