"""Independent low-level calls in worker processes, with results identical to a serial run.

Each job solves one determinized problem with the search's solver; jobs are
mapped in submission order, so the caller integrates them in the same order as
a serial run would. With a deterministic solver (cpsat with ``workers: 1`` and a
work limit) the schedules are identical too.
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Sequence
from concurrent.futures import Executor, ProcessPoolExecutor

from hindsched.core.schedule import Schedule
from hindsched.core.scheduling import SchedulingProblem
from hindsched.core.solver import Solver

__all__ = ["SolvePool"]

Job = tuple[SchedulingProblem, Schedule | None, float | None]


def _solve(solver: Solver, job: Job) -> Schedule:
    problem, hint, limit = job
    return solver.solve(problem, hint, limit)


class SolvePool:
    """Solves batches of problems serially (``workers == 1``) or in a process pool."""

    def __init__(self, workers: int = 1) -> None:
        self.workers = workers
        self._executor: Executor | None = None

    def solve(self, solver: Solver, jobs: Sequence[Job]) -> list[Schedule]:
        """The schedules of ``jobs``, in order."""
        if self.workers <= 1 or len(jobs) <= 1:
            return [_solve(solver, job) for job in jobs]
        if self._executor is None:
            # fork would copy OR-Tools' threads' state; a fresh interpreter is safe
            context = multiprocessing.get_context("spawn")
            self._executor = ProcessPoolExecutor(self.workers, mp_context=context)
        return list(self._executor.map(_solve, [solver] * len(jobs), jobs))

    def close(self) -> None:
        """Stop the worker processes."""
        if self._executor is not None:
            self._executor.shutdown(wait=True, cancel_futures=True)
            self._executor = None
