"""MCTS and lookahead at full strength, against exact expectimax on tiny MMDPs."""

from __future__ import annotations

import random

import pytest

from hindsched.core.domain import Scenario
from hindsched.core.dynamics import apply_action, make_action, transitions
from hindsched.core.simulator import check_execution, simulate
from hindsched.core.state import State
from hindsched.searches.lookahead import Lookahead
from hindsched.searches.mcts import MCTS
from hindsched.searches.rollout import expected_cost, greedy_action, rollout, safe_action
from hindsched.solvers.cpsat import CpSatSolver
from searches.exact import Expectimax, SafeRedoStall
from searches.toy import Fixable, mitigation_problem, prevention_problem

OLD_MCTS = {"exploration": "mean", "ucb_c": 0.3, "rollout": "dispatch", "reuse_tree": False}
PREVENT = make_action([("X", "R2"), ("Z", "R1")])
OPTIMISTIC = make_action([("X", "R1"), ("Z", "R2")])


def solver():
    return CpSatSolver({"workers": 1, "time_limit_s": 10})


def exact_best(state, domain):
    q = Expectimax(domain).q_values(state)
    return min(q, key=q.get), q


# -- rollouts ---------------------------------------------------------------------------------
def test_safe_rollout_routes_the_risky_task_to_the_safe_agent_and_dispatch_does_not():
    state, domain = State.initial(prevention_problem(0.3)), SafeRedoStall()
    # X on R1: 0.7 * 10 + 0.3 * 5 (failing halfway) + 0.3 * (8 recovery + 10 redo)
    assert expected_cost(state, domain, "X", "R1") == pytest.approx(13.9)
    assert expected_cost(state, domain, "X", "R2") == pytest.approx(10.0)
    assert safe_action(state, domain) == PREVENT
    assert greedy_action(state) == OPTIMISTIC


def test_safe_rollout_waits_for_a_busy_safe_agent():
    problem = prevention_problem(0.9)
    state, domain = State.initial(problem), SafeRedoStall()
    busy = apply_action(state, make_action([("Z", "R2")]))  # R2 busy until 10
    # X on R1 costs 0.1*10 + 0.9*(5 + 18) = 21.7 > 10 + 10 on R2: X waits, R1 stays idle
    assert safe_action(busy, domain) == ()
    assert greedy_action(busy) == make_action([("X", "R1")])


def test_waiting_agents_start_nothing_in_the_rollout_epoch():
    state, domain = State.initial(prevention_problem(0.0)), SafeRedoStall()
    # R1 waits: Z on R2 at 0, then X at 10 on R1 (or R2): makespan 20, not 10
    assert rollout(state, domain, random.Random(0), "dispatch", [("Z", "R2")], waiting=["R1"]) == 20
    assert rollout(state, domain, random.Random(0), "dispatch", [("Z", "R2")]) == 10


# -- MCTS -------------------------------------------------------------------------------------
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_mcts_prevents_where_prevention_pays(seed):
    state, domain = State.initial(prevention_problem(0.3)), SafeRedoStall()
    best, q = exact_best(state, domain)
    assert best == PREVENT and q[PREVENT] == pytest.approx(11.0)
    decision = MCTS({"iterations": 300, "seed": seed}).decide(state, domain, None)
    assert decision.action == best


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_mcts_does_not_prevent_where_prevention_does_not_pay(seed):
    state, domain = State.initial(prevention_problem(0.02)), SafeRedoStall()
    best, q = exact_best(state, domain)
    assert best == OPTIMISTIC and q[OPTIMISTIC] < q[PREVENT]
    decision = MCTS({"iterations": 1000, "seed": seed}).decide(state, domain, None)
    assert decision.action == best


def test_mcts_mitigates_on_the_fig3_problem():
    state, domain = State.initial(mitigation_problem(0.3)), Fixable()
    best, _ = exact_best(state, domain)
    assert best == make_action([("tau1", "A1"), ("tau3", "A2")])
    assert MCTS({"iterations": 300}).decide(state, domain, None).action == best


