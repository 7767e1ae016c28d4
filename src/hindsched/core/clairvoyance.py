"""Clairvoyant determinization: the best schedule from a state for a scenario whose draws
are known (the offline problem of online stochastic optimization; Bent & Van Hentenryck,
*Online Stochastic Combinatorial Optimization*, 2006, ch. 1-2).

Knowing a scenario's draws, every attempt either succeeds or fails. A plan meets the
scenario in one *case*: the failing attempts it makes (their contingency work added
ahead of time, as mitigation does, eq. 13) and those it avoids (forbidden, eq. 14).
Enumerating every case — a redo created by a failure brings its own candidates — and
solving each determinization gives the clairvoyant optimum of the scenario from the
state. Tasks already under way are not a choice: the scenario decides their outcome,
conditioned on what the state shows (an attempt still running past the time its
failure would have ended it has not failed). Nor are finished attempts whose failure is
latent (``failure_testing``: done, their covering test still ahead): a scenario that
fails one puts it in every case, its rework anticipated.

Scenarios for a state are sampled by :func:`sample_scenarios`: fresh draws for every
future attempt, and draws for the running tasks that agree with the state (rejection
sampling through the domain's own ``realize``, so any domain's draw semantics hold).
Their seeds lie at or above ``2**62``, away from the small seeds evaluation scenarios use
(``seed + i``): a search never samples the draws it is evaluated on.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterator
from dataclasses import dataclass

import numpy as np

from hindsched.core.domain import Attempt, Domain, Outcome, Scenario
from hindsched.core.dynamics import Action, advance, apply_action, possible_outcomes
from hindsched.core.schedule import Schedule, Status
from hindsched.core.scheduling import SchedulingProblem, determinize
from hindsched.core.state import Phase, State

__all__ = [
    "SAMPLED_SEED_BASE",
    "Case",
    "ClairvoyantPlan",
    "clairvoyant_cases",
    "clairvoyant_optimum",
    "clairvoyant_problem",
    "first_action",
    "forced_failures",
    "realized_outcome",
    "sample_scenarios",
    "scenario_step",
]

Case = tuple[frozenset[Attempt], frozenset[Attempt]]
"""A way to meet a scenario: the candidate attempts made (they fail), those avoided."""

SAMPLED_SEED_BASE = 2**62
"""Sampled scenarios have seeds in ``[2**62, 2**63)``; evaluation scenarios use small ones."""

_MAX_REJECTIONS = 200

Solve = Callable[[SchedulingProblem], Schedule]
"""A low-level call: a determinized problem in, a schedule (relative time) out."""


@dataclass(frozen=True)
class ClairvoyantPlan:
    """The best schedule found for one scenario from a state.

    ``makespan`` is absolute; ``schedule`` is relative to the state's time, for the
    determinization ``problem`` of ``case``. ``lower_bound`` is the least proven bound
    over all cases (absolute): equal to ``makespan`` when every case was solved exactly."""

    makespan: int
    lower_bound: int
    case: Case
    problem: SchedulingProblem
    schedule: Schedule
    cases: int


def realized_outcome(
    state: State, domain: Domain, task: str, agent: str, start: int, scenario: Scenario
) -> Outcome:
    """The outcome ``scenario`` gives a task started at ``start``, as seen at ``state``: the
    scenario's draw if the state still allows it, else the most likely outcome left."""
    outcome = domain.realize(state, task, agent, scenario)
    options = possible_outcomes(state, domain, task, agent, start)
    for o in options:
        if o.label == outcome.label and o.duration == outcome.duration:
            return o
    return max(options, key=lambda o: (o.probability, o.nominal))


def _consistent(state: State, domain: Domain, scenario: Scenario) -> bool:
    """Whether the scenario's draws agree with what the state shows of its running tasks."""
    for task, agent, start in state.running:
        outcome = domain.realize(state, task, agent, scenario)
        options = possible_outcomes(state, domain, task, agent, start)
        if not any(o.label == outcome.label and o.duration == outcome.duration for o in options):
            return False
    return True


def sample_scenarios(
    state: State, domain: Domain, rng: np.random.Generator, count: int, prefix: str = "sampled"
) -> tuple[Scenario, ...]:
    """``count`` scenarios conditioned on ``state`` (see the module docstring)."""
    scenarios = []
    for i in range(count):
        scenario = None
        for _ in range(_MAX_REJECTIONS):
            seed = SAMPLED_SEED_BASE + int(rng.integers(0, SAMPLED_SEED_BASE))
            scenario = Scenario(seed, name=f"{prefix}-{i}")
            if _consistent(state, domain, scenario):
                break
        # after many rejections keep the last: realized_outcome falls back on the state
        assert scenario is not None
        scenarios.append(scenario)
    return tuple(scenarios)


def forced_failures(state: State, domain: Domain, scenario: Scenario) -> frozenset[Attempt]:
    """The attempts that ``scenario`` fails and that are not a choice any more: the running
    ones, and the started ones whose failure is latent — not shown yet, so anticipating it
    still adds work (a task done before its covering test in ``failure_testing``)."""
    running = {
        (task, agent)
        for task, agent, start in state.running
        if not realized_outcome(state, domain, task, agent, start, scenario).nominal
    }
    return frozenset(running | _latent_failures(state, domain, scenario))


