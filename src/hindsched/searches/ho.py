"""``ho``: hindsight optimization with recovery, mitigation and prevention (paper Alg. 2).

The first determinization is the most likely one from the root; its schedule,
replayed into a trajectory, seeds the policy tree. Then, per iteration, a
contingency state is selected (lower confidence bound at state nodes; at action
nodes the unexplored leaf of highest path probability × estimated value gap,
``leaf_priority: impact``, the default, or of highest path probability alone, the
paper's ``probability``) and reasoned about in hindsight:

- recovery (eq. 12): re-plan from the contingency state;
- mitigation (eq. 13): re-plan from the root knowing the failures on its path;
- prevention (eq. 14): re-plan from the root without the failing (task, agent)
  pairs that another agent could do — and, with ``prevention_base: incumbent`` (the
  default; ``path`` is the paper's), without the risky attempts that the root action
  on the selected path already avoids, so that insurance builds up failure by failure
  instead of trading one prevented failure for another.

The trajectories are merged into the tree and costs backed up (eq. 15). The
exploration stage uses all three mechanisms, the exploitation stage recovery
only. The root action of lowest expected makespan is returned (``value: tree``, the
default; with ``unexplored: ignore``, ``reuse_tree: false``, ``min_path_prob: 0``,
``ucb_relative: false`` and ``prevention_base: path`` it is Algorithm 2 as written:
without estimates every outcome weighs 1, so the leaf priority is the path
probability whatever ``leaf_priority`` says).

Budgets are per decision, as in the paper: a decision makes its own calls whatever
the subtree it inherits with ``reuse_tree`` holds. ``reuse_budget: true`` (not the
paper's accounting; issue 13) counts the trajectories of each mechanism that already
went through the reused root against the decision's budgets, topping them up as MCTS
with tree reuse does: a decision whose state the previous one explored well makes
few calls or none (stats ``inherited``).

With ``value: scenarios`` the root decision is made on a common footing instead: the same
three mechanisms make candidate root plans — the optimistic plan (eq. 12 from
the root), and per failure set the sampled scenarios reveal, a mitigation plan
(eq. 13) and a prevention plan (eq. 14) — and every candidate is valued on the
same sampled scenarios with recovery plans at each deviation
(:mod:`hindsched.searches.scenarios`); the optimistic plan is left only for a
candidate whose paired improvement, on scenarios it was not selected on, is
significant. The chosen plan is then followed, as reactive replanning follows its
own, until the state leaves it (``revalue: deviation``): a failure, or a risky
attempt that outlives its failure time, calls for a new valuation. It removes the
optimizer's curse by construction, but in the paper regime it captured less of the
room than the tree (12 % against 39 % over 150 runs at 26 tasks, docs/results.md):
the held-out confirmation rarely lets it leave the optimistic plan, so the tree
stays the default.
"""

from __future__ import annotations

import math
import time
from collections import deque
from collections.abc import Callable, Iterator, Mapping
from typing import Any, Literal

from pydantic import Field, model_validator

from hindsched.core.domain import Attempt, Domain, Scenario
from hindsched.core.dynamics import Action
from hindsched.core.errors import InvalidActionError
from hindsched.core.options import PluginOptions, coerce_options
from hindsched.core.plugins import get_plugin
from hindsched.core.search import Decision, Search
from hindsched.core.solver import Solver
from hindsched.core.state import Phase, State
from hindsched.searches.parallel import SolvePool
from hindsched.searches.planner import KeptPlanner, Plan, Planner, Request
from hindsched.searches.scenarios import (
    Candidate,
    Rollout,
    choose,
    rollout,
    sample_scenarios,
    suffix,
    worse,
)
from hindsched.searches.tree import ActionNode, PolicyTree, StateNode

__all__ = ["HOOptions", "HindsightOptimization"]

_MIN_CALL_S = 0.05
"""Under a wall-clock budget, the least time limit a call of an iteration gets; an
iteration whose calls cannot each have it (and their measured overhead) is not started."""

_OVERHEAD_WINDOW = 16
"""Decisions whose measured overheads a decision under a wall-clock budget reserves from its
first iteration on (the largest of them)."""

_FIRST_RESERVE = 0.1
"""Share of the time left that the root's first solve, cut to the budget, leaves at least
for building its model and integrating its plan (as reactive replanning's reserve); more
when a root solve of an earlier decision was seen to need more."""


