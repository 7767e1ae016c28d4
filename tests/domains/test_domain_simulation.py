"""Simulated runs of the contingency domains: every scenario finishes, executed schedules are
valid, runs are reproducible, and contingencies happen exactly when the draws say so."""

from __future__ import annotations

import pytest

from domains.domain_checks import check_run, expected_draw_failure, same_run
from hindsched.core.domain import FAILURE, Scenario
from hindsched.core.simulator import RunResult, simulate
from hindsched.core.state import SUCCESS
from hindsched.domains.failure_testing import FailureTestingDomain
from hindsched.domains.incapacitated import IncapacitatedDomain
from hindsched.domains.scenarios import evaluation_scenarios, random_scenarios
from hindsched.searches.reactive import Reactive
from hindsched.solvers.cpsat import CpSatSolver
from hindsched.solvers.dispatch import DispatchSolver

# a work limit, not a wall-clock one: the same answers on a loaded machine (0.2 s of wall
# clock per call once found no schedule under CI's load)
WORK_LIMITED = {"time_limit_s": 30, "max_deterministic_time": 0.2, "workers": 1}


def run(domain, problem, scenario, solver=None, search=None) -> RunResult:
    result = simulate(problem, domain, search or Reactive(), solver or DispatchSolver(), scenario)
    assert check_run(result, domain) == []
    return result


def assert_incapacitated_contingencies_follow_the_draws(result: RunResult, scenario) -> None:
    problem = result.final_problem
    expected: set[str] = set()
    failed = []
    for e in result.schedule:
        fails = expected_draw_failure(scenario, problem.task(e.task), e.agent)
        assert (e.outcome == FAILURE) == fails, e
        if fails:
            expected |= {f"{e.task}/recover", f"{e.task}/redo"}
            failed.append((e.task, e.agent))
    assert set(result.contingency_tasks) == expected
    assert sorted((f.task, f.agent) for f in result.failures) == sorted(failed)
    assert sorted(a for a, _, _ in result.releases) == sorted(a for _, a in failed)
    end = {e.task: e.end for e in result.schedule}
    for robot, recover, since in result.releases:
        assert since == end[recover.removesuffix("/recover")]  # down from its failure
        idle = [e for e in result.schedule if e.agent == robot and since <= e.start < end[recover]]
        assert idle == [], f"{robot} worked before {recover} ended"


def assert_tests_fail_by_the_draws(result: RunResult, scenario) -> None:
    problem = result.final_problem
    agent = {e.task: e.agent for e in result.schedule}
    expected: set[str] = set()
    for e in result.schedule:
        t = problem.task(e.task)
        if t.kind != "test":
            assert e.outcome == SUCCESS  # failures are latent
            continue
        failed = {
            c
            for c in t.attrs["covers"]
            if expected_draw_failure(scenario, problem.task(c), agent[c])
        }
        assert (e.outcome == FAILURE) == bool(failed), e
        if failed:
            expected |= {f"{t.id}/rework", f"{t.id}/retest"} | {f"{c}/redo" for c in failed}
            (f,) = [f for f in result.failures if f.task == t.id]
            assert set(f.culprits) == {(c, agent[c]) for c in failed}
    assert set(result.contingency_tasks) == expected


@pytest.mark.parametrize("assemblies", [1, 2])
def test_incapacitated_runs_finish_validly_and_fail_exactly_by_the_draws(assemblies):
    domain = IncapacitatedDomain({"assemblies": assemblies, "seed": 3})
    problem = domain.generate()
    t = next(t for t in problem.tasks if t.failure)
    pinned = Scenario(0, {t.id: 0.0}, name="pinned")  # t fails if a robot does it
    failures = 0
    for scenario in (*random_scenarios(0, 6), pinned):
        result = run(domain, problem, scenario)
        assert_incapacitated_contingencies_follow_the_draws(result, scenario)
        failures += len(result.failures)
    assert failures > 0


