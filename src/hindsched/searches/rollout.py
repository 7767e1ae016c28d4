"""Fast simulation to the goal for Monte-Carlo searches: rollout policies and outcome sampling.

Outcomes are sampled from the domain's transition function with the search's
own random generator (a search never sees the simulator's scenario).

Policies:

- ``dispatch``: most work remaining first, each task to the idle agent that does
  it fastest (nominal durations) — blind to failures;
- ``safe``: failure-aware earliest expected finish. An attempt's expected cost is
  its outcomes' mean duration plus, for each contingency outcome, its
  probability times the fastest work of the tasks the contingency function F
  adds (a recovery and a redo, say). A task goes to the agent of earliest
  expected finish; when that agent is busy the task waits for it, so a rollout
  can route a risky task to a safe agent (prevention) or delay it (the dispatching
  analogue of the expected-duration rules of stochastic scheduling, e.g.
  Pinedo, *Scheduling: Theory, Algorithms, and Systems*, Part II);
- ``random``: each idle agent takes a random ready task it can do.
"""

from __future__ import annotations

import math
import random
from collections.abc import Collection, Sequence

from hindsched.core.domain import Domain, Outcome
from hindsched.core.dynamics import (
    Action,
    advance,
    apply_action,
    make_action,
    possible_outcomes,
)
from hindsched.core.state import AgentStatus, State

__all__ = [
    "ROLLOUT_POLICIES",
    "expected_cost",
    "greedy_action",
    "policy_action",
    "random_action",
    "rollout",
    "safe_action",
    "sample_outcome",
    "work_remaining",
]

ROLLOUT_POLICIES = ("safe", "dispatch", "random")


def sample_outcome(
    domain: Domain, state: State, task: str, agent: str, rng: random.Random
) -> Outcome:
    """One outcome of ``agent`` doing ``task`` (just started), drawn with ``rng``."""
    return _draw(domain.outcomes(state, task, agent), rng)


def _draw(options: Sequence[Outcome], rng: random.Random) -> Outcome:
    if len(options) == 1:
        return options[0]
    u = rng.random()
    acc = 0.0
    for o in options:
        acc += o.probability
        if u < acc:
            return o
    return options[-1]


def greedy_action(
    state: State, taken: Sequence[tuple[str, str]] = (), waiting: Collection[str] = ()
) -> Action:
    """Most work remaining first, each to the idle agent that does it fastest; agents in
    ``waiting`` start nothing now."""
    problem = state.problem
    busy = {a for _, a in taken} | set(waiting)
    used = {t for t, _ in taken}
    idle = [a for a in state.idle_agents if a not in busy]
    chosen = list(taken)
    for task in sorted(
        (t for t in state.ready if t not in used), key=lambda t: (-_tail(state, t), t)
    ):
        if not idle:
            break
        durations = problem.task(task).durations
        options = [a for a in idle if a in durations]
        if not options:
            continue
        agent = min(options, key=lambda a: (durations[a], a))
        chosen.append((task, agent))
        idle.remove(agent)
    return make_action(chosen)


def random_action(
    state: State,
    rng: random.Random,
    taken: Sequence[tuple[str, str]] = (),
    waiting: Collection[str] = (),
) -> Action:
    """Each remaining idle agent takes a random ready task it can do (if any is left)."""
    problem = state.problem
    busy = {a for _, a in taken} | set(waiting)
    left = [t for t in state.ready if t not in {t for t, _ in taken}]
    chosen = list(taken)
    agents = [a for a in state.idle_agents if a not in busy]
    rng.shuffle(agents)
    for agent in agents:
        options = [t for t in left if agent in problem.task(t).durations]
        if options:
            task = rng.choice(options)
            chosen.append((task, agent))
            left.remove(task)
    return make_action(chosen)


def expected_cost(
    state: State, domain: Domain, task: str, agent: str, cache: dict | None = None
) -> float:
    """Expected time ``agent`` spends on ``task`` with what its contingencies add: mean
    outcome duration plus, per contingency outcome, its probability times the fastest work
    of the tasks F adds. A latent risk (a failure probability the attempt's own outcomes do
    not show, revealed later, e.g. by a test) adds its probability times the duration, a
    redo's worth. ``cache`` (owned by the caller, cleared per run so results do not depend
    on earlier runs) keeps costs per (problem, task, agent): a heuristic, exact when the
    outcomes depend on the problem only, as in the incapacitated domain."""
    key = (state.problem, task, agent)
    if cache is not None:
        cached = cache.get(key)
        if cached is not None:
            return cached
    cost, shown = 0.0, False
    for o in domain.outcomes(state, task, agent):
        cost += o.probability * o.duration
        if not o.nominal and o.probability > 0:
            shown = True
            cost += o.probability * _added_work(state, domain, task, agent, o)
    if not shown:
        t = state.problem.task(task)
        cost += t.failure_prob(agent) * t.durations[agent]
    if cache is not None:
        if len(cache) > 200_000:
            cache.clear()
        cache[key] = cost
    return cost


def _added_work(state: State, domain: Domain, task: str, agent: str, outcome: Outcome) -> float:
    grown = domain.contingency(state, task, agent, outcome)
    old = state.problem.task_index
    return float(sum(min(t.durations.values()) for t in grown.tasks if t.id not in old))


