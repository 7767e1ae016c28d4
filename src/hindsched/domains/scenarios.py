"""Scenarios with common random numbers: random ones from a seed, and the paper's predefined
evaluation set for `failure_testing` (Sec. VII-D: 10 scenarios with 1-8 failing tasks, plus
one where nothing fails).

A :class:`~hindsched.core.domain.Scenario` holds one uniform draw per task
attempt, keyed by task id; a task attempt fails when its draw is below the
failure probability of the agent doing it. A predefined scenario *pins* the
draws of the problem's failable tasks:

- a chosen failing task gets a draw between the highest failure probability of
  its non-robot agents (the human's 0.05) and the lowest of its robots
  (0.10-0.20): it fails if a robot does it, not if the human does — the luck is
  fixed, the choice of agent still matters, as common random numbers require;
  a task no robot can do gets half its lowest failure probability (it fails);
- every other failable task, and the redo copy ``t/redo`` of every failable
  task, gets a draw above all its failure probabilities: it never fails, so a
  scenario has exactly its chosen failures (``redo_failures=True`` leaves the
  copies' draws to the seed).

The failure counts of the ``count`` scenarios are spread evenly from
``min_failing`` to ``max_failing`` (1, 2, 3, 3, 4, 5, 6, 6, 7, 8 for ten), capped
by the number of failable tasks; which tasks fail is drawn from ``seed``.
"""

from __future__ import annotations

import numpy as np

from hindsched.core.domain import Scenario
from hindsched.core.errors import ConfigError
from hindsched.core.frozen import FrozenMap
from hindsched.core.model import Problem, Task
from hindsched.domains.assembly import round_half_up

__all__ = [
    "evaluation_scenarios",
    "failable_tasks",
    "failing_counts",
    "failing_draw",
    "random_scenarios",
    "safe_draw",
]


def random_scenarios(seed: int, count: int) -> tuple[Scenario, ...]:
    """``count`` scenarios of fresh draws; scenario ``i`` uses seed ``seed + i``."""
    return tuple(Scenario(seed + i, name=f"random-{seed + i}") for i in range(count))


def failable_tasks(problem: Problem) -> tuple[Task, ...]:
    """The tasks some agent can fail, in problem order."""
    return tuple(t for t in problem.tasks if any(p > 0.0 for p in t.failure.values()))


def failing_draw(problem: Problem, task: Task) -> float:
    """A draw under which ``task`` fails with every robot but with no other agent (when its
    probabilities allow), else with every agent."""
    robots = [a for a in task.durations if problem.agent(a).kind == "robot"]
    others = [a for a in task.durations if a not in robots]
    if robots:
        low = min(task.failure_prob(a) for a in robots)
        high = max((task.failure_prob(a) for a in others), default=0.0)
        if low > high:
            return (low + high) / 2.0
    return min(p for p in task.failure.values() if p > 0.0) / 2.0


def safe_draw(task: Task) -> float:
    """A draw under which ``task`` fails with no agent."""
    return (1.0 + max(task.failure.values(), default=0.0)) / 2.0


def failing_counts(count: int, min_failing: int, max_failing: int) -> list[int]:
    """``count`` failure counts spread evenly from ``min_failing`` to ``max_failing``."""
    if count == 1:
        return [max_failing]
    span = max_failing - min_failing
    return [min_failing + round_half_up(i * span / (count - 1)) for i in range(count)]


def evaluation_scenarios(
    problem: Problem,
    seed: int = 0,
    count: int = 10,
    min_failing: int = 1,
    max_failing: int = 8,
    include_none: bool = True,
    redo_failures: bool = False,
) -> tuple[Scenario, ...]:
    """The paper's predefined evaluation set for ``problem`` (see the module docstring)."""
    if count < 0 or not 0 <= min_failing <= max_failing:
        raise ConfigError(
            f"evaluation scenarios: need count >= 0 and 0 <= min_failing <= max_failing, got "
            f"{count}, {min_failing}, {max_failing}"
        )
    failable = failable_tasks(problem)
    safe = {t.id: safe_draw(t) for t in failable}
    redo_safe = {} if redo_failures else {f"{t.id}/redo": safe[t.id] for t in failable}
    rng = np.random.default_rng([seed, 17])
    scenarios = []
    for i, k in enumerate(failing_counts(count, min_failing, max_failing) if count else []):
        k = min(k, len(failable))
        chosen = sorted(int(j) for j in rng.choice(len(failable), size=k, replace=False))
        draws = {**safe, **redo_safe}
        for j in chosen:
            draws[failable[j].id] = failing_draw(problem, failable[j])
        scenarios.append(Scenario(seed + i, FrozenMap(draws), name=f"eval{i + 1:02d}-{k}fail"))
    if include_none:
        scenarios.append(Scenario(seed + count, FrozenMap({**safe, **redo_safe}), name="none"))
    return tuple(scenarios)
