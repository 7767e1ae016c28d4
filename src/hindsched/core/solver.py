"""The low-level solver interface: a determinized problem in, a schedule out.

A solver plugin subclasses :class:`Solver`, names itself, declares its options
model and implements :meth:`Solver._solve`. The base class handles what every
solver would otherwise repeat: empty and obviously infeasible problems, the
wall-clock timing, and a check that warm starts are never worse than given.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from typing import Any, ClassVar

from pydantic import Field

from hindsched.core.errors import SolverUnavailableError
from hindsched.core.options import PluginOptions, coerce_options
from hindsched.core.schedule import Schedule, Status, check_schedule, left_shift
from hindsched.core.scheduling import SchedulingProblem

__all__ = ["Solver", "SolverOptions"]


class SolverOptions(PluginOptions):
    """Options every solver takes."""

    time_limit_s: float = Field(default=10.0, gt=0, description="wall-clock limit per solve")
    seed: int = Field(default=0, ge=0, description="random seed of the solver")


class Solver:
    """Base class of low-level solver plugins."""

    name: ClassVar[str] = ""
    Options: ClassVar[type[SolverOptions]] = SolverOptions
    requires: ClassVar[str | None] = None
    """The pip extra that installs this solver's backend, when it is optional."""

    def __init__(self, options: SolverOptions | Mapping[str, Any] | None = None) -> None:
        self.options = coerce_options(self.Options, options, f"solver {self.name}")

    @classmethod
    def available(cls) -> bool:
        """Whether the backend can run here."""
        return True

    @classmethod
    def ensure_available(cls) -> None:
        """Raise a clear error, naming the extra to install, if the backend is missing."""
        if not cls.available():
            hint = f" (pip install 'hindsched[{cls.requires}]')" if cls.requires else ""
            raise SolverUnavailableError(f"solver {cls.name} is not installed{hint}")

    def with_options(self, **changes: Any) -> Solver:
        """The same solver with some options changed."""
        data = self.options.model_dump()
        data.update(changes)
        return type(self)(data)

    def solve(
        self,
        problem: SchedulingProblem,
        warm_start: Schedule | None = None,
        time_limit_s: float | None = None,
    ) -> Schedule:
        """The best schedule found for ``problem`` within the time limit, left-shifted.

        ``warm_start`` (a schedule of this problem, possibly partial) seeds the
        search; the result is never worse than a complete, valid warm start.
        """
        began = time.perf_counter()
        if not problem.tasks:
            return Schedule(Status.OPTIMAL, (), 0, 0, self.name, time.perf_counter() - began)
        reason = problem.infeasibility()
        if reason is not None:
            return Schedule(
                Status.INFEASIBLE, solver=self.name, wall_time_s=time.perf_counter() - began
            )
        limit = self.options.time_limit_s if time_limit_s is None else time_limit_s
        result = left_shift(problem, self._solve(problem, warm_start, limit))
        if warm_start is not None and _usable(problem, warm_start):
            given = Schedule.from_assignments(
                Status.FEASIBLE, warm_start.assignments, result.lower_bound, self.name
            )
            if not result.has_solution or (result.makespan or 0) > (given.makespan or 0):
                result = given
        return _timed(result, self.name, time.perf_counter() - began)

    def makespan(self, problem: SchedulingProblem, time_limit_s: float | None = None) -> int | None:
        """The makespan of :meth:`solve`'s schedule of ``problem`` (None when it has none).
        Estimators call this thousands of times per decision; a solver that can tell it
        without building the schedule overrides it (the same number)."""
        schedule = self.solve(problem, None, time_limit_s)
        return schedule.makespan if schedule.has_solution else None

    def _solve(
        self, problem: SchedulingProblem, warm_start: Schedule | None, time_limit_s: float
    ) -> Schedule:
        raise NotImplementedError


def _usable(problem: SchedulingProblem, schedule: Schedule) -> bool:
    return schedule.has_solution and not check_schedule(problem, schedule)


def _timed(result: Schedule, name: str, wall: float) -> Schedule:
    return Schedule(
        result.status, result.assignments, result.makespan, result.lower_bound, name, wall
    )
