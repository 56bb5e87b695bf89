"""The command line's standard streams: nothing a user wrote can drive the terminal, a failed write is named.

While a command runs, `guarded_streams` puts two thin wrappers in place of
``sys.stdout`` and ``sys.stderr``:

* stdout is written as `lincoulomb.core.text.terminal_text` escapes it, so a path
  or a name in any line a command prints (an escape sequence, a bell, a carriage
  return) reaches the terminal as visible text;
* stderr drops CasADi's own messages (CasADi prints its warnings through
  ``sys.stderr``: a Ctrl-C inside a solver, a deprecated option), which the run's
  one line already says in the user's terms; ``LINCOULOMB_DEBUG`` keeps them;
* a write the operating system refuses (a full disk behind ``> file``, a closed
  terminal) is a `lincoulomb.core.output.OutputError` naming ``stdout`` or
  ``stderr``; a reader that went away is still a `BrokenPipeError`.
"""

import contextlib
import os
import re
import sys

from ..core.output import OutputError
from ..core.text import terminal_text

__all__ = ["guarded_streams"]

#: One whole CasADi message, as it arrives fragment by fragment.
_CASADI = re.compile(r'CasADi - [^\n]*?\b[A-Z]+\(".*"\) \[[^\]\n]*\]\n', re.S)
_CASADI_START = "CasADi - "
#: A message longer than this is not CasADi's: let it through.
_CASADI_LONGEST = 1 << 16


class _DropCasadi:
    """A filter of text written in fragments that removes CasADi's messages and passes everything else."""

    def __init__(self):
        self.pending = None

    def __call__(self, text):
        if self.pending is None:
            if not text.startswith(_CASADI_START):
                return text
            self.pending = ""
        self.pending += text
        if self.pending.endswith("]\n") and _CASADI.fullmatch(self.pending):
            self.pending = None
            return ""
        if len(self.pending) > _CASADI_LONGEST:
            return self.drain()
        return ""

    def drain(self):
        """What is held back, to be written after all."""
        text, self.pending = self.pending or "", None
        return text


class _Guarded:
    """``stream`` with every write passed through ``clean`` and a refused write raised as an `OutputError`."""

    def __init__(self, stream, name, clean):
        self._stream = stream
        self._name = name
        self._clean = clean

    def write(self, text):
        self._call(self._stream.write, self._clean(text))
        return len(text)

    def flush(self):
        self._call(self._stream.flush)

    def _call(self, method, *args):
        try:
            method(*args)
        except BrokenPipeError:
            raise
        except OSError as exc:
            self._silence()
            raise OutputError(self._name, exc.strerror or exc) from None

    def _silence(self):
        """After a refused write to the process's own stdout, send the rest nowhere: the interpreter's last
        flush must not fail again (and turn the exit status into 120)."""
        with contextlib.suppress(OSError, ValueError, AttributeError):
            fd = self._stream.fileno()
            if fd in (1, 2):
                os.dup2(os.open(os.devnull, os.O_WRONLY), fd)

    def __getattr__(self, name):
        return getattr(self._stream, name)


@contextlib.contextmanager
def guarded_streams():
    """Guard ``sys.stdout`` and ``sys.stderr`` while the block runs (see the module notes)."""
    out, err = sys.stdout, sys.stderr
    casadi = _DropCasadi()
    debug = bool(os.environ.get("LINCOULOMB_DEBUG"))
    sys.stdout = _Guarded(out, "stdout", terminal_text)
    sys.stderr = _Guarded(err, "stderr", (lambda text: text) if debug else casadi)
    try:
        yield
    finally:
        sys.stdout, sys.stderr = out, err
        held = casadi.drain()
        if held:
            with contextlib.suppress(OSError, ValueError):
                err.write(held)
