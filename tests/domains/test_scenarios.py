from __future__ import annotations

import pytest

from domains.domain_checks import expected_draw_failure
from hindsched.core.domain import Domain
from hindsched.core.errors import ConfigError
from hindsched.domains.failure_testing import FailureTestingDomain
from hindsched.domains.incapacitated import IncapacitatedDomain
from hindsched.domains.scenarios import (
    evaluation_scenarios,
    failable_tasks,
    failing_counts,
    random_scenarios,
)


def problem(n: int = 30):
    return FailureTestingDomain({"assemblies": 4, "tasks": n, "seed": 2}).generate()


def failing_in(scenario, p):
    """The failable tasks this scenario makes fail with some agent."""
    return {
        t.id
        for t in failable_tasks(p)
        if any(expected_draw_failure(scenario, t, a) for a in t.failure)
    }


def test_the_evaluation_set_has_ten_scenarios_with_one_to_eight_failures_and_one_without():
    p = problem()
    scenarios = evaluation_scenarios(p)
    assert len(scenarios) == 11
    assert [len(failing_in(s, p)) for s in scenarios] == [1, 2, 3, 3, 4, 5, 6, 6, 7, 8, 0]
    assert scenarios[-1].name == "none"
    assert scenarios[0].name == "eval01-1fail"
    assert len({s.seed for s in scenarios}) == 11


def test_chosen_tasks_fail_with_a_robot_but_not_with_the_human():
    p = problem(100)
    for scenario in evaluation_scenarios(p, seed=4):
        for t in failable_tasks(p):
            robots = [a for a in t.durations if a.startswith("R")]
            fails = {a: expected_draw_failure(scenario, t, a) for a in t.durations}
            if t.id not in failing_in(scenario, p):
                assert not any(fails.values())
            elif robots:
                assert all(fails[r] for r in robots) and not fails["H1"]
            else:
                assert fails["H1"]  # no robot can do it: it fails whoever does it
            assert scenario.draw(f"{t.id}/redo") > max(t.failure.values())


def test_the_evaluation_set_is_reproducible_and_seeded():
    p = problem(50)
    assert evaluation_scenarios(p, seed=1) == evaluation_scenarios(p, seed=1)
    assert evaluation_scenarios(p, seed=1) != evaluation_scenarios(p, seed=2)


def test_counts_are_capped_by_the_failable_tasks_and_can_be_changed():
    p = problem()
    many = evaluation_scenarios(p, count=3, min_failing=20, max_failing=30, include_none=False)
    assert [len(failing_in(s, p)) for s in many] == [8, 8, 8]  # 30 tasks: 8 failable
    assert failing_counts(10, 1, 8) == [1, 2, 3, 3, 4, 5, 6, 6, 7, 8]
    assert failing_counts(1, 1, 8) == [8]
    with pytest.raises(ConfigError):
        evaluation_scenarios(p, min_failing=5, max_failing=2)


def test_failure_testing_provides_the_predefined_set():
    p = problem()
    assert FailureTestingDomain().predefined_scenarios(p, seed=3) == evaluation_scenarios(p, 3)
    assert not hasattr(Domain(), "predefined_scenarios")
    assert not hasattr(IncapacitatedDomain(), "predefined_scenarios")


def test_random_scenarios_use_consecutive_seeds():
    scenarios = random_scenarios(5, 3)
    assert [s.seed for s in scenarios] == [5, 6, 7]
    assert scenarios[0].draw("A1.S1.T1") != scenarios[1].draw("A1.S1.T1")
