"""The policy tree's path probabilities and Bellman backups, checked by hand."""

from __future__ import annotations

import pytest

from hindsched.core.domain import Domain
from hindsched.core.htn import Leaf, Seq
from hindsched.core.model import Agent, Problem, Task
from hindsched.core.state import State
from hindsched.searches.planner import Planner
from hindsched.searches.tree import PolicyTree
from hindsched.solvers.cpsat import CpSatSolver


def chain() -> Problem:
    # one robot: a (4, fails 0.3) then b (6, fails 0.5); a failure means a redo
    return Problem(
        "chain",
        (Agent("R1"),),
        (Task("a", {"R1": 4}, failure={"R1": 0.3}), Task("b", {"R1": 6}, failure={"R1": 0.5})),
        Seq((Leaf("a"), Leaf("b"))),
    )


@pytest.fixture
def grown():
    domain = Domain()
    planner = Planner(domain, CpSatSolver())
    tree = PolicyTree(State.initial(chain()), domain)
    plan = planner.plan(tree.root.state)
    tree.integrate(tree.root, plan.trajectory, plan.schedule)
    return tree, planner


def child(action_node, label):
    (node,) = [c for c in action_node.children.values() if c.events[0].outcome.label == label]
    return node


def test_first_trajectory_adds_the_alternative_outcomes_as_leaves(grown):
    tree, _ = grown
    (act_a,) = tree.root.children.values()
    a_ok, a_fail = child(act_a, "success"), child(act_a, "failure")
    assert (a_ok.prob, a_fail.prob) == pytest.approx((0.7, 0.3))
    assert a_ok.explored and not a_fail.explored
    (act_b,) = a_ok.children.values()
    b_fail = child(act_b, "failure")
    assert b_fail.path_prob == pytest.approx(0.7 * 0.5)
    assert tree.root.cost == 10  # only the optimistic scenario explored so far
    assert tree.root.best_leaf is b_fail


def test_backups_average_explored_children_by_probability(grown):
    tree, planner = grown
    (act_a,) = tree.root.children.values()
    a_ok, a_fail = child(act_a, "success"), child(act_a, "failure")
    (act_b,) = a_ok.children.values()

    leaf = tree.select(0.05)
    assert leaf is child(act_b, "failure")  # path 0.35 beats 0.3
    plan = planner.plan(leaf.state)
    tree.integrate(leaf, plan.trajectory, plan.schedule)  # b is redone: ends at 16
    assert act_b.cost == pytest.approx(0.5 * 10 + 0.5 * 16)
    assert act_a.cost == pytest.approx(13.0)  # a's failure still unexplored

    leaf = tree.select(0.05)
    assert leaf is a_fail  # 0.3 beats the redo of b failing again (0.35 * 0.5)
    plan = planner.plan(leaf.state)
    tree.integrate(leaf, plan.trajectory, plan.schedule)  # redo a 4..8, b 8..14
    assert a_fail.cost == 14
    assert act_a.cost == pytest.approx(0.7 * 13 + 0.3 * 14)
    assert tree.root.cost == pytest.approx(13.3)
    assert tree.best_action() is act_a
    assert act_a.visits == 3 and tree.root.visits == 3


def test_an_identical_trajectory_merges_without_new_nodes(grown):
    tree, planner = grown
    size = (tree.state_nodes, tree.action_nodes)
    plan = planner.plan(tree.root.state)
    merged = tree.integrate(tree.root, plan.trajectory, plan.schedule)
    assert merged.merged and merged.shared_steps == len(plan.trajectory.steps)
    assert (tree.state_nodes, tree.action_nodes) == size
    assert planner.hits == 1 and planner.calls == 1


def test_unexplored_outcomes_can_be_valued_by_an_estimator():
    domain = Domain()
    planner = Planner(domain, CpSatSolver())
    tree = PolicyTree(State.initial(chain()), domain, estimator=planner.makespan)
    plan = planner.plan(tree.root.state)
    tree.integrate(tree.root, plan.trajectory, plan.schedule)
    (act_a,) = tree.root.children.values()
    (act_b,) = child(act_a, "success").children.values()
    # exact optimistic estimates: b failing ends at 16, a failing at 14 (redo a, then b)
    assert act_b.cost == pytest.approx(0.5 * 10 + 0.5 * 16)
    # a's failure is scaled like its explored sibling: backed up 13 against estimated 10
    assert act_a.cost == pytest.approx(0.7 * 13 + 0.3 * 14 * 13 / 10)
    assert tree.select(0.05) is child(act_b, "failure")  # estimated, still unexplored


def test_a_quick_estimate_is_the_makespan_of_the_estimator_solvers_plan():
    from hindsched.solvers.dispatch import DispatchSolver

    domain = Domain()
    quick = Planner(domain, DispatchSolver({"rule": "eft"}))
    tree = PolicyTree(State.initial(chain()), domain)
    plan = Planner(domain, CpSatSolver()).plan(tree.root.state)
    tree.integrate(tree.root, plan.trajectory, plan.schedule)
    states, stack = [], [tree.root]
    while stack:  # every state of the tree: on the plan and its unexplored outcomes
        node = stack.pop()
        states.append(node.state)
        stack += [c for a in node.children.values() for c in a.children.values()]
    assert len(states) > 3
    for state in states:
        planned = Planner(domain, DispatchSolver({"rule": "eft"})).plan(state)
        assert quick.makespan(state) == (None if planned is None else planned.makespan)
    calls = quick.calls
    assert [quick.makespan(s) for s in states] and quick.calls == calls  # cached


def test_contingencies_below_the_floor_are_not_selected():
    domain = Domain()
    planner = Planner(domain, CpSatSolver())
    tree = PolicyTree(State.initial(chain()), domain, min_path_prob=0.5)
    plan = planner.plan(tree.root.state)
    tree.integrate(tree.root, plan.trajectory, plan.schedule)
    assert tree.select(0.05) is None  # the likeliest contingency has probability 0.35


def test_a_held_leaf_is_not_selected_again_and_costs_do_not_move(grown):
    tree, planner = grown
    first = tree.select(0.05)
    costs = (tree.root.cost, [a.cost for a in tree.root.children.values()])
    tree.hold(first)
    second = tree.select(0.05)
    assert second is not None and second is not first and not second.explored
    assert (tree.root.cost, [a.cost for a in tree.root.children.values()]) == costs
    tree.hold(second)
    held = {id(first), id(second)}
    third = tree.select(0.05)
    assert third is None or id(third) not in held
    # integrating a held leaf's plan releases it; releasing the other puts it back
    plan = planner.plan(first.state, warm_start=first.parent.schedule)
    tree.integrate(first, plan.trajectory, plan.schedule)
    assert not first.held and first.explored
    tree.release(second)
    assert not second.held
    assert tree.select(0.05) is not None  # selectable again (it is unexplored)
