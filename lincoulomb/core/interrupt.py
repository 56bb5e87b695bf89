"""Ctrl-C that is never lost: a SIGINT handler that also remembers the interrupt.

Python raises `KeyboardInterrupt` wherever the main thread happens to be; raised
inside a callback (a weakref finalizer of the import system, say) it is printed
as "ignored" and the run goes on. `install` adds a flag the handler sets, and
`check` (called before anything is published, `lincoulomb.core.output`) raises
the interrupt again if it was swallowed, so an interrupted run never replaces
the previous results.
"""

import signal
import threading

__all__ = ["install", "uninstall", "requested", "check"]

_FLAG = threading.Event()
_previous = None


def _handler(signum, frame):
    _FLAG.set()
    raise KeyboardInterrupt


def install():
    """Use the remembering SIGINT handler (main thread only); returns whether it was installed."""
    global _previous
    if threading.current_thread() is not threading.main_thread():
        return False
    _FLAG.clear()
    _previous = signal.signal(signal.SIGINT, _handler)
    return True


def uninstall():
    """Restore the SIGINT handler that `install` replaced."""
    global _previous
    if _previous is not None:
        signal.signal(signal.SIGINT, _previous)
        _previous = None


def requested():
    """Whether a Ctrl-C arrived since `install`."""
    return _FLAG.is_set()


def check():
    """Raise `KeyboardInterrupt` if a Ctrl-C arrived (even one that was swallowed)."""
    if _FLAG.is_set():
        raise KeyboardInterrupt
