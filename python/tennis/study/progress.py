"""A text progress bar: runs done, failed and remaining, with rate and ETA.

On a terminal the bar is redrawn in place after every finished run; on anything else
(a log file, CI) a plain line is printed at most every `interval_s` seconds and at the
end. The ETA is the remaining count over the rate of the runs finished since start.
"""

from __future__ import annotations

import sys
import time
from typing import TextIO


def progress_line(*, total: int, done: int, failed: int, elapsed_s: float, finished_now: int, width: int = 24) -> str:
    """The bar text. finished_now: runs finished since this process started (for the rate)."""
    left = max(total - done - failed, 0)
    filled = 0 if total == 0 else round(width * (done + failed) / total)
    bar = "#" * filled + "-" * (width - filled)
    rate = finished_now / elapsed_s if finished_now > 0 and elapsed_s > 0 else None
    speed = "-- runs/min" if rate is None else f"{rate * 60:.1f} runs/min"
    if left == 0:
        eta = "0:00:00"
    else:
        eta = "--:--:--" if rate is None else _clock(left / rate)
    return f"[{bar}] {done} done, {failed} failed, {left} left | {speed} | ETA {eta}"


class Progress:
    """Counts finished runs and shows the bar on stream (stderr by default)."""

    def __init__(
        self,
        total: int,
        *,
        done: int = 0,
        failed: int = 0,
        stream: TextIO | None = None,
        enabled: bool = True,
        interval_s: float = 10.0,
    ):
        self.total = total
        self.done = done
        self.failed = failed
        self.finished_now = 0
        self.stream = sys.stderr if stream is None else stream
        self.enabled = enabled
        self.interval_s = interval_s
        self._t0 = time.monotonic()
        self._last_print = -float("inf")
        self._tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self._show(force=True)

    def update(self, status: str) -> None:
        """Count one finished run: status "done" or "failed"."""
        if status == "done":
            self.done += 1
        else:
            self.failed += 1
        self.finished_now += 1
        self._show(force=False)

    def close(self) -> None:
        self._show(force=True, final=True)

    def line(self) -> str:
        return progress_line(
            total=self.total,
            done=self.done,
            failed=self.failed,
            elapsed_s=time.monotonic() - self._t0,
            finished_now=self.finished_now,
        )

    def _show(self, *, force: bool, final: bool = False) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        if self._tty:
            self.stream.write("\r" + self.line() + ("\n" if final else ""))
        elif force or now - self._last_print >= self.interval_s:
            self.stream.write(self.line() + "\n")
            self._last_print = now
        self.stream.flush()


def _clock(seconds: float) -> str:
    seconds = int(round(seconds))
    return f"{seconds // 3600}:{seconds // 60 % 60:02d}:{seconds % 60:02d}"