@pytest.mark.parametrize("n", [30, 50, 100])
def test_failure_testing_runs_every_predefined_scenario_to_the_end(n):
    domain = FailureTestingDomain({"assemblies": 4, "tasks": n, "seed": 1})
    problem = domain.generate()
    failures = 0
    for scenario in domain.predefined_scenarios(problem):
        result = run(domain, problem, scenario)
        assert_tests_fail_by_the_draws(result, scenario)
        failures += len(result.failures)
        if scenario.name == "none":
            assert result.failures == [] and result.contingency_tasks == []
    assert failures > 0


def test_failure_testing_random_scenarios_can_fail_again_after_rework():
    domain = FailureTestingDomain({"assemblies": 2, "seed": 4})
    problem = domain.generate()
    retests = 0
    for scenario in random_scenarios(0, 8):
        result = run(domain, problem, scenario)
        assert_tests_fail_by_the_draws(result, scenario)
        retests += sum(t.endswith("/retest") for t in result.contingency_tasks)
    assert retests > 0


@pytest.mark.parametrize(
    "domain",
    [
        IncapacitatedDomain({"assemblies": 2, "seed": 5}),
        FailureTestingDomain({"assemblies": 4, "tasks": 50, "seed": 5}),
    ],
    ids=["incapacitated", "failure_testing"],
)
def test_the_same_seed_gives_the_same_run_twice(domain):
    problem = domain.generate()
    scenario = Scenario(11)
    one = run(domain, problem, scenario)
    two = run(type(domain)(domain.options), type(domain)(domain.options).generate(), Scenario(11))
    assert same_run(one, two)


@pytest.mark.parametrize(
    ("domain", "scenario"),
    [
        (IncapacitatedDomain({"seed": 3}), Scenario(2)),
        (
            FailureTestingDomain({"assemblies": 4, "tasks": 30, "seed": 1}),
            "eval05",
        ),
    ],
    ids=["incapacitated", "failure_testing"],
)
def test_reactive_with_cpsat_finishes(domain, scenario):
    problem = domain.generate()
    if isinstance(scenario, str):
        scenario = next(s for s in evaluation_scenarios(problem) if s.name.startswith(scenario))
    result = run(domain, problem, scenario, CpSatSolver(WORK_LIMITED), Reactive())
    assert result.failures
    if isinstance(domain, IncapacitatedDomain):
        assert_incapacitated_contingencies_follow_the_draws(result, scenario)
    else:
        assert_tests_fail_by_the_draws(result, scenario)


@pytest.mark.parametrize(
    "domain",
    [
        IncapacitatedDomain({"seed": 3}),
        FailureTestingDomain({"assemblies": 4, "tasks": 30, "seed": 1}),
    ],
    ids=["incapacitated", "failure_testing"],
)
def test_hindsight_optimization_runs_on_the_domains(domain):
    from hindsched.searches.ho import HindsightOptimization

    problem = domain.generate()
    scenario = evaluation_scenarios(problem)[4]
    ho = HindsightOptimization({"exploration_calls": 2, "exploitation_calls": 4})
    result = run(domain, problem, scenario, search=ho)
    assert result.failures


@pytest.mark.slow
@pytest.mark.parametrize(
    "domain",
    [
        IncapacitatedDomain({"assemblies": 1, "seed": 0}),
        IncapacitatedDomain({"assemblies": 2, "seed": 0}),
        FailureTestingDomain({"assemblies": 4, "tasks": 100, "seed": 0}),
    ],
    ids=["incapacitated-26", "incapacitated-52", "failure_testing-100"],
)
def test_many_scenarios_with_cpsat(domain):
    problem = domain.generate()
    if isinstance(domain, FailureTestingDomain):
        scenarios = domain.predefined_scenarios(problem)
        follow = assert_tests_fail_by_the_draws
    else:
        scenarios = random_scenarios(0, 30)
        follow = assert_incapacitated_contingencies_follow_the_draws
    solver = CpSatSolver(WORK_LIMITED)
    for scenario in scenarios:
        result = run(domain, problem, scenario, solver, Reactive())
        follow(result, scenario)
