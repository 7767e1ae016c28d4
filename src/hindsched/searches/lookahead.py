"""``lookahead``: 1-step lookahead with optimistic rollouts (the authors' earlier method).

Candidate joint actions come from low-level plans: the optimistic plan's first
action, and the first action of each plan that forbids one attempt of that
action (another agent, or waiting). Each candidate is evaluated by the exact
distribution of outcome states at the next epoch and an optimistic low-level
rollout from each of the ``max_outcomes`` most likely ones; the contingencies
each rollout runs into (the ``rollout_contingencies`` most likely) add their
probability-weighted delay, valued by a recovery rollout from each — failures
are sampled along the rollouts, one at a time, as in the authors' earlier
method, but no policy is built beyond the first action. The candidate of
lowest expected makespan is chosen.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from typing import Any

from pydantic import Field

from hindsched.core.domain import Domain
from hindsched.core.dynamics import Action, apply_action, transitions
from hindsched.core.errors import InvalidActionError
from hindsched.core.options import PluginOptions
from hindsched.core.search import Decision, Search
from hindsched.core.solver import Solver
from hindsched.core.state import State
from hindsched.searches.parallel import SolvePool
from hindsched.searches.planner import Plan, Planner, Request

__all__ = ["Lookahead", "LookaheadOptions"]


class LookaheadOptions(PluginOptions):
    """Options of the 1-step lookahead."""

    max_candidates: int = Field(default=8, ge=1, description="joint actions evaluated")
    max_outcomes: int = Field(
        default=8, ge=1, description="most likely outcome states rolled out per candidate"
    )
    rollout_contingencies: int = Field(
        default=4,
        ge=0,
        description="most likely contingencies along each rollout valued by a recovery plan "
        "(0: the next epoch's outcomes only)",
    )
    time_limit_s: float | None = Field(
        default=None, gt=0, description="solver time limit per call (default: the solver's)"
    )
    workers: int = Field(default=1, ge=1, description="processes for independent solver calls")


class Lookahead(Search):
    """1-step lookahead: expected makespan of each candidate action by optimistic rollouts."""

    name = "lookahead"
    Options = LookaheadOptions
    options: LookaheadOptions

    def __init__(self, options: LookaheadOptions | Mapping[str, Any] | None = None) -> None:
        super().__init__(options)
        self._pool = SolvePool(self.options.workers)
        self.reset()

    def reset(self, seed: int = 0) -> None:
        self._planner: Planner | None = None

    def close(self) -> None:
        """Stop worker processes."""
        self._pool.close()

    def decide(self, state: State, domain: Domain, solver: Solver) -> Decision:
        began = time.perf_counter()
        planner = self._planner_for(domain, solver)
        calls0, hits0 = planner.calls, planner.hits
        candidates = self._candidates(state, planner)
        if not candidates:
            raise InvalidActionError(
                f"search lookahead: solver {solver.name} found no schedule at t={state.time}"
            )
        scored = [
            (self._evaluate(state, action, planner, plan), action)
            for action, plan in candidates.items()
        ]
        value, action = min(scored, key=lambda x: (x[0], x[1]))
        stats = {
            "candidates": len(candidates),
            "solver_calls": planner.calls - calls0,
            "cache_hits": planner.hits - hits0,
            "values": sorted(round(v, 3) for v, _ in scored),
        }
        return Decision(action, value, stats, time.perf_counter() - began)

    def _planner_for(self, domain: Domain, solver: Solver) -> Planner:
        p = self._planner
        if p is None or p.domain is not domain or p.solver is not solver:
            self._planner = Planner(domain, solver, self.options.time_limit_s, self._pool)
        return self._planner  # type: ignore[return-value]

    def _candidates(self, state: State, planner: Planner) -> dict[Action, Plan]:
        """First actions of the optimistic plan and of plans forbidding one of its moves."""
        base = planner.plan(state)
        if base is None:
            return {}
        first = base.trajectory.actions[0] if base.trajectory.steps else ()
        found: dict[Action, Plan] = {first: base}
        requests = [
            Request(state, forbidden=frozenset({pair}), warm_start=base.schedule) for pair in first
        ]
        for plan in planner.plan_many(requests):
            if len(found) >= self.options.max_candidates:
                break
            if plan is not None and plan.trajectory.steps:
                found.setdefault(plan.trajectory.actions[0], plan)
        return found

    def _evaluate(self, state: State, action: Action, planner: Planner, plan: Plan) -> float:
        """Expected makespan over the next epoch's outcomes, optimistic beyond."""
        started = apply_action(state, action)
        if not started.running:
            return float(plan.makespan)
        outcomes = transitions(started, planner.domain)[: self.options.max_outcomes]
        rollouts = planner.plan_many(
            [Request(tr.state, warm_start=plan.schedule) for tr in outcomes]
        )
        weight = total = 0.0
        for tr, rollout in zip(outcomes, rollouts, strict=True):
            if rollout is None:
                continue
            weight += tr.probability
            total += tr.probability * (rollout.makespan + self._risk(rollout, planner))
        return total / weight if weight > 0 else float("inf")

    def _risk(self, rollout: Plan, planner: Planner) -> float:
        """First-order expected delay of the contingencies an optimistic rollout runs into:
        each alternative outcome along it, weighted by its probability at that step,
        valued by an optimistic rollout from the contingency state (one at a time)."""
        if self.options.rollout_contingencies == 0:
            return 0.0
        branches = []
        for step in rollout.trajectory.steps:
            if not step.state.running and not step.action:
                continue
            started = apply_action(step.state, step.action, check=False)
            for tr in transitions(started, planner.domain):
                if tr.state != step.next_state and tr.probability > 0:
                    branches.append(tr)
        branches.sort(key=lambda tr: -tr.probability)
        branches = branches[: self.options.rollout_contingencies]
        plans = planner.plan_many(
            [Request(tr.state, warm_start=rollout.schedule) for tr in branches]
        )
        return math.fsum(
            tr.probability * max(0.0, p.makespan - rollout.makespan)
            for tr, p in zip(branches, plans, strict=True)
            if p is not None
        )
