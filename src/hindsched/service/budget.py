"""A ``next`` request's wall-clock budget, charged from the request's arrival.

A request with ``budget_s`` S is to be answered within S of its arrival. Its search
gets what is left of S once the request's own work so far is paid (waiting for the
cell, loading it, storing the previous decision's snapshot), less an allowance for
what follows the search's budget: the search's overrun (a solve that ends a little
after its limit, the statistics) and the service's work on the answer (the record,
storing it, validating and serialising the reply, writing it to the socket).

The allowance is measured, not guessed: every decision taken under a budget reports
its *lateness*, the time from the search's deadline — or from the search's end, when
it ended before its deadline (its call budget spent) — to the reply's last byte
handed to the server; the allowance is the largest lateness of the service's recent
decisions (``window``), or ``initial_s`` before there is any. A request whose budget
is spent before its search starts gives the search :data:`MIN_SEARCH_S`: its
quickest answer (the first solve, or a dispatching rule's schedule).
"""

from __future__ import annotations

import threading
from collections import deque

__all__ = ["MIN_SEARCH_S", "Lateness"]

MIN_SEARCH_S = 0.001
"""The least budget a search is given (``max_time_s`` must be positive)."""


class Lateness:
    """The measured allowance for the work after a search's budget (thread-safe)."""

    def __init__(self, initial_s: float = 0.05, window: int = 32) -> None:
        self.initial_s = initial_s
        self._seen: deque[float] = deque(maxlen=window)
        self._lock = threading.Lock()

    def observe(self, search_end: float, deadline: float, sent: float) -> None:
        """A decision's search ended at ``search_end`` (its deadline: ``deadline``) and its
        reply was handed over at ``sent`` (``time.perf_counter`` readings)."""
        with self._lock:
            self._seen.append(sent - min(search_end, deadline))

    @property
    def samples(self) -> tuple[float, ...]:
        """The lateness of the recent decisions, oldest first."""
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
