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

An attempt is a candidate when the scenario fails it: its own outcome is a failure
(``incapacitated``, problem files), or — for a domain with a ``fails_in(state, task,
agent, scenario)`` method — it fails latently. In ``failure_testing`` (Sec. III-D) a
failing attempt ends normally and shows at its covering test; knowing the draws, its
rework, reassembly copy and re-test are anticipated after that test (the domain's
``anticipate``, the mitigation of eq. 13), or the attempt is handed to an agent whose
draw passes (eq. 14). A reassembly copy has its own draw, so it brings its own
candidates, like a redo.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from dataclasses import dataclass

from hindsched.core.domain import Attempt, Domain, Scenario
from hindsched.core.errors import HindschedError
from hindsched.core.model import Problem
from hindsched.core.schedule import Status
from hindsched.core.scheduling import determinize
from hindsched.core.solver import Solver
from hindsched.core.state import State

__all__ = [
    "BoundTimeLimit",
    "ClairvoyantBound",
    "clairvoyant_bound",
    "clairvoyant_cases",
    "fails",
]

Case = tuple[frozenset[Attempt], frozenset[Attempt]]
"""A way to meet a scenario: the candidate attempts made (they fail), those avoided."""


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
    avoided: tuple[Attempt, ...] = ()
    """The failing attempts the best clairvoyant schedule avoids (where prevention pays)."""

    @property
    def optimal(self) -> bool:
        """Whether the bound is tight (every case proven)."""
        return self.makespan == self.lower_bound


def clairvoyant_cases(problem: Problem, domain: Domain, scenario: Scenario) -> Iterator[Case]:
    """Every way of making or avoiding the attempts ``scenario`` fails, from the initial
    state of ``problem`` (redos of failed attempts included)."""
    root = State.initial(problem)
    stack: list[Case] = [(frozenset(), frozenset())]
    while stack:
        failing, avoided = stack.pop()
        pending = _first_candidate(root, domain, scenario, failing, avoided)
        if pending is None:
            yield failing, avoided
            continue
        stack.append((failing, avoided | {pending}))
        stack.append((failing | {pending}, avoided))


def _first_candidate(
    root: State,
    domain: Domain,
    scenario: Scenario,
    failing: frozenset[Attempt],
    avoided: frozenset[Attempt],
) -> Attempt | None:
    """The first attempt, in problem order, that the scenario fails and the case has not
    decided; tasks pinned to a failing attempt are decided."""
    state = root.with_problem(domain.anticipate(root, failing)) if failing else root
    pinned = {task for task, _ in failing}
    for task in state.problem.tasks:
        if task.id in pinned:
            continue
        for agent in task.durations:
            attempt = (task.id, agent)
            if attempt in avoided:
                continue
            if fails(domain, state, task.id, agent, scenario):
                return attempt
    return None


def fails(domain: Domain, state: State, task: str, agent: str, scenario: Scenario) -> bool:
    """Whether ``scenario`` fails ``agent`` doing ``task``: latently, if the domain says so
    (``fails_in``), else by the attempt's own outcome."""
    latent = getattr(domain, "fails_in", None)
    if latent is not None:
        return bool(latent(state, task, agent, scenario))
    return not domain.realize(state, task, agent, scenario).nominal


class BoundTimeLimit(HindschedError):
    """Solving every case of a scenario took longer than the budget given."""


def clairvoyant_bound(
    problem: Problem,
    domain: Domain,
    solver: Solver,
    scenario: Scenario,
    time_limit_s: float | None = None,
    budget_s: float | None = None,
) -> ClairvoyantBound:
    """Solve every case of ``scenario`` (see the module docstring) and keep the best;
    ``time_limit_s`` limits each solve, ``budget_s`` all of them together (wall clock: past
    it, :class:`BoundTimeLimit` is raised rather than a weaker bound returned)."""
    root = State.initial(problem)
    deadline = None if budget_s is None else time.perf_counter() + budget_s
    best: tuple[int, tuple[Attempt, ...], tuple[Attempt, ...]] | None = None
    lower: int | None = None
    count = 0
    for failing, avoided in clairvoyant_cases(problem, domain, scenario):
        count += 1
        determinized = determinize(root, domain, failing, avoided)
        if determinized.infeasibility() is not None:
            continue  # an avoided attempt was the task's only way
        if best is not None and determinized.lower_bound() >= best[0]:
            continue  # cannot beat the best case: its own bound is no lower than ``lower``
        limit = time_limit_s
        if deadline is not None:
            left = deadline - time.perf_counter()
            if left <= 0:
                raise BoundTimeLimit(_over(scenario, budget_s, count))
            limit = left if limit is None else min(limit, left)
        schedule = solver.solve(determinized, time_limit_s=limit)
        if deadline is not None and time.perf_counter() > deadline:
            raise BoundTimeLimit(_over(scenario, budget_s, count))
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
            best = (schedule.makespan, tuple(sorted(failing)), tuple(sorted(avoided)))
    if best is None or lower is None:
        raise HindschedError(f"clairvoyant bound of {scenario.name}: every case is infeasible")
    return ClairvoyantBound(best[0], lower, best[1], count, best[2])


def _over(scenario: Scenario, budget_s: float | None, count: int) -> str:
    return (
        f"clairvoyant bound of {scenario.name or scenario.seed}: over its time limit of "
        f"{budget_s:g} s after {count} case(s)"
    )
