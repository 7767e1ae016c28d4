from __future__ import annotations

import math
from collections import Counter

import pytest

from hindsched.core.domain import FAILURE, Scenario
from hindsched.core.dynamics import advance, apply_action, make_action
from hindsched.core.errors import ConfigError
from hindsched.core.htn import precedence_pairs
from hindsched.core.scheduling import determinize
from hindsched.core.state import SUCCESS, Phase, State, TaskState
from hindsched.domains.assembly import round_half_up
from hindsched.domains.failure_testing import FailureTestingDomain
from hindsched.searches.planner import Planner
from hindsched.solvers.cpsat import CpSatSolver
from hindsched.solvers.dispatch import DispatchSolver

from conftest import assert_valid

ROBOTS = ("R1", "R2", "R3")


def domain(**options) -> FailureTestingDomain:
    return FailureTestingDomain({"assemblies": 4, "tasks": 30, "seed": 3, **options})


def checks_in(problem):
    return [t for t in problem.tasks if t.kind == "test"]


@pytest.mark.parametrize(("n", "failable"), [(30, 8), (50, 13), (100, 25)])
def test_counts_match_the_paper(n, failable):
    problem = domain(tasks=n).generate()
    assert [(a.id, a.kind) for a in problem.agents] == [
        ("Tester", "tester"),
        ("Rework", "rework"),
        ("R1", "robot"),
        ("R2", "robot"),
        ("R3", "robot"),
        ("H1", "human"),
    ]
    assert len(problem.tasks) == n
    fails = [t for t in problem.tasks if t.failure]
    assert len(fails) == failable == round_half_up(0.25 * n)
    for t in problem.tasks:
        if t.kind == "test":
            assert set(t.durations) == {"Tester"} and not t.failure
            continue
        assert "H1" in t.durations, "the human can do every assembly task"
        assert len(t.durations) <= 2
        for agent, p in t.failure.items():
            if agent == "H1":
                assert p == pytest.approx(0.05)
            else:
                assert 0.10 <= p <= 0.20


def test_the_robots_have_distinct_proficiencies():
    problem = domain(tasks=100).generate()
    skills = {r: {t.id for t in problem.tasks if r in t.durations} for r in ROBOTS}
    assert all(skills.values())
    assert not (skills["R1"] & skills["R2"] or skills["R1"] & skills["R3"])


def test_each_failable_task_is_covered_by_its_assemblys_next_test():
    problem = domain(tasks=100).generate()
    covered = Counter(c for t in checks_in(problem) for c in t.attrs["covers"])
    assert covered == {t.id: 1 for t in problem.tasks if t.failure}
    for t in checks_in(problem):
        a = t.attrs["assembly"]
        kinds = {problem.task(c).kind for c in t.attrs["covers"]}
        final = t.id.endswith("final_test")
        assert kinds <= ({"external"} if final else {"subassembly", "merge"})
        for c in t.attrs["covers"]:
            assert problem.task(c).attrs["assembly"] == a
            assert (c, t.id) in precedence_pairs(problem.htn)


def with_done(state: State, done: dict[str, str]) -> State:
    """``state`` with tasks marked done by the given agents."""
    updates = {t: TaskState(Phase.DONE, a, 0, 1, SUCCESS) for t, a in done.items()}
    return state.with_updates(updates)


def covered_test(problem, k: int = 2):
    """A test covering at least ``k`` failable tasks that a robot can do."""
    for t in checks_in(problem):
        robotic = [
            c for c in t.attrs["covers"] if any(r in problem.task(c).durations for r in ROBOTS)
        ]
        if len(robotic) >= k:
            return t, robotic
    raise AssertionError("no such test")


def robot_of(task):
    """A robot able to do ``task``, or the human when none is."""
    return next((a for a in task.durations if a in ROBOTS), "H1")


