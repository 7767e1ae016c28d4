"""CP-SAT specifics; behaviour shared by every solver lives in test_all_solvers.py."""

from __future__ import annotations

import random
import time
from dataclasses import replace

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from ortools.sat.python import cp_model

from hindsched.core.domain import Domain
from hindsched.core.dynamics import apply_action, make_action
from hindsched.core.errors import ConfigError
from hindsched.core.schedule import Schedule, Status
from hindsched.core.scheduling import SchedulingProblem, determinize
from hindsched.core.state import State
from hindsched.domains.fjs import read_fjs
from hindsched.solvers import cpsat
from hindsched.solvers.cpsat import CpSatSolver
from hindsched.solvers.cpsat_lns import (
    NEIGHBOURHOODS,
    Incumbent,
    LnsBudget,
    LnsStats,
    Pool,
    _SubModel,
    improve,
    incumbent_of,
    skeleton_bound,
)
from hindsched.solvers.dispatch import dispatch_schedule
from solvers.cases import (
    blocked_problems,
    known_optimum,
    mitigation_problem,
    released,
    scheduling_problems,
)

from conftest import FJSP_DIR, assert_valid
from reference import optimal_makespan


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


# ---- the large neighbourhood search (cpsat_lns) ------------------------------------------

FORCE_LNS = {"lns_min_tasks": 1, "lns_probe": 0.05}
"""Options that engage the LNS on any problem the whole model does not solve at once."""


def _dispatch_incumbent(problem: SchedulingProblem) -> Incumbent:
    start = dispatch_schedule(problem)
    assert start.has_solution
    by = start.by_task()
    agent = [problem.agent_index[by[t].agent] for t in problem.tasks]
    found = incumbent_of(problem, agent, [by[t].start for t in problem.tasks])
    assert found is not None and found.makespan == start.makespan
    return found


def _as_schedule(problem: SchedulingProblem, inc: Incumbent) -> Schedule:
    return Schedule.from_assignments(Status.FEASIBLE, inc.assignments(problem))


def _work_budget(work: float, seed: int = 0, **tuning: object) -> LnsBudget:
    return LnsBudget(
        deadline=time.perf_counter() + 30, deterministic_time=work, seed=seed, **tuning
    )


@settings(max_examples=30, deadline=None)
@given(scheduling_problems(max_tasks=8), st.integers(0, 3))
def test_lns_steps_keep_every_constraint_and_never_worsen(problem, seed):
    if dispatch_schedule(problem).status is Status.UNKNOWN:
        return
    first = _dispatch_incumbent(problem)
    pool = Pool(first, 0)
    improve(problem, pool, _work_budget(0.02, seed, size0=2.0))
    assert_valid(problem, _as_schedule(problem, pool.incumbent))
    assert optimal_makespan(problem) <= pool.incumbent.makespan <= first.makespan


@settings(max_examples=20, deadline=None)
@given(scheduling_problems(max_tasks=8))
def test_an_lns_step_freeing_every_task_solves_the_problem(problem):
    if dispatch_schedule(problem).status is Status.UNKNOWN or len(problem.running) == len(
        problem.tasks
    ):
        return
    pool = Pool(_dispatch_incumbent(problem), 0)
    everything = _work_budget(1.0, size0=float(len(problem.tasks)), kinds=("window",))
    improve(problem, pool, everything)
    assert pool.finished()  # the step was the whole problem: its optimum is proven
    assert pool.incumbent.makespan == optimal_makespan(problem)
    assert_valid(problem, _as_schedule(problem, pool.incumbent))


@pytest.mark.parametrize("kind", sorted(NEIGHBOURHOODS))
def test_a_submodel_is_exact_about_the_schedule_it_returns(kind):
    # the suffix left out of a submodel is summed up by tails: the objective CP-SAT
    # reports must be the makespan of the schedule rebuilt from its answer
    problem = determinize(State.initial(read_fjs(FJSP_DIR / "brandimarte" / "mk04.fjs")))
    inc = _dispatch_incumbent(problem)
    rng = random.Random(5)
    for size in (5, 15, 30):
        freed = NEIGHBOURHOODS[kind](problem, inc, size, rng)
        sub = _SubModel(problem, inc, freed, 0)
        solver = cp_model.CpSolver()
        solver.parameters.num_workers = 1
        solver.parameters.max_deterministic_time = 0.05
        assert solver.solve(sub.model) in (cp_model.OPTIMAL, cp_model.FEASIBLE)
        rebuilt = incumbent_of(problem, *sub.read(solver))
        assert rebuilt is not None
        assert rebuilt.makespan == round(solver.objective_value) <= inc.makespan
        assert skeleton_bound(problem, inc, freed) <= round(solver.best_objective_bound)
        assert_valid(problem, _as_schedule(problem, rebuilt))
        inc = rebuilt


