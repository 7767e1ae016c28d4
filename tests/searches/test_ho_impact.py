"""Leaf selection by impact and prevention relative to the incumbent (issue 11)."""

from __future__ import annotations

import pytest

from hindsched.core.domain import Domain, Scenario
from hindsched.core.htn import Leaf, Par
from hindsched.core.model import Agent, Problem, Task
from hindsched.core.simulator import check_execution, simulate
from hindsched.core.state import State
from hindsched.searches.ho import HindsightOptimization, _avoided, _root_action
from hindsched.searches.planner import Planner, Request
from hindsched.searches.tree import PolicyTree
from hindsched.solvers.cpsat import CpSatSolver
from searches.test_searches import PAPER
from searches.toy import Stall, prevention_problem


def slack_problem() -> Problem:
    # a (R1, 2) fails often but has slack: redone it still ends by 4, long before c;
    # c (R2, 10) fails less often and is the critical path: redone, the goal moves to 20
    return Problem(
        "slack",
        (Agent("R1"), Agent("R2")),
        (Task("a", {"R1": 2}, failure={"R1": 0.4}), Task("c", {"R2": 10}, failure={"R2": 0.2})),
        Par((Leaf("a"), Leaf("c"))),
    )


def grown(priority: str) -> PolicyTree:
    domain = Domain()
    planner = Planner(domain, CpSatSolver({"workers": 1}))
    tree = PolicyTree(
        State.initial(slack_problem()), domain, estimator=planner.makespan, leaf_priority=priority
    )
    plan = planner.plan(tree.root.state)
    tree.integrate(tree.root, plan.trajectory, plan.schedule)
    return tree


def failed(node) -> set[str]:
    return {e.task for e in node.events if not e.outcome.nominal}


def test_probability_selects_the_likely_failure_off_the_critical_path():
    leaf = grown("probability").select(0.05)
    assert failed(leaf) == {"a"}  # 0.4, the most probable contingency (c fails with 0.12)
    assert leaf.weight == 1.0


def test_impact_selects_the_failure_that_moves_the_goal():
    tree = grown("impact")
    (act,) = tree.root.children.values()
    a_ok, a_fail = sorted(act.children.values(), key=lambda c: len(failed(c)))
    # a's failure is redone in its slack: estimated 10 like its success, so no gap
    assert a_ok.raw_estimate == a_fail.raw_estimate == 10
    assert a_fail.weight == 1.0  # the floor
    (then,) = a_ok.children.values()  # a done at 2; c ends at 10, or fails and is redone
    c_ok, c_fail = sorted(then.children.values(), key=lambda c: len(failed(c)))
    assert (c_ok.raw_estimate, c_fail.raw_estimate) == (10, 20)
    # mean 0.8 x 10 + 0.2 x 20 = 12: gaps 2 and 8
    assert (c_ok.weight, c_fail.weight) == pytest.approx((2.0, 8.0))
    # 0.6 x 0.2 x 8 = 0.96 against 0.4 x 1 for a's failure
    assert tree.select(0.05) is c_fail


def test_without_estimates_impact_is_probability_alone():
    domain = Domain()
    planner = Planner(domain, CpSatSolver({"workers": 1}))
    tree = PolicyTree(State.initial(slack_problem()), domain, leaf_priority="impact")
    plan = planner.plan(tree.root.state)
    tree.integrate(tree.root, plan.trajectory, plan.schedule)
    (act,) = tree.root.children.values()
    assert {c.weight for c in act.children.values()} == {1.0}
    assert failed(tree.select(0.05)) == {"a"}


def test_the_paper_variant_does_not_depend_on_the_leaf_priority():
    problem, domain = prevention_problem(0.3), Stall()
    solver = CpSatSolver({"workers": 1, "max_deterministic_time": 1.0, "time_limit_s": 30})
    budgets = {"exploration_calls": 4, "exploitation_calls": 8}
    runs = []
    for priority in ("probability", "impact"):
        ho = HindsightOptimization({**PAPER, **budgets, "leaf_priority": priority})
        result = simulate(problem, domain, ho, solver, Scenario(1))
        assert check_execution(result) == []
        runs.append((result.makespan, [s.get("root_costs") for s in result.stats]))
    assert runs[0] == runs[1]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_impact_runs_are_feasible_and_reproducible(seed):
    problem, domain = prevention_problem(0.4), Stall()
    solver = CpSatSolver({"workers": 1, "max_deterministic_time": 1.0, "time_limit_s": 30})
    budgets = {"exploration_calls": 4, "exploitation_calls": 8}
    results = [
        simulate(problem, domain, HindsightOptimization(budgets), solver, Scenario(seed))
        for _ in range(2)
    ]
    for r in results:
        assert check_execution(r) == []
    assert results[0].makespan == results[1].makespan
    assert [s["root_costs"] for s in results[0].stats] == [
        s["root_costs"] for s in results[1].stats
    ]


def two_risks() -> Problem:
    # X and Y: each on its robot fails with 0.3, or on the human never (slower)
    return Problem(
        "two-risks",
        (Agent("R1"), Agent("R2"), Agent("H1", "human")),
        (
            Task("X", {"R1": 10, "H1": 12}, failure={"R1": 0.3}),
            Task("Y", {"R2": 10, "H1": 12}, failure={"R2": 0.3}),
        ),
        Par((Leaf("X"), Leaf("Y"))),
    )


def test_prevention_below_a_prevented_action_keeps_what_it_avoids():
    domain = Stall()
    planner = Planner(domain, CpSatSolver({"workers": 1}))
    root = State.initial(two_risks())
    tree = PolicyTree(root, domain)
    safe_x = planner.plan_many([Request(root, forbidden=frozenset({("X", "R1")}))])[0]
    tree.integrate(tree.root, safe_x.trajectory, safe_x.schedule)
    (act,) = tree.root.children.values()
    assert ("X", "H1") in act.action  # the prevention plan gives X to the human
    assert _avoided(root, act) == frozenset({("X", "R1")})
    # the contingency below it: Y fails on R2; preventing it keeps X off R1 as well
    leaf = next(c for c in act.children.values() if failed(c) == {"Y"})
    assert _root_action(leaf) is act and _root_action(tree.root) is None
    optimistic = planner.plan(root)
    tree.integrate(tree.root, optimistic.trajectory, optimistic.schedule)
    risky = tree.root.children[optimistic.trajectory.actions[0]]
    assert _avoided(root, risky) == frozenset()  # both on the robots: nothing avoided


@pytest.mark.parametrize("base", ["path", "incumbent"])
def test_both_prevention_bases_give_feasible_reproducible_runs(base):
    problem, domain = two_risks(), Stall()
    solver = CpSatSolver({"workers": 1, "max_deterministic_time": 1.0, "time_limit_s": 30})
    options = {"exploration_calls": 4, "exploitation_calls": 8, "prevention_base": base}
    for seed in range(3):
        results = [
            simulate(problem, domain, HindsightOptimization(options), solver, Scenario(seed))
            for _ in range(2)
        ]
        for r in results:
            assert check_execution(r) == []
        assert results[0].makespan == results[1].makespan
