"""``expectation``, ``consensus``, ``regret``: online stochastic optimization (Bent & Van
Hentenryck, *Online Stochastic Combinatorial Optimization*, MIT Press 2006).

At each decision: sample scenarios conditioned on the state (fresh draws for future
attempts, draws for the running tasks that agree with what the state shows), and
solve each one *clairvoyantly* — knowing its draws, every way of making or avoiding
its failing attempts, the best kept (core/clairvoyance.py). The candidate root
actions are the first joint actions of those clairvoyant optima, most voted first,
and the first action of the most-likely (reactive) plan. The rules (book ch. 2):

- **expectation** (Alg. E): each candidate is evaluated on every scenario — the
  scenario's next epoch after the candidate, then its clairvoyant optimum from there —
  and the least mean makespan wins (candidates x scenarios offline solves);
- **consensus** (Alg. C): each scenario's optimum votes for its first action; the
  most voted wins, no candidate is evaluated (one offline solve per scenario);
- **regret** (Alg. R): a candidate's value on a scenario is the scenario's optimum
  plus a cheap regret estimate: zero for the optimum's own first action, else how much
  a quick schedule (the ``estimator`` solver) after the candidate is longer than the
  same quick schedule after the optimum's first action, both in the optimum's case.

Scenario samples are seeded by ``seed``, the run's seed and the decision's index:
the same config and seed give the same decisions. ``max_time_s`` stops sampling and
evaluation when spent, and the rule then decides on the scenarios evaluated for
every candidate.
"""

from __future__ import annotations

import math
import statistics
import time
from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np
from pydantic import Field

from hindsched.core.clairvoyance import (
    ClairvoyantPlan,
    clairvoyant_optimum,
    clairvoyant_problem,
    first_action,
    forced_failures,
    sample_scenarios,
    scenario_step,
)
from hindsched.core.domain import Domain, Scenario
from hindsched.core.dynamics import Action
from hindsched.core.errors import InvalidActionError
from hindsched.core.options import PluginOptions
from hindsched.core.plugins import get_plugin
from hindsched.core.schedule import Schedule
from hindsched.core.scheduling import SchedulingProblem, determinize
from hindsched.core.search import Decision, Search
from hindsched.core.solver import Solver
from hindsched.core.state import Phase, State
from hindsched.searches.planner import time_share
from hindsched.solvers.dispatch import dispatch_schedule

__all__ = ["Consensus", "Expectation", "OSCOOptions", "Regret"]

_CACHE_SIZE = 20_000


class OSCOOptions(PluginOptions):
    """Options of the online stochastic optimization searches."""

    scenarios: int = Field(default=10, ge=1, description="scenarios sampled per decision")
    candidates: int = Field(
        default=4, ge=1, description="root actions compared (most voted, and the optimistic one)"
    )
    seed: int = Field(default=0, ge=0, description="seed of the scenario sampler")
    time_limit_s: float | None = Field(
        default=None, gt=0, description="solver time limit per call (default: the solver's)"
    )
    max_time_s: float | None = Field(
        default=None, gt=0, description="stop a decision's sampling and evaluation after this"
    )
    non_delay: bool = Field(
        default=False,
        description="drop candidates leaving an agent idle beside a ready task it could start "
        "(the optimistic plan's action stays)",
    )
    estimator: dict[str, Any] = Field(
        default_factory=lambda: {"name": "dispatch", "rule": "eft"},
        description="regret only: the solver plugin (name and options) of the quick schedules",
    )


