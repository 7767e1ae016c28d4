"""CP-SAT specifics; behaviour shared by every solver lives in test_all_solvers.py."""

from __future__ import annotations

import pytest

from hindsched.core.domain import Domain
from hindsched.core.dynamics import apply_action, make_action
from hindsched.core.errors import ConfigError
from hindsched.core.schedule import Status
from hindsched.core.scheduling import SchedulingProblem, determinize
from hindsched.core.state import State
from hindsched.domains.fjs import read_fjs
from hindsched.solvers.cpsat import CpSatSolver

from conftest import FJSP_DIR, assert_valid


def test_same_problem_same_schedule_with_one_worker_and_a_work_limit():
    problem = determinize(State.initial(read_fjs(FJSP_DIR / "brandimarte" / "mk04.fjs")))
    solver = CpSatSolver(
        {"workers": 1, "seed": 3, "max_deterministic_time": 0.5, "time_limit_s": 60}
    )
    one, two = solver.solve(problem), solver.solve(problem)
    assert_valid(problem, one)
    assert one.assignments == two.assignments


def test_release_blocks_the_agent_until_the_reset_ends():
    # R1 is down until the human's reset ends; the job R1 does best must wait or move
    p = SchedulingProblem(
        ("R1", "H1"), ("reset", "job"), (((1, 5),), ((0, 3), (1, 10))), releases=((0, 0),)
    )
    result = CpSatSolver().solve(p)
    assert_valid(p, result)
    assert result.makespan == 8  # reset on H1 [0,5), job on R1 [5,8) beats H1 [5,15)


def test_extra_cp_sat_parameters_pass_through(tiny):
    problem = determinize(State.initial(tiny))
    result = CpSatSolver({"parameters": {"cp_model_presolve": False}}).solve(problem)
    assert_valid(problem, result)
    with pytest.raises(ConfigError, match="Do not specify both"):
        CpSatSolver({"parameters": {"num_search_workers": 1}}).solve(problem)
    with pytest.raises(ConfigError, match="unknown CP-SAT parameter"):
        CpSatSolver({"parameters": {"no_such_thing": 1}}).solve(problem)


def test_warm_start_from_a_parent_trajectory_is_used(tiny):
    domain = Domain()
    state = State.initial(tiny)
    root = CpSatSolver().solve(determinize(state, domain))
    # the state after the first joint action, 3 time units later
    first = [(a.task, a.agent) for a in root.assignments if a.start == 0]
    later = State(0, tiny, apply_action(state, make_action(first)).tasks)
    later = State(1, later.problem, later.tasks)
    sub = determinize(later, domain)
    hint = root.shifted(-1)
    result = CpSatSolver().solve(sub, warm_start=hint)
    assert_valid(sub, result)
    assert result.status is Status.OPTIMAL
    assert result.makespan == root.makespan - 1
