"""Independent low-level calls in worker processes, with results identical to a serial run.

Each job solves one determinized problem with the search's solver; jobs are
mapped in submission order, so the caller integrates them in the same order as
a serial run would. With a deterministic solver (cpsat with ``workers: 1`` and a
work limit) the schedules are identical too. :meth:`SolvePool.solve_iter` hands
each schedule over as soon as it and those before it are there, so the caller
integrates the first plans while the workers still solve the others.

:meth:`SolvePool.speculate` starts a job nobody asked for yet on a worker that would
idle (a search that solves one call at a time in its own process guesses its next call):
a later :meth:`SolvePool.solve_iter` of the very same job (problem, warm start, limit)
takes that result instead of solving again. A job's answer does not depend on where or
when it is solved, so what the caller gets is the same with or without speculation; a
guess that is never asked for only costs the idle worker's time.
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

_KEPT = 8
"""Speculated jobs whose answers are kept until asked for (the oldest are dropped)."""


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


def _serial(
    solver: Solver, jobs: Sequence[Job], taken: dict[int, Future[Schedule]]
) -> Iterator[Schedule]:
    """Each job solved here when asked for, or a speculated one's answer taken."""
    for k, job in enumerate(jobs):
        future = taken.get(k)
        yield future.result() if future is not None else _solve(solver, job)


class SolvePool:
    """Solves batches of problems serially (``workers == 1``) or in a process pool."""

    def __init__(self, workers: int = 1) -> None:
        self.workers = workers
        self._executor: Executor | None = None
        # the solver is kept beside its guess, so that its id is not reused meanwhile
        self._speculated: dict[tuple[int, Job], tuple[Solver, Future[Schedule]]] = {}
        self.speculated = 0  # jobs started ahead of being asked for
        self.taken = 0  # of them, asked for later (their answers used)

    def _pool(self) -> Executor:
        if self._executor is None:
            # fork would copy OR-Tools' threads' state; a fresh interpreter is safe
            context = multiprocessing.get_context("spawn")
            self._executor = ProcessPoolExecutor(self.workers, mp_context=context)
        return self._executor

    def speculate(self, solver: Solver, job: Job) -> bool:
        """Start ``job`` on a worker before it is asked for, if a worker is free of other
        guesses (at most ``workers - 1`` run at once, so one is always left for the jobs
        asked for). Whether it was started."""
        if self.workers <= 1:
            return False
        key = (id(solver), job)
        if key in self._speculated:
            return False
        running = sum(not f.done() for _, f in self._speculated.values())
        if running >= self.workers - 1:
            return False
        while len(self._speculated) >= _KEPT:
            self._speculated.pop(next(iter(self._speculated)))[1].cancel()
        self._speculated[key] = (solver, self._pool().submit(_solve, solver, job))
        self.speculated += 1
        return True

    def _take(self, solver: Solver, job: Job) -> Future[Schedule] | None:
        kept = self._speculated.pop((id(solver), job), None)
        if kept is None or kept[1].cancelled():
            return None
        self.taken += 1
        return kept[1]

    def solve(self, solver: Solver, jobs: Sequence[Job]) -> list[Schedule]:
        """The schedules of ``jobs``, in order."""
        return list(self.solve_iter(solver, jobs))

    def solve_iter(self, solver: Solver, jobs: Sequence[Job]) -> Iterator[Schedule]:
        """The schedules of ``jobs``, in order, each as soon as it is there: in a pool all
        jobs are submitted at once (before this returns); serially each is solved when
        it is asked for."""
        taken: dict[int, Future[Schedule]] = {}
        if self._speculated:
            for k, job in enumerate(jobs):
                future = self._take(solver, job)
                if future is not None:
                    taken[k] = future
        if self.workers <= 1 or len(jobs) - len(taken) <= 1:
            return _serial(solver, jobs, taken)
        executor = self._pool()
        futures = [
            taken[k] if k in taken else executor.submit(_solve, solver, job)
            for k, job in enumerate(jobs)
        ]
        return _results(futures)

    def close(self) -> None:
        """Stop the worker processes."""
        self._speculated.clear()
        if self._executor is not None:
            self._executor.shutdown(wait=True, cancel_futures=True)
            self._executor = None
