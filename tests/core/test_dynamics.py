from __future__ import annotations

import math
import pickle

import pytest

from hindsched.core.domain import FAILURE, Domain, Outcome, Scenario
from hindsched.core.dynamics import (
    advance,
    apply_action,
    make_action,
    possible_outcomes,
    transitions,
)
from hindsched.core.errors import InvalidActionError
from hindsched.core.state import SUCCESS, AgentStatus, Phase, State


def test_initial_state_has_ready_tasks_and_idle_agents(tiny):
    s = State.initial(tiny)
    assert set(s.ready) == {"a", "b"}
    assert s.idle_agents == ("R1", "R2", "H1")
    assert not s.is_goal


@pytest.mark.parametrize(
    ("action", "message"),
    [
        ((("c", "R1"),), "before its predecessor"),
        ((("a", "R2"),), "who cannot do it"),
        ((("a", "R1"), ("b", "R1")), "agent R1 twice"),
        ((("a", "R1"), ("a", "H1")), "task a twice"),
        ((("zz", "R1"),), "unknown task"),
    ],
)
def test_invalid_actions_are_errors_naming_the_assignment(tiny, action, message):
    with pytest.raises(InvalidActionError, match=message):
        apply_action(State.initial(tiny), make_action(action))


def test_busy_agent_cannot_take_a_second_task(tiny):
    s = apply_action(State.initial(tiny), make_action([("a", "R1")]))
    assert s.agent_status("R1") is AgentStatus.BUSY
    with pytest.raises(InvalidActionError, match="busy agent R1"):
        apply_action(s, make_action([("b", "R1")]))


def test_advance_moves_to_the_earliest_end(tiny):
    domain = Domain()
    s = apply_action(State.initial(tiny), make_action([("a", "R1"), ("b", "R2")]))
    planned = {"a": Outcome(SUCCESS, 1.0, 4), "b": Outcome(SUCCESS, 1.0, 3)}
    nxt, events = advance(s, domain, planned)
    assert nxt.time == 3 and [e.task for e in events] == ["b"]
    assert nxt.of("b").phase is Phase.DONE and nxt.of("a").phase is Phase.RUNNING


def test_transition_probabilities_sum_to_one_and_failure_adds_a_redo(tiny):
    domain = Domain()
    s = apply_action(State.initial(tiny), make_action([("a", "R1"), ("b", "R2")]))
    trs = transitions(s, domain)
    assert math.isclose(sum(t.probability for t in trs), 1.0)
    probs = {t.events[0].outcome.label: t.probability for t in trs}
    assert probs == pytest.approx({SUCCESS: 0.8, FAILURE: 0.2})
    failed = next(t.state for t in trs if t.events[0].outcome.label == FAILURE)
    assert "b/redo" in failed.problem.task_index
    assert "b/redo" in failed.problem.predecessors["c"]


def test_outcomes_already_past_are_ruled_out():
    class Early(Domain):
        def outcomes(self, state, task, agent):
            return (Outcome(SUCCESS, 0.75, 10), Outcome(FAILURE, 0.25, 4))

    from conftest import two_robot_problem

    domain = Early()
    s = apply_action(State.initial(two_robot_problem()), make_action([("a", "R1")]))
    assert len(possible_outcomes(s, domain, "a", "R1", 0)) == 2
    later = State(5, s.problem, s.tasks)
    (only,) = possible_outcomes(later, domain, "a", "R1", 0)
    assert only.label == SUCCESS and only.probability == 1.0


def test_states_are_hashable_and_pickle_safely(tiny):
    s = apply_action(State.initial(tiny), make_action([("a", "R1")]))
    t = pickle.loads(pickle.dumps(s))
    assert t == s and hash(t) == hash(s)


def test_scenario_draws_are_reproducible_and_respect_agents(tiny):
    domain = Domain()
    s = State.initial(tiny)
    one, again = Scenario(7), Scenario(7)
    assert one.draw("b") == again.draw("b")
    assert Scenario(7).draw("b") != Scenario(8).draw("b")
    pinned = Scenario(0, {"b": 0.1})
    assert domain.realize(s, "b", "R2", pinned).label == FAILURE  # 0.1 < p(R2) = 0.2
    assert domain.realize(s, "b", "H1", pinned).label == SUCCESS  # the human never fails b


def test_derived_states_hash_as_the_same_state_built_anew(tiny):
    # a state derived by changing a few tasks updates its parent's hash; it must be the
    # hash of the equal state made from scratch, or dictionaries keyed by states miss
    domain = Domain()
    s = apply_action(State.initial(tiny), make_action([("a", "R1"), ("b", "R2")]))
    hash(s)
    for tr in transitions(s, domain):
        child = tr.state
        anew = State(child.time, child.problem, tuple(child.tasks))
        assert child == anew and hash(child) == hash(anew)
        # the running tasks and the goal test are updated from the parent's too
        assert child.running == anew.running and child.is_goal == anew.is_goal
        grown = [t for t in transitions(s, domain) if len(t.state.problem.tasks) > 5]
        assert grown  # a failure adds a redo task: with_problem grew the state
        g = grown[0].state
        fresh = State(g.time, g.problem, tuple(g.tasks))
        assert hash(g) == hash(fresh)
        assert g.running == fresh.running and g.is_goal == fresh.is_goal
