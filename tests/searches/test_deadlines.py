"""Searches under a wall-clock budget (``max_time_s``): an action whatever the budget, a sound
fallback when the solver has nothing in the time, nothing changed when the budget does not bind.

No timing is asserted (the machine is shared): what is checked is what the search did."""

from __future__ import annotations

import pytest

from hindsched.core.dynamics import check_action, make_action
from hindsched.core.plugins import get_plugin
from hindsched.core.schedule import Schedule, Status, check_schedule
from hindsched.core.scheduling import determinize
from hindsched.core.solver import Solver
from hindsched.core.state import State
from hindsched.searches.ho import HindsightOptimization
from hindsched.searches.planner import Planner, Request, time_share
from hindsched.solvers.cpsat import CpSatSolver
from hindsched.solvers.dispatch import DispatchSolver

HO = {"exploration_calls": 4, "exploitation_calls": 8}


class _NothingWhenCut(Solver):
    """cpsat, except that a call whose time limit is below its own finds no schedule (as a
    solver cut short before its first solution); it records every limit."""

    name = "nothing-when-cut"

    def __init__(self) -> None:
        super().__init__({"time_limit_s": 30})
        self.inner = CpSatSolver({"workers": 1, "time_limit_s": 30, "max_deterministic_time": 0.3})
        self.limits: list[float] = []

    def _solve(self, problem, warm_start, time_limit_s):
        self.limits.append(time_limit_s)
        if time_limit_s < self.options.time_limit_s:
            return Schedule(Status.UNKNOWN)
        return self.inner._solve(problem, warm_start, time_limit_s)


def _cell(assemblies: int = 1):
    domain = get_plugin("domain", "incapacitated")({"assemblies": assemblies, "seed": 7})
    return domain, State.initial(domain.generate())


def _cpsat() -> CpSatSolver:
    return CpSatSolver({"workers": 1, "time_limit_s": 30, "max_deterministic_time": 0.3})


def _chosen_plan(ho: HindsightOptimization, state: State, action) -> Schedule:
    """The schedule the tree holds for the chosen root action, from ``state``'s time."""
    node = ho._tree.root.children[action]
    return node.schedule.shifted(-state.time)


def test_ho_with_a_tiny_budget_answers_a_valid_action_and_a_feasible_plan():
    domain, state = _cell()
    ho = HindsightOptimization({**HO, "max_time_s": 1e-3})
    d = ho.decide(state, domain, _cpsat())
    check_action(state, make_action(d.action))  # raises if invalid
    schedule = _chosen_plan(ho, state, d.action)
    assert check_schedule(determinize(state, domain), schedule) == []
    starts_now = {(a.task, a.agent) for a in schedule.assignments if a.start == 0}
    assert set(d.action) <= starts_now  # the action is the plan's first move
    assert d.stats["budget_s"] == 1e-3 and d.stats["iterations"] == 1  # the root's solve only


def test_ho_follows_the_dispatching_rule_when_the_cut_root_solve_finds_nothing():
    domain, state = _cell()
    solver = _NothingWhenCut()
    ho = HindsightOptimization({**HO, "max_time_s": 0.5})
    d = ho.decide(state, domain, solver)
    assert solver.limits[0] < 0.5  # the root's first solve was cut to the budget
    assert d.stats["fallback"] == 1
    dispatch = Planner(domain, DispatchSolver()).plan(state)
    assert dispatch is not None and d.action == dispatch.trajectory.actions[0]
    check_action(state, make_action(d.action))
    assert check_schedule(determinize(state, domain), _chosen_plan(ho, state, d.action)) == []


def test_ho_under_call_budgets_keeps_the_solvers_own_limit_and_needs_no_fallback():
    domain, state = _cell()
    solver = _NothingWhenCut()
    d = HindsightOptimization(HO).decide(state, domain, solver)
    assert solver.limits and all(limit == 30 for limit in solver.limits)
    assert "fallback" not in d.stats and d.stats["budget_s"] is None


def test_a_budget_that_does_not_bind_changes_no_decision():
    """With a work-limited solver, a wall-clock budget far above what the decision needs
    gives the decision the call budgets give (the deadline logic only ever cuts)."""
    domain, state = _cell()
    free = HindsightOptimization(HO).decide(state, domain, _cpsat())
    roomy = HindsightOptimization({**HO, "max_time_s": 3600}).decide(state, domain, _cpsat())
    assert roomy.action == free.action
    assert roomy.expected_makespan == free.expected_makespan
    keys = ("iterations", "recovery", "mitigation", "prevention", "solver_calls", "root_costs")
    assert {k: roomy.stats[k] for k in keys} == {k: free.stats[k] for k in keys}
    assert roomy.stats["unexplored"] == 0


