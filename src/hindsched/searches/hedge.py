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

Under a wall-clock budget (``max_time_s``, issue 14: a service request's budget) the
static hedge's first decision trains within the budget: the training may use
:data:`_TRAINING_SHARE` of it, a training simulation stops at that deadline (before a
solve, or after one the deadline may have cut, which is then no training result) and
the hedge is the best set whose simulations all finished — none (prevent-nothing, i.e.
``reactive``) if not even that of the empty set did. The decision's replanning call gets
what is left of the budget. Stats say ``training_cut``; only a finished training is kept
for the next run on the same problem (it does not depend on the budget).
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


_clock = time.perf_counter  # the training deadline's clock (tests substitute their own)

_TRAINING_SHARE = 0.5
"""Share of a first decision's ``max_time_s`` the static hedge's training may use; the
rest is its replanning call's (a design choice, not the paper's)."""

_LEAST_S = 0.001
"""The least budget a decision's replanning call is given once training has used the rest."""


class _TrainingCut(Exception):
    """The training deadline passed before a training simulation finished."""


class HedgeOptions(ReactiveOptions):
    """Options of the hedged replanners."""

    max_time_s: float | None = Field(
        default=None,
        gt=0,
        description="anytime budget per decision (static-hedge: its training, cut to half "
        "of the first decision's, then its replanning call)",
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
        if self._shared is not None:  # kept while the run's domain and solver are its own
            self._planner.hold(self._shared, self._shared.domain, self._shared.solver)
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


class _TrainingReplanner(HedgedReplanning):
    """The hedged replanner of a training simulation, stopped by the training deadline."""

    def __init__(
        self,
        options: Mapping[str, Any],
        forbid: Forbid,
        planner: Planner,
        deadline: float | None,
    ) -> None:
        self._deadline = deadline
        super().__init__(options, forbid, planner)

    def decide(self, state: State, domain: Domain, solver: Solver) -> Decision:
        if self._deadline is None:
            return super().decide(state, domain, solver)
        left = self._deadline - _clock()
        if left <= 0:
            raise _TrainingCut
        planner = self._planner_for(domain, solver)
        kept = planner.time_limit_s
        configured = kept or float(getattr(solver.options, "time_limit_s", 0))
        planner.time_limit_s = left if not configured else min(configured, left)
        try:
            decision = super().decide(state, domain, solver)
        finally:
            planner.time_limit_s = kept
        if _clock() >= self._deadline:  # a solve the deadline may have cut: no result
            raise _TrainingCut
        return decision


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
        began = _clock()
        budget = self.options.max_time_s
        trained_now = not self._training
        if trained_now:  # the run's first decision: its problem
            deadline = None if budget is None else began + _TRAINING_SHARE * budget
            cached = self._train(state.problem, domain, solver, deadline)
        decision = self._replanning(state, domain, solver, began)
        stats = {
            **decision.stats,
            "budget_s": budget,
            "hedge": sorted(list(a) for a in self._hedge),
            "trained": trained_now,
            "training_cached": trained_now and cached,
            "training_cut": trained_now and self._training["cut"],
            "used_s": _clock() - began,
            "unexplored": self._training["unexplored"] if trained_now else 0,
        }
        return Decision(decision.action, decision.expected_makespan, stats, stats["used_s"])

    def _replanning(self, state: State, domain: Domain, solver: Solver, began: float) -> Decision:
        """The hedged replanner's decision, within what is left of the budget."""
        budget = self.options.max_time_s
        if budget is None:
            return super().decide(state, domain, solver)
        kept = self.options
        left = max(_LEAST_S, budget - (_clock() - began))
        self.options = kept.model_copy(update={"max_time_s": left})
        try:
            return super().decide(state, domain, solver)
        finally:
            self.options = kept

    def _train(
        self, problem: Problem, domain: Domain, solver: Solver, deadline: float | None
    ) -> bool:
        """Choose the hedge (by the training deadline); whether a finished training of the
        same problem and options was reused."""
        key = (
            problem,
            domain.name,
            json.dumps(domain.options.model_dump(mode="json"), sort_keys=True),
            solver.name,
            json.dumps(solver.options.model_dump(mode="json"), sort_keys=True),
            json.dumps(
                self.options.model_dump(mode="json", exclude={"max_time_s"}), sort_keys=True
            ),
        )
        chosen = _CHOSEN.get(key)
        cached = chosen is not None
        if chosen is None:
            chosen = self.choose(problem, domain, solver, deadline)
            if not chosen[1]["cut"]:  # a finished training does not depend on the budget
                _CHOSEN[key] = chosen
        self._hedge, self._training = chosen
        return cached

    def training_scenarios(self, problem: Problem, domain: Domain) -> tuple[Any, ...]:
        """The scenarios sets are compared on: their own seed stream, from ``seed``."""
        rng = np.random.default_rng([self.options.seed, 0x5E])
        return sample_scenarios(
            State.initial(problem), domain, rng, self.options.training_scenarios, "training"
        )

    def choose(
        self, problem: Problem, domain: Domain, solver: Solver, deadline: float | None = None
    ) -> tuple[frozenset[Attempt], dict[str, Any]]:
        """The set of least mean training makespan (ties: the smaller, then the first),
        among the sets whose simulations all finished by ``deadline`` (a ``_clock``
        reading; None: no deadline)."""
        scenarios = self.training_scenarios(problem, domain)
        pool = sorted(preventable_attempts(State.initial(problem)))
        planner = Planner(domain, solver, self.options.time_limit_s)
        scores: dict[frozenset[Attempt], float] = {}

        def score(hedge: frozenset[Attempt]) -> float:
            if hedge not in scores:
                replanner = _TrainingReplanner(
                    {"time_limit_s": self.options.time_limit_s},
                    lambda s: hedge & preventable_attempts(s),
                    planner,
                    deadline,
                )
                scores[hedge] = statistics.fmean(
                    simulate(problem, domain, replanner, solver, sc).makespan for sc in scenarios
                )
            return scores[hedge]

        def late() -> bool:
            return deadline is not None and _clock() >= deadline

        size = min(self.options.max_size, len(pool))
        best = frozenset[Attempt]()
        candidates = [best]  # the sets the search is weighing now
        cut = False
        try:
            if self.options.method == "exhaustive":
                candidates = [
                    frozenset(c) for k in range(size + 1) for c in itertools.combinations(pool, k)
                ]
                for hedge in candidates:
                    if late():
                        raise _TrainingCut
                    if score(hedge) < score(best):
                        best = hedge
            else:
                if late():
                    raise _TrainingCut
                score(best)
                while len(best) < size:
                    candidates = [best | {a} for a in pool if a not in best]
                    if late():
                        raise _TrainingCut
                    trial = min(candidates, key=lambda h: (score(h), sorted(h)))
                    if score(trial) >= score(best):
                        break
                    best = trial
        except _TrainingCut:  # what it has: the best set it finished (greedy: mid-round too)
            cut = True
            finished = [h for h in scores if scores[h] < scores.get(best, float("inf"))]
            if finished:
                best = min(finished, key=lambda h: (scores[h], len(h), sorted(h)))
        info = {
            "training_mean": scores.get(best),
            "sets_simulated": len(scores),
            "unexplored": sum(h not in scores for h in candidates) if cut else 0,
            "cut": cut,
            "training_seeds": [s.seed for s in scenarios],
        }
        return best, info
