"""Fast simulation to the goal for Monte-Carlo searches: rollout policies and outcome sampling.

Outcomes are sampled from the domain's transition function with the search's
own random generator (a search never sees the simulator's scenario).
"""

from __future__ import annotations

import random
from collections.abc import Sequence

from hindsched.core.domain import Domain, Outcome
from hindsched.core.dynamics import (
    Action,
    advance,
    apply_action,
    make_action,
    possible_outcomes,
)
from hindsched.core.state import State

__all__ = ["ROLLOUT_POLICIES", "greedy_action", "random_action", "rollout", "sample_outcome"]

ROLLOUT_POLICIES = ("dispatch", "random")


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


def greedy_action(state: State, taken: Sequence[tuple[str, str]] = ()) -> Action:
    """Most work remaining first, each to the idle agent that does it fastest."""
    problem = state.problem
    busy = {a for _, a in taken}
    used = {t for t, _ in taken}
    idle = [a for a in state.idle_agents if a not in busy]
    chosen = list(taken)
    for task in sorted(
        (t for t in state.ready if t not in used), key=lambda t: (-_tail(state, t), t)
    ):
        durations = problem.task(task).durations
        options = [a for a in idle if a in durations]
        if not options:
            continue
        agent = min(options, key=lambda a: (durations[a], a))
        chosen.append((task, agent))
        idle.remove(agent)
        if not idle:
            break
    return make_action(chosen)


def random_action(
    state: State, rng: random.Random, taken: Sequence[tuple[str, str]] = ()
) -> Action:
    """Each remaining idle agent takes a random ready task it can do (if any is left)."""
    problem = state.problem
    busy = {a for _, a in taken}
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


def _tail(state: State, task: str) -> int:
    """Fastest work of the task and everything after it along one chain (cached per problem)."""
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
) -> int:
    """Simulate from ``state`` to the goal; return the makespan. ``first`` are assignments
    already chosen at this epoch; ``planned`` the outcomes of tasks already running."""
    planned = dict(planned or {})
    taken = list(first)
    for _ in range(100_000):
        if state.is_goal:
            return state.time
        action = (
            greedy_action(state, taken)
            if policy == "dispatch"
            else random_action(state, rng, taken)
        )
        taken = []
        state = apply_action(state, action, check=False)
        for task, agent in action:
            planned[task] = sample_outcome(domain, state, task, agent, rng)
        for task, agent, start in state.running:
            if task not in planned:  # under way before the rollout: what can still happen
                planned[task] = _draw(possible_outcomes(state, domain, task, agent, start), rng)
        state, events = advance(state, domain, planned)
        for e in events:
            planned.pop(e.task, None)
    raise RuntimeError("rollout did not reach the goal")
