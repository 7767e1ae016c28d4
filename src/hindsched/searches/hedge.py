"""``prevent-all`` and ``static-hedge``: the hedges an engineer would try first, then reactive
replanning (issue 11.4; the paper's Sec. I calls the first "naively allocating the tasks
to the human").

Both forbid some failable attempts — a (task, agent) pair the agent can fail, on a task
some other agent can do without failing — and otherwise replan like ``reactive``:
follow the most likely schedule without the forbidden attempts (eq. 14's
determinization, applied to a fixed set), re-solve when the state deviates.

- **prevent-all** forbids every such attempt (redos included);
- **static-hedge** forbids the best fixed set, chosen once per problem by simulating
  the hedged replanner on ``training_scenarios`` scenarios of its own seed stream
  (seeds at or above ``2**62``, disjoint from the evaluation's ``seed + i``), all sets
  compared on the same scenarios (common random numbers): ``exhaustive`` tries every
  set up to ``max_size`` attempts; ``greedy`` adds, round by round, the attempt that
  lowers the training mean most, while one does.
"""

from __future__ import annotations

import dataclasses
import itertools
import json
import statistics
import time
from collections.abc import Callable, Mapping
from typing import Any, Literal

import numpy as np
from pydantic import Field

from hindsched.core.clairvoyance import sample_scenarios
from hindsched.core.domain import Attempt, Domain
from hindsched.core.model import Problem
from hindsched.core.search import Decision
from hindsched.core.simulator import simulate
from hindsched.core.solver import Solver
from hindsched.core.state import Phase, State
from hindsched.searches.planner import Planner
from hindsched.searches.reactive import Reactive, ReactiveOptions

__all__ = [
    "HedgeOptions",
    "HedgedReplanning",
    "PreventAll",
    "StaticHedge",
    "StaticHedgeOptions",
    "preventable_attempts",
]

Forbid = Callable[[State], frozenset[Attempt]]


def preventable_attempts(state: State) -> frozenset[Attempt]:
    """Pending attempts an agent can fail, on tasks another agent can do without failing."""
    out = set()
    for task, ts in zip(state.problem.tasks, state.tasks, strict=True):
        if ts.phase is not Phase.PENDING:
            continue
        safe = [a for a in task.durations if task.failure_prob(a) <= 0.0]
        if not safe:
            continue
        out.update((task.id, a) for a in task.durations if task.failure_prob(a) > 0.0)
    return frozenset(out)


class HedgeOptions(ReactiveOptions):
    """Options of the hedged replanners."""

    max_time_s: float | None = Field(
        default=None,
        gt=0,
        description="anytime budget per decision (static-hedge: ends its training early)",
    )


class HedgedReplanning(Reactive):
    """Reactive replanning that never plans a forbidden attempt."""

    name = "hedged"
    Options = HedgeOptions
    options: HedgeOptions

    def __init__(
        self,
        options: HedgeOptions | Mapping[str, Any] | None = None,
        forbid: Forbid = preventable_attempts,
        planner: Planner | None = None,
    ) -> None:
        self._forbid = forbid
        self._shared = planner
        super().__init__(options)

    def reset(self, seed: int = 0) -> None:
        super().reset(seed)
        self._planner = self._shared
        self._now: frozenset[Attempt] = frozenset()

    def _forbidden(self, state: State) -> frozenset[Attempt]:
        return self._now

    def decide(self, state: State, domain: Domain, solver: Solver) -> Decision:
        self._now = self._forbid(state)
        decision = super().decide(state, domain, solver)
        stats = {**decision.stats, "forbidden": len(self._now)}
        return dataclasses.replace(decision, stats=stats)


class PreventAll(HedgedReplanning):
    """Every failable attempt with a safe alternative forbidden, then reactive replanning."""

    name = "prevent-all"

    def __init__(self, options: HedgeOptions | Mapping[str, Any] | None = None) -> None:
        super().__init__(options, preventable_attempts)


class StaticHedgeOptions(HedgeOptions):
    """Options of the static hedge."""

    training_scenarios: int = Field(
        default=10, ge=1, description="scenarios (own seed stream) each set is simulated on"
    )
    method: Literal["greedy", "exhaustive"] = Field(
        default="greedy", description="search over sets of attempts to forbid"
    )
    max_size: int = Field(default=8, ge=0, description="most attempts in the forbidden set")
    seed: int = Field(default=0, ge=0, description="seed of the training scenarios")


