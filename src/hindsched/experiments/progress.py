"""Progress over runs: a bar with an ETA on a terminal, plain lines otherwise."""

from __future__ import annotations

import sys
import time
from typing import IO, Any

__all__ = ["Progress"]


class Progress:
    """Counts finished runs and shows the rate and the time left."""

    def __init__(
        self, total: int, done: int = 0, stream: IO[str] | None = None, quiet: bool = False
    ) -> None:
        self.total = total
        self.done = done
        self.first = done
        self.stream = stream or sys.stderr
        self.tty = self.stream.isatty()
        self.quiet = quiet
        self.began = time.monotonic()

    def update(self, row: dict[str, Any], what: str | None = None) -> None:
        """One more run finished (``what`` describes it; default: a simulated run)."""
        self.done += 1
        if self.quiet:
            return
        if what is None:
            what = (
                f"{row['case']} {row['method']} run {row['run']}: makespan {row['makespan']}, "
                f"{row['n_failures']} failure(s)"
            )
        if self.tty:
            width = 24
            filled = int(width * self.done / max(self.total, 1))
            bar = "#" * filled + "-" * (width - filled)
            self.stream.write(f"\r[{bar}] {self.done}/{self.total} ETA {self.eta()}  {what}\033[K")
            if self.done == self.total:
                self.stream.write("\n")
        else:
            self.stream.write(f"{self.done}/{self.total} (ETA {self.eta()}) {what}\n")
        self.stream.flush()

    def eta(self) -> str:
        """Time left at the rate of this session's runs."""
        finished = self.done - self.first
        if finished <= 0:
            return "?"
        left = (self.total - self.done) * (time.monotonic() - self.began) / finished
        minutes, seconds = divmod(int(left), 60)
        hours, minutes = divmod(minutes, 60)
        return f"{hours}h{minutes:02d}m" if hours else f"{minutes}m{seconds:02d}s"
