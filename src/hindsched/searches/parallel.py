"""Independent low-level calls in worker processes, with results identical to a serial run.

Each job solves one determinized problem with the search's solver; jobs are
mapped in submission order, so the caller integrates them in the same order as
a serial run would. With a deterministic solver (cpsat with ``workers: 1`` and a
work limit) the schedules are identical too. :meth:`SolvePool.solve_iter` hands
each schedule over as soon as it and those before it are there, so the caller
integrates the first plans while the workers still solve the others.
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Iterator, Sequence
from concurrent.futures import Executor, Future, ProcessPoolExecutor

from hindsched.core.schedule import Schedule
from hindsched.core.scheduling import SchedulingProblem
from hindsched.core.solver import Solver

__all__ = ["SolvePool"]

Job = tuple[SchedulingProblem, Schedule | None, float | None]


def _solve(solver: Solver, job: Job) -> Schedule:
    problem, hint, limit = job
    return solver.solve(problem, hint, limit)


def _results(futures: list[Future[Schedule]]) -> Iterator[Schedule]:
    try:
        for future in futures:
            yield future.result()
    finally:  # abandoned half-way (an error, or the caller stopped): drop what is queued
        for future in futures:
            future.cancel()


class SolvePool:
    """Solves batches of problems serially (``workers == 1``) or in a process pool."""

    def __init__(self, workers: int = 1) -> None:
        self.workers = workers
        self._executor: Executor | None = None

    def solve(self, solver: Solver, jobs: Sequence[Job]) -> list[Schedule]:
        """The schedules of ``jobs``, in order."""
        return list(self.solve_iter(solver, jobs))

    def solve_iter(self, solver: Solver, jobs: Sequence[Job]) -> Iterator[Schedule]:
        """The schedules of ``jobs``, in order, each as soon as it is there: in a pool all
        jobs are submitted at once (before this returns); serially each is solved when
        it is asked for."""
        if self.workers <= 1 or len(jobs) <= 1:
            return (_solve(solver, job) for job in jobs)
        if self._executor is None:
            # fork would copy OR-Tools' threads' state; a fresh interpreter is safe
            context = multiprocessing.get_context("spawn")
            self._executor = ProcessPoolExecutor(self.workers, mp_context=context)
        futures = [self._executor.submit(_solve, solver, job) for job in jobs]
        return _results(futures)

    def close(self) -> None:
        """Stop the worker processes."""
        if self._executor is not None:
            self._executor.shutdown(wait=True, cancel_futures=True)
            self._executor = None