class _Solves:
    """Offline solves for one domain and solver, cached by determinized problem."""

    def __init__(self, solver: Solver, time_limit_s: float | None) -> None:
        self.solver = solver
        self.time_limit_s = time_limit_s
        self.deadline: float | None = None  # a decision's, under max_time_s
        self._cache: dict[SchedulingProblem, Schedule] = {}
        self.calls = 0
        self.hits = 0

    def __call__(self, problem: SchedulingProblem) -> Schedule:
        cached = self._cache.get(problem)
        if cached is not None:
            self.hits += 1
            return cached
        if len(self._cache) >= _CACHE_SIZE:
            self._cache.clear()
        limit, cut = self.time_limit_s, False
        deadline = getattr(self, "deadline", None)  # (absent from older snapshots)
        if deadline is not None:  # limited to the time left (a cut result is not kept)
            own = limit if limit is not None else float(self.solver.options.time_limit_s)
            limit = time_share(deadline, 1, own_limit_s=own)
            cut = limit < own
        schedule = self.solver.solve(problem, None, limit)
        if not cut:
            self._cache[problem] = schedule
        self.calls += 1
        return schedule


@dataclass
class _Round:
    """One decision's samples, optima, candidates and values."""

    state: State
    scenarios: list[Scenario] = field(default_factory=list)
    optima: list[ClairvoyantPlan | None] = field(default_factory=list)
    firsts: list[Action | None] = field(default_factory=list)
    candidates: list[Action] = field(default_factory=list)
    votes: Counter[Action] = field(default_factory=Counter)
    values: dict[Action, list[float]] = field(default_factory=dict)
    unexplored: int = 0