# chosen sets by (problem, domain, solver, options): a pure function, kept across runs
_CHOSEN: dict[tuple[Any, ...], tuple[frozenset[Attempt], dict[str, Any]]] = {}


class StaticHedge(HedgedReplanning):
    """The best fixed set of failable attempts to forbid, chosen by training simulations."""

    name = "static-hedge"
    Options = StaticHedgeOptions
    options: StaticHedgeOptions

    def __init__(self, options: StaticHedgeOptions | Mapping[str, Any] | None = None) -> None:
        super().__init__(options, self._hedged)

    def reset(self, seed: int = 0) -> None:
        super().reset(seed)
        self._hedge: frozenset[Attempt] = frozenset()
        self._training: dict[str, Any] = {}

    def _hedged(self, state: State) -> frozenset[Attempt]:
        return self._hedge & preventable_attempts(state)

    def decide(self, state: State, domain: Domain, solver: Solver) -> Decision:
        began = time.perf_counter()
        trained_now = False
        if not self._training:  # the run's first decision: its problem
            self._train(state.problem, domain, solver, began)
            trained_now = True
        decision = super().decide(state, domain, solver)
        stats = {
            **decision.stats,
            "hedge": sorted(list(a) for a in self._hedge),
            "trained": trained_now,
            "used_s": time.perf_counter() - began,
            "unexplored": self._training.get("unexplored", 0) if trained_now else 0,
        }
        return Decision(decision.action, decision.expected_makespan, stats, stats["used_s"])

    def _train(self, problem: Problem, domain: Domain, solver: Solver, began: float) -> None:
        key = (
            problem,
            domain.name,
            json.dumps(domain.options.model_dump(mode="json"), sort_keys=True),
            solver.name,
            json.dumps(solver.options.model_dump(mode="json"), sort_keys=True),
            json.dumps(self.options.model_dump(mode="json"), sort_keys=True),
        )
        if key not in _CHOSEN or self.options.max_time_s is not None:
            _CHOSEN[key] = self.choose(problem, domain, solver, began)
        self._hedge, info = _CHOSEN[key]
        self._training = info

    def training_scenarios(self, problem: Problem, domain: Domain) -> tuple[Any, ...]:
        """The scenarios sets are compared on: their own seed stream, from ``seed``."""
        rng = np.random.default_rng([self.options.seed, 0x5E])
        return sample_scenarios(
            State.initial(problem), domain, rng, self.options.training_scenarios, "training"
        )

    def choose(
        self, problem: Problem, domain: Domain, solver: Solver, began: float
    ) -> tuple[frozenset[Attempt], dict[str, Any]]:
        """The set of least mean training makespan (ties: the smaller, then the first)."""
        scenarios = self.training_scenarios(problem, domain)
        pool = sorted(preventable_attempts(State.initial(problem)))
        planner = Planner(domain, solver, self.options.time_limit_s)
        deadline = None if self.options.max_time_s is None else began + self.options.max_time_s
        scores: dict[frozenset[Attempt], float] = {}

        def score(hedge: frozenset[Attempt]) -> float:
            if hedge not in scores:
                replanner = HedgedReplanning(
                    {"time_limit_s": self.options.time_limit_s},
                    lambda s: hedge & preventable_attempts(s),
                    planner,
                )
                scores[hedge] = statistics.fmean(
                    simulate(problem, domain, replanner, solver, sc).makespan for sc in scenarios
                )
            return scores[hedge]

        def late() -> bool:
            return deadline is not None and time.perf_counter() > deadline

        size = min(self.options.max_size, len(pool))
        best = frozenset[Attempt]()
        unexplored = 0
        if self.options.method == "exhaustive":
            sets = [frozenset(c) for k in range(size + 1) for c in itertools.combinations(pool, k)]
            for i, hedge in enumerate(sets):
                if late() and i > 0:
                    unexplored = len(sets) - i
                    break
                if score(hedge) < score(best):
                    best = hedge
        else:
            score(best)
            while len(best) < size:
                options = [best | {a} for a in pool if a not in best]
                if late():
                    unexplored = len(options)
                    break
                trial = min(options, key=lambda h: (score(h), sorted(h)))
                if score(trial) >= score(best):
                    break
                best = trial
        info = {
            "training_mean": scores[best],
            "sets_simulated": len(scores),
            "unexplored": unexplored,
            "training_seeds": [s.seed for s in scenarios],
        }
        return best, info
