"""The ``exact`` search: the optimal policy, checked against hand-worked values and against
the tests' own expectimax (tests/searches/exact.py: every state kept whole, no future key)."""

from __future__ import annotations

import pytest

from hindsched.core.domain import Scenario
from hindsched.core.dynamics import apply_action, make_action
from hindsched.core.errors import ProblemError
from hindsched.core.simulator import check_execution, simulate
from hindsched.core.state import Phase, State, TaskState
from hindsched.domains.incapacitated import IncapacitatedDomain
from hindsched.searches import exact
from hindsched.searches.exact import Exact, future_key, joint_actions
from searches.exact import SMALL_CELL, Expectimax, SafeRedoStall
from searches.exact import joint_actions as all_actions
from searches.toy import Fixable, mitigation_problem, prevention_problem


@pytest.fixture(autouse=True)
def _fresh_tables(monkeypatch):
    monkeypatch.setattr(exact, "_TABLES", {})


@pytest.mark.parametrize(
    ("p", "pairs", "expected"),
    [
        # X on R2 and Z on R1 end at 11 whatever happens; the optimistic pair ends at 10,
        # or at 23 when X fails (halfway at 5, 8 of recovery, the redo from 13): 10 + 13p
        (0.3, [("X", "R2"), ("Z", "R1")], 11.0),
        (0.02, [("X", "R1"), ("Z", "R2")], 10.26),
    ],
)
def test_exact_prevents_exactly_where_prevention_pays(p, pairs, expected):
    state, domain = State.initial(prevention_problem(p)), SafeRedoStall()
    decision = Exact().decide(state, domain, None)
    assert decision.action == make_action(pairs)
    assert decision.expected_makespan == pytest.approx(expected)


@pytest.mark.parametrize("p", [0.05, 0.3, 0.8])
def test_exact_matches_the_tests_expectimax_on_the_mitigation_problem(p):
    state, domain = State.initial(mitigation_problem(p)), Fixable({"fixer": "A1"})
    decision = Exact().decide(state, domain, None)
    q = Expectimax(domain).q_values(state)
    assert decision.expected_makespan == pytest.approx(min(q.values()))
    assert q[decision.action] == pytest.approx(min(q.values()))


@pytest.mark.parametrize("seed", [100, 101])
def test_the_future_key_loses_nothing_on_a_small_incapacitated_cell(seed):
    domain = IncapacitatedDomain({**SMALL_CELL, "seed": seed})
    problem = domain.generate()
    assert any(t.failure for t in problem.tasks)  # the test means something
    state = State.initial(problem)
    whole = Expectimax(domain)
    decision = Exact().decide(state, domain, None)
    assert decision.expected_makespan == pytest.approx(whole.value(state))
    # fewer values kept than whole states: states that differ only in when done tasks ran
    assert decision.stats["states"] < len(whole._memo)


def test_an_exact_run_is_feasible_and_every_decision_is_optimal_where_it_is_taken():
    domain = IncapacitatedDomain({**SMALL_CELL, "seed": 102})
    problem = domain.generate()
    whole = Expectimax(domain)
    for seed in range(4):
        result = simulate(problem, domain, Exact(), None, Scenario(seed))
        assert check_execution(result) == []
        first = result.stats[0]
        assert first["expected_makespan"] == pytest.approx(whole.value(State.initial(problem)))
        assert first["new_states"] == (first["states"] if seed == 0 else 0)  # kept across runs


def test_joint_actions_are_those_of_the_tests_enumeration_plus_waiting_when_idle():
    state = State.initial(prevention_problem(0.3))
    ours = set(joint_actions(state))
    assert ours == set(all_actions(state)) | {()}
    started = apply_action(state, make_action([("Z", "R2")]))
    assert set(joint_actions(started)) == set(all_actions(started))
    assert next(joint_actions(state)) == ()  # waiting first


def test_the_future_key_ignores_when_done_tasks_ran_but_not_how_long_running_ones_have():
    domain = IncapacitatedDomain({**SMALL_CELL, "seed": 100})
    problem = domain.generate()
    a, b = problem.tasks[0].id, problem.tasks[1].id
    base = State.initial(problem)
    assert future_key(base, domain) == future_key(base.with_updates({}, time=5), domain)

    agent = next(iter(problem.tasks[0].durations))
    done_early = base.with_updates({a: TaskState(Phase.DONE, agent, 0, 10, "success")}, time=20)
    done_late = base.with_updates({a: TaskState(Phase.DONE, agent, 5, 15, "success")}, time=20)
    assert future_key(done_early, domain) == future_key(done_late, domain)
    other = next(iter(problem.tasks[1].durations))
    run_long = done_early.with_updates({b: TaskState(Phase.RUNNING, other, 10)})
    run_short = done_early.with_updates({b: TaskState(Phase.RUNNING, other, 15)})
    assert future_key(run_long, domain) != future_key(run_short, domain)


def test_a_cell_too_large_for_max_states_is_refused_in_one_line():
    domain = IncapacitatedDomain({**SMALL_CELL, "seed": 100})
    state = State.initial(domain.generate())
    with pytest.raises(ProblemError, match=r"more than 50 states") as err:
        Exact({"max_states": 50}).decide(state, domain, None)
    assert "\n" not in str(err.value)
    # the refused table is dropped: a later search with room for it solves the cell
    assert Exact().decide(state, domain, None).expected_makespan > 0


def test_kept_tables_stay_within_max_states_in_all():
    first = IncapacitatedDomain({**SMALL_CELL, "seed": 100})
    second = IncapacitatedDomain({**SMALL_CELL, "seed": 101})
    a = Exact().decide(State.initial(first.generate()), first, None).stats["states"]
    b = Exact().decide(State.initial(second.generate()), second, None).stats["states"]
    assert len(exact._TABLES) == 2  # both kept while there is room
    Exact({"max_states": a + b - 1}).decide(State.initial(first.generate()), first, None)
    assert len(exact._TABLES) == 1  # the older (second's) dropped to make room
    again = Exact().decide(State.initial(first.generate()), first, None)
    assert again.stats["new_states"] == 0  # first's table kept
