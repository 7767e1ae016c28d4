"""The clairvoyant bound of a scenario: the best makespan any policy could reach knowing
every draw in advance.

A policy executed against a scenario makes some attempts that the scenario's draws
fail (its *candidate* attempts) and avoids the others. Whatever it did, its
executed schedule is feasible for the deterministic problem that knows those
attempts fail (their contingency work added ahead of time, as mitigation does,
eq. 13) and forbids the avoided ones (eq. 14). Enumerating every way of making or
avoiding the candidate attempts — a redo created by a failure brings its own
candidates — and solving each determinization exactly gives a makespan no policy
can beat on that scenario, whatever it knows: a lower bound on the expected
makespan of every policy, and on how far any search can get ahead of reactive
replanning.

The bound is exact for domains where an attempt's failure is that attempt's own
outcome (``incapacitated``, problem files). Where failures are latent and show at a
later test (``failure_testing``), no attempt has a failing outcome of its own, so
the bound reduces to the failure-free optimum: still a lower bound, but a loose one.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

from hindsched.core.clairvoyance import Case
from hindsched.core.clairvoyance import clairvoyant_cases as cases_from
from hindsched.core.domain import Attempt, Domain, Scenario
from hindsched.core.errors import HindschedError
from hindsched.core.model import Problem
from hindsched.core.schedule import Status
from hindsched.core.scheduling import determinize
from hindsched.core.solver import Solver
from hindsched.core.state import State

__all__ = ["ClairvoyantBound", "clairvoyant_bound", "clairvoyant_cases"]


@dataclass(frozen=True)
class ClairvoyantBound:
    """The clairvoyant optimum of one scenario.

    ``lower_bound`` is proven (the least solver bound over all cases): no policy
    finishes this scenario sooner. ``makespan`` is the best clairvoyant schedule
    found; the two are equal when every case was solved to optimality."""

    makespan: int
    lower_bound: int
    failing: tuple[Attempt, ...]
    cases: int

    @property
    def optimal(self) -> bool:
        """Whether the bound is tight (every case proven)."""
        return self.makespan == self.lower_bound


def clairvoyant_cases(problem: Problem, domain: Domain, scenario: Scenario) -> Iterator[Case]:
    """Every way of making or avoiding the attempts ``scenario`` fails, from the initial
    state of ``problem`` (redos of failed attempts included)."""
    return cases_from(State.initial(problem), domain, scenario)


def clairvoyant_bound(
    problem: Problem,
    domain: Domain,
    solver: Solver,
    scenario: Scenario,
    time_limit_s: float | None = None,
) -> ClairvoyantBound:
    """Solve every case of ``scenario`` (see the module docstring) and keep the best."""
    root = State.initial(problem)
    best: tuple[int, tuple[Attempt, ...]] | None = None
    lower: int | None = None
    count = 0
    for failing, avoided in clairvoyant_cases(problem, domain, scenario):
        count += 1
        determinized = determinize(root, domain, failing, avoided)
        if determinized.infeasibility() is not None:
            continue  # an avoided attempt was the task's only way
        schedule = solver.solve(determinized, time_limit_s=time_limit_s)
        if schedule.status is Status.INFEASIBLE:
            continue
        if not schedule.has_solution or schedule.makespan is None:
            raise HindschedError(
                f"clairvoyant bound of {scenario.name}: {solver.name} found no schedule for "
                f"a case within its time limit"
            )
        if schedule.status is Status.OPTIMAL:
            bound = schedule.makespan
        else:
            bound = max(schedule.lower_bound or 0, determinized.lower_bound())
        lower = bound if lower is None else min(lower, bound)
        if best is None or schedule.makespan < best[0]:
            best = (schedule.makespan, tuple(sorted(failing)))
    if best is None or lower is None:
        raise HindschedError(f"clairvoyant bound of {scenario.name}: every case is infeasible")
    return ClairvoyantBound(best[0], lower, best[1], count)
