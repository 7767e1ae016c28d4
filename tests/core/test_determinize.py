from __future__ import annotations

from hindsched.core.domain import Domain, Outcome
from hindsched.core.dynamics import advance, apply_action, make_action
from hindsched.core.scheduling import determinize
from hindsched.core.state import SUCCESS, State


def test_initial_state_gives_every_task_with_all_modes(tiny):
    sp = determinize(State.initial(tiny))
    assert sp.tasks == ("a", "b", "c", "d", "e")
    a = sp.task_index["a"]
    assert sp.durations[a] == {sp.agent_index["R1"]: 4, sp.agent_index["H1"]: 6}
    assert sp.running == ()
    pairs = {(sp.tasks[i], sp.tasks[j]) for i, j in sp.precedence}
    assert pairs == {("a", "c"), ("b", "c"), ("c", "d"), ("c", "e")}


def test_running_tasks_are_fixed_with_remaining_time_and_done_tasks_dropped(tiny):
    domain = Domain()
    s = apply_action(State.initial(tiny), make_action([("a", "R1"), ("b", "R2")]))
    s, _ = advance(s, domain, {"a": Outcome(SUCCESS, 1, 4), "b": Outcome(SUCCESS, 1, 3)})
    assert s.time == 3
    sp = determinize(s, domain)
    assert "b" not in sp.task_index
    a = sp.task_index["a"]
    assert sp.running == (a,)
    assert sp.modes[a] == ((sp.agent_index["R1"], 1),)  # 4 - 3 elapsed
    assert all(j != a for _, j in sp.precedence)


def test_forbidden_pairs_remove_modes_and_can_make_a_problem_infeasible(tiny):
    s = State.initial(tiny)
    sp = determinize(s, forbidden=[("b", "R2")])
    b = sp.task_index["b"]
    assert sp.durations[b] == {sp.agent_index["H1"]: 5}
    assert sp.forbidden == (("b", "R2"),)
    none_left = determinize(s, forbidden=[("d", "H1")])
    assert none_left.infeasibility() == "task d has no allowed agent"


def test_failing_attempts_pin_the_agent_and_add_the_contingency_ahead(tiny):
    sp = determinize(State.initial(tiny), Domain(), failing=[("b", "R2")])
    b = sp.task_index["b"]
    assert sp.modes[b] == ((sp.agent_index["R2"], 3),)
    redo = sp.task_index["b/redo"]
    pairs = {(sp.tasks[i], sp.tasks[j]) for i, j in sp.precedence}
    assert ("b", "b/redo") in pairs and ("b/redo", "c") in pairs
    assert sp.durations[redo] == {sp.agent_index["R2"]: 3, sp.agent_index["H1"]: 5}


def test_identical_states_give_equal_hashable_problems(tiny):
    one = determinize(State.initial(tiny))
    two = determinize(State.initial(tiny))
    assert one == two and hash(one) == hash(two)
