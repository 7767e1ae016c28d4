"""Discrete-event execution of a search against a scenario (interleaved planning and execution).

At every decision epoch where an idle agent could start a ready task, the
search is called on the current state and its joint action is checked and
started; each started task's outcome is drawn from the scenario (common random
numbers) through the domain, and the clock moves to the next end, where the
domain's contingency function applies. Planning time does not advance
simulated time. The search never sees the drawn outcomes. A search decides with
automatic garbage collection held off (:mod:`hindsched.core.collection`); the
collection due meanwhile runs after the decision, and its seconds are the decision's
``collection_s`` stat.
"""

from __future__ import annotations

import itertools
import time
from dataclasses import asdict, dataclass, field
from typing import Any

from hindsched.core import collection
from hindsched.core.domain import Domain, Outcome, Scenario
from hindsched.core.dynamics import Event, apply_action, complete, make_action
from hindsched.core.errors import InvalidActionError
from hindsched.core.model import Problem
from hindsched.core.search import Search
from hindsched.core.solver import Solver
from hindsched.core.state import State

__all__ = ["ExecutedTask", "Failure", "RunResult", "check_execution", "simulate"]


@dataclass(frozen=True)
class ExecutedTask:
    """A task as it was executed (one bar of a Gantt chart)."""

    task: str
    agent: str
    start: int
    end: int
    outcome: str
    kind: str


@dataclass(frozen=True)
class Failure:
    """A contingency outcome that happened."""

    task: str
    agent: str
    time: int
    outcome: str
    culprits: tuple[tuple[str, str], ...]


@dataclass
class RunResult:
    """One simulated run: makespan, failures, contingency tasks, decisions, planning times
    and the executed schedule."""

    makespan: int
    failures: list[Failure] = field(default_factory=list)
    contingency_tasks: list[str] = field(default_factory=list)
    decisions: int = 0
    planning_time_s: list[float] = field(default_factory=list)
    schedule: list[ExecutedTask] = field(default_factory=list)
    stats: list[dict[str, Any]] = field(default_factory=list)
    releases: list[tuple[str, str, int]] = field(default_factory=list)
    final_problem: Problem | None = field(default=None, repr=False)

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict (without the final problem)."""
        final, self.final_problem = self.final_problem, None
        try:
            data = asdict(self)
        finally:
            self.final_problem = final
        data.pop("final_problem", None)
        data["failures"] = [
            {**asdict(f), "culprits": [list(c) for c in f.culprits]} for f in self.failures
        ]
        return data


def simulate(
    problem: Problem,
    domain: Domain,
    search: Search,
    solver: Solver,
    scenario: Scenario,
    max_steps: int = 100_000,
) -> RunResult:
    """Execute ``search`` on ``problem`` until every task is done, with outcomes from
    ``scenario``. An invalid action is an :class:`InvalidActionError` naming it."""
    search.reset(scenario.seed)
    state = State.initial(problem)
    truth: dict[str, Outcome] = {}
    result = RunResult(makespan=0)
    original = {t.id for t in problem.tasks}
    for _ in range(max_steps):
        if state.is_goal:
            break
        if _can_assign(state):
            with collection.held() as hold:
                began = time.perf_counter()
                decision = search.decide(state, domain, solver)
                result.planning_time_s.append(time.perf_counter() - began)
            result.decisions += 1
            result.stats.append({**decision.stats, "collection_s": hold.catch_up_s})
            action = make_action(decision.action)
            try:
                state = apply_action(state, action)
            except InvalidActionError as err:
                raise InvalidActionError(f"search {search.name} at t={state.time}: {err}") from None
            for task, agent in action:
                truth[task] = domain.realize(state, task, agent, scenario)
        if not state.running:
            raise InvalidActionError(
                f"search {search.name} left the cell idle at t={state.time} with tasks "
                f"{', '.join(state.ready[:3])} ready"
            )
        before = state.problem.releases
        state = _advance(state, domain, truth, result)
        if state.problem.releases != before:
            known = set(before)
            result.releases += [
                (r[0], r[1], state.time) for r in state.problem.releases if r not in known
            ]
    else:
        raise InvalidActionError(f"simulation did not finish within {max_steps} steps")
    result.makespan = state.time
    result.final_problem = state.problem
    result.contingency_tasks = [t.id for t in state.problem.tasks if t.id not in original]
    return result


def _can_assign(state: State) -> bool:
    idle = set(state.idle_agents)
    return any(a in idle for t in state.ready for a in state.problem.task(t).durations)


def _advance(state: State, domain: Domain, truth: dict[str, Outcome], result: RunResult) -> State:
    ends = {t: start + truth[t].duration for t, _, start in state.running}
    t_next = min(ends.values())
    events = [Event(t, a, truth[t]) for t, a, _ in state.running if ends[t] == t_next]
    for e in sorted(events, key=lambda e: e.task):
        start = state.of(e.task).start
        assert start is not None
        kind = state.problem.task(e.task).kind
        result.schedule.append(ExecutedTask(e.task, e.agent, start, t_next, e.outcome.label, kind))
        if not e.outcome.nominal:
            culprits = domain.culprits(state, e.task, e.agent, e.outcome)
            result.failures.append(Failure(e.task, e.agent, t_next, e.outcome.label, culprits))
        del truth[e.task]
    return complete(state, domain, t_next, events)


def check_execution(result: RunResult) -> list[str]:
    """Every way an executed schedule breaks the final problem: each task done once by a
    capable agent, no overlap per agent, precedence (contingency tasks included), and no
    task started by an agent between its incapacitation and the end of its release task."""
    problem = result.final_problem
    if problem is None:
        return ["the run kept no final problem"]
    errors: list[str] = []
    done: dict[str, ExecutedTask] = {}
    for e in result.schedule:
        if e.task in done:
            errors.append(f"task {e.task} executed twice")
        done[e.task] = e
        if e.agent not in problem.task(e.task).durations:
            errors.append(f"task {e.task} executed by {e.agent}, who cannot do it")
        if e.end < e.start:
            errors.append(f"task {e.task} ends before it starts")
    errors += [f"task {t.id} never executed" for t in problem.tasks if t.id not in done]
    for a, b in problem.edges:
        if a in done and b in done and done[b].start < done[a].end:
            errors.append(f"{b} starts at {done[b].start} before {a} ends at {done[a].end}")
    by_agent: dict[str, list[ExecutedTask]] = {}
    for e in done.values():
        by_agent.setdefault(e.agent, []).append(e)
    for agent, items in by_agent.items():
        items.sort(key=lambda e: (e.start, e.end))
        for x, y in itertools.pairwise(items):
            if y.start < x.end:
                errors.append(f"{agent} overlaps {x.task} and {y.task}")
    after_of = {(r[0], r[1]): r[2] for r in problem.releases if len(r) == 3}
    for agent, task, since in result.releases:
        after = done.get(after_of.get((agent, task), ""))
        if after is not None:
            since = max(since, after.end)
        release = done.get(task)
        until = release.end if release is not None else result.makespan
        for e in by_agent.get(agent, []):
            if since <= e.start < until:
                errors.append(
                    f"{agent} starts {e.task} at {e.start} while down "
                    f"({since} until {task} ends at {until})"
                )
    if result.schedule and max(e.end for e in result.schedule) != result.makespan:
        errors.append("makespan is not the last end")
    return errors
