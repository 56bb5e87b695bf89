"""A progress bar for long reports: on a terminal only, silent under --quiet or when piped."""

import sys

__all__ = ["Progress"]


class Progress:
    """Count steps and draw ``[#####.....] 5/10 what`` on stderr.

    Parameters
    ----------
    total : int
        Number of steps.
    enabled : bool, optional
        Draw the bar; by default only when stderr is a terminal.
    """

    def __init__(self, total, enabled=None, stream=None):
        self.stream = stream or sys.stderr
        self.enabled = self.stream.isatty() if enabled is None else enabled
        self.total = max(1, total)
        self.done = 0

    def step(self, label):
        """Announce the step about to run."""
        if self.enabled:
            width = 30
            filled = int(width * self.done / self.total)
            self.stream.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {self.done}/{self.total} {label:<40}")
            self.stream.flush()
        self.done += 1

    def warn(self, message):
        """A warning on stderr (shown even when the bar is not)."""
        prefix = "\n" if self.enabled and self.done else ""
        self.stream.write(f"{prefix}lincoulomb report: warning: {message}\n")
        self.stream.flush()

    def close(self):
        if self.enabled:
            self.stream.write(f"\r[{'#' * 30}] {self.total}/{self.total} done{' ' * 36}\n")
            self.stream.flush()