class OnlineStochastic(Search):
    """Shared machinery: sampling, clairvoyant optima, candidates; subclasses set the rule."""

    rule: ClassVar[str] = ""
    Options = OSCOOptions
    options: OSCOOptions

    def __init__(self, options: OSCOOptions | Mapping[str, Any] | None = None) -> None:
        super().__init__(options)
        self.reset()

    def reset(self, seed: int = 0) -> None:
        self._run_seed = seed
        self._decisions = 0
        self._solves: _Solves | None = None
        self._quick: _Solves | None = None

    def decide(self, state: State, domain: Domain, solver: Solver) -> Decision:
        began = time.perf_counter()
        deadline = None if self.options.max_time_s is None else began + self.options.max_time_s
        solves = self._solves_for(solver)
        calls0, hits0 = solves.calls, solves.hits
        rng = np.random.default_rng([self.options.seed, self._run_seed, self._decisions])
        self._decisions += 1
        solves.deadline = deadline
        try:
            optimistic = self._optimistic(state, domain, solves)
            rnd = self._sample(state, domain, rng, solves, deadline)
            rnd.candidates = self._candidates(rnd, optimistic)
            self.evaluate(rnd, domain, solves, deadline)
        finally:
            solves.deadline = None
        ranked = self.rank(rnd, optimistic)
        action, value = ranked[0]
        stats = {
            "rule": self.rule,
            "scenarios": sum(o is not None for o in rnd.optima),
            "candidates": len(rnd.candidates),
            "votes": {_key(a): n for a, n in rnd.votes.most_common()},
            "solver_calls": solves.calls - calls0,
            "cache_hits": solves.hits - hits0,
            "alternatives": [
                {"action": [list(p) for p in a], "expected_makespan": _finite(v)} for a, v in ranked
            ],
            "budget_s": self.options.max_time_s,
            "used_s": time.perf_counter() - began,
            "unexplored": rnd.unexplored,
        }
        return Decision(action, _finite(value), stats, time.perf_counter() - began)

    # -- shared steps -------------------------------------------------------------------------
    def _solves_for(self, solver: Solver) -> _Solves:
        if self._solves is None or self._solves.solver is not solver:
            self._solves = _Solves(solver, self.options.time_limit_s)
        return self._solves

    def _optimistic(self, state: State, domain: Domain, solves: _Solves) -> Action:
        """The first action of the most-likely plan (what reactive replanning would start)."""
        schedule = solves(determinize(state, domain))
        if not schedule.has_solution and solves.deadline is not None:
            schedule = dispatch_schedule(determinize(state, domain))  # nothing in time
        if not schedule.has_solution:
            raise InvalidActionError(
                f"search {self.name}: solver {solves.solver.name} found no schedule at "
                f"t={state.time}"
            )
        return first_action(state, schedule)

    def _sample(
        self,
        state: State,
        domain: Domain,
        rng: np.random.Generator,
        solves: _Solves,
        deadline: float | None,
    ) -> _Round:
        """Sample scenarios and solve each clairvoyantly from the state, while time lasts."""
        rnd = _Round(state)
        scenarios = sample_scenarios(state, domain, rng, self.options.scenarios)
        for i, scenario in enumerate(scenarios):
            if _late(deadline) and rnd.optima:
                rnd.unexplored += len(scenarios) - i
                break
            plan = clairvoyant_optimum(state, domain, scenario, solves)
            first = None if plan is None else first_action(state, plan.schedule)
            if first is not None and not first and not state.running:
                first = None  # waiting with nothing under way is no action
            rnd.scenarios.append(scenario)
            rnd.optima.append(plan)
            rnd.firsts.append(first)
            if first is not None:
                rnd.votes[first] += 1
        return rnd

    def _candidates(self, rnd: _Round, optimistic: Action) -> list[Action]:
        """The most voted first actions, the optimistic plan's among them."""
        voted = [a for a in rnd.votes if not self.options.non_delay or _non_delay(rnd.state, a)]
        ranked = sorted(voted, key=lambda a: (-rnd.votes[a], a != optimistic, a))
        chosen = ranked[: self.options.candidates]
        if optimistic not in chosen:
            chosen = [*chosen[: self.options.candidates - 1], optimistic]
        return chosen

    def evaluate(
        self, rnd: _Round, domain: Domain, solves: _Solves, deadline: float | None
    ) -> None:
        """Fill ``rnd.values``: per candidate, its value on each scenario evaluated."""

    def rank(self, rnd: _Round, optimistic: Action) -> list[tuple[Action, float]]:
        """Candidates best first with their expected makespans, by mean value; ties go to
        the most voted, then to the optimistic plan's action."""
        n = min((len(v) for v in rnd.values.values()), default=0)
        means = {a: _mean(rnd.values.get(a, [])[:n]) for a in rnd.candidates}
        if n == 0:  # nothing evaluated in time: the optimistic plan, valued by the optima
            means = {a: _optima_mean(rnd, None) for a in rnd.candidates}
        order = sorted(rnd.candidates, key=lambda a: (means[a], -rnd.votes[a], a != optimistic, a))
        return [(a, means[a]) for a in order]

    def step_optimum(
        self, rnd: _Round, domain: Domain, solves: _Solves, action: Action, i: int
    ) -> float:
        """The clairvoyant makespan of scenario ``i`` after starting ``action`` now."""
        optimum = rnd.optima[i]
        if optimum is not None and rnd.firsts[i] == action:
            return float(optimum.makespan)  # its own first action: the optimum itself
        scenario = rnd.scenarios[i]
        nxt = scenario_step(rnd.state, domain, action, scenario)
        if nxt.is_goal:
            return float(nxt.time)
        plan = clairvoyant_optimum(nxt, domain, scenario, solves)
        return math.inf if plan is None else float(plan.makespan)


class Expectation(OnlineStochastic):
    """Expectation: every candidate evaluated clairvoyantly on every scenario."""

    name = "expectation"
    rule = "expectation"

    def evaluate(
        self, rnd: _Round, domain: Domain, solves: _Solves, deadline: float | None
    ) -> None:
        rnd.values = {a: [] for a in rnd.candidates}
        for i in range(len(rnd.scenarios)):
            for k, a in enumerate(rnd.candidates):
                if _late(deadline):  # the rule decides on the scenarios every candidate had
                    rnd.unexplored += (len(rnd.scenarios) - i) * len(rnd.candidates) - k
                    return
                rnd.values[a].append(self.step_optimum(rnd, domain, solves, a, i))


class Consensus(OnlineStochastic):
    """Consensus: each scenario's clairvoyant optimum votes for its first action."""

    name = "consensus"
    rule = "consensus"

    def rank(self, rnd: _Round, optimistic: Action) -> list[tuple[Action, float]]:
        """Most voted first (ties: the optimistic action, then the lower optima); each
        valued by the mean clairvoyant makespan of the scenarios that voted for it."""
        means = {a: _optima_mean(rnd, a) for a in rnd.candidates}
        order = sorted(rnd.candidates, key=lambda a: (-rnd.votes[a], a != optimistic, means[a], a))
        return [(a, means[a]) for a in order]