def _latent_failures(state: State, domain: Domain, scenario: Scenario) -> set[Attempt]:
    """Started attempts the scenario fails although they end nominally (the failure shows
    later), whose consequences are still ahead (anticipating them changes the problem)."""
    out = set()
    for task, ts in zip(state.problem.tasks, state.tasks, strict=True):
        agent = ts.agent
        if ts.phase is Phase.PENDING or agent is None or not task.failure_prob(agent):
            continue
        if not domain.fails_in(state, task.id, agent, scenario):
            continue
        if not domain.realize(state, task.id, agent, scenario).nominal:
            continue  # an immediate failure: the running set or the state has it
        if domain.anticipate(state, {(task.id, agent)}) != state.problem:
            out.add((task.id, agent))
    return out


def scenario_step(state: State, domain: Domain, action: Action, scenario: Scenario) -> State:
    """The next decision epoch after starting ``action``, with outcomes from ``scenario``."""
    started = apply_action(state, action, check=False)
    if not started.running:
        return started
    planned = {
        task: realized_outcome(started, domain, task, agent, start, scenario)
        for task, agent, start in started.running
    }
    return advance(started, domain, planned)[0]


def clairvoyant_cases(state: State, domain: Domain, scenario: Scenario) -> Iterator[Case]:
    """Every way of making or avoiding the pending attempts ``scenario`` fails, from
    ``state`` (redos of failed attempts included); running failures are in every case."""
    forced = forced_failures(state, domain, scenario)
    stack: list[Case] = [(forced, frozenset())]
    while stack:
        failing, avoided = stack.pop()
        pending = _first_candidate(state, domain, scenario, failing, avoided)
        if pending is None:
            yield failing, avoided
            continue
        stack.append((failing, avoided | {pending}))
        stack.append((failing | {pending}, avoided))


def _first_candidate(
    state: State,
    domain: Domain,
    scenario: Scenario,
    failing: frozenset[Attempt],
    avoided: frozenset[Attempt],
) -> Attempt | None:
    """The first pending attempt, in problem order, that the scenario fails and the case
    has not decided; tasks pinned to a failing attempt are decided."""
    grown = state.with_problem(domain.anticipate(state, failing)) if failing else state
    pinned = {task for task, _ in failing}
    for task, ts in zip(grown.problem.tasks, grown.tasks, strict=True):
        if task.id in pinned or ts.phase is not Phase.PENDING:
            continue
        for agent in task.durations:
            attempt = (task.id, agent)
            if attempt in avoided:
                continue
            if domain.fails_in(grown, task.id, agent, scenario):
                return attempt
    return None


def clairvoyant_problem(
    state: State, domain: Domain, scenario: Scenario, case: Case
) -> SchedulingProblem:
    """The determinization of one case: its failing attempts fail, its avoided ones are
    forbidden, and a running attempt that fails keeps only the time to its failure (not
    the nominal remaining time the most-likely determinization gives it)."""
    failing, avoided = case
    problem = determinize(state, domain, failing, avoided)
    if not state.running:
        return problem
    modes = list(problem.modes)
    for task, agent, start in state.running:
        if (task, agent) not in failing:
            continue
        outcome = realized_outcome(state, domain, task, agent, start, scenario)
        i = problem.task_index[task]
        k = problem.agent_index[agent]
        modes[i] = ((k, start + outcome.duration - state.time),)
    return dataclasses.replace(problem, modes=tuple(modes))


def clairvoyant_optimum(
    state: State, domain: Domain, scenario: Scenario, solve: Solve
) -> ClairvoyantPlan | None:
    """Solve every case of ``scenario`` from ``state`` and keep the best (None if every
    case is infeasible or unsolved)."""
    best: ClairvoyantPlan | None = None
    lower: int | None = None
    count = 0
    for case in clairvoyant_cases(state, domain, scenario):
        count += 1
        problem = clairvoyant_problem(state, domain, scenario, case)
        if problem.infeasibility() is not None:
            continue  # an avoided attempt was the task's only way
        schedule = solve(problem)
        if not schedule.has_solution or schedule.makespan is None:
            continue
        bound = (
            schedule.makespan
            if schedule.status is Status.OPTIMAL
            else max(schedule.lower_bound or 0, problem.lower_bound())
        )
        lower = bound if lower is None else min(lower, bound)
        if best is None or state.time + schedule.makespan < best.makespan:
            best = ClairvoyantPlan(state.time + schedule.makespan, 0, case, problem, schedule, 0)
    if best is None or lower is None:
        return None
    return dataclasses.replace(best, lower_bound=state.time + lower, cases=count)


def first_action(state: State, schedule: Schedule) -> Action:
    """The joint action a schedule (relative to ``state.time``) starts now: its pending,
    ready tasks at time 0 whose agent is idle."""
    idle = set(state.idle_agents)
    ready = set(state.ready)
    pairs = []
    for a in sorted(schedule.assignments, key=lambda a: (a.start, a.end, a.agent, a.task)):
        if a.start == 0 and a.task in ready and a.agent in idle:
            idle.discard(a.agent)  # a zero-length task first: one start per agent
            pairs.append((a.task, a.agent))
    return tuple(sorted(pairs, key=lambda p: (p[1], p[0])))