def safe_action(
    state: State,
    domain: Domain,
    taken: Sequence[tuple[str, str]] = (),
    waiting: Collection[str] = (),
    cache: dict | None = None,
) -> Action:
    """Failure-aware earliest expected finish (see the module docstring): tasks by most
    work remaining; each goes to the agent whose expected finish is earliest, and waits
    when that agent is busy (its time is then reserved for the task)."""
    problem, now = state.problem, state.time
    free = _free_times(state, domain, taken, waiting, cache)
    assignable = {a for a in state.idle_agents if a not in free}
    for a in assignable:
        free[a] = now
    chosen = list(taken)
    used = {t for t, _ in taken}
    for task in sorted(
        (t for t in state.ready if t not in used), key=lambda t: (-_tail(state, t), t)
    ):
        best, finish = None, math.inf
        for a in problem.task(task).durations:
            start = free.get(a)
            if start is None:
                continue
            f = start + expected_cost(state, domain, task, a, cache)
            if f < finish - 1e-9 or (abs(f - finish) <= 1e-9 and a in assignable):
                best, finish = a, f
        if best is None:
            continue
        if best in assignable:
            chosen.append((task, best))
            assignable.discard(best)
        free[best] = finish  # a busy agent's time is reserved for the task
    if not chosen and not state.running:  # waiting for nobody would stall the cell
        return greedy_action(state, taken, waiting)
    return make_action(chosen)


def _free_times(
    state: State,
    domain: Domain,
    taken: Sequence[tuple[str, str]],
    waiting: Collection[str],
    cache: dict | None,
) -> dict[str, float]:
    """When agents that cannot start now are expected to be free: busy ones after their
    running task's expected cost (at least one step ahead), waiting ones one step ahead.
    Unavailable agents are left out (their release time is unknown)."""
    now = state.time
    free: dict[str, float] = {}
    for task, agent, start in state.running:
        free[agent] = max(now + 1.0, start + expected_cost(state, domain, task, agent, cache))
    for task, agent in taken:
        free[agent] = now + expected_cost(state, domain, task, agent, cache)
    for agent in waiting:
        if state.agent_status(agent) is AgentStatus.IDLE and agent not in free:
            free[agent] = now + 1.0
    for agent in state.problem.agent_index:
        if state.agent_status(agent) is AgentStatus.UNAVAILABLE:
            free.pop(agent, None)
    return free


def work_remaining(state: State, task: str) -> int:
    """Fastest work of the task and everything after it along one chain (cached per problem)."""
    return _tail(state, task)


def _tail(state: State, task: str) -> int:
    cache = _TAILS.get(id(state.problem))
    if cache is None or cache[0] is not state.problem:
        cache = (state.problem, _tails(state))
        if len(_TAILS) > 64:
            _TAILS.clear()
        _TAILS[id(state.problem)] = cache
    return cache[1][task]


_TAILS: dict[int, tuple[object, dict[str, int]]] = {}


def _tails(state: State) -> dict[str, int]:
    problem = state.problem
    tail: dict[str, int] = {}

    def visit(t: str) -> int:
        if t not in tail:
            own = min(problem.task(t).durations.values())
            tail[t] = own + max((visit(s) for s in problem.successors[t]), default=0)
        return tail[t]

    for t in problem.task_index:
        visit(t)
    return tail


def rollout(
    state: State,
    domain: Domain,
    rng: random.Random,
    policy: str = "dispatch",
    first: Sequence[tuple[str, str]] = (),
    planned: dict[str, Outcome] | None = None,
    waiting: Collection[str] = (),
    cache: dict | None = None,
) -> int:
    """Simulate from ``state`` to the goal; return the makespan. ``first`` are assignments
    already chosen at this epoch and ``waiting`` the agents that chose to start nothing at
    it; ``planned`` the outcomes of tasks already running; ``cache`` the ``safe`` policy's
    expected costs (see :func:`expected_cost`)."""
    planned = dict(planned or {})
    taken, idle_now = list(first), set(waiting)
    for _ in range(100_000):
        if state.is_goal:
            return state.time
        action = policy_action(state, domain, rng, policy, taken, idle_now, cache)
        taken, idle_now = [], set()
        state = apply_action(state, action, check=False)
        for task, agent in action:
            planned[task] = sample_outcome(domain, state, task, agent, rng)
        for task, agent, start in state.running:
            if task not in planned:  # under way before the rollout: what can still happen
                planned[task] = _draw(possible_outcomes(state, domain, task, agent, start), rng)
        if not state.running:  # everyone chose to wait with nothing under way
            state = apply_action(state, greedy_action(state), check=False)
            for task, agent in _unplanned(state, planned):
                planned[task] = sample_outcome(domain, state, task, agent, rng)
        state, events = advance(state, domain, planned)
        for e in events:
            planned.pop(e.task, None)
    raise RuntimeError("rollout did not reach the goal")


def _unplanned(state: State, planned: dict[str, Outcome]) -> list[tuple[str, str]]:
    """Running tasks without a planned outcome yet."""
    return [(t, a) for t, a, _ in state.running if t not in planned]


def policy_action(
    state: State,
    domain: Domain,
    rng: random.Random,
    policy: str,
    taken: Sequence[tuple[str, str]] = (),
    waiting: Collection[str] = (),
    cache: dict | None = None,
) -> Action:
    """The rollout ``policy``'s action at ``state``, ``taken`` already chosen and the agents
    in ``waiting`` starting nothing."""
    if policy == "safe":
        return safe_action(state, domain, taken, waiting, cache)
    if policy == "random":
        return random_action(state, rng, taken, waiting)
    return greedy_action(state, taken, waiting)
