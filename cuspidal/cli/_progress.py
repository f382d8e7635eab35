"""A text progress bar for the command line: items done, elapsed time and ETA, on stderr."""

from __future__ import annotations

import sys
import time
from typing import TextIO

__all__ = ["ProgressBar", "format_seconds"]


def format_seconds(s: float) -> str:
    if s != s or s == float("inf"):
        return "?"
    s = int(round(s))
    return f"{s // 60}:{s % 60:02d}" if s < 3600 else f"{s // 3600}:{s % 3600 // 60:02d}:{s % 60:02d}"


class ProgressBar:
    """``label |#####.....| done/total unit  pct  elapsed m:ss  ETA m:ss``.

    On a terminal the line is redrawn in place (at most every ``interval`` s);
    otherwise a line is written at each tenth of the work and at the end. The
    ETA extrapolates the rate of the items done in this run (items found
    already done, e.g. cached chunks, do not count towards the rate).
    """

    def __init__(self, label: str, total: int, done: int = 0, unit: str = "chunks",
                 stream: TextIO | None = None, enabled: bool = True, interval: float = 0.2, width: int = 28):
        self.label, self.total, self.unit = label, int(total), unit
        self.done = self.start_done = int(done)
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.interval, self.width = interval, width
        self.t0 = time.perf_counter()
        self._last_draw = -1.0
        self._last_tenth = -1
        self._closed = False
        self._draw(force=True)

    def line(self) -> str:
        elapsed = time.perf_counter() - self.t0
        frac = self.done / self.total if self.total else 1.0
        fill = int(round(frac * self.width))
        ran = self.done - self.start_done
        left = self.total - self.done
        eta = 0.0 if left == 0 else (elapsed / ran * left if ran > 0 else float("nan"))
        return (f"{self.label} |{'#' * fill}{'.' * (self.width - fill)}| {self.done}/{self.total} {self.unit} "
                f"{frac:4.0%}  elapsed {format_seconds(elapsed)}  ETA {format_seconds(eta)}")

    def _draw(self, force: bool = False) -> None:
        if not self.enabled:
            return
        now = time.perf_counter()
        if self.tty:
            if force or now - self._last_draw >= self.interval:
                self.stream.write("\r" + self.line() + "\x1b[K")
                self.stream.flush()
                self._last_draw = now
        else:
            tenth = int(10 * self.done / self.total) if self.total else 10
            if force or tenth > self._last_tenth:
                self.stream.write(self.line() + "\n")
                self.stream.flush()
                self._last_tenth = tenth

    def advance(self, n: int = 1) -> None:
        self.done = min(self.total, self.done + n)
        self._draw(force=self.done == self.total and not self.tty)

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        if self.enabled:
            if self.tty:
                self.stream.write("\r" + self.line() + "\x1b[K\n")
            elif self._last_tenth < 10 or self.done < self.total:
                self.stream.write(self.line() + "\n")
            self.stream.flush()