class HOOptions(PluginOptions):
    """Options of hindsight optimization. Budgets count reasoning-mechanism calls, as in
    the paper (incapacitated: 20 and 40; failure testing: 10 and 30)."""

    exploration_calls: int = Field(
        default=20, ge=0, description="mitigation calls, and prevention calls, per decision"
    )
    exploitation_calls: int = Field(
        default=40, ge=1, description="recovery calls per decision, exploration stage included"
    )
    recovery: bool = Field(default=True, description="use the recovery mechanism (eq. 12)")
    mitigation: bool = Field(default=True, description="use the mitigation mechanism (eq. 13)")
    prevention: bool = Field(default=True, description="use the prevention mechanism (eq. 14)")
    ucb_c: float = Field(
        default=0.05, ge=0, description="exploration constant, relative to the root's cost"
    )
    time_limit_s: float | None = Field(
        default=None, gt=0, description="solver time limit per call (default: the solver's)"
    )
    workers: int = Field(default=1, ge=1, description="processes for independent solver calls")
    exploit_leaves: int = Field(
        default=1,
        ge=1,
        description="exploitation: recovery calls under way at once (a window): a leaf is "
        "selected, the others under way held out, whenever fewer are, and plans are "
        "integrated oldest first while the workers solve the rest; the decision depends on "
        "it, never on workers (1: the paper's one leaf per iteration)",
    )
    max_time_s: float | None = Field(
        default=None, gt=0, description="stop a decision's search after this wall time"
    )
    root_solver: dict[str, Any] = Field(
        default_factory=dict,
        description="solver options changed for one solve from the root at every decision, "
        "the subtree reused or not (e.g. {max_deterministic_time: 1.0} when the tree's calls "
        "get less work): the tree then holds the plan reactive replanning with those options "
        "follows; empty: the root is solved like any call, when its tree is new",
    )
    reuse_tree: bool = Field(
        default=True, description="keep the subtree of the state reached at the next decision"
    )
    reuse_budget: bool = Field(
        default=False,
        description="with reuse_tree, count the trajectories a reused subtree already holds "
        "against the decision's call budgets (topped up, as MCTS with tree reuse; not the "
        "paper's per-decision budget)",
    )
    switch_margin: float = Field(
        default=0.0,
        ge=0,
        lt=1,
        description="keep the optimistic plan's action unless another is cheaper by this share",
    )
    unexplored: Literal["ignore", "estimate"] = Field(
        default="estimate",
        description="unexplored outcomes: left out of the mean (eq. 15) or estimated",
    )
    estimator: dict[str, Any] = Field(
        default_factory=lambda: {"name": "dispatch", "rule": "eft"},
        description="the solver plugin (name and options) giving the quick estimates",
    )
    min_path_prob: float = Field(
        default=1e-3,
        ge=0,
        lt=1,
        description="contingency states less likely than this (from the root) are not explored",
    )
    backup: Literal["min", "visits"] = Field(
        default="min",
        description="a state's cost: min over actions (eq. 15) or its most visited action's",
    )
    leaf_priority: Literal["probability", "impact"] = Field(
        default="impact",
        description="leaves selected by path probability (the paper) or by probability x the "
        "outcome's estimated value gap (needs unexplored: estimate)",
    )
    prevention_base: Literal["path", "incumbent"] = Field(
        default="incumbent",
        description="prevention (eq. 14) forbids the failures on the selected path (path: the "
        "paper), or those and every risky attempt the path's root action already avoids",
    )
    ucb_relative: bool = Field(
        default=True, description="scale ucb_c by the root's cost (false: the paper's term)"
    )
    value: Literal["scenarios", "tree"] = Field(
        default="tree",
        description="root plans valued on common sampled scenarios, or by the tree (eq. 15)",
    )
    scenarios: int = Field(
        default=64, ge=2, description="sampled scenarios every candidate root plan is run on"
    )
    confidence_z: float = Field(
        default=1.0,
        ge=0,
        description="leave the optimistic plan only for a paired gain above z standard errors",
    )
    prevent_all: bool = Field(
        default=True,
        description="also a prevention candidate without every risky attempt a safe agent can do",
    )
    holdout: float = Field(
        default=0.5,
        ge=0,
        lt=1,
        description="share of the scenarios kept out of the selection to confirm a switch on",
    )
    race_z: float = Field(
        default=2.0,
        gt=0,
        description="stop valuing a candidate once worse than the first by z standard errors",
    )
    sample_seed: int = Field(default=0, description="seed of the sampled scenarios")
    revalue: Literal["deviation", "always"] = Field(
        default="deviation",
        description="value the candidates again only when the state leaves the chosen plan",
    )
    batch: int = Field(
        default=4, ge=1, description="scenarios per batch of rollouts (budgets checked between)"
    )

    @model_validator(mode="after")
    def _root_solver_is_the_tree_s(self) -> HOOptions:
        if self.root_solver and self.value != "tree":
            raise ValueError("root_solver is an option of value: tree")
        return self


