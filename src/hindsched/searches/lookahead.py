"""``lookahead``: 1-step lookahead with optimistic rollouts (the authors' earlier method).

Candidate joint actions come from low-level plans: the optimistic plan's first
action, and the first action of each plan that forbids one attempt of that
action (another agent, or waiting). Besides these, **delay candidates** hold a
risky attempt of the optimistic action back: the action without it (its agent
stays idle, so the task can go to a safer agent later or be done when the
human is free) and the action with that agent on the safe ready task of most
work remaining instead. Each candidate is evaluated by the exact
distribution of outcome states at the next epoch and an optimistic low-level
rollout from each of the ``max_outcomes`` most likely ones; the contingencies
each rollout runs into (the ``rollout_contingencies`` most likely) add their
probability-weighted delay, valued by a recovery rollout from each — failures
are sampled along the rollouts, one at a time, as in the authors' earlier
method, but no policy is built beyond the first action. The candidate of
lowest expected makespan is chosen.

Anytime (issue 13): under ``max_time_s`` candidates are evaluated in order (the
optimistic plan's first) until the budget runs out, every solver call is limited to
the time left, the forbidding plans are not made once it is spent (nor the first
candidate's rollouts: it keeps its plan's makespan), and a dispatching rule's plan
stands in when the optimistic solve has nothing in time; stats report ``budget_s``,
``used_s``, ``unexplored`` (candidates left) and ``alternatives`` (the evaluated
candidates with their expected makespans, best first).
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from typing import Any

from pydantic import Field

from hindsched.core.domain import Domain
from hindsched.core.dynamics import Action, apply_action, make_action, transitions
from hindsched.core.errors import InvalidActionError
from hindsched.core.options import PluginOptions
from hindsched.core.search import Decision, Search
from hindsched.core.solver import Solver
from hindsched.core.state import State
from hindsched.searches.parallel import SolvePool
from hindsched.searches.planner import KeptPlanner, Plan, Planner, Request
from hindsched.searches.rollout import work_remaining

__all__ = ["Lookahead", "LookaheadOptions"]


class LookaheadOptions(PluginOptions):
    """Options of the 1-step lookahead. The earlier version is ``delay_candidates: 0``."""

    max_candidates: int = Field(
        default=8, ge=1, description="joint actions from plans (optimistic and forbidding)"
    )
    delay_candidates: int = Field(
        default=4,
        ge=0,
        description="joint actions delaying a risky attempt of the optimistic action (0: none)",
    )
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
    max_time_s: float | None = Field(
        default=None,
        gt=0,
        description="wall-time budget per decision: candidates left unevaluated when it ends",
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
        self._planner = KeptPlanner()

    def close(self) -> None:
        """Stop worker processes."""
        self._pool.close()

    def decide(self, state: State, domain: Domain, solver: Solver) -> Decision:
        began = time.perf_counter()
        budget = self.options.max_time_s
        deadline = None if budget is None else began + budget
        planner = self._planner_for(domain, solver)
        calls0, hits0 = planner.calls, planner.hits
        candidates = self._candidates(state, planner, deadline)
        if not candidates:
            raise InvalidActionError(
                f"search lookahead: solver {solver.name} found no schedule at t={state.time}"
            )
        scored: list[tuple[float, Action]] = []
        for action, plan in candidates.items():  # the optimistic plan's action first
            value = self._evaluate(state, action, planner, plan, deadline, first=not scored)
            scored.append((value, action))
            if deadline is not None and time.perf_counter() > deadline:
                break
        scored.sort(key=lambda x: (x[0], x[1]))
        value, action = scored[0]
        used = time.perf_counter() - began
        stats = {
            "candidates": len(candidates),
            "solver_calls": planner.calls - calls0,
            "cache_hits": planner.hits - hits0,
            "values": [round(v, 3) for v, _ in scored],
            "budget_s": budget,
            "used_s": round(used, 6),
            "unexplored": len(candidates) - len(scored),
            "alternatives": [
                {"action": [list(p) for p in a], "expected_makespan": round(v, 3)}
                for v, a in scored
            ],
        }
        return Decision(action, value, stats, used)

    def _planner_for(self, domain: Domain, solver: Solver) -> Planner:
        return self._planner.get(
            lambda: Planner(domain, solver, self.options.time_limit_s, self._pool), domain, solver
        )

    def _candidates(
        self, state: State, planner: Planner, deadline: float | None = None
    ) -> dict[Action, Plan]:
        """First actions of the optimistic plan, of plans forbidding one of its moves, and
        of delays of its risky attempts (each with the plan that warm-starts its rollouts)."""
        # nothing in time: the dispatching rule's plan
        base = planner.plan_many([Request(state)], deadline, fallback=True)[0]
        if base is None:
            return {}
        first = base.trajectory.actions[0] if base.trajectory.steps else ()
        found: dict[Action, Plan] = {first: base}
        requests = [
            Request(state, forbidden=frozenset({pair}), warm_start=base.schedule) for pair in first
        ]
        if _late(deadline):
            requests = []
        for plan in planner.plan_many(requests, deadline):
            if len(found) >= self.options.max_candidates:
                break
            if plan is not None and plan.trajectory.steps:
                found.setdefault(plan.trajectory.actions[0], plan)
        delays = 0
        for action in _delays(state, planner.domain, first):
            if delays >= self.options.delay_candidates:
                break
            if action not in found:
                found[action] = base
                delays += 1
        return found

    def _evaluate(
        self,
        state: State,
        action: Action,
        planner: Planner,
        plan: Plan,
        deadline: float | None = None,
        first: bool = False,
    ) -> float:
        """Expected makespan over the next epoch's outcomes, optimistic beyond. Under a
        deadline, the first candidate keeps its plan's makespan when the budget leaves no
        rollout."""
        started = apply_action(state, action)
        if not started.running or _late(deadline):
            return float(plan.makespan)
        outcomes = transitions(started, planner.domain)[: self.options.max_outcomes]
        rollouts = planner.plan_many(
            [Request(tr.state, warm_start=plan.schedule) for tr in outcomes], deadline
        )
        weight = total = 0.0
        for tr, rollout in zip(outcomes, rollouts, strict=True):
            if rollout is None:
                continue
            weight += tr.probability
            risk = self._risk(rollout, planner, deadline)
            total += tr.probability * (rollout.makespan + risk)
        if weight > 0:
            return total / weight
        return float(plan.makespan) if first and deadline is not None else float("inf")

    def _risk(self, rollout: Plan, planner: Planner, deadline: float | None = None) -> float:
        """First-order expected delay of the contingencies an optimistic rollout runs into:
        each alternative outcome along it, weighted by its probability at that step,
        valued by an optimistic rollout from the contingency state (one at a time)."""
        if self.options.rollout_contingencies == 0 or _late(deadline):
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
            [Request(tr.state, warm_start=rollout.schedule) for tr in branches], deadline
        )
        return math.fsum(
            tr.probability * max(0.0, p.makespan - rollout.makespan)
            for tr, p in zip(branches, plans, strict=True)
            if p is not None
        )


def _late(deadline: float | None) -> bool:
    return deadline is not None and time.perf_counter() > deadline


def _risky(state: State, domain: Domain, task: str, agent: str) -> bool:
    """Whether the attempt can fail: visibly (a contingency outcome) or latently (a failure
    probability revealed later, e.g. by a test)."""
    if state.problem.task(task).failure_prob(agent) > 0:
        return True
    return any(not o.nominal and o.probability > 0 for o in domain.outcomes(state, task, agent))


def _delays(state: State, domain: Domain, first: Action) -> list[Action]:
    """Per risky attempt of ``first`` (most work remaining first): ``first`` without it,
    then with its agent on the safe ready task of most work remaining that ``first``
    leaves. Actions that would leave the cell with nothing under way are skipped."""
    problem = state.problem
    used = {t for t, _ in first}
    risky = sorted(
        ((t, a) for t, a in first if _risky(state, domain, t, a)),
        key=lambda p: (-work_remaining(state, p[0]), p),
    )
    found: list[Action] = []
    for pair in risky:
        rest = [p for p in first if p != pair]
        _, agent = pair
        safe = sorted(
            (
                t
                for t in state.ready
                if t not in used
                and agent in problem.task(t).durations
                and not _risky(state, domain, t, agent)
            ),
            key=lambda t: (-work_remaining(state, t), t),
        )
        options = [make_action(rest)]
        if safe:
            options.append(make_action([*rest, (safe[0], agent)]))
        found += [a for a in options if a or state.running]
    return found
