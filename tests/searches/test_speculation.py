"""Speculative calls: a worker that would idle solves the call a search guesses comes next.

A guess changes when an answer is there, never which: the pool hands over the guessed
job's answer only to the very same job, and ``ho``'s decisions and exact stats are the
same with and without guessing, on one worker or two.
"""

from __future__ import annotations

import pytest

from hindsched.core.domain import Scenario
from hindsched.core.plugins import registry
from hindsched.core.scheduling import determinize
from hindsched.core.search import WALL_CLOCK_STATS
from hindsched.core.simulator import check_execution, simulate
from hindsched.core.state import State
from hindsched.searches.ho import HindsightOptimization
from hindsched.searches.parallel import SolvePool
from hindsched.searches.planner import Planner, Request
from hindsched.solvers.cpsat import CpSatSolver


def _deterministic() -> CpSatSolver:
    return CpSatSolver({"workers": 1, "max_deterministic_time": 0.2, "time_limit_s": 30})


def _problem(seed: int = 1, tasks: int = 10):
    domain = registry()["domain"]["failure_testing"].cls(
        {"regime": "paper", "assemblies": 1, "tasks": tasks, "seed": seed}
    )
    return domain.generate(), domain


def test_the_pool_hands_a_guess_over_to_the_same_job_only():
    problem, domain = _problem()
    solver = _deterministic()
    state = State.initial(problem)
    job = (determinize(state, domain), None, None)
    assert SolvePool(1).speculate(solver, job) is False  # no worker to spare
    pool = SolvePool(2)
    try:
        assert pool.speculate(solver, job) is True
        assert pool.speculate(solver, job) is False  # already under way
        other = (job[0], None, 5.0)  # another limit: another job
        (answer,) = pool.solve(solver, [other])
        assert pool.taken == 0
        (guessed,) = pool.solve(solver, [job])
        assert (pool.speculated, pool.taken) == (1, 1)
        direct = solver.solve(*job)
        assert guessed.assignments == direct.assignments == answer.assignments
        (again,) = pool.solve(solver, [job])  # taken once: solved anew
        assert pool.taken == 1 and again.assignments == direct.assignments
    finally:
        pool.close()


def test_the_planner_guesses_what_it_would_solve_and_not_what_it_holds():
    problem, domain = _problem()
    solver = _deterministic()
    pool = SolvePool(2)
    try:
        planner = Planner(domain, solver, pool=pool)
        request = Request(State.initial(problem))
        assert planner.speculate(request) is True
        (plan,) = planner.plan_many([request])
        assert pool.taken == 1 and planner.calls == 1
        assert planner.speculate(request) is False  # its answer is cached now
        alone = Planner(domain, solver).plan_many([request])[0]
        assert plan.schedule.assignments == alone.schedule.assignments
    finally:
        pool.close()


@pytest.mark.parametrize("seed", [1, 2])
def test_ho_decides_the_same_with_and_without_guesses(seed):
    problem, domain = _problem(seed)
    solver = _deterministic()
    options = {"exploration_calls": 3, "exploitation_calls": 10}
    serial = HindsightOptimization(options).decide(State.initial(problem), domain, solver)
    decisions = {}
    for speculate in (False, True):
        ho = HindsightOptimization({**options, "workers": 2, "speculate": speculate})
        try:
            decisions[speculate] = ho.decide(State.initial(problem), domain, solver)
        finally:
            ho.close()
    guessing = decisions[True]
    exact = {k: v for k, v in serial.stats.items() if k not in WALL_CLOCK_STATS}
    for d in decisions.values():
        assert (d.action, d.expected_makespan) == (serial.action, serial.expected_makespan)
        assert {k: v for k, v in d.stats.items() if k not in WALL_CLOCK_STATS} == exact
    assert "guessed" not in decisions[False].stats
    # the first guess of a decision always starts (no other is under way)
    assert guessing.stats["guessed"] >= 1
    assert 0 <= guessing.stats["guesses_taken"] <= guessing.stats["guessed"]


def test_a_run_with_guesses_is_the_run_without():
    problem, domain = _problem(3)
    solver = _deterministic()
    options = {"exploration_calls": 2, "exploitation_calls": 6, "workers": 2}
    results = []
    for speculate in (False, True):
        ho = HindsightOptimization({**options, "speculate": speculate})
        try:
            results.append(simulate(problem, domain, ho, solver, Scenario(4)))
        finally:
            ho.close()
    plain, guessed = results
    assert check_execution(guessed) == []
    assert guessed.makespan == plain.makespan
    assert [(e.task, e.agent, e.start) for e in guessed.schedule] == [
        (e.task, e.agent, e.start) for e in plain.schedule
    ]
    assert sum(s.get("guessed", 0) for s in guessed.stats) >= 1


def test_no_guess_under_a_wall_clock_budget():
    problem, domain = _problem()
    ho = HindsightOptimization(
        {"exploration_calls": 2, "exploitation_calls": 6, "workers": 2, "max_time_s": 5.0}
    )
    try:
        decision = ho.decide(State.initial(problem), domain, _deterministic())
    finally:
        ho.close()
    assert "guessed" not in decision.stats  # call limits there depend on the time left