def test_spread_exploration_is_invariant_to_shifting_time_and_mean_exploration_is_not():
    problem, domain = prevention_problem(0.3), SafeRedoStall()
    early, late = State.initial(problem), State.initial(problem, time=1000)

    def visits(options, state):
        d = MCTS({"iterations": 200, **options}).decide(state, domain, None)
        return [(tuple(map(tuple, a["action"])), a["visits"]) for a in d.stats["alternatives"]], d

    (v0, d0), (v1, d1) = visits({}, early), visits({}, late)
    assert v0 == v1 and d0.action == d1.action
    assert d1.expected_makespan == pytest.approx(d0.expected_makespan + 1000)
    assert visits(OLD_MCTS, early)[0] != visits(OLD_MCTS, late)[0]


def test_mcts_is_reproducible_for_a_seed_and_reports_its_budget():
    state, domain = State.initial(mitigation_problem(0.3)), Fixable()
    a, b = (MCTS({"iterations": 150, "seed": 3}).decide(state, domain, None) for _ in range(2))
    assert a.action == b.action and a.stats["alternatives"] == b.stats["alternatives"]
    assert a.stats["budget_s"] is None and a.stats["unexplored"] == 0
    assert a.stats["iterations"] == 150 and a.stats["used_s"] >= 0
    alts = a.stats["alternatives"]
    assert tuple(map(tuple, alts[0]["action"])) == a.action
    assert all(set(x) >= {"action", "expected_makespan"} for x in alts) and len(alts) >= 2


def test_mcts_stops_at_its_time_budget_with_an_action():
    state, domain = State.initial(mitigation_problem(0.3)), Fixable()
    d = MCTS({"iterations": 10_000_000, "max_time_s": 0.05}).decide(state, domain, None)
    assert d.stats["budget_s"] == 0.05 and d.stats["unexplored"] > 0
    assert 1 <= d.stats["iterations"] < 10_000_000
    assert d.wall_time_s < 5.0  # generous: the machine is shared
    apply_action(state, d.action)  # valid


def test_mcts_begins_no_iteration_the_longest_so_far_would_carry_past_its_budget(monkeypatch):
    import hindsched.searches.mcts as mcts_module

    class Clock:  # a stand-in clock: every iteration takes one second of it
        now = 0.0

        @classmethod
        def perf_counter(cls):
            return cls.now

    iterate = MCTS._iterate

    def slow(self, root, domain):
        iterate(self, root, domain)
        Clock.now += 1.0

    monkeypatch.setattr(mcts_module, "time", Clock)
    monkeypatch.setattr(MCTS, "_iterate", slow)
    state, domain = State.initial(mitigation_problem(0.3)), Fixable()
    d = MCTS({"iterations": 100, "max_time_s": 2.5}).decide(state, domain, None)
    # after two iterations (2 s) a third would end at 3 s, past the 2.5 s budget
    assert d.stats["iterations"] == 2 and d.stats["used_s"] == 2.0 <= 2.5
    first = MCTS({"iterations": 100, "max_time_s": 0.5}).decide(state, domain, None)
    assert first.stats["iterations"] == 1  # the first always runs
    assert first.action  # nothing runs: an action that starts work (see the next test)
    apply_action(state, first.action)  # valid


@pytest.mark.parametrize("iterations", [1, 2, 3, 5, 8])
def test_mcts_never_leaves_the_cell_idle_when_nothing_runs(iterations):
    # with few iterations the most visited path ends at a choice never expanded: the agents
    # left are decided by the rollout policy that valued it, so work starts
    state, domain = State.initial(mitigation_problem(0.3)), Fixable()
    for seed in range(4):
        for policy in ("safe", "dispatch", "random"):
            options = {"iterations": iterations, "seed": seed, "rollout": policy}
            d = MCTS(options).decide(state, domain, None)
            assert d.action and apply_action(state, d.action).running


def test_a_reused_tree_decides_as_well_as_a_fresh_one_with_the_same_total_budget():
    problem, domain = mitigation_problem(0.3), Fixable()
    mcts = MCTS({"iterations": 200})
    first = mcts.decide(State.initial(problem), domain, None)
    started = apply_action(State.initial(problem), first.action)
    for tr in transitions(started, domain):  # each state the action can reach
        if tr.state.is_goal or not tr.state.idle_agents:
            continue
        reused = MCTS({"iterations": 200})
        reused.decide(State.initial(problem), domain, None)
        second = reused.decide(tr.state, domain, None)
        carried = second.stats["reused_visits"]
        assert carried > 0
        fresh = MCTS({"iterations": 200 + carried, "reuse_tree": False}).decide(
            tr.state, domain, None
        )
        _, q = exact_best(tr.state, domain)
        assert q[second.action] <= q[fresh.action] + 1e-9