def _count_lns(monkeypatch: pytest.MonkeyPatch) -> list[LnsStats]:
    """Record the LNS runs of the solver (their statistics)."""
    runs: list[LnsStats] = []

    def counted(problem, pool, budget, stats=None):
        runs.append(LnsStats())
        improve(problem, pool, budget, runs[-1])

    monkeypatch.setattr(cpsat, "improve", counted)
    return runs


def test_the_lns_path_is_reproducible_with_one_worker_and_a_work_limit(monkeypatch):
    runs = _count_lns(monkeypatch)
    problem = determinize(State.initial(read_fjs(FJSP_DIR / "brandimarte" / "mk04.fjs")))
    solver = CpSatSolver(
        {"workers": 1, "seed": 4, "max_deterministic_time": 0.2, "time_limit_s": 60, **FORCE_LNS}
    )
    one, two = solver.solve(problem), solver.solve(problem)
    assert len(runs) == 2 and sum(sum(r[0] for r in s.steps.values()) for s in runs) > 2
    assert_valid(problem, one)
    assert one.assignments == two.assignments
    other = solver.with_options(seed=5).solve(problem)
    assert_valid(problem, other)


def test_small_problems_never_see_the_lns(monkeypatch, tiny):
    runs = _count_lns(monkeypatch)
    for problem in (
        determinize(State.initial(tiny)),
        determinize(State.initial(read_fjs(FJSP_DIR / "kacem" / "kacem1.fjs"))),
    ):
        assert_valid(problem, CpSatSolver({"workers": 1}).solve(problem))
    assert runs == []


def _lns_steps(runs: list[LnsStats]) -> int:
    return sum(sum(row[0] for row in s.steps.values()) for s in runs)


@pytest.mark.parametrize("kind", ["blocks", "releases"])
def test_blocked_and_released_problems_get_the_lns_reproducibly(monkeypatch, kind):
    # a mitigation problem (robots down from a failing attempt until the reset) at 56
    # tasks, and the same once the attempts have failed (robots released by the reset)
    runs = _count_lns(monkeypatch)
    problem = mitigation_problem(seed=102)
    if kind == "releases":
        problem = released(problem)
        assert problem.releases and not problem.blocks
    # only work limits it (a loaded machine must not reach a wall-clock limit first)
    work = {"workers": 1, "max_deterministic_time": 0.3, "time_limit_s": 600}
    solver = CpSatSolver({**work, **FORCE_LNS})
    one, two = solver.solve(problem), solver.solve(problem)
    assert len(runs) == 2 and _lns_steps(runs) > 2
    assert_valid(problem, one)
    assert one.assignments == two.assignments
    whole = CpSatSolver({"workers": 1, "max_deterministic_time": 0.3, "lns": False})
    bound = whole.solve(problem).lower_bound
    assert bound <= one.makespan and one.lower_bound <= two.makespan


@settings(max_examples=30, deadline=None)
@given(blocked_problems(max_tasks=8), st.integers(0, 3))
def test_lns_steps_keep_every_block_and_never_worsen(problem, seed):
    # random blocks (k, a, u): a on agent k or not, u before or after a
    first = dispatch_schedule(problem)
    if not first.has_solution:
        return
    by = first.by_task()
    agent = [problem.agent_index[by[t].agent] for t in problem.tasks]
    start = incumbent_of(problem, agent, [by[t].start for t in problem.tasks])
    if start is None:
        return  # its order is not semi-active under the blocks: no LNS start from it
    assert_valid(problem, _as_schedule(problem, start))
    assert start.makespan <= first.makespan
    pool = Pool(start, 0)
    improve(problem, pool, _work_budget(0.02, seed, size0=2.0))
    assert_valid(problem, _as_schedule(problem, pool.incumbent))
    best = CpSatSolver({"workers": 1, "lns": False}).solve(problem)
    assert best.status is Status.OPTIMAL
    assert best.makespan <= pool.incumbent.makespan <= start.makespan


@pytest.mark.parametrize("kind", sorted(NEIGHBOURHOODS))
def test_a_blocked_submodel_is_exact_about_the_schedule_it_returns(kind):
    problem = mitigation_problem(seed=103)
    inc = _dispatch_incumbent(problem)
    rng = random.Random(7)
    for size in (5, 15, 30, 45):
        freed = NEIGHBOURHOODS[kind](problem, inc, size, rng)
        sub = _SubModel(problem, inc, freed, 0)
        solver = cp_model.CpSolver()
        solver.parameters.num_workers = 1
        solver.parameters.max_deterministic_time = 0.05
        assert solver.solve(sub.model) in (cp_model.OPTIMAL, cp_model.FEASIBLE)
        rebuilt = incumbent_of(problem, *sub.read(solver))
        assert rebuilt is not None
        assert rebuilt.makespan <= round(solver.objective_value) <= inc.makespan
        assert skeleton_bound(problem, inc, freed) <= round(solver.best_objective_bound)
        assert_valid(problem, _as_schedule(problem, rebuilt))
        inc = rebuilt


