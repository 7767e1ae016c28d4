"""Dispatching-rule specifics; behaviour shared by every solver lives in test_all_solvers.py."""

from __future__ import annotations

import pytest
from hypothesis import given, settings

from hindsched.core.schedule import Status, check_schedule
from hindsched.core.scheduling import SchedulingProblem, determinize
from hindsched.core.state import State
from hindsched.domains.fjs import read_fjs
from hindsched.solvers.dispatch import RULES, DispatchSolver, dispatch_schedule
from solvers.cases import blocked_problems, scheduling_problems

from conftest import FJSP_DIR, assert_valid


@pytest.mark.parametrize("instance", ["kacem/kacem2", "brandimarte/mk01"])
def test_every_rule_is_valid_and_best_is_the_best_of_them(instance):
    problem = determinize(State.initial(read_fjs(FJSP_DIR / f"{instance}.fjs")))
    makespans = []
    for rule in RULES:
        result = DispatchSolver({"rule": rule}).solve(problem)
        assert_valid(problem, result)
        makespans.append(result.makespan)
    best = DispatchSolver({"rule": "best"}).solve(problem)
    assert best.makespan == min(makespans)
    assert best.lower_bound == problem.lower_bound() <= best.makespan


def test_a_running_task_on_an_agent_waiting_for_its_release_has_no_schedule():
    # R1 still runs job while it should be down until the human's reset ends
    p = SchedulingProblem(
        ("R1", "H1"), ("job", "reset"), (((0, 3),), ((1, 5),)), running=(0,), releases=((0, 1),)
    )
    result = DispatchSolver().solve(p)
    assert result.status is Status.UNKNOWN and result.assignments == ()


@settings(max_examples=40, deadline=None)
@given(scheduling_problems(max_tasks=8, max_agents=4))
def test_random_problems_give_valid_schedules_or_none(problem):
    for rule in (*RULES, "best"):
        result = dispatch_schedule(problem, rule)
        if result.has_solution:
            assert not check_schedule(problem, result)
        else:
            assert result.assignments == ()


@settings(max_examples=40, deadline=None)
@given(blocked_problems(max_tasks=7))
def test_blocks_give_valid_schedules_or_none(problem):
    result = DispatchSolver().solve(problem)
    if result.has_solution:
        assert not check_schedule(problem, result)
    else:
        assert result.assignments == ()


def _solved_makespan(solver, problem):
    result = solver.solve(problem)
    return result.makespan if result.has_solution else None


@settings(max_examples=60, deadline=None)
@given(scheduling_problems(max_tasks=8, max_agents=4))
def test_makespan_without_a_schedule_is_the_solved_schedules(problem):
    for rule in (*RULES, "best"):
        solver = DispatchSolver({"rule": rule})
        assert solver.makespan(problem) == _solved_makespan(solver, problem)


@settings(max_examples=40, deadline=None)
@given(blocked_problems(max_tasks=7))
def test_makespan_without_a_schedule_is_the_solved_schedules_with_blocks(problem):
    solver = DispatchSolver({"rule": "eft"})
    assert solver.makespan(problem) == _solved_makespan(solver, problem)


def test_makespan_of_zero_length_tasks_is_the_left_shifted_schedules():
    # b and c take no time; the left shift may start c before b (same start and end,
    # sorted by name): the quick path must not trust the placements there
    p = SchedulingProblem(
        ("R1", "R2"),
        ("a", "c", "b"),
        (((0, 4),), ((1, 0),), ((0, 0), (1, 3))),
        precedence=((0, 2), (2, 1)),
    )
    for rule in (*RULES, "best"):
        solver = DispatchSolver({"rule": rule})
        assert solver.makespan(p) == _solved_makespan(solver, p) is not None
    assert DispatchSolver().makespan(SchedulingProblem((), (), ())) == 0


def test_quick_earliest_finish_makespan_is_the_placements_on_a_growing_cell():
    # the estimator's path (no placement list) against the placements themselves, on the
    # determinizations of a failure-testing run: ties, running tasks, grown problems
    from hindsched.core.dynamics import apply_action, make_action, transitions
    from hindsched.domains.failure_testing import FailureTestingDomain
    from hindsched.solvers.dispatch import _eft_makespan, _place

    domain = FailureTestingDomain({"regime": "paper", "assemblies": 2, "tasks": 40, "seed": 5})
    state, checked = State.initial(domain.generate()), 0
    while not state.is_goal and checked < 60:
        free, action = list(state.idle_agents), []
        for task in state.ready:
            agents = [a for a in state.problem.task(task).durations if a in free]
            if agents:
                action.append((task, agents[-1]))
                free.remove(agents[-1])
        state = apply_action(state, make_action(action)) if action else state
        for tr in transitions(state, domain):
            problem = determinize(tr.state, domain)
            placed = _place(problem, "eft")
            expected = None if placed is None else max((e for *_, e in placed), default=0)
            assert _eft_makespan(problem) == expected
            checked += 1
        state = transitions(state, domain)[-1].state  # the least likely: failures too
    assert checked >= 60
