"""The deterministic planner P(s_0, M_d) of paper Alg. 1, with a cache of low-level calls.

Determinize the state (optionally knowing some attempts fail, or forbidding some),
solve the scheduling problem with the configured solver (warm-started from a
given schedule), and replay the schedule into a state-action trajectory.
Identical determinized problems are solved once.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from hindsched.core.domain import Attempt, Domain
from hindsched.core.schedule import Schedule
from hindsched.core.scheduling import SchedulingProblem, determinize
from hindsched.core.solver import Solver
from hindsched.core.state import State
from hindsched.core.trajectory import Trajectory, extract_trajectory

__all__ = ["Plan", "Planner"]


@dataclass(frozen=True)
class Plan:
    """A solved determinization: the problem, its schedule (absolute times), the trajectory."""

    problem: SchedulingProblem
    schedule: Schedule
    trajectory: Trajectory

    @property
    def makespan(self) -> int:
        """The makespan the trajectory reaches (absolute time)."""
        return self.trajectory.makespan


class Planner:
    """Solves determinizations of states for one domain and solver, caching results."""

    def __init__(self, domain: Domain, solver: Solver, time_limit_s: float | None = None) -> None:
        self.domain = domain
        self.solver = solver
        self.time_limit_s = time_limit_s
        self._cache: dict[SchedulingProblem, Schedule] = {}
        self.calls = 0
        self.hits = 0
        self.solve_time_s = 0.0

    def clear(self) -> None:
        """Forget cached schedules and counters."""
        self._cache.clear()
        self.calls = self.hits = 0
        self.solve_time_s = 0.0

    def plan(
        self,
        state: State,
        failing: Iterable[Attempt] = (),
        forbidden: Iterable[Attempt] = (),
        warm_start: Schedule | None = None,
    ) -> Plan | None:
        """The optimistic plan from ``state`` for this determinization, or None if the
        solver finds no schedule. ``warm_start`` is in absolute time."""
        failing = frozenset(failing)
        problem = determinize(state, self.domain, failing, forbidden)
        schedule = self._cache.get(problem)
        if schedule is None:
            hint = warm_start.shifted(-state.time) if warm_start is not None else None
            schedule = self.solver.solve(problem, hint, self.time_limit_s)
            self.calls += 1
            self.solve_time_s += schedule.wall_time_s
            self._cache[problem] = schedule
        else:
            self.hits += 1
        if not schedule.has_solution:
            return None
        trajectory = extract_trajectory(state, schedule, self.domain, failing)
        return Plan(problem, schedule.shifted(state.time), trajectory)

    @property
    def hit_rate(self) -> float:
        """Share of plan requests answered from the cache."""
        total = self.calls + self.hits
        return self.hits / total if total else 0.0
