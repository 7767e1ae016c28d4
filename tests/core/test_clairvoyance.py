"""Clairvoyant determinization from any state: conditioned samples, forced failures, the
failing running attempt's remaining time, hand-computed optima."""

from __future__ import annotations

import numpy as np
import pytest

from hindsched.core.clairvoyance import (
    SAMPLED_SEED_BASE,
    clairvoyant_cases,
    clairvoyant_optimum,
    clairvoyant_problem,
    forced_failures,
    sample_scenarios,
    scenario_step,
)
from hindsched.core.domain import Scenario
from hindsched.core.dynamics import apply_action
from hindsched.core.frozen import FrozenMap
from hindsched.core.htn import Leaf
from hindsched.core.model import Agent, Problem, Task
from hindsched.core.schedule import check_schedule
from hindsched.core.state import State
from hindsched.domains.incapacitated import IncapacitatedDomain
from hindsched.solvers.cpsat import CpSatSolver


def one_task(human: int = 30, p: float = 0.5) -> Problem:
    """A: 10 on robot R1 (fails with p, at 5), ``human`` on H1; a reset takes H1 4."""
    agents = (Agent("R1", "robot"), Agent("H1", "human"))
    task = Task("A", {"R1": 10, "H1": human}, {"R1": p}, attrs={"recovery": 4})
    return Problem("one", agents, (task,), Leaf("A"))


def running_at(time: int, problem: Problem | None = None) -> State:
    """A started on R1 at 0, seen at ``time``."""
    started = apply_action(State.initial(problem or one_task()), (("A", "R1"),))
    return State(time, started.problem, started.tasks)


def scenario(**draws: float) -> Scenario:
    return Scenario(0, FrozenMap({k.replace("__", "/"): v for k, v in draws.items()}))


def solve(problem):
    schedule = CpSatSolver({"workers": 1, "time_limit_s": 10}).solve(problem)
    assert not check_schedule(problem, schedule)
    return schedule


def test_samples_agree_with_a_running_attempt_past_its_failure_time():
    domain = IncapacitatedDomain()
    late = running_at(6)  # a failure would have ended A at 5: it succeeds
    samples = sample_scenarios(late, domain, np.random.default_rng(1), 40)
    assert not any(forced_failures(late, domain, s) for s in samples)
    early = running_at(2)  # still open: about half the samples fail it
    samples = sample_scenarios(early, domain, np.random.default_rng(1), 40)
    failing = sum(bool(forced_failures(early, domain, s)) for s in samples)
    assert 8 <= failing <= 32
    assert all(s.seed >= SAMPLED_SEED_BASE for s in samples)


def test_samples_are_reproducible_for_a_seed():
    domain, state = IncapacitatedDomain(), running_at(2)
    a = sample_scenarios(state, domain, np.random.default_rng([3, 4]), 5)
    b = sample_scenarios(state, domain, np.random.default_rng([3, 4]), 5)
    assert [s.seed for s in a] == [s.seed for s in b]


def test_a_running_failing_attempt_keeps_only_the_time_to_its_failure():
    domain, state = IncapacitatedDomain(), running_at(2)
    fails = scenario(A=0.1, A__redo=0.9)
    cases = list(clairvoyant_cases(state, domain, fails))
    assert cases == [(frozenset({("A", "R1")}), frozenset())]  # forced: no choice left
    problem = clairvoyant_problem(state, domain, fails, cases[0])
    assert problem.modes[problem.task_index["A"]] == ((0, 3),)  # fails at 5, seen at 2
    # fail at 5, H1 resets R1 [5, 9], the redo on R1 [9, 19] beats H1's 30
    plan = clairvoyant_optimum(state, domain, fails, solve)
    assert plan is not None and (plan.makespan, plan.lower_bound) == (19, 19)


def test_a_pending_failing_attempt_is_made_or_avoided():
    domain = IncapacitatedDomain()
    root = State.initial(one_task(human=14))
    fails = scenario(A=0.1, A__redo=0.9)
    plan = clairvoyant_optimum(root, domain, fails, solve)
    assert plan is not None and plan.makespan == 14 and plan.cases == 2  # H1 takes A
    assert plan.case == (frozenset(), frozenset({("A", "R1")}))


def test_scenario_step_moves_to_the_next_epoch_with_the_scenario_outcomes():
    domain = IncapacitatedDomain()
    root = State.initial(one_task())
    failed = scenario_step(root, domain, (("A", "R1"),), scenario(A=0.1))
    assert failed.time == 5 and failed.of("A").outcome == "failure"
    assert "A/recover" in failed.problem.task_index
    fine = scenario_step(root, domain, (("A", "R1"),), scenario(A=0.9))
    assert fine.time == 10 and fine.is_goal


@pytest.mark.parametrize("time", [2, 6])
def test_the_optimum_from_a_running_state_matches_the_scenario(time):
    domain = IncapacitatedDomain()
    state = running_at(time)
    s = scenario(A=0.1, A__redo=0.9)
    plan = clairvoyant_optimum(state, domain, s, solve)
    assert plan is not None
    # at 6 the draw can no longer fail A (it would have ended at 5): A ends at 10
    assert plan.makespan == (19 if time == 2 else 10)