def test_failures_are_latent_and_the_test_outcome_follows_who_did_the_work():
    d = domain(tasks=50, max_joint_failures=20)
    problem = d.generate()
    test, covers = covered_test(problem)
    state = State.initial(problem)
    c = problem.task(covers[0])
    (only,) = d.outcomes(state, c.id, robot_of(c))
    assert only.nominal and only.duration == c.durations[robot_of(c)]
    by_robot = with_done(state, {x: robot_of(problem.task(x)) for x in test.attrs["covers"]})
    by_human = with_done(state, dict.fromkeys(test.attrs["covers"], "H1"))
    for s in (by_robot, by_human):
        options = d.outcomes(s, test.id, "Tester")
        assert math.isclose(math.fsum(o.probability for o in options), 1.0)
        assert options[0].label == SUCCESS
        assert all(o.label == FAILURE and o.detail for o in options[1:])
    p_robot = d.outcomes(by_robot, test.id, "Tester")[0].probability
    p_human = d.outcomes(by_human, test.id, "Tester")[0].probability
    assert p_human == pytest.approx(0.95 ** len(test.attrs["covers"]))
    assert p_robot < p_human


def test_a_test_lists_at_most_max_joint_failures_failed_tasks():
    d = domain(tasks=100, max_joint_failures=1)
    problem = d.generate()
    test = max(checks_in(problem), key=lambda t: len(t.attrs["covers"]))
    k = len(test.attrs["covers"])
    assert k >= 3
    state = with_done(State.initial(problem), dict.fromkeys(test.attrs["covers"], "H1"))
    capped = d.outcomes(state, test.id, "Tester")
    assert len(capped) == 1 + k and all(len(o.detail) <= 1 for o in capped)
    assert math.isclose(math.fsum(o.probability for o in capped), 1.0)
    full = domain(tasks=100, max_joint_failures=k).outcomes(state, test.id, "Tester")
    assert len(full) == 2**k


def test_realize_fails_a_test_by_the_draws_of_its_covered_tasks():
    d = domain(tasks=50)
    problem = d.generate()
    test, covers = covered_test(problem)
    a, b = (problem.task(c) for c in covers[:2])
    agents = {c: robot_of(problem.task(c)) for c in test.attrs["covers"]}
    state = with_done(State.initial(problem), agents)
    draws = dict.fromkeys(test.attrs["covers"], 0.99)
    draws[a.id] = 0.07  # below every robot's failure probability, above the human's
    outcome = d.realize(state, test.id, "Tester", Scenario(0, draws))
    assert outcome.label == FAILURE and outcome.detail == (a.id,)
    assert d.culprits(state, test.id, "Tester", outcome) == ((a.id, agents[a.id]),)
    safer = with_done(state, {a.id: "H1"})
    assert d.realize(safer, test.id, "Tester", Scenario(0, draws)).label == SUCCESS
    draws[b.id] = 0.01
    both = d.realize(state, test.id, "Tester", Scenario(0, draws))
    assert set(both.detail) == {a.id, b.id}
    assert d.realize(state, a.id, agents[a.id], Scenario(0, draws)).nominal  # latent


def fail_test(d, state, test, culprits):
    """Run ``test`` on ``state`` with exactly ``culprits`` failed."""
    started = apply_action(state, make_action([(test, "Tester")]), check=False)
    draws = {
        c: (0.0 if c in culprits else 0.99) for c in started.problem.task(test).attrs["covers"]
    }
    outcome = d.realize(started, test, "Tester", Scenario(0, draws))
    nxt, _ = advance(started, d, {test: outcome})
    return nxt