class HindsightOptimization(Search):
    """Hindsight optimization: recover, mitigate and prevent contingencies (paper Alg. 2)."""

    name = "ho"
    Options = HOOptions
    options: HOOptions

    def __init__(self, options: HOOptions | Mapping[str, Any] | None = None) -> None:
        super().__init__(options)
        self._pool = SolvePool(self.options.workers)
        self.reset()

    @classmethod
    def check_solver(
        cls, options: PluginOptions, solver: type[Solver], solver_options: PluginOptions
    ) -> None:
        """``root_solver``'s changes must be options of the solver the search runs with."""
        changes = getattr(options, "root_solver", None)
        if changes:
            data = {**solver_options.model_dump(), **changes}
            coerce_options(solver.Options, data, "root_solver")

    def reset(self, seed: int = 0) -> None:
        self._planner = KeptPlanner()  # the tree's, for (domain, run solver)
        self._root = KeptPlanner()  # root_solver's, for (domain, run solver)
        self._tree: PolicyTree | None = None
        self._estimates = KeptPlanner()  # the estimator's, for (domain,)
        self._candidates: list[Candidate] = []
        self._expected = 0.0
        self._seed = seed
        self._decisions = 0

    def close(self) -> None:
        """Stop worker processes."""
        self._pool.close()

    def decide(self, state: State, domain: Domain, solver: Solver) -> Decision:
        if self.options.value == "scenarios":
            return self._decide_on_scenarios(state, domain, solver)
        began = time.perf_counter()
        planner = self._planner_for(domain, solver)
        root_planner = self._root_planner_for(domain, solver)
        calls0, hits0, solving0 = self._counters(planner, root_planner)
        tree = self._tree_for(state, domain)
        run = _Run(self.options, tree, planner, began)
        if self.options.reuse_budget:
            run.inherited = tree.inherited()
        # overheads measured in the last decisions (a snapshot of an older version has none):
        # a warm decision's first iteration reserves them as later iterations do
        recent: deque[tuple[float, float]] = getattr(self, "_overheads", None) or deque(
            maxlen=_OVERHEAD_WINDOW
        )
        if recent:
            run.overhead_s = max(o for o, _ in recent)
            run.root_overhead_s = max(r for _, r in recent)
        if root_planner is not None:
            run.solve_root(root_planner)
        elif not tree.root.explored:
            run.recover(tree.root)
        run.explore()
        run.exploit()
        if run.deadline is not None:
            recent.append((run.seen_overhead_s, run.seen_root_overhead_s))
        self._overheads = recent
        best = tree.best_action()
        if best is None:
            raise InvalidActionError(
                f"search ho: solver {solver.name} found no schedule at t={state.time}"
            )
        best = self._keep_optimistic(tree, planner, best)
        self._tree = tree
        calls1, hits1, solving1 = self._counters(planner, root_planner)
        stats = {
            **run.counts,
            "solver_calls": calls1 - calls0,
            "cache_hits": hits1 - hits0,
            "solver_s": round(solving1 - solving0, 4),
            "tree_states": tree.state_nodes,
            "tree_actions": tree.action_nodes,
            "root_actions": len(tree.root.children),
            "root_costs": sorted(
                round(a.cost, 3) for a in tree.root.children.values() if a.cost is not None
            ),
            "alternatives": chosen_first(
                [
                    {"action": [list(p) for p in a.action], "expected_makespan": a.cost}
                    for a in sorted(
                        (a for a in tree.root.children.values() if a.cost is not None),
                        key=lambda a: (a.cost, -a.visits),
                    )
                ],
                best.action,
                best.cost,
            ),
            "budget_s": self.options.max_time_s,
            "used_s": time.perf_counter() - began,
            "unexplored": tree.unexplored() if run.out_of_time() else 0,
        }
        stats.update(run.phases())
        if self.options.reuse_budget:
            stats["inherited"] = run.inherited
        return Decision(best.action, best.cost, stats, time.perf_counter() - began)

    def _decide_on_scenarios(self, state: State, domain: Domain, solver: Solver) -> Decision:
        began = time.perf_counter()
        planner = self._planner_for(domain, solver)
        calls0, hits0, solving0 = planner.calls, planner.hits, planner.solve_time_s
        followed = self._follow(state)
        if followed is not None:
            return followed
        # fresh samples per decision: sampling errors do not persist along a run
        samples = sample_scenarios(
            self._seed, f"{self.options.sample_seed}/{self._decisions}", self.options.scenarios
        )
        self._decisions += 1
        ev = _Evaluation(self.options, planner, state, samples, began)
        ev.seed(self._candidates)
        if not ev.candidates:
            raise InvalidActionError(
                f"search ho: solver {solver.name} found no schedule at t={state.time}"
            )
        ev.run()
        chosen, gain = ev.chosen, ev.gain
        self._candidates = [chosen]  # followed on while the state stays on its course
        stats = {
            **ev.counts,
            "solver_calls": planner.calls - calls0,
            "cache_hits": planner.hits - hits0,
            "solver_s": round(planner.solve_time_s - solving0, 4),
            "candidates": len(ev.candidates),
            "scenarios": ev.done,
            "confirmed_on": ev.confirmed,
            "chosen": chosen.kind,
            "gain": round(gain, 3),
            "alternatives": chosen_first(ev.alternatives(), chosen.action, ev.expected()),
            "budget_s": self.options.max_time_s,
            "used_s": time.perf_counter() - began,
            "unexplored": ev.unexplored(),
        }
        expected = ev.expected()
        self._expected = expected
        return Decision(chosen.action, expected, stats, time.perf_counter() - began)

    def _follow(self, state: State) -> Decision | None:
        """With ``revalue: deviation``, the chosen plan's next action while the state is
        on its course: nothing has happened that the valuation did not foresee."""
        if self.options.revalue != "deviation" or not self._candidates:
            return None
        rest = suffix(self._candidates[0].plan, state)
        if rest is None:
            return None
        action = rest.trajectory.steps[0].action
        stats = {
            "followed": True,
            "solver_calls": 0,
            "alternatives": [
                {"action": [list(p) for p in action], "expected_makespan": self._expected}
            ],
            "budget_s": self.options.max_time_s,
            "used_s": 0.0,
            "unexplored": 0,
        }
        return Decision(action, self._expected, stats, 0.0)

    def _keep_optimistic(self, tree: PolicyTree, planner: Planner, best: ActionNode) -> ActionNode:
        """The optimistic plan's action unless ``best`` beats it by the switch margin."""
        if self.options.switch_margin <= 0:
            return best
        plan = planner.plan(tree.root.state)
        if plan is None or not plan.trajectory.steps:
            return best
        optimistic = tree.root.children.get(plan.trajectory.actions[0])
        if optimistic is None or optimistic.cost is None or optimistic is best:
            return best
        assert best.cost is not None
        return (
            best if best.cost < optimistic.cost * (1 - self.options.switch_margin) else optimistic
        )

    def _planner_for(self, domain: Domain, solver: Solver) -> Planner:
        return self._planner.get(
            lambda: Planner(domain, solver, self.options.time_limit_s, self._pool), domain, solver
        )

    def _root_planner_for(self, domain: Domain, solver: Solver) -> Planner | None:
        """The planner of the root's solve with ``root_solver``'s options (None without).

        Kept while the domain and the run's solver stay the same, as ``_planner_for``.
        """
        changes = self.options.root_solver
        if not changes:
            return None
        return self._root.get(
            lambda: Planner(
                domain, solver.with_options(**changes), self.options.time_limit_s, self._pool
            ),
            domain,
            solver,
        )

    @staticmethod
    def _counters(*planners: Planner | None) -> tuple[int, int, float]:
        """Calls, cache hits and solving seconds of the planners, summed."""
        ps = [p for p in planners if p is not None]
        return (
            sum(p.calls for p in ps),
            sum(p.hits for p in ps),
            sum(p.solve_time_s for p in ps),
        )

    def _tree_for(self, state: State, domain: Domain) -> PolicyTree:
        old = self._tree
        if self.options.reuse_tree and old is not None and old.domain is domain:
            for act in old.root.children.values():
                node = act.children.get(state)
                if node is not None and node.explored and not node.dead:
                    return PolicyTree.rerooted(old, node)
        return PolicyTree(
            state,
            domain,
            self.options.backup,
            self._estimator(domain),
            self.options.min_path_prob,
            self.options.leaf_priority,
        )

    def _estimator(self, domain: Domain) -> Callable[[State], float | None] | None:
        """Quick makespan estimates of states by the estimator solver, cached."""
        if self.options.unexplored != "estimate":
            return None

        def make() -> Planner:
            spec = dict(self.options.estimator)
            return Planner(domain, get_plugin("solver", str(spec.pop("name", "dispatch")))(spec))

        return self._estimates.get(make, domain).makespan


