"""``reactive``: the paper's R-MILP / constraint-program baseline (optimistic replanning).

Solve the most-likely determinization from the current state, follow its
schedule, and re-solve only when the state deviates from the plan (a failure,
an unexpected duration). It never reasons about contingencies ahead of time.
"""

from __future__ import annotations

import time

from pydantic import Field

from hindsched.core.domain import Domain
from hindsched.core.dynamics import Action
from hindsched.core.errors import InvalidActionError
from hindsched.core.options import PluginOptions
from hindsched.core.schedule import Schedule
from hindsched.core.search import Decision, Search
from hindsched.core.solver import Solver
from hindsched.core.state import State
from hindsched.searches.planner import Planner

__all__ = ["Reactive", "ReactiveOptions"]


class ReactiveOptions(PluginOptions):
    """Options of reactive replanning."""

    time_limit_s: float | None = Field(
        default=None, gt=0, description="solver time limit per call (default: the solver's)"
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
        self._planner: Planner | None = None
        self._expected: dict[State, Action] = {}
        self._schedule: Schedule | None = None
        self._makespan: int | None = None

    def decide(self, state: State, domain: Domain, solver: Solver) -> Decision:
        began = time.perf_counter()
        planner = self._planner_for(domain, solver)
        calls0, hits0 = planner.calls, planner.hits
        replanned = state not in self._expected
        if replanned:
            plan = planner.plan(state, warm_start=self._schedule)
            if plan is None:
                raise InvalidActionError(
                    f"search reactive: solver {solver.name} found no schedule at t={state.time}"
                )
            self._expected = {step.state: step.action for step in plan.trajectory.steps}
            self._schedule = plan.schedule
            self._makespan = plan.makespan
        stats = {
            "replanned": replanned,
            "solver_calls": planner.calls - calls0,
            "cache_hits": planner.hits - hits0,
        }
        return Decision(self._expected[state], self._makespan, stats, time.perf_counter() - began)

    def _planner_for(self, domain: Domain, solver: Solver) -> Planner:
        if (
            self._planner is None
            or self._planner.domain is not domain
            or (self._planner.solver is not solver)
        ):
            self._planner = Planner(domain, solver, self.options.time_limit_s)
        return self._planner
