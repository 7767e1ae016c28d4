"""``reactive``: the paper's R-MILP / constraint-program baseline (optimistic replanning).

Solve the most-likely determinization from the current state, follow its
schedule, and re-solve only when the state deviates from the plan (a failure,
an unexpected duration). It never reasons about contingencies ahead of time.

Anytime (issue 13; the paper's note to practitioners: approximate the best
allocation "for a fixed computation budget and dispatch the best tasks"): with
``max_time_s`` the replanning call's time limit is cut to what is left of the
budget, and the solver returns its best schedule so far; if it has none by then,
a dispatching-rule schedule is followed. Decision stats report ``budget_s``,
``used_s`` and ``unexplored`` (1 when the budget cut the call short).
"""

from __future__ import annotations

import time

from pydantic import Field

from hindsched.core.domain import Attempt, Domain
from hindsched.core.dynamics import Action
from hindsched.core.errors import InvalidActionError
from hindsched.core.options import PluginOptions
from hindsched.core.plugins import get_plugin
from hindsched.core.schedule import Schedule, Status
from hindsched.core.search import Decision, Search
from hindsched.core.solver import Solver
from hindsched.core.state import State
from hindsched.searches.planner import KeptPlanner, Plan, Planner

__all__ = ["Reactive", "ReactiveOptions"]

_RESERVE = 0.1
"""Share of the budget kept for what follows the solve (trajectory, bookkeeping)."""


class ReactiveOptions(PluginOptions):
    """Options of reactive replanning."""

    time_limit_s: float | None = Field(
        default=None, gt=0, description="solver time limit per call (default: the solver's)"
    )
    max_time_s: float | None = Field(
        default=None,
        gt=0,
        description="wall-clock budget per decision (None: unbounded); the replanning call "
        "returns its best schedule so far when it ends",
    )


class Reactive(Search):
    """Optimistic replanning: follow the most-likely schedule, re-solve on deviation."""

    name = "reactive"
    Options = ReactiveOptions
    options: ReactiveOptions

    def __init__(self, options: ReactiveOptions | dict | None = None) -> None:
        super().__init__(options)
        self.reset()

    def reset(self, seed: int = 0) -> None:
        self._planner = KeptPlanner()
        self._fallback = KeptPlanner()
        self._expected: dict[State, Action] = {}
        self._schedule: Schedule | None = None
        self._makespan: int | None = None

    def decide(self, state: State, domain: Domain, solver: Solver) -> Decision:
        began = time.perf_counter()
        planner = self._planner_for(domain, solver)
        calls0, hits0 = planner.calls, planner.hits
        replanned = state not in self._expected
        cut = False
        if replanned:
            plan, cut = self._replan(state, planner, solver, began)
            if plan is None:
                raise InvalidActionError(
                    f"search reactive: solver {solver.name} found no schedule at t={state.time}"
                )
            self._expected = {step.state: step.action for step in plan.trajectory.steps}
            self._schedule = plan.schedule
            self._makespan = plan.makespan
        used = time.perf_counter() - began
        stats = {
            "replanned": replanned,
            "solver_calls": planner.calls - calls0,
            "cache_hits": planner.hits - hits0,
            "budget_s": self.options.max_time_s,
            "used_s": round(used, 4),
            "unexplored": int(cut),
        }
        return Decision(self._expected[state], self._makespan, stats, used)

    def _replan(
        self, state: State, planner: Planner, solver: Solver, began: float
    ) -> tuple[Plan | None, bool]:
        """The plan from ``state`` and whether the budget cut its solve short."""
        budget = self.options.max_time_s
        if budget is None:
            return planner.plan(
                state, forbidden=self._forbidden(state), warm_start=self._schedule
            ), False
        configured = planner.time_limit_s or float(getattr(solver.options, "time_limit_s", 0))
        left = budget * (1 - _RESERVE) - (time.perf_counter() - began)
        limit = max(0.01, left if not configured else min(configured, left))
        planner.time_limit_s = limit
        try:
            plan = planner.plan(state, forbidden=self._forbidden(state), warm_start=self._schedule)
        finally:
            planner.time_limit_s = self.options.time_limit_s
        if plan is None:
            # nothing found in the time left: follow the dispatching rule's schedule
            fallback = self._fallback_for(planner.domain)
            plan = fallback.plan(state, forbidden=self._forbidden(state), warm_start=self._schedule)
            return plan, True
        # cut short: the budget, not the solver's own limits, ended an unproven search
        schedule = plan.schedule
        cut = (
            (not configured or limit < configured)
            and schedule.status is not Status.OPTIMAL
            and schedule.wall_time_s >= 0.9 * limit
        )
        return plan, cut

    def _forbidden(self, state: State) -> frozenset[Attempt]:
        """Attempts the plans from ``state`` may not make: none (the hedges forbid some)."""
        return frozenset()

    def _fallback_for(self, domain: Domain) -> Planner:
        return self._fallback.get(
            lambda: Planner(domain, get_plugin("solver", "dispatch")({})), domain
        )

    def _planner_for(self, domain: Domain, solver: Solver) -> Planner:
        return self._planner.get(
            lambda: Planner(domain, solver, self.options.time_limit_s), domain, solver
        )