class _Run:
    """One decision's search: budgets, counters and the three mechanisms."""

    def __init__(self, options: HOOptions, tree: PolicyTree, planner: Planner, began: float):
        self.o = options
        self.tree = tree
        self.planner = planner
        self.deadline = None if options.max_time_s is None else began + options.max_time_s
        self.began = began
        self.started = time.perf_counter()  # the tree is ready (reused or new)
        self.ended = self.started  # the last iteration ended
        self.overhead_s = 0.0  # measured: how long an iteration's round outlasts its limit
        self.root_overhead_s = 0.0  # measured: how long a root solve's iteration outlasts it
        self.seen_overhead_s = 0.0  # the two as measured in this decision (not carried over)
        self.seen_root_overhead_s = 0.0
        self.stopped = False  # an iteration was not started: no time left for its calls
        self._limit: float | None = None  # the time limit of the calls under way
        # with reuse_budget: trajectories of each mechanism the reused subtree already holds,
        # counted against this decision's budgets
        self.inherited: dict[str, int] = {}
        self.counts = {
            "iterations": 0,
            "recovery": 0,
            "mitigation": 0,
            "prevention": 0,
            "trajectories": 0,
            "merged": 0,
            "new_actions": 0,
            "shared_steps": 0,
        }

    def out_of_time(self) -> bool:
        return self.deadline is not None and (self.stopped or time.perf_counter() > self.deadline)

    def _rounds(self, calls: int) -> int:
        """Rounds of ``calls`` independent calls (one after another on each worker)."""
        return -(-calls // max(1, self.o.workers))

    def _time_for(self, calls: int) -> bool:
        """Whether ``calls`` can each have the least useful time limit (and their measured
        overhead) before the deadline."""
        if self.deadline is None:
            return True
        need = self._rounds(calls) * (_MIN_CALL_S + self._overhead())
        return self.deadline - time.perf_counter() >= need

    def _overhead(self) -> float:
        """What an iteration's round is reserved beyond its calls' limit: the overhead
        measured for iterations, or before any was (the first warm decision follows a
        decision of one root solve), the root solve's: its model building and plan
        integration are the same work (at 100 tasks, nearly a second: without it the
        second decision outlasted a 5 s budget by up to 1.4 s in 10 of 11 runs)."""
        return self.overhead_s if self.overhead_s > 0 else self.root_overhead_s

    def spent(self, kind: str) -> int:
        """Calls of ``kind`` counted against this decision's budget: its own, and with
        ``reuse_budget`` the trajectories of that mechanism its reused subtree holds."""
        return self.counts[kind] + self.inherited.get(kind, 0)

    def explore(self) -> None:
        """Exploration stage: all three mechanisms per selected contingency state."""
        o = self.o
        wants_m = o.mitigation and o.exploration_calls > 0
        wants_p = o.prevention and o.exploration_calls > 0
        while not self.out_of_time():
            m_left = wants_m and self.spent("mitigation") < o.exploration_calls
            p_left = wants_p and self.spent("prevention") < o.exploration_calls
            if not (m_left or p_left) or self.spent("recovery") >= o.exploitation_calls:
                return
            node = self.tree.select(o.ucb_c, o.ucb_relative)
            if node is None:
                return
            self.iterate(node, m_left, p_left)

    def exploit(self) -> None:
        """Exploitation stage: recovery only, until its budget is spent."""
        try:
            if not self.o.recovery:
                return
            window = self.o.exploit_leaves
            if self.deadline is not None:  # calls queued behind others would outlast it
                window = min(window, self.o.workers)
            if window > 1:
                self._exploit_window(window)
                return
            while self.spent("recovery") < self.o.exploitation_calls and not self.out_of_time():
                node = self.tree.select(self.o.ucb_c, self.o.ucb_relative)
                if node is None:
                    return
                self.recover(node)
        finally:
            self.ended = time.perf_counter()

    def _exploit_window(self, window: int) -> None:
        """Exploitation with up to ``window`` recovery calls under way: a leaf is selected
        (the ones under way held out of selection) whenever fewer are, and the oldest
        call's plan is integrated first, while the workers solve the others. Every
        selection sees the plans of all but the last ``window - 1`` calls, the same
        whatever the workers: they change when a plan comes, never which."""
        under_way: deque[tuple[StateNode, Iterator[Plan | None]]] = deque()
        budget = self.o.exploitation_calls
        while True:
            while (
                len(under_way) < window
                and self.spent("recovery") + len(under_way) < budget
                and not self.out_of_time()
            ):
                node = self.tree.select(self.o.ucb_c, self.o.ucb_relative)
                if node is None:
                    break
                if self.tree.root.explored and not self._time_for(1):
                    self.stopped = True  # the call would outlast the budget
                    break
                self.tree.hold(node)
                self.counts["iterations"] += 1
                under_way.append((node, self._plan_iter([_recovery_request(node)])))
                self._limit = None  # calls overlap: no iteration's overhead is measured
            if not under_way:
                return
            node, plans = under_way.popleft()
            plan = next(plans)
            self.counts["recovery"] += 1
            self._integrate("recovery", node, plan)  # out of the hold, as is a dead end

    def phases(self) -> dict[str, float]:
        """Seconds before the first iteration (the tree reused or made) and after the last
        (the decision's answer and stats): what no call's limit covers."""
        return {
            "setup_s": round(self.started - self.began, 4),
            "tail_s": round(time.perf_counter() - self.ended, 4),
        }

    def recover(self, node: StateNode) -> None:
        self.iterate(node, False, False)

    def solve_root(self, planner: Planner) -> None:
        """The root's recovery call by ``planner`` (the root's own solver), whether or not
        the root was explored: the plan it gives is merged into the tree like any other."""
        calls = self.planner
        self.planner = planner
        try:
            self.recover(self.tree.root)
        finally:
            self.planner = calls

    def iterate(self, node: StateNode, mitigate: bool, prevent: bool) -> None:
        """Determinize the selected state three ways, solve, integrate in a fixed order."""
        tree, domain = self.tree, self.tree.domain
        root = tree.root
        jobs: list[tuple[str, StateNode, Request]] = []
        if self.o.recovery or node is root:
            jobs.append(("recovery", node, _recovery_request(node)))
        if node is not root and (mitigate or prevent):
            failing = node.failing(domain)
            best = tree.best_action()
            warm = best.schedule if best is not None else None
            if mitigate and failing:
                jobs.append(("mitigation", root, Request(root.state, failing, warm_start=warm)))
            forbid = _preventable(root.state, failing) if prevent else frozenset()
            if forbid and self.o.prevention_base == "incumbent":
                forbid |= _avoided(root.state, _root_action(node))
            if forbid:
                jobs.append(
                    ("prevention", root, Request(root.state, forbidden=forbid, warm_start=warm))
                )
        if root.explored and not self._time_for(len(jobs)):
            self.stopped = True  # its calls would outlast the budget: the decision ends here
            return
        self.counts["iterations"] += 1
        if not jobs or all(kind != "recovery" for kind, _, _ in jobs):
            # nothing will explore this state: take it out of selection
            tree.mark_dead(node)
        self._solve_jobs(jobs)

    def _solve_jobs(self, jobs: list[tuple[str, StateNode, Request]]) -> None:
        """Solve one round of calls and integrate their plans in order."""
        first = not self.tree.root.explored
        began, solving = time.perf_counter(), self.planner.solve_time_s
        fallbacks = self.planner.fallbacks
        # each plan is integrated as it comes, while the workers solve the later ones
        plans = self._plan_iter([r for _, _, r in jobs])
        for (kind, start, _), plan in zip(jobs, plans, strict=True):
            self.counts[kind] += 1
            self._integrate(kind, start, plan)
        if self.planner.fallbacks > fallbacks:
            self.counts["fallback"] = 1
        self._measure(first, time.perf_counter() - began, self.planner.solve_time_s - solving, jobs)

    def _measure(self, first: bool, elapsed: float, solving: float, jobs: list[Any]) -> None:
        """What an iteration took beyond its calls' time limit (model building, plans,
        integration): the overhead later iterations, and later root solves, reserve."""
        limit = self._limit
        if limit is None:
            return
        if first:  # a solve that ended early shows at least its plan's integration
            over = elapsed - min(limit, solving)
            self.seen_root_overhead_s = max(self.seen_root_overhead_s, over)
            self.root_overhead_s = max(self.root_overhead_s, over)
        else:
            # beyond the limit, or beyond the calls' own time when they ended early (their
            # plans' integration is paid whatever the solver took)
            rounds = max(1, self._rounds(len(jobs)))
            over = max(elapsed / rounds - limit, (elapsed - min(solving, rounds * limit)) / rounds)
            self.seen_overhead_s = max(self.seen_overhead_s, over)
            self.overhead_s = max(self.overhead_s, over)
        self._limit = None

    def _plan_iter(self, requests: list[Request]) -> Iterator[Plan | None]:
        """Plans for ``requests``, one by one as they are solved; under a wall-clock budget
        (anytime, issue 13) no call outlasts the budget by more than its measured
        overhead, so a decision ends within it. The root's first solve, the action there
        is to return, is limited to the time left (less a reserve); when the solver has no
        schedule by then, a dispatching rule's plan is taken. The calls of an iteration
        share the time left (they run one after another on one worker), less the overhead
        calls were seen to have."""
        if self.deadline is None:
            return self.planner.plan_iter(requests)
        first = not self.tree.root.explored
        if first:
            left = self.deadline - time.perf_counter()
            reserve, least = max(left * _FIRST_RESERVE, self.root_overhead_s), 0.01
        else:
            reserve, least = self._rounds(len(requests)) * self._overhead(), _MIN_CALL_S
        plans = self.planner.plan_iter(requests, self.deadline, reserve, least, fallback=first)
        self._limit = self.planner.last_limit_s
        return plans

    def _integrate(self, kind: str, start: StateNode, plan: Plan | None) -> None:
        if plan is None:
            if kind == "recovery":
                self.tree.mark_dead(start)
            return
        merged = self.tree.integrate(start, plan.trajectory, plan.schedule, kind)
        c = self.counts
        c["trajectories"] += 1
        c["merged"] += merged.merged
        c["new_actions"] += merged.new_actions
        c["shared_steps"] += merged.shared_steps


class _Evaluation:
    """One decision's candidate root plans and their rollouts on the common scenarios."""

    def __init__(
        self,
        options: HOOptions,
        planner: Planner,
        root: State,
        samples: list[Scenario],
        began: float,
    ) -> None:
        self.o = options
        self.planner = planner
        self.root = root
        self.samples = samples
        self.deadline = None if options.max_time_s is None else began + options.max_time_s
        self.candidates: list[Candidate] = []
        self.done = 0  # scenarios every candidate still in the race has been run on
        self.left = 0
        self.confirmed = 0
        self._seen: set[tuple[object, ...]] = set()
        self.counts = {"recovery": 0, "mitigation": 0, "prevention": 0, "rounds": 0}

    def out_of_time(self) -> bool:
        return self.deadline is not None and time.perf_counter() > self.deadline

    def over_budget(self) -> bool:
        return self.out_of_time() or self.counts["recovery"] >= self.o.exploitation_calls

    def _add(self, plan: Plan | None, kind: str) -> None:
        if plan is None or not plan.trajectory.steps:
            return
        key = plan.trajectory.actions
        if key not in self._seen:
            self._seen.add(key)
            self.candidates.append(Candidate(plan, kind))

    def seed(self, previous: list[Candidate]) -> None:
        """The plan followed so far (its rest, when the state is on it) first, then the
        optimistic plan from here and the other earlier candidates still on course."""
        rests = [(suffix(c.plan, self.root), c.kind) for c in previous]
        if rests and rests[0][0] is not None:
            self._add(rests[0][0], rests[0][1])
        if not self.candidates or self.candidates[0].kind != "optimistic":
            warm = previous[0].plan.schedule if previous else None
            self._add(
                self._solve([Request(self.root, warm_start=warm)], "recovery")[0], "optimistic"
            )
        for plan, kind in rests[1:]:
            self._add(plan, kind)

    def _plan_many(self, requests: list[Request]) -> list[Plan | None]:
        """Plans for ``requests``; under a wall-clock budget, no call outlives it by much
        (each solver call is limited to the time left, batch by batch of the workers)."""
        if self.deadline is None:
            return self.planner.plan_many(requests)
        plans: list[Plan | None] = []
        size = max(1, self.o.workers)
        for i in range(0, len(requests), size):
            if i > 0 and self.deadline - time.perf_counter() <= 0:
                plans += [None] * (len(requests) - i)  # out of time: the rest is not planned
                break
            batch = requests[i : i + size]
            # each call of the batch gets the whole time left (one round on the workers)
            plans += self.planner.plan_many(batch, self.deadline, min_limit_s=_MIN_CALL_S)
        return plans

    def _solve(self, requests: list[Request], kind: str) -> list[Plan | None]:
        calls = self.planner.calls
        plans = self._plan_many(requests)
        if kind == "recovery":
            self.counts[kind] += self.planner.calls - calls  # cache hits are free
        else:
            self.counts[kind] += len(requests)
        return plans

    def run(self) -> None:
        """Value the first candidate on every scenario; make mitigation and prevention
        candidates from the failures met on the selection scenarios; race them there;
        confirm the best on the held-out scenarios (its gain there is free of the
        selection's optimism)."""
        first = self.candidates[0]
        self.chosen, self.gain = first, 0.0
        if self.over_budget():
            return
        n_sel = len(self.samples)
        if self.o.holdout > 0:
            n_sel = min(n_sel - 2, max(2, round(n_sel * (1 - self.o.holdout))))
        n_sel_planned = n_sel
        revealed = self._chunked(first, self.samples[:n_sel])
        if any(math.isinf(m) for m in first.makespans):
            first.makespans = []  # it cannot finish somewhere: rely on the rest
            return
        n_sel = len(first.makespans)
        self._make_candidates(revealed)
        active = self.candidates[1:]
        for k in range(n_sel):
            # at least two common scenarios for a paired comparison, unless out of time
            if active and k > 0 and (self.out_of_time() or (k >= 2 and self.over_budget())):
                self.left = sum(n_sel - len(c.makespans) for c in active)
                break
            if active:
                self._round(active, self.samples[k : k + 1])
                # racing: the budget goes to candidates that can still beat the first
                active = [c for c in active if not worse(first, c, k + 1, self.o.race_z)]
            self.done = k + 1
        z = self.o.confidence_z if self.o.holdout == 0 else 0.0
        best, gain = choose(self.candidates, self.done, z)
        held = self.samples[n_sel_planned:]
        if best is first or self.o.holdout == 0:
            self.chosen, self.gain = best, gain
            return
        best.makespans = best.makespans[: self.done]
        first.makespans = first.makespans[: self.done]
        pair = [first, best]
        confirmed = 0
        for i in range(0, len(held), self.o.batch):
            if (confirmed >= 2 and self.over_budget()) or self.out_of_time():
                self.left += 2 * (len(held) - confirmed)
                break
            self._round(pair, held[i : i + self.o.batch])
            confirmed = len(best.makespans) - self.done
        self.confirmed = confirmed
        if confirmed < 2:
            return
        trimmed = [Candidate(c.plan, c.kind, c.makespans[self.done :]) for c in pair]
        winner, gain = choose(trimmed, confirmed, self.o.confidence_z)
        if winner is trimmed[1]:
            self.chosen, self.gain = best, gain

    def _chunked(self, c: Candidate, samples: list[Scenario]) -> list[frozenset[Attempt]]:
        """``c`` on ``samples``, batch by batch while the budget lasts (two at least)."""
        revealed: list[frozenset[Attempt]] = []
        for i in range(0, len(samples), self.o.batch):
            if len(revealed) >= 2 and self.over_budget():
                break
            revealed += self._round([c], samples[i : i + self.o.batch])
        return revealed

    def expected(self) -> float:
        """The chosen plan's sampled mean: on every scenario for the first, on the held-out
        ones for a confirmed switch (unbiased both ways)."""
        c = self.chosen
        if not c.makespans:
            return float(c.plan.makespan)
        if c is not self.candidates[0] and self.confirmed:
            return math.fsum(c.makespans[-self.confirmed :]) / self.confirmed
        return math.fsum(c.makespans) / len(c.makespans)

    def _round(self, cands: list[Candidate], samples: list[Scenario]) -> list[frozenset[Attempt]]:
        """Run each candidate on each sample, their recovery requests solved batch by batch."""
        runs: list[tuple[Candidate, Rollout]] = [
            (c, rollout(c.plan, s, self.planner.domain)) for s in samples for c in cands
        ]
        results: list[tuple[float, frozenset[Attempt]] | None] = [None] * len(runs)
        pending: dict[int, Request] = {}
        for i, (_, gen) in enumerate(runs):
            self._step(i, gen, None, pending, results, first=True)
        while pending:
            order = sorted(pending)
            plans = self._solve([pending[i] for i in order], "recovery")
            pending = {}
            for i, plan in zip(order, plans, strict=True):
                self._step(i, runs[i][1], plan, pending, results)
        self.counts["rounds"] += 1
        out = []
        for (c, _), res in zip(runs, results, strict=True):
            assert res is not None
            c.makespans.append(res[0])
            out.append(res[1])
        return out

    @staticmethod
    def _step(
        i: int,
        gen: Rollout,
        plan: Plan | None,
        pending: dict[int, Request],
        results: list[tuple[float, frozenset[Attempt]] | None],
        first: bool = False,
    ) -> None:
        try:
            pending[i] = next(gen) if first else gen.send(plan)
        except StopIteration as stop:
            results[i] = stop.value

    def _make_candidates(self, revealed: list[frozenset[Attempt]]) -> None:
        """Mitigation and prevention plans per failure set met, most frequent first."""
        o = self.o
        freq: dict[frozenset[Attempt], int] = {}
        for f in revealed:
            if f:
                freq[f] = freq.get(f, 0) + 1
        sets = sorted(freq, key=lambda f: (-freq[f], sorted(f)))
        base = self.candidates[0].plan.schedule
        requests: list[tuple[str, Request]] = []
        if o.mitigation:
            requests += [
                ("mitigation", Request(self.root, f, warm_start=base))
                for f in sets[: o.exploration_calls]
            ]
        if o.prevention:
            forbids = [_preventable(self.root, f) for f in sets]
            if o.prevent_all:
                forbids.append(_risky(self.root))
            unique = list(dict.fromkeys(f for f in forbids if f))
            requests += [
                ("prevention", Request(self.root, forbidden=f, warm_start=base))
                for f in unique[: o.exploration_calls]
            ]
        if not requests:
            return
        # one batch under call budgets (identical with any workers); under a wall-clock
        # budget, batches of workers' size, most frequent failure sets first
        size = len(requests) if self.deadline is None else max(1, self.o.workers)
        for i in range(0, len(requests), size):
            if i > 0 and self.out_of_time():
                self.left += len(requests) - i
                break
            chunk = requests[i : i + size]
            for kind in ("mitigation", "prevention"):
                self.counts[kind] += sum(k == kind for k, _ in chunk)
            plans = self._plan_many([r for _, r in chunk])
            for (kind, _), plan in zip(chunk, plans, strict=True):
                self._add(plan, kind)

    def alternatives(self) -> list[dict[str, object]]:
        """The root actions weighed, best first, each at its best plan's sampled mean."""
        if not self.done:
            c = self.candidates[0]
            return [{"action": [list(p) for p in c.action], "expected_makespan": c.plan.makespan}]
        best: dict[tuple[tuple[str, str], ...], float] = {}
        for c in self.candidates:
            m = c.mean(min(self.done, len(c.makespans)))
            best[c.action] = min(m, best.get(c.action, math.inf))
        return [
            {"action": [list(p) for p in a], "expected_makespan": m}
            for a, m in sorted(best.items(), key=lambda x: x[1])
        ]

    def unexplored(self) -> int:
        """Candidate rollouts on common scenarios left undone when the budget ended."""
        if not self.done:
            return len(self.candidates) * len(self.samples)
        return self.left


def _recovery_request(node: StateNode) -> Request:
    """Recovery from a selected state (eq. 12), warm-started from its parent's plan."""
    return Request(node.state, warm_start=node.parent.schedule if node.parent is not None else None)


def _risky(root: State) -> frozenset[Attempt]:
    """Every risky attempt on a task not started yet that a safe agent could take instead."""
    out = set()
    for task_id in root.pending:
        task = root.problem.task(task_id)
        risky = {a for a in task.durations if task.failure_prob(a) > 0}
        if risky and len(risky) < len(task.durations):
            out.update((task_id, a) for a in risky)
    return frozenset(out)


def _root_action(node: StateNode) -> ActionNode | None:
    """The root's action on the path to ``node`` (None for the root itself)."""
    act = node.parent
    while act is not None and act.parent.parent is not None:
        act = act.parent.parent
    return act


def _avoided(root: State, act: ActionNode | None) -> frozenset[Attempt]:
    """The risky attempts that ``act``'s plan avoids: pending tasks it gives to an agent
    that cannot fail them although an agent that can is capable. A prevention plan for a
    contingency below ``act`` keeps them avoided (prevention relative to the incumbent), so
    insurance builds up failure by failure instead of trading one failure for another."""
    if act is None or act.schedule is None:
        return frozenset()
    problem = root.problem
    pending = set(root.pending)
    out = set()
    for a in act.schedule.assignments:
        if a.task not in pending or a.task not in problem.task_index:
            continue
        task = problem.task(a.task)
        if task.failure_prob(a.agent) > 0:
            continue
        out.update((a.task, r) for r in task.durations if task.failure_prob(r) > 0)
    return frozenset(out)


def _preventable(root: State, failing: frozenset[Attempt]) -> frozenset[Attempt]:
    """Failed attempts another agent could take instead, on tasks not yet started at the root."""
    problem = root.problem
    out = set()
    for task, agent in failing:
        if task not in problem.task_index or root.of(task).phase is not Phase.PENDING:
            continue
        if any(a != agent for a in problem.task(task).durations):
            out.add((task, agent))
    return frozenset(out)


def chosen_first(
    alternatives: list[dict[str, object]], action: Action, expected: float | None
) -> list[dict[str, object]]:
    """The root actions weighed with the chosen one first, at the decision's own expected
    makespan, then the others best first (the ``alternatives`` convention)."""
    key = [list(p) for p in action]
    rest = [a for a in alternatives if a["action"] != key]
    return [{"action": key, "expected_makespan": expected}, *rest]