@pytest.mark.parametrize(
    "name,options",
    [
        ("ho", HO),
        ("reactive", {}),
        ("mcts", {"iterations": 100_000}),
        ("lookahead", {}),
        ("expectation", {"scenarios": 4}),
    ],
)
def test_every_search_with_a_tiny_budget_answers_a_valid_action(name, options):
    domain, state = _cell()
    search = get_plugin("search", name)({**options, "max_time_s": 1e-3})
    search.reset(0)
    d = search.decide(state, domain, _cpsat())
    check_action(state, make_action(d.action))
    assert d.stats["budget_s"] == 1e-3


def test_ho_reserves_the_overheads_of_earlier_decisions_from_its_first_iteration(monkeypatch):
    """A decision's first iteration reserves the overheads measured in earlier decisions
    (model building and integration beyond a call's limit), not only what its own
    iterations measure: without that, the first iteration of a warm decision got the whole
    time left and outlasted the budget by its overhead."""
    from hindsched.searches import ho as ho_module

    reserved: list[tuple[float, float]] = []  # per decision, at its first iteration

    class Spy(ho_module._Run):
        def iterate(self, node, mitigate, prevent):
            if self.counts["iterations"] == 0 and not self.stopped:
                reserved.append((self.overhead_s, self.root_overhead_s))
            return super().iterate(node, mitigate, prevent)

    monkeypatch.setattr(ho_module, "_Run", Spy)
    domain, state = _cell()
    ho = HindsightOptimization({**HO, "max_time_s": 0.5})
    ho.decide(state, domain, _cpsat())
    assert reserved == [(0.0, 0.0)]  # nothing measured before the first decision
    (measured,) = ho._overheads
    assert measured[1] > 0  # a call's plan is built and merged after its solve
    d = ho.decide(state, domain, _cpsat())
    assert reserved[1] == measured
    check_action(state, make_action(d.action))  # raises if invalid


def test_ho_measures_the_overhead_of_calls_that_end_before_their_limit():
    """Calls that end early (a roomy budget) still show the time outside the solver (their
    plans built and merged): measured as that, not as a negative time beyond the limit."""
    domain, state = _cell()
    ho = HindsightOptimization({**HO, "max_time_s": 600})
    d = ho.decide(state, domain, _cpsat())
    assert d.stats["iterations"] > 1  # the budget did not bind: iterations after the root's
    ((calls, root),) = ho._overheads
    assert calls > 0 and root > 0


def test_until_a_call_is_measured_ho_reserves_a_root_solves_overhead(monkeypatch):
    """A first decision may solve only the root: the next decision's calls then reserve the
    root solve's overhead, not nothing (which let a warm decision's first iteration outlast
    the budget by its calls' overheads)."""
    from collections import deque

    from hindsched.searches import ho as ho_module

    reserved: list[tuple[float, float, float]] = []

    class Spy(ho_module._Run):
        def iterate(self, node, mitigate, prevent):
            if node is not self.tree.root and not reserved:
                reserved.append((self._overhead(), self.overhead_s, self.seen_root_overhead_s))
            return super().iterate(node, mitigate, prevent)

    monkeypatch.setattr(ho_module, "_Run", Spy)
    domain, state = _cell()
    ho = HindsightOptimization({**HO, "max_time_s": 600})
    ho._overheads = deque([(0.0, 0.125)], maxlen=ho_module._OVERHEAD_WINDOW)
    ho.decide(state, domain, _cpsat())
    [(overhead, iteration_overhead, this_root)] = reserved
    # no iteration overhead measured yet: the root solve's is reserved, the larger of the
    # earlier decision's (0.125) and this decision's own root solve's (small on a quiet
    # machine, larger on a loaded one)
    assert iteration_overhead == 0.0
    assert overhead == max(0.125, this_root) >= 0.125


def test_ho_without_a_budget_measures_no_overheads():
    domain, state = _cell()
    ho = HindsightOptimization(HO)
    ho.decide(state, domain, _cpsat())
    assert not getattr(ho, "_overheads", None)


def test_calls_under_a_deadline_share_the_time_left_by_rounds_of_workers():
    import time

    far = time.perf_counter() + 10.0
    share = time_share(far, calls=4, workers=2, reserve_s=2.0)
    assert 3.0 < share <= 4.0  # (10 - 2) / 2 rounds, less the moments since
    assert time_share(far, calls=4, workers=2, own_limit_s=1.0) == 1.0  # never above its own
    assert time_share(time.perf_counter() - 1.0, calls=3, min_limit_s=0.05) == 0.05


