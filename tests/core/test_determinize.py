from __future__ import annotations

import pytest

from hindsched.core.domain import Domain, Outcome
from hindsched.core.dynamics import advance, apply_action, make_action
from hindsched.core.scheduling import determinize
from hindsched.core.state import SUCCESS, Phase, State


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


def _walk_states(domain, problem, steps=40, failures=None):
    """States along one run of the most likely outcomes, with a failing outcome every
    third epoch where there is one (grown problems, running tests, done tasks), at most
    ``failures`` of them."""
    from hindsched.core.dynamics import transitions

    state, out = State.initial(problem), []
    for k in range(steps):
        if state.is_goal:
            break
        free = list(state.idle_agents)
        action = []
        for task in state.ready:
            agents = [a for a in state.problem.task(task).durations if a in free]
            if agents:
                action.append((task, agents[0]))
                free.remove(agents[0])
        state = apply_action(state, make_action(action)) if action else state
        out.append(state)
        options = transitions(state, domain)
        failed = [t for t in options if any(not e.outcome.nominal for e in t.events)]
        fail = failed and k % 3 == 0 and (failures is None or failures > 0)
        if fail and failures is not None:
            failures -= 1
        state = failed[0].state if fail else options[0].state
        out.append(state)
    return out


def _tests_take_longer_later(options):
    """failure_testing with a test's planned duration depending on the state (longer the
    more tasks are done): the layout cannot keep those modes, each state plans them."""
    from hindsched.domains.failure_testing import TEST, FailureTestingDomain

    class Later(FailureTestingDomain):
        def planned_duration(self, state, task, agent, failing=frozenset()):
            base = super().planned_duration(state, task, agent, failing)
            if state.problem.task(task).kind != TEST:
                return base
            return base + sum(ts.phase is Phase.DONE for ts in state.tasks) % 3

        def planned_is_static(self, task):
            return task.kind != TEST

    return Later(options)


@pytest.mark.parametrize("state_dependent", [False, True])
def test_determinizing_without_failing_or_forbidden_attempts_takes_the_same_problem(
    state_dependent,
):
    # the hot path reuses what every state of a problem shares; the general path builds
    # everything per state (a forbidden attempt of no task changes nothing but the path);
    # with modes that depend on the state, the hot path plans those in each state
    from hindsched.domains.failure_testing import FailureTestingDomain

    options = {"regime": "paper", "assemblies": 1, "tasks": 20, "seed": 4}
    make = _tests_take_longer_later if state_dependent else FailureTestingDomain
    domain = make(options)
    states = _walk_states(domain, domain.generate())
    assert any(len(s.problem.tasks) > 20 for s in states) and any(s.running for s in states)
    for state in states:
        fast = determinize(state, domain)
        slow = determinize(state, domain, forbidden=[("no such task", "R1")])
        assert fast == slow and fast.name == slow.name and fast.forbidden == ()
        again = determinize(state, domain)  # from the remembered layout
        assert again == fast and hash(again) == hash(fast)


def test_states_derived_along_a_run_keep_their_running_tasks_and_goal_test():
    # with_updates and with_problem update their parent's running tasks and done count
    # instead of scanning every task: along a whole run (failures, grown problems, the
    # goal) they must be what a state built anew finds
    from hindsched.domains.failure_testing import FailureTestingDomain

    domain = FailureTestingDomain({"regime": "paper", "assemblies": 1, "tasks": 20, "seed": 4})
    states = _walk_states(domain, domain.generate(), steps=200, failures=2)
    assert states[-1].is_goal and len(states[-1].tasks) > 20  # a failure grew the problem
    for s in states:
        fresh = State(s.time, s.problem, tuple(s.tasks))
        assert s.running == fresh.running
        assert s.is_goal == fresh.is_goal
        assert hash(s) == hash(fresh)