class Regret(OnlineStochastic):
    """Regret: each scenario's optimum plus a quick estimate of each candidate's regret."""

    name = "regret"
    rule = "regret"

    def evaluate(
        self, rnd: _Round, domain: Domain, solves: _Solves, deadline: float | None
    ) -> None:
        quick = self._quick_for()
        rnd.values = {a: [] for a in rnd.candidates}
        for i, optimum in enumerate(rnd.optima):
            if _late(deadline) and i > 0:
                rnd.unexplored += (len(rnd.optima) - i) * len(rnd.candidates)
                return
            if optimum is None:
                for a in rnd.candidates:
                    rnd.values[a].append(math.inf)
                continue
            own = rnd.firsts[i]
            base = None if own is None else self._quick_value(rnd, domain, quick, own, i)
            for a in rnd.candidates:
                if a == own or base is None:
                    rnd.values[a].append(float(optimum.makespan))
                    continue
                other = self._quick_value(rnd, domain, quick, a, i)
                regret = math.inf if other is None else max(0.0, other - base)
                rnd.values[a].append(optimum.makespan + regret)

    def _quick_for(self) -> _Solves:
        if self._quick is None:
            spec = dict(self.options.estimator)
            solver = get_plugin("solver", str(spec.pop("name", "dispatch")))(spec)
            self._quick = _Solves(solver, None)
        return self._quick

    def _quick_value(
        self, rnd: _Round, domain: Domain, quick: _Solves, action: Action, i: int
    ) -> float | None:
        """A quick makespan of scenario ``i`` after ``action``, in the optimum's case."""
        optimum = rnd.optima[i]
        assert optimum is not None
        scenario = rnd.scenarios[i]
        nxt = scenario_step(rnd.state, domain, action, scenario)
        if nxt.is_goal:
            return float(nxt.time)
        failing, avoided = optimum.case
        pending = {t.id for t, ts in zip(nxt.problem.tasks, nxt.tasks, strict=True)
                   if ts.phase is Phase.PENDING}  # fmt: skip
        case = (
            forced_failures(nxt, domain, scenario) | {f for f in failing if f[0] in pending},
            frozenset(x for x in avoided if x[0] in pending),
        )
        problem = clairvoyant_problem(nxt, domain, scenario, case)
        if problem.infeasibility() is not None:
            return None
        schedule = quick(problem)
        if not schedule.has_solution or schedule.makespan is None:
            return None
        return float(nxt.time + schedule.makespan)


def _non_delay(state: State, action: Action) -> bool:
    """Whether no agent the action leaves idle could start a task it leaves ready."""
    busy = {a for _, a in action}
    started = {t for t, _ in action}
    idle = set(state.idle_agents) - busy
    return not any(
        a in idle for t in state.ready if t not in started for a in state.problem.task(t).durations
    )


def _late(deadline: float | None) -> bool:
    return deadline is not None and time.perf_counter() > deadline


def _mean(values: Sequence[float]) -> float:
    return statistics.fmean(values) if values else math.inf


def _optima_mean(rnd: _Round, action: Action | None) -> float:
    """Mean clairvoyant makespan of the scenarios whose optimum starts ``action`` (all
    scenarios for None, or when none voted for it)."""
    optima = [
        (float(o.makespan), first)
        for o, first in zip(rnd.optima, rnd.firsts, strict=True)
        if o is not None
    ]
    voters = [m for m, first in optima if first == action]
    return _mean(voters or [m for m, _ in optima])


def _finite(value: float) -> float | None:
    """A value for JSON: None for an action no scenario could finish."""
    return value if math.isfinite(value) else None


def _key(action: Action) -> str:
    return " ".join(f"{t}@{a}" for t, a in action) or "(wait)"