def test_a_failed_test_adds_rework_reassembly_and_a_retest_before_the_assembly_goes_on():
    d = domain(tasks=50)
    problem = d.generate()
    test, covers = covered_test(problem)
    state = with_done(State.initial(problem), {c: "H1" for c in test.attrs["covers"]})
    culprits = covers[:2]
    after = fail_test(d, state, test.id, culprits)
    grown = after.problem
    rework, retest = grown.task(f"{test.id}/rework"), grown.task(f"{test.id}/retest")
    copies = [grown.task(f"{c}/redo") for c in culprits]
    assert (
        set(rework.durations) == {"Rework"} and rework.durations["Rework"] == test.attrs["rework"]
    )
    assert retest.kind == "test" and retest.durations == test.durations
    assert retest.attrs["covers"] == tuple(c.id for c in copies)
    assert len(grown.tasks) == len(problem.tasks) + 2 + len(culprits)
    for copy, c in zip(copies, culprits, strict=True):
        assert copy.kind == "reassembly" and copy.attrs["origin"] == c
        assert copy.durations == problem.task(c).durations
        assert copy.failure == problem.task(c).failure
    pairs = precedence_pairs(grown.htn)
    for copy in copies:
        assert (test.id, rework.id) in pairs and (rework.id, copy.id) in pairs
        assert (copy.id, retest.id) in pairs
    for succ in problem.successors[test.id]:
        assert (retest.id, succ) in pairs
    original = precedence_pairs(problem.htn)
    a, b = culprits
    if (a, b) in original:
        assert (f"{a}/redo", f"{b}/redo") in pairs  # reassembly keeps the original order
    # the re-test can fail again: the contingency nests
    state = with_done(after, {rework.id: "Rework", **{c.id: robot_of(c) for c in copies}})
    again = fail_test(d, state, retest.id, [copies[0].id])
    assert {
        f"{test.id}/retest/rework",
        f"{culprits[0]}/redo/redo",
        f"{test.id}/retest/retest",
    } <= set(again.problem.task_index)


def test_anticipated_failures_match_the_contingency_the_replay_applies():
    d = domain(tasks=50)
    problem = d.generate()
    root = State.initial(problem)
    test, covers = covered_test(problem)
    attempts = frozenset((c, robot_of(problem.task(c))) for c in covers[:2])
    anticipated = d.anticipate(root, attempts)
    assert {f"{test.id}/rework", f"{test.id}/retest"} <= set(anticipated.task_index)
    sp = determinize(root, d, attempts)
    assert_valid(sp, CpSatSolver({"time_limit_s": 0.5}).solve(sp))
    plan = Planner(d, DispatchSolver()).plan(root, failing=attempts)
    assert plan is not None and plan.trajectory.final.is_goal
    final = plan.trajectory.final.problem
    assert {t.id for t in final.tasks} == {t.id for t in anticipated.tasks}
    assert final == anticipated
    # an attempt by an agent that is not failing changes nothing
    safe = frozenset((c, "H1") for c in covers[:2] if problem.task(c).failure_prob("H1") == 0)
    assert d.anticipate(root, safe) == problem


def test_planned_outcome_of_a_test_is_success_unless_told_otherwise():
    d = domain(tasks=50)
    problem = d.generate()
    test, covers = covered_test(problem)
    agents = {c: robot_of(problem.task(c)) for c in test.attrs["covers"]}
    state = with_done(State.initial(problem), agents)
    assert d.planned_outcome(state, test.id, "Tester").nominal
    told = frozenset({(covers[0], agents[covers[0]])})
    planned = d.planned_outcome(state, test.id, "Tester", told)
    assert planned.label == FAILURE and planned.detail == (covers[0],)
    assert planned in d.outcomes(state, test.id, "Tester")
    # the duration the determinized problem holds, for every mode: the planned outcome's
    for failing in (frozenset(), told):
        for t in problem.tasks:
            for a in t.durations:
                expected = d.planned_outcome(state, t.id, a, failing).duration
                assert d.planned_duration(state, t.id, a, failing) == expected


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"human_success": 1.2}, r"human_success: Input should be less than or equal to 1"),
        ({"robot_success": (0.8, 1.1)}, r"robot_success\.1"),
        ({"robot_success": (0.9, 0.8)}, r"robot_success \[0.9, 0.8\] is empty"),
        ({"failable_fraction": -0.1}, "failable_fraction"),
        ({"tasks": 27}, "fewer than the 28 that 4 assemblies keep at least"),
        ({"tasks": 105}, "more than the 104 tasks"),
    ],
)
def test_bad_options_are_refused(options, message):
    with pytest.raises(ConfigError, match=message):
        domain(**options)


def test_a_failure_foreseen_in_hindsight_is_not_added_twice():
    d = domain(tasks=50)
    problem = d.generate()
    test, covers = covered_test(problem)
    state = with_done(State.initial(problem), {c: "H1" for c in test.attrs["covers"]})
    anticipated = state.with_problem(d.anticipate(state, {(covers[0], "H1")}))
    after = fail_test(d, anticipated, test.id, [covers[0]])
    assert after.problem == anticipated.problem