def test_the_planner_cuts_its_calls_to_the_deadline_and_falls_back_to_the_dispatching_rule():
    import time

    domain, state = _cell()
    solver = _NothingWhenCut()
    cut = Planner(domain, solver)
    assert cut.plan_many([Request(state)], time.perf_counter() + 0.5)[0] is None
    assert solver.limits[-1] < 0.5 and cut.last_limit_s == solver.limits[-1]
    assert cut.fallbacks == 0
    rescued = Planner(domain, solver)
    plan = rescued.plan_many([Request(state)], time.perf_counter() + 0.5, fallback=True)[0]
    dispatch = Planner(domain, DispatchSolver()).plan(state)
    assert rescued.fallbacks == 1 and plan is not None and dispatch is not None
    assert plan.schedule.assignments == dispatch.schedule.assignments
    assert check_schedule(determinize(state, domain), plan.schedule.shifted(-state.time)) == []
    # without a deadline: the solver's own limit, and a plan of its own
    free = Planner(domain, solver)
    assert free.plan_many([Request(state)], fallback=True)[0] is not None
    assert solver.limits[-1] == 30 and free.fallbacks == 0


def test_before_any_iteration_overhead_is_measured_the_root_solves_is_reserved():
    """The first warm decision follows a decision of one root solve: no iteration overhead
    was measured, and its iterations reserve the root solve's instead of nothing."""
    import time

    from hindsched.searches.ho import HOOptions, _Run
    from hindsched.searches.tree import PolicyTree

    domain, state = _cell()
    planner = Planner(domain, _cpsat())
    run = _Run(HOOptions(max_time_s=2.0), PolicyTree(state, domain), planner, time.perf_counter())
    assert run._time_for(3)  # nothing measured: 3 x 50 ms fit in 2 s
    run.root_overhead_s = 0.7
    assert run._overhead() == 0.7 and not run._time_for(3)  # 3 x 0.75 s do not
    run.overhead_s = 0.1
    assert run._overhead() == 0.1 and run._time_for(3)  # measured: it takes over


class _WorseWhenCut(Solver):
    """cpsat; a call whose limit is below its own returns the dispatching rule's schedule
    (a cut-short answer). It records every call's limit and warm start."""

    name = "worse-when-cut"

    def __init__(self) -> None:
        super().__init__({"time_limit_s": 30})
        self.inner = _cpsat()
        self.calls: list[tuple[float, Schedule | None]] = []

    def _solve(self, problem, warm_start, time_limit_s):
        self.calls.append((time_limit_s, warm_start))
        if time_limit_s < self.options.time_limit_s:
            return DispatchSolver()._solve(problem, None, time_limit_s)
        return self.inner._solve(problem, warm_start, time_limit_s)


def test_a_schedule_a_deadline_cut_short_is_solved_again_when_a_request_has_more_time():
    import time

    domain, state = _cell()
    problem = determinize(state, domain)
    solver = _WorseWhenCut()
    planner = Planner(domain, solver)
    cut = planner.plan_many([Request(state)], time.perf_counter() + 0.5)[0]
    assert cut is not None and len(solver.calls) == 1
    # the same limit again (the rest of one decision): answered from the cache
    again = planner.plan_many([Request(state)], time.perf_counter() + 0.5)[0]
    assert len(solver.calls) == 1 and again.schedule.assignments == cut.schedule.assignments
    # the solver's own limit: solved again, warm-started from the cut schedule
    full = planner.plan(state)
    assert len(solver.calls) == 2
    limit, hint = solver.calls[-1]
    assert limit == 30 and hint is not None and hint.makespan == cut.schedule.makespan - state.time
    assert full is not None and full.makespan <= cut.makespan
    assert check_schedule(problem, full.schedule.shifted(-state.time)) == []
    # now uncut: a request with any limit takes it from the cache
    planner.plan_many([Request(state)], time.perf_counter() + 0.5)
    assert planner.plan(state) is not None and len(solver.calls) == 2
    assert planner.makespan(state) == full.makespan and len(solver.calls) == 2


def test_a_schedule_a_deadline_did_not_cut_is_reused_under_call_budgets():
    domain, state = _cell()
    solver = _WorseWhenCut()
    planner = Planner(domain, solver)
    first = planner.plan(state)
    assert planner.plan(state).schedule.assignments == first.schedule.assignments
    assert len(solver.calls) == 1 and planner.hits == 1
