"""HO's root decision on common sampled scenarios: rollouts, the paired choice, budgets,
workers, and the running failing attempt of mitigation."""

from __future__ import annotations

import pytest

from hindsched.core.domain import Scenario
from hindsched.core.dynamics import apply_action, make_action
from hindsched.core.schedule import check_schedule
from hindsched.core.scheduling import determinize
from hindsched.core.simulator import check_execution, simulate
from hindsched.core.state import State
from hindsched.domains.incapacitated import IncapacitatedDomain
from hindsched.searches.ho import HindsightOptimization
from hindsched.searches.planner import Planner
from hindsched.searches.reactive import Reactive
from hindsched.searches.scenarios import Candidate, choose, rollout, sample_scenarios, worse
from hindsched.solvers.cpsat import CpSatSolver
from searches.toy import Fixable, Stall, mitigation_problem, prevention_problem


def solver():
    return CpSatSolver({"workers": 1, "max_deterministic_time": 1.0, "time_limit_s": 30})


def drive(gen, planner):
    """Run a rollout to its end with a planner answering its recovery requests."""
    try:
        request = next(gen)
        while True:
            request = gen.send(planner.plan(request.state, warm_start=request.warm_start))
    except StopIteration as stop:
        return stop.value


@pytest.mark.parametrize("case", ["stall", "fix"])
def test_the_optimistic_plans_rollout_is_reactive_replanning_on_that_scenario(case):
    problem, domain = (
        (prevention_problem(0.4), Stall())
        if case == "stall"
        else (mitigation_problem(0.4), Fixable())
    )
    planner = Planner(domain, solver())
    plan = planner.plan(State.initial(problem))
    for scenario in sample_scenarios(3, "test", 12):
        makespan, revealed = drive(rollout(plan, scenario, domain), planner)
        result = simulate(problem, domain, Reactive(), solver(), scenario)
        assert check_execution(result) == []
        assert makespan == result.makespan
        assert {(f.task, f.agent) for f in result.failures} == set(revealed)


def test_a_candidate_replaces_the_optimistic_plan_only_on_a_significant_paired_gain():
    plan = None
    base = Candidate(plan, "optimistic", [20.0, 30.0, 20.0, 30.0])  # type: ignore[arg-type]
    steady = Candidate(plan, "prevention", [21.0, 21.0, 21.0, 21.0])  # type: ignore[arg-type]
    lucky = Candidate(plan, "mitigation", [10.0, 40.0, 10.0, 20.0])  # type: ignore[arg-type]
    chosen, gain = choose([base, lucky, steady], 4, z=1.0)
    assert chosen is steady and gain == pytest.approx(4.0)
    # the lucky one has the lower mean on 4 scenarios but its paired gain is noise
    assert lucky.mean(4) < steady.mean(4)
    assert choose([base, lucky], 4, z=1.0)[0] is base
    assert choose([base, steady], 1, z=0.0)[0] is base  # one scenario proves nothing
    assert choose([base, steady], 4, z=100.0)[0] is base


def test_a_race_drops_only_candidates_clearly_worse_on_a_spread():
    base = Candidate(None, "optimistic", [20.0, 30.0] * 4)  # type: ignore[arg-type]
    costly = Candidate(None, "prevention", [31.0, 40.0] * 4)  # type: ignore[arg-type]
    insurance = Candidate(None, "prevention", [21.0] * 8)  # type: ignore[arg-type]
    steady_loss = Candidate(None, "mitigation", [21.0, 31.0] * 4)  # type: ignore[arg-type]
    assert worse(base, costly, 8, z=2.0)
    assert not worse(base, costly, 4, z=2.0)  # too few scenarios to race on
    assert not worse(base, insurance, 8, z=2.0)  # better on average
    # worse by 1 on every scenario: no spread, and what it insures may not have come yet
    assert not worse(base, steady_loss, 8, z=2.0)


