from __future__ import annotations

import dataclasses

import pytest

from hindsched.core.domain import Domain, Scenario
from hindsched.core.errors import InvalidActionError
from hindsched.core.search import WALL_CLOCK_STATS, Decision, Search
from hindsched.core.simulator import check_execution, simulate
from hindsched.searches.reactive import Reactive
from hindsched.solvers.dispatch import DispatchSolver
from searches.toy import Stall, prevention_problem


def failing_run():
    # X on R1 fails when its draw is below 0.3: pin the draws
    problem = prevention_problem(0.3)
    scenario = Scenario(0, {"X": 0.1, "X/redo": 0.9})
    return simulate(problem, Stall(), Reactive(), DispatchSolver(), scenario)


def test_a_pinned_failure_happens_and_adds_its_contingency_tasks():
    result = failing_run()
    assert [(f.task, f.agent) for f in result.failures] == [("X", "R1")]
    assert set(result.contingency_tasks) == {"X/recover", "X/redo"}
    assert result.releases == [("R1", "X/recover", 5)]
    assert check_execution(result) == []


def test_no_failure_when_the_draw_says_so():
    problem = prevention_problem(0.3)
    result = simulate(problem, Stall(), Reactive(), DispatchSolver(), Scenario(0, {"X": 0.9}))
    assert result.failures == [] and result.contingency_tasks == []
    assert result.makespan == 10


def test_same_scenario_same_run():
    one, two = failing_run().to_json(), failing_run().to_json()
    one.pop("planning_time_s"), two.pop("planning_time_s")  # wall-clock, the rest is exact
    for stats in (*one["stats"], *two["stats"]):
        for key in WALL_CLOCK_STATS:  # wall-clock too (the anytime budget's report)
            stats.pop(key, None)
    assert one == two


def test_the_execution_checker_catches_violations():
    result = failing_run()
    by_task = {e.task: e for e in result.schedule}
    # R1 is down from 5 until X/recover ends: move the redo onto R1 inside that window
    down = dataclasses.replace(by_task["X/redo"], agent="R1", start=6, end=16)
    bad = dataclasses.replace(
        result, schedule=[e if e.task != "X/redo" else down for e in result.schedule]
    )
    errors = check_execution(bad)
    assert any("while down" in e for e in errors), errors
    early = dataclasses.replace(by_task["X/redo"], start=0)
    bad = dataclasses.replace(
        result, schedule=[e if e.task != "X/redo" else early for e in result.schedule]
    )
    assert any("before X/recover ends" in e for e in check_execution(bad))


class Lazy(Search):
    """Never does anything."""

    name = "lazy"

    def decide(self, state, domain, solver):
        return Decision(())


class Greedy(Search):
    """Assigns a task to an agent that cannot do it."""

    name = "bad"

    def decide(self, state, domain, solver):
        return Decision((("Z", "H1"),))


@pytest.mark.parametrize(
    ("policy", "message"), [(Lazy(), "left the cell idle"), (Greedy(), "who cannot do it")]
)
def test_an_invalid_policy_is_an_error_naming_it(policy, message):
    with pytest.raises(InvalidActionError, match=message):
        simulate(prevention_problem(), Domain(), policy, DispatchSolver(), Scenario(0))
