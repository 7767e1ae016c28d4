"""Clairvoyance from a mid-run state of the failure-testing domain (issue 10, item 5 of the
brief): an attempt already started whose failure is latent — it ends nominally, its covering
test still ahead — is no choice any more, so a scenario that fails it puts it in every case.
Hand-computed on one task and its test."""

from __future__ import annotations

import pytest

from hindsched.core.clairvoyance import (
    clairvoyant_cases,
    clairvoyant_optimum,
    forced_failures,
    scenario_step,
)
from hindsched.core.domain import Scenario
from hindsched.core.dynamics import apply_action
from hindsched.core.frozen import FrozenMap
from hindsched.core.htn import Leaf, Seq
from hindsched.core.model import Agent, Problem, Task
from hindsched.core.schedule import check_schedule
from hindsched.core.state import Phase, State
from hindsched.domains.failure_testing import FailureTestingDomain
from hindsched.solvers.cpsat import CpSatSolver

AGENTS = (
    Agent("Tester", "tester"),
    Agent("Rework", "rework"),
    Agent("R1", "robot"),
    Agent("H1", "human"),
)


def one_task() -> Problem:
    """A: 10 on R1 (fails with p 0.2), 15 on H1 (p 0.05); then test X: 5 on the Tester,
    covering A, whose rework takes 4."""
    a = Task("A", {"R1": 10, "H1": 15}, {"R1": 0.2, "H1": 0.05})
    x = Task("X", {"Tester": 5}, kind="test", attrs={"covers": ("A",), "rework": 4})
    return Problem("latent", AGENTS, (a, x), Seq((Leaf("A"), Leaf("X"))))


def scenario(a: float) -> Scenario:
    return Scenario(0, FrozenMap({"A": a, "A/redo": 0.9}))


def solve(problem):
    schedule = CpSatSolver({"workers": 1, "time_limit_s": 10}).solve(problem)
    assert check_schedule(problem, schedule) == []
    return schedule


def done_on_r1(s: Scenario) -> State:
    domain = FailureTestingDomain()
    state = scenario_step(State.initial(one_task()), domain, (("A", "R1"),), s)
    assert state.time == 10 and state.of("A").phase is Phase.DONE
    return state


@pytest.mark.parametrize(
    ("draw", "expected", "forced"),
    [
        # A failed on R1, unseen: test 10-15, rework 4, redo on R1 10, retest 5 -> 34
        (0.1, 34, {("A", "R1")}),
        # A passed: the test alone, 15
        (0.9, 15, set()),
    ],
)
def test_a_finished_latent_failure_is_in_every_case(draw, expected, forced):
    domain = FailureTestingDomain()
    s = scenario(draw)
    state = done_on_r1(s)
    assert forced_failures(state, domain, s) == forced
    cases = list(clairvoyant_cases(state, domain, s))
    assert cases and all(forced <= failing for failing, _ in cases)
    plan = clairvoyant_optimum(state, domain, s, solve)
    assert plan is not None and plan.makespan == plan.lower_bound == expected


def test_a_running_latent_failure_is_in_every_case():
    """A just started on R1 (its draw fails it): the rework follows the test, 34."""
    domain = FailureTestingDomain()
    s = scenario(0.1)
    state = apply_action(State.initial(one_task()), (("A", "R1"),))
    assert forced_failures(state, domain, s) == {("A", "R1")}
    plan = clairvoyant_optimum(state, domain, s, solve)
    assert plan is not None and plan.makespan == 34


def test_after_the_test_passed_nothing_is_forced():
    """Once the covering test ran, a draw below A's odds has no consequence left."""
    domain = FailureTestingDomain()
    s = scenario(0.9)
    state = scenario_step(done_on_r1(s), domain, (("X", "Tester"),), s)
    assert state.is_goal
    late = scenario(0.1)
    assert forced_failures(state, domain, late) == frozenset()
