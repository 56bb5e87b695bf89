"""Ctrl-C and SIGTERM that are never lost: signal handlers that also remember the signal.

Python raises the handler's exception wherever the main thread happens to be;
raised inside a callback (a weakref finalizer of the import system, say) it is
printed as "ignored" and the run goes on, to exit 0 as if nothing had happened.
`install` adds a flag each handler sets, and `check` (called before anything is
published, `lincoulomb.core.output`, and once more when the command returns)
raises the signal's exception again if it was swallowed, so an interrupted or
terminated run never replaces the previous results and never reports success.
"""

import signal
import threading

__all__ = ["Terminated", "install", "uninstall", "requested", "check"]


class Terminated(BaseException):
    """Raised by the SIGTERM handler so that cleanup runs as for Ctrl-C."""


_INTERRUPTED = threading.Event()
_TERMINATED = threading.Event()
_previous: dict = {}


def _on_sigint(signum, frame):
    _INTERRUPTED.set()
    raise KeyboardInterrupt


def _on_sigterm(signum, frame):
    _TERMINATED.set()
    raise Terminated()


def install():
    """Use the remembering SIGINT and SIGTERM handlers (main thread only); returns whether they were installed."""
    if threading.current_thread() is not threading.main_thread():
        return False
    _INTERRUPTED.clear()
    _TERMINATED.clear()
    _previous[signal.SIGINT] = signal.signal(signal.SIGINT, _on_sigint)
    _previous[signal.SIGTERM] = signal.signal(signal.SIGTERM, _on_sigterm)
    return True


def uninstall():
    """Restore the handlers that `install` replaced."""
    while _previous:
        signum, handler = _previous.popitem()
        signal.signal(signum, handler)


def requested():
    """Whether a Ctrl-C or a SIGTERM arrived since `install`."""
    return _INTERRUPTED.is_set() or _TERMINATED.is_set()


def check():
    """Raise `Terminated` or `KeyboardInterrupt` if the signal arrived (even if its exception was swallowed)."""
    if _TERMINATED.is_set():
        raise Terminated()
    if _INTERRUPTED.is_set():
        raise KeyboardInterrupt
