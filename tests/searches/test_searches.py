"""Behaviour of the high-level searches on tiny problems with known right answers."""

from __future__ import annotations

import pytest

from hindsched.core.domain import Domain, Scenario
from hindsched.core.dynamics import make_action
from hindsched.core.errors import ProblemError
from hindsched.core.model import Task
from hindsched.core.plugins import registry
from hindsched.core.scheduling import determinize
from hindsched.core.search import WALL_CLOCK_STATS
from hindsched.core.simulator import check_execution, simulate
from hindsched.core.state import State
from hindsched.searches import ho as ho_module
from hindsched.searches.ho import HindsightOptimization
from hindsched.searches.reactive import Reactive
from hindsched.searches.scenarios import sample_scenarios
from hindsched.solvers.cpsat import CpSatSolver
from searches.toy import Fixable, Stall, mitigation_problem, prevention_problem

from conftest import two_robot_problem
from reference import optimal_makespan

# enough samples (32 to select, 32 to confirm) to see a gain of 2 against a spread of 4.6
SAMPLED = {"value": "scenarios", "scenarios": 64, "exploitation_calls": 40}

SEARCH_OPTIONS = {
    "ho": {"exploration_calls": 6, "exploitation_calls": 12},
    "mcts": {"iterations": 60},
    "lookahead": {},
    "reactive": {},
    "expectation": {"scenarios": 6},
    "consensus": {"scenarios": 6},
    "regret": {"scenarios": 6},
    "prevent-all": {},
    "static-hedge": {"training_scenarios": 4},
    "exact": {},
}


def search(name):
    return registry()["search"][name].cls(SEARCH_OPTIONS.get(name, {}))


def solver():
    return CpSatSolver({"workers": 1, "time_limit_s": 10})


PAPER = {  # Alg. 2 and eq. (15) as written
    "value": "tree",
    "unexplored": "ignore",
    "reuse_tree": False,
    "min_path_prob": 0.0,
    "ucb_relative": False,
    "prevention_base": "path",
}


@pytest.mark.parametrize("mode", [{}, PAPER], ids=["defaults", "paper"])
def test_prevention_assigns_the_safe_agent_and_reactive_does_not(mode):
    problem, domain = prevention_problem(0.3), Stall()
    root = State.initial(problem)
    ho = HindsightOptimization(
        {"exploration_calls": 5, "exploitation_calls": 10, "mitigation": False, **(mode or SAMPLED)}
    )
    decision = ho.decide(root, domain, solver())
    assert decision.action == make_action([("X", "R2"), ("Z", "R1")])
    assert decision.expected_makespan == pytest.approx(11)  # nothing can fail this way
    assert decision.stats["prevention"] >= 1
    reactive = Reactive().decide(root, domain, solver())
    assert reactive.action == make_action([("X", "R1"), ("Z", "R2")])


@pytest.mark.parametrize("mode", [{}, PAPER], ids=["defaults", "paper"])
def test_mitigation_schedules_the_risky_task_first_and_reactive_does_not(mode):
    problem, domain = mitigation_problem(0.3), Fixable()
    root = State.initial(problem)
    ho = HindsightOptimization(
        {"exploration_calls": 5, "exploitation_calls": 10, "prevention": False, **(mode or SAMPLED)}
    )
    decision = ho.decide(root, domain, solver())
    assert decision.action == make_action([("tau1", "A1"), ("tau3", "A2")])
    assert decision.expected_makespan == pytest.approx(21)  # hand calculation in toy.py
    assert decision.stats["mitigation"] >= 1
    reactive = Reactive().decide(root, domain, solver())
    assert reactive.action == make_action([("tau1", "A1"), ("tau2", "A2")])
    if mode:  # the tree: the alternative HO rejected costs 20 + 10 p in expectation
        assert sorted(decision.stats["root_costs"]) == pytest.approx([21.0, 23.0])
    else:  # sampled: 20, or 30 on the selection scenarios where tau3 fails
        fails = [s.draw("tau3") < 0.3 for s in sample_scenarios(0, "0/0", 64)[:32]]
        costs = [a["expected_makespan"] for a in decision.stats["alternatives"]]
        assert costs == pytest.approx([21.0, 20 + 10 * sum(fails) / 32])
        assert decision.stats["scenarios"] == 32 and decision.stats["confirmed_on"] == 32
        assert decision.stats["chosen"] == "mitigation"


def test_ho_beats_reactive_on_the_mitigation_problem_under_common_random_numbers():
    problem, domain = mitigation_problem(0.3), Fixable()
    makespans = {}
    for name, s in [
        ("reactive", Reactive()),
        ("ho", HindsightOptimization({"exploration_calls": 4, "exploitation_calls": 8})),
    ]:
        makespans[name] = [
            simulate(problem, domain, s, solver(), Scenario(i)).makespan for i in range(8)
        ]
    assert sum(makespans["ho"]) < sum(makespans["reactive"])
    # mitigating ends at 21 whatever happens; HO mitigates unless its own samples (16)
    # show too few failures of tau3 for a significant gain
    assert sum(m == 21 for m in makespans["ho"]) >= 6


