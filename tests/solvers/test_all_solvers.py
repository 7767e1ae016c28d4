"""Behaviour every registered solver must have (parametrised over ``solver_name``).

A third-party solver installed through the entry point runs through these too.
Optimal makespans are checked against the exhaustive reference scheduler or a
proven optimum from bks.csv, never a number typed in.
"""

from __future__ import annotations

import csv

import pytest

from hindsched.core.domain import Domain, Outcome
from hindsched.core.dynamics import advance, apply_action, make_action
from hindsched.core.schedule import Status
from hindsched.core.scheduling import SchedulingProblem, determinize
from hindsched.core.state import SUCCESS, State
from hindsched.domains.fjs import read_fjs

from conftest import FJSP_DIR, assert_valid
from reference import optimal_makespan

EXACT = {"cpsat"}


def known_optimum(instance: str) -> int:
    with open(FJSP_DIR / "bks.csv", newline="") as fh:
        for row in csv.DictReader(fh):
            if row["instance"] == instance:
                assert row["optimal"] == "yes"
                return int(row["ub"])
    raise KeyError(instance)


def test_tiny_htn_problem(solver, solver_name, tiny):
    problem = determinize(State.initial(tiny))
    result = solver.solve(problem)
    assert_valid(problem, result)
    best = optimal_makespan(problem)
    assert result.makespan >= best
    if solver_name in EXACT:
        assert result.status is Status.OPTIMAL and result.makespan == best
    assert result.lower_bound is None or result.lower_bound <= best


@pytest.mark.parametrize("instance", ["fattahi/fattahi1", "fattahi/fattahi2", "kacem/kacem1"])
def test_small_fjs_instances(solver, solver_name, instance):
    problem = determinize(State.initial(read_fjs(FJSP_DIR / f"{instance}.fjs")))
    result = solver.solve(problem)
    assert_valid(problem, result)
    best = known_optimum(instance)
    assert result.makespan >= best
    if solver_name in EXACT:
        assert result.makespan == best


def test_in_progress_tasks_stay_on_their_agent_at_zero(solver, tiny):
    domain = Domain()
    s = apply_action(State.initial(tiny), make_action([("a", "H1"), ("b", "R2")]))
    s, _ = advance(s, domain, {"a": Outcome(SUCCESS, 1, 6), "b": Outcome(SUCCESS, 1, 3)})
    problem = determinize(s, domain)
    result = solver.solve(problem)
    assert_valid(problem, result)
    a = result.by_task()["a"]
    assert (a.agent, a.start, a.end) == ("H1", 0, 3)


def test_forbidden_pairs_are_honoured(solver, tiny):
    problem = determinize(State.initial(tiny), forbidden=[("b", "R2"), ("e", "R1")])
    result = solver.solve(problem)
    assert_valid(problem, result)
    assert result.by_task()["b"].agent != "R2"
    assert result.by_task()["e"].agent != "R1"


def test_warm_start_is_never_worse_than_given(solver, tiny):
    from hindsched.solvers.dispatch import dispatch_schedule

    problem = determinize(State.initial(read_fjs(FJSP_DIR / "kacem" / "kacem2.fjs")))
    given = dispatch_schedule(problem, "spt")
    result = solver.solve(problem, warm_start=given, time_limit_s=0.5)
    assert_valid(problem, result)
    assert result.makespan <= given.makespan


def test_no_feasible_schedule_is_a_status(solver):
    # the reset can only be done by the robot it releases: never possible
    p = SchedulingProblem(("R1",), ("reset", "job"), (((0, 2),), ((0, 1),)), releases=((0, 0),))
    result = solver.solve(p)
    assert result.status in (Status.INFEASIBLE, Status.UNKNOWN)
    assert result.assignments == ()


def test_empty_problem_is_trivially_optimal(solver):
    result = solver.solve(SchedulingProblem(("R1",), (), ()))
    assert result.status is Status.OPTIMAL and result.makespan == 0
