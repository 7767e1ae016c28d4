"""The deterministic planner P(s_0, M_d) of paper Alg. 1, with a cache of low-level calls.

Determinize the state (optionally knowing some attempts fail, or forbidding some),
solve the scheduling problem with the configured solver (warm-started from a
given schedule), and replay the schedule into a state-action trajectory.
Identical determinized problems are solved once.

Under a decision's deadline (anytime searches, issue 13) a batch of calls shares the
time left (:func:`time_share`, the one rule every search uses), and the dispatching
rule's plan can stand in for a first call that found nothing in its time.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass
from typing import cast

from hindsched.core.domain import Attempt, Domain
from hindsched.core.plugins import get_plugin
from hindsched.core.schedule import Schedule, Status
from hindsched.core.scheduling import SchedulingProblem, determinize
from hindsched.core.solver import Solver
from hindsched.core.state import State
from hindsched.core.trajectory import Trajectory, extract_trajectory
from hindsched.searches.parallel import SolvePool

__all__ = ["KeptPlanner", "Plan", "Planner", "Request", "time_share"]


def time_share(
    deadline: float,
    calls: int,
    workers: int = 1,
    own_limit_s: float | None = None,
    reserve_s: float = 0.0,
    min_limit_s: float = 0.01,
) -> float:
    """The time limit of each of ``calls`` independent calls that must end by ``deadline``
    (a ``time.perf_counter()`` time): they run one after another on each of ``workers``,
    and share the time left less ``reserve_s``; ``min_limit_s`` at least, and never more
    than the caller's own limit."""
    rounds = max(1, -(-calls // max(1, workers)))
    share = max(min_limit_s, (deadline - time.perf_counter() - reserve_s) / rounds)
    return share if own_limit_s is None else min(own_limit_s, share)


@dataclass(frozen=True)
class Request:
    """One determinization to plan: from ``state``, knowing ``failing`` attempts fail,
    without the ``forbidden`` ones, warm-started from ``warm_start`` (absolute time)."""

    state: State
    failing: frozenset[Attempt] = frozenset()
    forbidden: frozenset[Attempt] = frozenset()
    warm_start: Schedule | None = None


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

    def __init__(
        self,
        domain: Domain,
        solver: Solver,
        time_limit_s: float | None = None,
        pool: SolvePool | None = None,
    ) -> None:
        self.domain = domain
        self.pool = pool or SolvePool(1)
        self.solver = solver
        self.time_limit_s = time_limit_s
        self._cache: dict[SchedulingProblem, Schedule] = {}
        # the limit of cached schedules a deadline cut short (not optimal, solved with
        # less time than the solver's own): a later request that has more time solves
        # again, warm-started from the cut schedule
        self._cut: dict[SchedulingProblem, float] = {}
        self._makespans: dict[SchedulingProblem, int | None] = {}  # of :meth:`makespan`
        self.calls = 0
        self.hits = 0
        self.solve_time_s = 0.0
        self.last_limit_s: float | None = None  # each call's limit in the last plan_many
        self.fallbacks = 0  # plans the dispatching rule made (nothing from the solver in time)

    def clear(self) -> None:
        """Forget cached schedules and counters."""
        self._cache.clear()
        self._cut.clear()
        self._makespans.clear()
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
        return self.plan_many(
            [Request(state, frozenset(failing), frozenset(forbidden), warm_start)]
        )[0]

    def plan_many(
        self,
        requests: Sequence[Request],
        deadline: float | None = None,
        reserve_s: float = 0.0,
        min_limit_s: float = 0.01,
        fallback: bool = False,
    ) -> list[Plan | None]:
        """Plans for several independent requests; uncached problems are solved by the
        pool (in parallel when it has workers), results in request order.

        Under ``deadline`` the calls share the time left less ``reserve_s``
        (:func:`time_share`; the limit they got is ``last_limit_s``), so that the batch
        ends by then but for its overheads; with ``fallback``, a first request the solver
        has no plan for in that time gets the dispatching rule's plan (counted in
        ``fallbacks``)."""
        return list(self.plan_iter(requests, deadline, reserve_s, min_limit_s, fallback))

    def plan_iter(
        self,
        requests: Sequence[Request],
        deadline: float | None = None,
        reserve_s: float = 0.0,
        min_limit_s: float = 0.01,
        fallback: bool = False,
    ) -> Iterator[Plan | None]:
        """:meth:`plan_many`'s plans one by one, each as soon as it is solved: the calls
        are made (and ``last_limit_s`` set) before this returns, so a caller integrating
        the first plans does it while the pool's workers solve the others. The same plans
        in the same order as :meth:`plan_many`; the caller takes them all."""
        if deadline is None or not requests:
            return self._plan_iter(requests, self.time_limit_s)
        self.last_limit_s = time_share(
            deadline, len(requests), self.pool.workers, self.time_limit_s, reserve_s, min_limit_s
        )
        plans = self._plan_iter(requests, self.last_limit_s)
        return self._with_fallback(plans, requests[0]) if fallback else plans

    def _with_fallback(self, plans: Iterator[Plan | None], first: Request) -> Iterator[Plan | None]:
        plan = next(plans)
        if plan is None:
            plan = self.dispatch_plan(first)
            self.fallbacks += plan is not None
        yield plan
        yield from plans

    def dispatch_plan(self, request: Request) -> Plan | None:
        """The dispatching rule's plan for ``request`` (what stands in when the solver has
        nothing in the time a decision leaves)."""
        dispatch = Planner(self.domain, get_plugin("solver", "dispatch")({}))
        return dispatch.plan_many([request])[0]

    def _lookup(
        self, problem: SchedulingProblem, limit: float | None
    ) -> tuple[Schedule | None, bool]:
        """The cached schedule of ``problem`` (None if there is none), and whether it
        answers a call of ``limit`` seconds: no deadline cut it to less than half of
        ``limit`` (a call with at least twice the time solves again). One hash of the
        problem when nothing was ever cut."""
        schedule = self._cache.get(problem)
        if schedule is None:
            return None, False
        if not self._cut:
            return schedule, True
        cut = self._cut.get(problem)
        return schedule, cut is None or (limit is not None and limit < _RESOLVE_FACTOR * cut)

    def _store(
        self,
        problem: SchedulingProblem,
        schedule: Schedule,
        earlier: Schedule | None,
        limit: float | None,
    ) -> Schedule:
        """Cache a new answer (or ``earlier``, the cut one it replaces, if that is better);
        a limit below the solver's own is a deadline's, so a non-optimal answer to it is
        marked cut short."""
        self.calls += 1
        if earlier is not None and _better(earlier, schedule):
            schedule = earlier
        self._cache[problem] = schedule
        cuts = limit is not None and (self.time_limit_s is None or limit < self.time_limit_s)
        if cuts and schedule.status != Status.OPTIMAL:
            self._cut[problem] = max(limit, self._cut.get(problem, 0.0))
        elif self._cut:
            self._cut.pop(problem, None)
        return schedule

    def _plan_iter(self, requests: Sequence[Request], limit: float | None) -> Iterator[Plan | None]:
        problems = [determinize(r.state, self.domain, r.failing, r.forbidden) for r in requests]
        jobs: dict[SchedulingProblem, tuple[Schedule | None, Schedule | None]] = {}
        for r, problem in zip(requests, problems, strict=True):
            if problem in jobs:
                self.hits += 1
                continue
            earlier, fresh = self._lookup(problem, limit)
            if fresh:
                self.hits += 1
                continue
            hint = r.warm_start.shifted(-r.state.time) if r.warm_start is not None else None
            jobs[problem] = (earlier, _start(earlier, hint))
        batch = [(p, hint, limit) for p, (_, hint) in jobs.items()]
        solved = self.pool.solve_iter(self.solver, batch) if batch else iter(())
        return self._collect(requests, problems, jobs, solved, limit)

    def _collect(
        self,
        requests: Sequence[Request],
        problems: list[SchedulingProblem],
        jobs: dict[SchedulingProblem, tuple[Schedule | None, Schedule | None]],
        solved: Iterator[Schedule],
        limit: float | None,
    ) -> Iterator[Plan | None]:
        """The plans in request order; a job's schedule is taken from ``solved`` (in job
        order, which is the order of first requests) when its first request comes."""
        for r, problem in zip(requests, problems, strict=True):
            job = jobs.pop(problem, None)
            if job is not None:
                schedule = next(solved)
                self.solve_time_s += schedule.wall_time_s
                schedule = self._store(problem, schedule, job[0], limit)
            else:
                schedule = self._cache[problem]
            if not schedule.has_solution:
                yield None
                continue
            trajectory = extract_trajectory(r.state, schedule, self.domain, r.failing)
            yield Plan(problem, schedule.shifted(r.state.time), trajectory)

    def makespan(self, state: State) -> float | None:
        """The optimistic makespan from ``state`` (absolute time), without a trajectory: a
        plan's schedule when one is cached, else the solver's
        :meth:`~hindsched.core.solver.Solver.makespan` (no schedule is built: the
        estimator's hot path), cached apart from the plans."""
        problem = determinize(state, self.domain)
        known = self._makespans.get(problem, _UNSOLVED)  # one hash of the problem on a hit
        if known is not _UNSOLVED:
            self.hits += 1
            value = cast("int | None", known)
        else:
            schedule, fresh = self._lookup(problem, self.time_limit_s)
            if fresh:
                self.hits += 1
            elif schedule is not None:  # cut short by a deadline: solve again, warm-started
                solved = self.solver.solve(problem, _start(schedule, None), self.time_limit_s)
                schedule = self._store(problem, solved, schedule, self.time_limit_s)
            else:
                self.calls += 1
                value = self._makespans[problem] = self.solver.makespan(problem, self.time_limit_s)
            if schedule is not None:
                value = schedule.makespan if schedule.has_solution else None
        return None if value is None else float(state.time + value)

    @property
    def hit_rate(self) -> float:
        """Share of plan requests answered from the cache."""
        total = self.calls + self.hits
        return self.hits / total if total else 0.0


_UNSOLVED = object()  # no makespan is cached for a problem
_RESOLVE_FACTOR = 2.0  # a cut schedule is solved again by a call with this much more time


class KeptPlanner:
    """One planner a search keeps while the objects it was made for stay the same.

    ``get(make, domain, solver)`` returns the kept planner if it was made for these very
    objects (compared by identity, as a run's domain and solver are), else a new one from
    ``make``; its cache and counters then start afresh. ``hold`` keeps a planner made
    elsewhere (one a caller shares) for the objects given."""

    def __init__(self) -> None:
        self.planner: Planner | None = None
        self.key: tuple[object, ...] = ()

    def get(self, make: Callable[[], Planner], *key: object) -> Planner:
        same = len(key) == len(self.key) and all(a is b for a, b in zip(key, self.key, strict=True))
        if self.planner is None or not same:
            self.hold(make(), *key)
        return self.planner  # type: ignore[return-value]

    def hold(self, planner: Planner, *key: object) -> None:
        self.planner, self.key = planner, key


def _start(earlier: Schedule | None, hint: Schedule | None) -> Schedule | None:
    """A new call's warm start: the cut-short schedule it replaces, else ``hint``."""
    return earlier if earlier is not None and earlier.has_solution else hint


def _better(a: Schedule, b: Schedule) -> bool:
    """Whether schedule ``a`` is strictly better than ``b`` (a solution, or a shorter one)."""
    if not a.has_solution or a.makespan is None:
        return False
    return not b.has_solution or b.makespan is None or a.makespan < b.makespan