@pytest.mark.parametrize("name", sorted(SEARCH_OPTIONS))
def test_without_failures_every_search_reaches_the_deterministic_optimum(name):
    base = two_robot_problem()
    problem = base.replace(tasks=tuple(Task(t.id, t.durations) for t in base.tasks))
    best = optimal_makespan(determinize(State.initial(problem)))
    result = simulate(problem, Domain(), search(name), solver(), Scenario(0))
    assert result.makespan == best
    assert not result.failures


def test_search_plugins_are_all_covered_here():
    assert set(registry()["search"]) >= set(SEARCH_OPTIONS)
    assert {n for n, i in registry()["search"].items() if i.source == "built-in"} == set(
        SEARCH_OPTIONS
    )


@pytest.mark.parametrize("name", sorted(SEARCH_OPTIONS))
@pytest.mark.parametrize("case", ["stall", "fix"])
def test_searches_only_propose_valid_actions(name, case):
    # the simulator checks every action (busy, incapable, unmet precedence raise)
    problem, domain = (
        (prevention_problem(0.4), Stall())
        if case == "stall"
        else (mitigation_problem(0.4), Fixable())
    )
    if name == "exact" and case == "stall":  # a redo can fail again: an infinite MMDP
        with pytest.raises(ProblemError, match="infinite"):
            simulate(problem, domain, search(name), solver(), Scenario(0))
        return
    for seed in range(3):
        result = simulate(problem, domain, search(name), solver(), Scenario(seed))
        assert result.decisions >= 1
        assert check_execution(result) == []


def test_ho_is_reproducible_and_workers_give_the_serial_result():
    problem, domain = prevention_problem(0.3), Stall()
    deterministic = CpSatSolver({"workers": 1, "max_deterministic_time": 1.0, "time_limit_s": 30})
    options = {"exploration_calls": 4, "exploitation_calls": 8}
    serial = [
        HindsightOptimization(options).decide(State.initial(problem), domain, deterministic)
        for _ in range(2)
    ]
    pooled = HindsightOptimization({**options, "workers": 2})
    try:
        parallel = pooled.decide(State.initial(problem), domain, deterministic)
    finally:
        pooled.close()
    assert serial[0].action == serial[1].action == parallel.action
    assert serial[0].expected_makespan == parallel.expected_makespan
    assert serial[0].stats["alternatives"] == parallel.stats["alternatives"]


def test_a_reused_tree_carries_over_to_the_state_reached():
    problem, domain = mitigation_problem(0.3), Fixable()
    ho = HindsightOptimization({"exploration_calls": 4, "exploitation_calls": 8, "value": "tree"})
    first = ho.decide(State.initial(problem), domain, solver())
    tree = ho._tree
    act = tree.root.children[first.action]
    reached = max(act.children.values(), key=lambda c: c.prob)  # tau3 succeeds at 10
    second = ho.decide(reached.state, domain, solver())
    assert ho._tree.root is reached  # the same node, its statistics kept
    assert second.action in reached.children
    fresh = HindsightOptimization(
        {"exploration_calls": 4, "exploitation_calls": 8, "reuse_tree": False, "value": "tree"}
    ).decide(reached.state, domain, solver())
    assert fresh.action == second.action


def _held(tree) -> int:
    """Nodes of a policy tree still held out of selection."""
    count, stack = 0, [tree.root]
    while stack:
        node = stack.pop()
        count += node.held
        for act in node.children.values():
            stack.extend(act.children.values())
    return count


@pytest.mark.parametrize("seed", [1, 2])
def test_ho_with_a_window_of_leaves_gives_the_same_decision_on_any_workers(seed, monkeypatch):
    domain = registry()["domain"]["failure_testing"].cls(
        {"regime": "paper", "assemblies": 1, "tasks": 10, "seed": seed}
    )
    problem = domain.generate()
    under_way: list[int] = []  # leaves already held when another is selected
    hold = ho_module.PolicyTree.hold

    def counted(self, node):
        under_way.append(_held(self))
        return hold(self, node)

    monkeypatch.setattr(ho_module.PolicyTree, "hold", counted)
    deterministic = CpSatSolver({"workers": 1, "max_deterministic_time": 0.2, "time_limit_s": 30})
    options = {"exploration_calls": 2, "exploitation_calls": 8, "exploit_leaves": 2}
    one = HindsightOptimization(options)
    serial = one.decide(State.initial(problem), domain, deterministic)
    assert under_way and max(under_way) == 1  # a second leaf while the first was solved
    pooled = HindsightOptimization({**options, "workers": 2})
    try:
        parallel = pooled.decide(State.initial(problem), domain, deterministic)
    finally:
        pooled.close()
    assert serial.action == parallel.action
    assert serial.expected_makespan == parallel.expected_makespan
    exact = {k: v for k, v in serial.stats.items() if k not in WALL_CLOCK_STATS}
    assert exact == {k: v for k, v in parallel.stats.items() if k not in WALL_CLOCK_STATS}
    assert serial.stats["recovery"] == options["exploitation_calls"]
    assert _held(one._tree) == 0  # nothing stays out of selection for the next decision
    result = simulate(problem, domain, HindsightOptimization(options), deterministic, Scenario(1))
    assert check_execution(result) == []