def test_a_running_attempt_known_to_fail_ends_at_its_failure_time_in_mitigation():
    problem, domain = prevention_problem(0.3), Stall()
    started = apply_action(State.initial(problem), make_action([("X", "R1"), ("Z", "R2")]))
    now = started.with_updates({}, time=2)
    nominal = determinize(now, domain)
    known = determinize(now, domain, frozenset({("X", "R1")}))
    x = nominal.task_index["X"]
    assert nominal.modes[x] == ((0, 8),)  # 10 nominal, 2 done
    assert known.modes[known.task_index["X"]] == ((0, 3),)  # fails halfway, at 5
    later = started.with_updates({}, time=6)  # past the failure time: it cannot fail now
    assert determinize(later, domain, frozenset({("X", "R1")})).modes[x] == ((0, 4),)


def test_mitigating_a_running_failing_robot_plans_its_reset_from_the_failure_time():
    domain = IncapacitatedDomain({"assemblies": 1, "seed": 100})
    problem = domain.generate()
    root = State.initial(problem)
    task, robot = next(
        (t, a)
        for t in root.ready
        for a in problem.task(t).durations
        if problem.task(t).failure_prob(a) > 0
    )
    now = apply_action(root, make_action([(task, robot)])).with_updates({}, time=1)
    known = determinize(now, domain, frozenset({(task, robot)}))
    d = problem.task(task).durations[robot]
    (mode,) = known.modes[known.task_index[task]]
    assert mode == (known.agent_index[robot], domain.failure_duration(d) - 1)
    schedule = solver().solve(known)
    assert schedule.has_solution and check_schedule(known, schedule) == []
    recover = schedule.by_task()[f"{task}/recover"]
    assert recover.start >= mode[1]  # the reset waits for the failure, not the nominal end


def test_one_and_two_workers_give_the_same_decision_under_call_budgets():
    problem, domain = prevention_problem(0.3), Stall()
    options = {
        "exploration_calls": 4,
        "exploitation_calls": 8,
        "scenarios": 8,
        "value": "scenarios",
    }
    one = HindsightOptimization(options)
    one.reset(7)
    serial = one.decide(State.initial(problem), domain, solver())
    two = HindsightOptimization({**options, "workers": 2})
    two.reset(7)
    try:
        parallel = two.decide(State.initial(problem), domain, solver())
    finally:
        two.close()
    assert serial.action == parallel.action
    assert serial.expected_makespan == parallel.expected_makespan
    assert serial.stats["alternatives"] == parallel.stats["alternatives"]
    assert serial.stats["solver_calls"] == parallel.stats["solver_calls"]


def test_decision_stats_report_the_budget_and_what_was_left():
    problem, domain = mitigation_problem(0.3), Fixable()
    full = HindsightOptimization({"value": "scenarios"}).decide(
        State.initial(problem), domain, solver()
    )
    assert full.stats["budget_s"] is None and full.stats["unexplored"] == 0
    assert full.stats["used_s"] >= 0
    alts = full.stats["alternatives"]
    assert [list(p) for p in full.action] in [a["action"] for a in alts]
    assert len(alts) == 2  # tau2 first (optimistic) and tau3 first (mitigation)
    assert [a["expected_makespan"] for a in alts] == sorted(a["expected_makespan"] for a in alts)
    # a tiny wall-clock budget: still an action (the optimistic plan's at least)
    hurried = HindsightOptimization({"value": "scenarios", "max_time_s": 1e-6}).decide(
        State.initial(problem), domain, solver()
    )
    assert hurried.stats["budget_s"] == 1e-6
    assert hurried.action in {full.action, make_action([("tau1", "A1"), ("tau2", "A2")])}
    assert hurried.stats["unexplored"] > 0


def test_ho_runs_are_valid_and_reproducible_on_both_toys():
    for problem, domain in [
        (prevention_problem(0.4), Stall()),
        (mitigation_problem(0.4), Fixable()),
    ]:
        runs = [
            simulate(
                problem,
                domain,
                HindsightOptimization({"value": "scenarios"}),
                solver(),
                Scenario(s),
            )
            for s in (0, 1, 0)
        ]
        assert all(check_execution(r) == [] for r in runs)
        assert runs[0].makespan == runs[2].makespan
        assert runs[0].schedule == runs[2].schedule
