"""A ``next`` request's wall-clock budget, charged from the request's arrival.

A request with ``budget_s`` S is to be answered within S of its arrival. Its search
gets what is left of S once the request's own work so far is paid (waiting for the
cell, loading it, storing the previous decision's snapshot), less an allowance for
the service's work after the decision (the record, storing it, validating and
serialising the reply, writing it to the socket). The search keeps its own budget
(``max_time_s``: each search's deadline logic).

The allowance is measured, not guessed: every decision taken under a budget reports
its *tail*, the time from the search's return to the reply's last byte handed to the
server; the allowance is the largest tail of the service's recent decisions
(``window``), or ``initial_s`` before there is any. (Not the lateness after the
search's deadline: a search given almost nothing overruns by its least work, and an
allowance grown from that would leave the next searches almost nothing in turn.) A
request whose budget is spent before its search starts gives the search
:data:`MIN_SEARCH_S`: its quickest answer (the first solve, or a dispatching rule's schedule).
"""

from __future__ import annotations

import threading
from collections import deque

__all__ = ["MIN_SEARCH_S", "Lateness"]

MIN_SEARCH_S = 0.001
"""The least budget a search is given (``max_time_s`` must be positive)."""


class Lateness:
    """The measured allowance for the service's work after a decision (thread-safe)."""

    def __init__(self, initial_s: float = 0.05, window: int = 32) -> None:
        self.initial_s = initial_s
        self._seen: deque[float] = deque(maxlen=window)
        self._lock = threading.Lock()

    def observe(self, search_end: float, sent: float) -> None:
        """A decision's search returned at ``search_end`` and its reply was handed over at
        ``sent`` (``time.perf_counter`` readings)."""
        with self._lock:
            self._seen.append(sent - search_end)

    @property
    def samples(self) -> tuple[float, ...]:
        """The tails of the recent decisions, oldest first."""
        with self._lock:
            return tuple(self._seen)

    def allowance(self) -> float:
        """Seconds kept back from a search for what follows it."""
        with self._lock:
            seen = list(self._seen)
        return max(0.0, *seen) if seen else self.initial_s

    def search_budget(self, budget_s: float, spent_s: float) -> float:
        """The budget a search gets out of a request's ``budget_s`` once ``spent_s`` of it
        has been used."""
        return max(MIN_SEARCH_S, budget_s - spent_s - self.allowance())
