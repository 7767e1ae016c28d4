"""``ho``'s call accounting with a reused tree: the paper's per-decision budget by default,
the topped-up budget (``reuse_budget``) as an option."""

from __future__ import annotations

import copy

from hindsched.core.dynamics import check_action
from hindsched.core.plugins import get_plugin
from hindsched.core.state import State
from hindsched.searches.ho import HindsightOptimization
from hindsched.solvers.cpsat import CpSatSolver

HO = {"exploration_calls": 3, "exploitation_calls": 8}
KINDS = ("recovery", "mitigation", "prevention")


def _cell():
    domain = get_plugin("domain", "incapacitated")({"assemblies": 1, "seed": 7})
    return domain, State.initial(domain.generate())


def _solver() -> CpSatSolver:
    return CpSatSolver({"workers": 1, "time_limit_s": 30, "max_deterministic_time": 0.3})


def _reached(ho: HindsightOptimization, action):
    """The most probable outcome state of the chosen root action (explored by the search)."""
    act = ho._tree.root.children[action]
    return max(
        (c for c in act.children.values() if c.explored and not c.dead), key=lambda c: c.prob
    )


def test_trajectories_through_a_state_are_counted_by_mechanism():
    domain, state = _cell()
    ho = HindsightOptimization(HO)
    d = ho.decide(state, domain, _solver())
    root = ho._tree.root
    # every trajectory of the decision went through the root, each counted once by its kind
    assert root.calls == {k: d.stats[k] for k in KINDS if d.stats[k]}
    node = _reached(ho, d.action)
    assert sum(node.calls.values()) == node.visits > 0


def test_the_topped_up_budget_counts_the_inherited_calls_and_the_default_does_not():
    domain, state = _cell()
    solver = _solver()
    first = HindsightOptimization({**HO, "reuse_budget": True})
    d = first.decide(state, domain, solver)
    reached = _reached(first, d.action)
    inherited = dict(reached.calls)
    paper = copy.deepcopy(first)
    paper.options = paper.options.model_copy(update={"reuse_budget": False})

    topped = first.decide(reached.state, domain, solver)
    assert topped.stats["inherited"] == inherited
    for kind, budget in (("recovery", 8), ("mitigation", 3), ("prevention", 3)):
        # a decision never makes more calls than the budget less what its subtree holds
        assert topped.stats[kind] <= max(0, budget - inherited.get(kind, 0))
    assert topped.stats["recovery"] < 8 or not inherited.get("recovery")
    check_action(reached.state, topped.action)

    full = paper.decide(reached.state, domain, solver)
    assert "inherited" not in full.stats
    assert full.stats["recovery"] == 8  # the paper's budget: every decision its own calls
    check_action(reached.state, full.action)


def test_a_decision_reports_the_time_no_call_limit_covers():
    domain, state = _cell()
    ho = HindsightOptimization({**HO, "max_time_s": 0.5})
    d = ho.decide(state, domain, _solver())
    assert d.stats["setup_s"] >= 0 and d.stats["tail_s"] >= 0
    assert d.stats["setup_s"] + d.stats["tail_s"] <= d.stats["used_s"]
    # the low-level calls' own time, one worker: within the decision's, not all of it
    assert 0 < d.stats["solver_s"] < d.stats["used_s"] and d.stats["solver_calls"] > 0