def test_two_releases_of_one_agent_leave_it_a_schedule():
    # the robot waits for both resets; two release intervals from 0 used to overlap
    problem = released(mitigation_problem(seed=102))
    assert [k for k, _ in problem.releases] == [1, 1]
    for options in ({"lns": False}, FORCE_LNS):
        result = CpSatSolver({"workers": 1, "max_deterministic_time": 0.3, **options}).solve(
            problem
        )
        assert_valid(problem, result)


def test_the_lns_path_starts_from_a_warm_start_and_keeps_it(monkeypatch):
    runs = _count_lns(monkeypatch)
    problem = determinize(State.initial(read_fjs(FJSP_DIR / "brandimarte" / "mk04.fjs")))
    given = CpSatSolver({"workers": 1, "max_deterministic_time": 0.3}).solve(problem)
    assert_valid(problem, given)
    again = CpSatSolver({"workers": 1, "max_deterministic_time": 0.01, **FORCE_LNS}).solve(
        problem, warm_start=given
    )
    assert runs  # the LNS ran, from the warm start
    assert_valid(problem, again)
    assert again.makespan <= given.makespan


@pytest.mark.parametrize("threads", [1, 2])
def test_several_workers_share_one_pool(monkeypatch, threads):
    # one LNS thread beside the whole model, or two LNS threads
    runs = _count_lns(monkeypatch)
    problem = determinize(State.initial(read_fjs(FJSP_DIR / "brandimarte" / "mk04.fjs")))
    options = {"workers": 2, "time_limit_s": 1.0, "lns_threads": threads, "lns_probe": 0.01}
    result = CpSatSolver({**options, "lns_min_tasks": 1}).solve(problem)
    assert len(runs) == threads
    assert_valid(problem, result)
    best = known_optimum("brandimarte/mk04")
    assert result.makespan >= best and result.lower_bound <= best
    if result.status is Status.OPTIMAL:
        assert result.makespan == best == result.lower_bound


def test_lns_options_are_validated():
    for bad in ({"lns_probe": 0}, {"lns_probe": 1.5}, {"lns_min_tasks": 0}, {"lns_size": 3}):
        with pytest.raises(ConfigError):
            CpSatSolver(bad)


def test_mitigation_blocks_are_intervals_and_proven_within_the_work_limit():
    # 56 tasks, two robots each down from the end of its failing attempt until the
    # human's reset ends: with the blocks as intervals the whole model proves its
    # schedule optimal within a work limit of 1 (the studies' per call), and the same
    # model with the blocks as disjunctions finds nothing shorter in that work
    problem = mitigation_problem(seed=100)
    assert cpsat._interval_blocks(problem) == frozenset({0, 1})
    options = {"workers": 1, "time_limit_s": 60, "max_deterministic_time": 1.0, "lns": False}
    proven = CpSatSolver(options).solve(problem)
    assert_valid(problem, proven)
    assert proven.status is Status.OPTIMAL and proven.lower_bound == proven.makespan
    disjunctive = CpSatSolver({**options, "block_intervals": False}).solve(problem)
    assert_valid(problem, disjunctive)
    assert disjunctive.makespan >= proven.makespan


def test_blocks_not_shaped_as_mitigation_stay_disjunctions():
    base = SchedulingProblem(
        ("R1", "H1"),
        ("t", "recover", "redo", "x"),
        (((0, 4),), ((1, 6),), ((0, 4),), ((0, 3), (1, 9))),
        precedence=((0, 1), (1, 2)),
    )
    assert cpsat._interval_blocks(replace(base, blocks=((0, 0, 1),))) == frozenset({0})
    unpinned = replace(base, modes=(((0, 4), (1, 6)), *base.modes[1:]), blocks=((0, 0, 1),))
    reset_by_r1 = replace(base, modes=(base.modes[0], ((0, 6), (1, 6)), *base.modes[2:]))
    not_after = replace(base, precedence=((1, 2),))
    same_start = replace(  # a second reset after t, by the human only
        base,
        modes=(*base.modes[:3], ((1, 9),)),
        precedence=((0, 1), (1, 2), (0, 3)),
        blocks=((0, 0, 1), (0, 0, 3)),
    )
    assert cpsat._interval_blocks(unpinned) == frozenset()
    assert cpsat._interval_blocks(replace(reset_by_r1, blocks=((0, 0, 1),))) == frozenset()
    assert cpsat._interval_blocks(replace(not_after, blocks=((0, 0, 1),))) == frozenset()
    assert cpsat._interval_blocks(same_start) == frozenset({0})
    for problem in (unpinned, same_start):
        result = CpSatSolver({"workers": 1}).solve(problem)
        assert_valid(problem, result)
        assert result.status is Status.OPTIMAL
