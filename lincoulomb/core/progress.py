"""Progress bars for long commands (tqdm): on a terminal only, silent under ``--quiet`` or when piped.

A `Progress` counts steps; library functions that run long studies take an
optional ``progress`` callable and call it with a label before each step, so a
bar (or nothing) can follow them without the library knowing about terminals.
"""

import sys

from .text import one_line

__all__ = ["Progress", "NO_PROGRESS"]


class Progress:
    """A tqdm bar of ``total`` steps on ``stream`` (stderr), shown only where ``enabled`` (a terminal by default).

    Call it (or `step`) with a label before each step; `warn` prints a line above
    the bar (also when the bar is hidden); `close` ends it. Labels and warnings are
    printed as `lincoulomb.core.text.one_line` escapes them (a file name cannot drive
    the terminal).
    """

    def __init__(self, total, enabled=None, stream=None, desc=None):
        self.stream = stream or sys.stderr
        self.enabled = bool(self.stream.isatty()) if enabled is None else bool(enabled)
        self.total = max(1, int(total))
        self.done = 0
        self._bar = None
        if self.enabled:
            from tqdm import tqdm

            self._bar = tqdm(total=self.total, file=self.stream, desc=None if desc is None else one_line(desc),
                             leave=False, dynamic_ncols=True, bar_format="{l_bar}{bar}| {n_fmt}/{total_fmt} {postfix}")

    def step(self, label):
        """Announce the step about to run."""
        if self._bar is not None:
            if self.done:
                self._bar.update(1)
            self._bar.set_postfix_str(one_line(label))
        self.done += 1

    __call__ = step

    def warn(self, message, prefix="lincoulomb report"):
        """A warning line on the stream, above the bar."""
        text = f"{prefix}: warning: {one_line(message)}"
        if self._bar is not None:
            self._bar.write(text, file=self.stream)
        else:
            print(text, file=self.stream)

    def close(self):
        if self._bar is not None:
            self._bar.update(self.total - self._bar.n)
            self._bar.close()
            self._bar = None


def _nothing(label):
    pass


#: A progress callback that does nothing.
NO_PROGRESS = _nothing