@pytest.mark.parametrize("options", [{}, OLD_MCTS], ids=["strong", "old"])
def test_mcts_executions_are_valid(options):
    problem, domain = prevention_problem(0.4), SafeRedoStall()
    for seed in range(3):
        result = simulate(
            problem, domain, MCTS({"iterations": 80, **options}), None, Scenario(seed)
        )
        assert check_execution(result) == []


# -- lookahead --------------------------------------------------------------------------------
@pytest.mark.parametrize("p", [0.02, 0.3])
def test_lookahead_values_its_candidates_exactly_on_one_failure_problems(p):
    state, domain = State.initial(prevention_problem(p)), SafeRedoStall()
    best, q = exact_best(state, domain)
    decision = Lookahead().decide(state, domain, solver())
    assert decision.action == best
    alts = decision.stats["alternatives"]
    for alt in alts:  # optimistic rollouts are exact after one failure here
        assert alt["expected_makespan"] == pytest.approx(q[make_action(map(tuple, alt["action"]))])
    assert [a["expected_makespan"] for a in alts] == sorted(a["expected_makespan"] for a in alts)


def test_lookahead_weighs_delaying_the_risky_attempt():
    state, domain = State.initial(prevention_problem(0.3)), SafeRedoStall()
    delayed = make_action([("Z", "R2")])  # R1 idle: X waits for a safer moment
    with_delays = Lookahead().decide(state, domain, solver())
    without = Lookahead({"delay_candidates": 0}).decide(state, domain, solver())
    actions = lambda d: {make_action(map(tuple, a["action"])) for a in d.stats["alternatives"]}  # noqa: E731
    assert delayed in actions(with_delays) and delayed not in actions(without)


def test_lookahead_anytime_budget_keeps_the_optimistic_candidate():
    state, domain = State.initial(prevention_problem(0.3)), SafeRedoStall()
    d = Lookahead({"max_time_s": 1e-6}).decide(state, domain, solver())
    assert d.stats["budget_s"] == 1e-6
    assert d.stats["unexplored"] == d.stats["candidates"] - 1
    assert d.action == OPTIMISTIC  # the only one evaluated: the optimistic plan's
    full = Lookahead().decide(state, domain, solver())
    assert full.stats["unexplored"] == 0 and full.stats["budget_s"] is None


def test_lookahead_executions_are_valid():
    problem, domain = prevention_problem(0.4), SafeRedoStall()
    for seed in range(3):
        result = simulate(problem, domain, Lookahead(), solver(), Scenario(seed))
        assert check_execution(result) == []


def test_mcts_runs_are_reproducible_whatever_ran_before():
    problem, domain = prevention_problem(0.4), SafeRedoStall()
    mcts = MCTS({"iterations": 60})
    first = [simulate(problem, domain, mcts, None, Scenario(s)) for s in range(3)]
    again = {
        s: simulate(problem, domain, MCTS({"iterations": 60}), None, Scenario(s)) for s in (2, 1, 0)
    }
    for s, r in enumerate(first):
        assert r.schedule == again[s].schedule
        assert [d["alternatives"] for d in r.stats] == [d["alternatives"] for d in again[s].stats]


def test_delays_leave_the_risky_agent_idle_or_give_it_a_safe_task():
    from hindsched.core.htn import Leaf, Par
    from hindsched.core.model import Task
    from hindsched.searches.lookahead import _delays

    base = prevention_problem(0.3)
    tasks = (*base.tasks, Task("W", {"R1": 3}), Task("V", {"R1": 2, "R2": 2}, failure={"R1": 0.5}))
    problem = base.replace(tasks=tasks, htn=Par(tuple(Leaf(t.id) for t in tasks)))
    state = State.initial(problem)
    delays = _delays(state, SafeRedoStall(), OPTIMISTIC)
    # X on R1 is risky: R1 idle, or on W (safe; V is risky for R1); Z on R2 is safe
    assert delays == [make_action([("Z", "R2")]), make_action([("W", "R1"), ("Z", "R2")])]
