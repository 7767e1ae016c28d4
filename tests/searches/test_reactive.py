"""reactive under a wall-clock budget per decision (issue 13): anytime, with stats."""

from __future__ import annotations

from hindsched.core.domain import Scenario
from hindsched.core.dynamics import apply_action, make_action
from hindsched.core.plugins import get_plugin
from hindsched.core.schedule import Schedule, Status
from hindsched.core.simulator import check_execution, simulate
from hindsched.core.solver import Solver
from hindsched.core.state import State
from hindsched.searches.reactive import Reactive
from hindsched.solvers.cpsat import CpSatSolver

from conftest import two_robot_problem


class _Recording(Solver):
    """cpsat that records the time limit of each call and finds nothing below ``needs``."""

    name = "recording"

    def __init__(self, needs: float = 0.0) -> None:
        super().__init__({"time_limit_s": 30})
        self.inner = CpSatSolver({"workers": 1, "time_limit_s": 30})
        self.needs = needs
        self.limits: list[float] = []

    def _solve(self, problem, warm_start, time_limit_s):
        self.limits.append(time_limit_s)
        if time_limit_s < self.needs:
            return Schedule(Status.UNKNOWN)
        return self.inner._solve(problem, warm_start, time_limit_s)


def _domain_and_cell(assemblies: int = 1):
    domain = get_plugin("domain", "incapacitated")({"assemblies": assemblies, "seed": 100})
    return domain, domain.generate()


def test_without_a_budget_the_solver_keeps_its_own_limit():
    domain, cell = _domain_and_cell()
    solver = _Recording()
    decision = Reactive().decide(State.initial(cell), domain, solver)
    assert solver.limits == [30]
    assert decision.stats["budget_s"] is None and decision.stats["unexplored"] == 0
    assert decision.stats["used_s"] >= 0


def test_a_budget_cuts_the_replanning_call_to_what_is_left():
    domain, cell = _domain_and_cell()
    solver = _Recording()
    decision = Reactive({"max_time_s": 2.0}).decide(State.initial(cell), domain, solver)
    assert len(solver.limits) == 1 and 0 < solver.limits[0] <= 2.0
    assert decision.stats["budget_s"] == 2.0
    assert decision.stats["unexplored"] in (0, 1)
    apply_action(State.initial(cell), make_action(decision.action))  # a valid action


def test_with_no_schedule_in_time_it_follows_the_dispatching_rule():
    domain, cell = _domain_and_cell()
    solver = _Recording(needs=5.0)  # nothing below 5 s: the budget leaves no schedule
    root = State.initial(cell)
    decision = Reactive({"max_time_s": 1.0}).decide(root, domain, solver)
    assert decision.stats["unexplored"] == 1
    assert decision.action  # the dispatching rule starts work at once
    apply_action(root, make_action(decision.action))


def test_a_budgeted_run_executes_validly_and_reports_every_decision():
    cell = two_robot_problem()
    domain = get_plugin("domain", "incapacitated")({})
    result = simulate(
        cell,
        domain,
        Reactive({"max_time_s": 0.5}),
        CpSatSolver({"workers": 1, "time_limit_s": 10}),
        Scenario(3),
    )
    assert not check_execution(result)
    assert all(s["budget_s"] == 0.5 and "used_s" in s for s in result.stats)
