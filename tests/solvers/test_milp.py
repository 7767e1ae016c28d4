"""The shared MILP formulation: its rows admit every good schedule, and only valid ones."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings

from hindsched.core.htn import Leaf, Seq
from hindsched.core.model import Agent, Problem, Task
from hindsched.core.schedule import Schedule, Status, check_schedule
from hindsched.core.scheduling import SchedulingProblem, determinize
from hindsched.core.state import State
from hindsched.solvers.dispatch import dispatch_schedule
from hindsched.solvers.highs import HighsSolver
from hindsched.solvers.milp import FAMILIES, build_milp, milp_result, starting_point
from solvers.cases import blocked_problems, htn_problems, scheduling_problems

from reference import optimal_makespan


def _check_model_admits(problem: SchedulingProblem) -> None:
    """With H the dispatching makespan, both the dispatch schedule and an optimal one
    satisfy every bound and row, and reading their values back gives a valid schedule
    that is no longer."""
    start = starting_point(problem, None)
    if start.incumbent is None:
        return
    model = build_milp(problem, start.horizon)
    assert model.infeasible is None
    assert set(model.row_family) <= set(FAMILIES)
    optimum = HighsSolver({"threads": 1}).solve(problem)
    assert optimum.has_solution and not check_schedule(problem, optimum)
    assert model.lower <= (optimum.makespan or 0)
    for schedule in (start.incumbent, optimum):
        values = model.column_values(schedule)
        assert values is not None
        assert model.violations(values) == []
        back = Schedule.from_assignments(Status.FEASIBLE, model.read(values))
        assert not check_schedule(problem, back)
        assert (back.makespan or 0) <= (schedule.makespan or 0)


@settings(max_examples=30, deadline=None)
@given(scheduling_problems(max_tasks=7))
def test_the_rows_admit_the_dispatch_and_the_optimal_schedule(problem):
    _check_model_admits(problem)


@settings(max_examples=20, deadline=None)
@given(blocked_problems(max_tasks=6))
def test_the_block_rows_admit_valid_schedules(problem):
    _check_model_admits(problem)


@settings(max_examples=20, deadline=None)
@given(htn_problems(max_tasks=7))
def test_the_model_lower_bound_never_exceeds_the_optimum(cell):
    problem = determinize(State.initial(cell))
    start = starting_point(problem, None)
    model = build_milp(problem, start.horizon)
    assert model.lower <= optimal_makespan(problem) <= start.horizon


def test_pairs_the_htn_orders_get_no_sequencing_binary():
    agents = (Agent("R1"),)
    tasks = tuple(Task(f"t{i}", {"R1": 2 + i}) for i in range(4))
    chain = Problem("chain", agents, tasks, Seq(tuple(Leaf(t.id) for t in tasks)))
    problem = determinize(State.initial(chain))
    model = build_milp(problem, starting_point(problem, None).horizon)
    assert model.y == {} and "no_overlap" not in model.row_family
    assert model.lower == sum(2 + i for i in range(4))  # the chain: solved before solving


def test_unordered_pairs_on_a_shared_agent_get_one_binary_each():
    p = SchedulingProblem(("R1", "R2"), ("a", "b", "c"), (((0, 3), (1, 3)),) * 3)
    model = build_milp(p, starting_point(p, None).horizon + 10)
    assert sorted(model.y) == [(0, 1), (0, 2), (1, 2)]
    # one pair of rows per shared agent and pair
    assert model.row_family.count("no_overlap") == 3 * 2 * 2


def test_modes_too_long_for_the_horizon_are_dropped():
    # the human's mode alone outlasts what the robots need for everything
    p = SchedulingProblem(("R1", "H1"), ("a", "b"), (((0, 2), (1, 50)), ((0, 3),)))
    start = starting_point(p, None)
    model = build_milp(p, start.horizon)
    assert model.modes[0] == {0: 2} and model.x[0] == {}


def test_a_task_only_its_released_agent_could_do_is_infeasible_before_solving():
    p = SchedulingProblem(("R1",), ("reset", "job"), (((0, 2),), ((0, 1),)), releases=((0, 0),))
    model = build_milp(p, p.horizon())
    assert model.infeasible is not None
    start = starting_point(p, None)
    assert start.incumbent is None
    result = milp_result(model, start, None, None, True, "test")
    assert result.status is Status.INFEASIBLE and result.assignments == ()


def test_the_matrix_is_well_formed():
    p = SchedulingProblem(
        ("R1", "R2", "H1"),
        ("a", "b", "c", "d"),
        (((0, 3), (2, 5)), ((1, 2), (2, 3)), ((0, 4),), ((1, 2), (2, 2))),
        precedence=((0, 3),),
        running=(2,),
        releases=((1, 0),),
    )
    model = build_milp(p, dispatch_schedule(p).makespan or 0)
    n = len(model.columns)
    assert model.starts[0] == 0 and model.starts[-1] == len(model.index)
    assert np.all(np.diff(model.starts) >= 1)
    assert np.all((model.index >= 0) & (model.index < n))
    for r in range(model.num_rows):
        idx, _ = model.row(r)
        assert len(set(idx.tolist())) == len(idx), "a column twice in one row"
    assert np.all(model.col_lower <= model.col_upper)
    assert model.columns[model.makespan] == ("C", ())
    assert model.integer[model.makespan] and not model.integer[model.s[0]]


def test_a_worse_solver_answer_than_the_incumbent_is_not_taken():
    p = SchedulingProblem(("R1", "R2"), ("a", "b"), (((0, 3), (1, 3)), ((0, 3), (1, 3))))
    start = starting_point(p, None)
    model = build_milp(p, start.horizon + 10)
    # both on R1, one after the other: valid but longer than the incumbent
    values = np.zeros(len(model.columns))
    values[model.s[1]] = 3.0
    for i in (0, 1):
        values[model.x[i][0]] = 1.0
    values[model.makespan] = 6.0
    result = milp_result(model, start, values, 3.0, False, "test")
    assert result.makespan == 3 and result.status is Status.OPTIMAL
