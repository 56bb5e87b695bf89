"""Ctrl-C, SIGTERM and SIGHUP that are never lost: signal handlers that also remember the signal.

Python raises the handler's exception wherever the main thread happens to be;
raised inside a callback (a weakref finalizer of the import system, say) it is
printed as "ignored" and the run goes on, to exit 0 as if nothing had happened.
`install` adds a flag each handler sets, and `check` (called before anything is
published, `lincoulomb.core.output`, and once more when the command returns)
raises the signal's exception again if it was swallowed, so an interrupted or
terminated run never replaces the previous results and never reports success.
While installed, such a swallowed signal exception is not printed either (Python
would print it as "Exception ignored in ...", with a traceback): `check` raises it
where it can be handled. SIGHUP (the terminal closed) ends a run as SIGTERM does,
with its own exit status.
"""

import signal
import sys
import threading

__all__ = ["Terminated", "SIGNALS", "install", "uninstall", "requested", "check"]

#: The signals that end a run cleanly: Ctrl-C, SIGTERM and, where it exists, SIGHUP.
SIGNALS = tuple(s for s in (signal.SIGINT, signal.SIGTERM, getattr(signal, "SIGHUP", None)) if s is not None)


class Terminated(BaseException):
    """Raised by the SIGTERM and SIGHUP handlers so that cleanup runs as for Ctrl-C.

    Attributes
    ----------
    signum : int
        The signal (`signal.SIGTERM` or `signal.SIGHUP`); the exit status is 128 + signum.
    """

    def __init__(self, signum=signal.SIGTERM):
        super().__init__(signum)
        self.signum = int(signum)

    @property
    def what(self):
        """``terminated``, or ``terminated (SIGHUP)`` for another signal than SIGTERM."""
        return "terminated" if self.signum == signal.SIGTERM else f"terminated ({signal.Signals(self.signum).name})"


_INTERRUPTED = threading.Event()
_TERMINATED = threading.Event()
_received = {"signum": signal.SIGTERM}
_previous: dict = {}


def _on_sigint(signum, frame):
    _INTERRUPTED.set()
    raise KeyboardInterrupt


def _on_termination(signum, frame):
    _received["signum"] = signum
    _TERMINATED.set()
    raise Terminated(signum)


def _unraisable(hook):
    """An unraisable-exception hook that keeps quiet about the signals' own exceptions (remembered, raised again
    by `check`) and passes anything else to ``hook``."""
    def quiet(unraisable):
        if not isinstance(unraisable.exc_value, (KeyboardInterrupt, Terminated)):
            hook(unraisable)
    quiet.lincoulomb_previous = hook
    return quiet


def install():
    """Use the remembering handlers of `SIGNALS` (main thread only); returns whether they were installed."""
    if threading.current_thread() is not threading.main_thread():
        return False
    _INTERRUPTED.clear()
    _TERMINATED.clear()
    for signum in SIGNALS:
        _previous[signum] = signal.signal(signum, _on_sigint if signum == signal.SIGINT else _on_termination)
    sys.unraisablehook = _unraisable(sys.unraisablehook)
    return True


def uninstall():
    """Restore the handlers that `install` replaced (with the signals blocked meanwhile: one that arrives goes to
    the restored handler, not to a half-restored state)."""
    blockable = hasattr(signal, "pthread_sigmask") and threading.current_thread() is threading.main_thread()
    mask = signal.pthread_sigmask(signal.SIG_BLOCK, set(SIGNALS)) if blockable else None
    try:
        while _previous:
            signum, handler = _previous.popitem()
            signal.signal(signum, handler)
        sys.unraisablehook = getattr(sys.unraisablehook, "lincoulomb_previous", sys.unraisablehook)
    finally:
        if mask is not None:
            signal.pthread_sigmask(signal.SIG_SETMASK, mask)


def requested():
    """Whether a Ctrl-C, a SIGTERM or a SIGHUP arrived since `install`."""
    return _INTERRUPTED.is_set() or _TERMINATED.is_set()


def check():
    """Raise `Terminated` or `KeyboardInterrupt` if the signal arrived (even if its exception was swallowed)."""
    if _TERMINATED.is_set():
        raise Terminated(_received["signum"])
    if _INTERRUPTED.is_set():
        raise KeyboardInterrupt
