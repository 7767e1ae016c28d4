from __future__ import annotations

from collections import Counter

import pytest

from hindsched.core.domain import FAILURE, Outcome, Scenario
from hindsched.core.dynamics import advance, apply_action, make_action
from hindsched.core.errors import ConfigError
from hindsched.core.htn import precedence_pairs
from hindsched.core.scheduling import determinize
from hindsched.core.state import SUCCESS, AgentStatus, State
from hindsched.domains.assembly import round_half_up
from hindsched.domains.incapacitated import IncapacitatedDomain
from hindsched.searches.planner import Planner
from hindsched.solvers.cpsat import CpSatSolver
from hindsched.solvers.dispatch import DispatchSolver

from conftest import assert_valid

ROBOTS = {"R1", "R2", "R3", "R4"}


def domain(**options) -> IncapacitatedDomain:
    return IncapacitatedDomain({"seed": 7, **options})


def failable(problem):
    return [t for t in problem.tasks if t.failure]


@pytest.mark.parametrize(("assemblies", "tasks"), [(1, 26), (2, 52)])
def test_counts_match_the_paper(assemblies, tasks):
    problem = domain(assemblies=assemblies).generate()
    assert [(a.id, a.kind) for a in problem.agents] == [
        ("R1", "robot"),
        ("R2", "robot"),
        ("R3", "robot"),
        ("R4", "robot"),
        ("H1", "human"),
    ]
    assert len(problem.tasks) == tasks
    human_only = Counter(t.attrs["assembly"] for t in problem.tasks if set(t.durations) == {"H1"})
    assert human_only == {f"A{a}": 4 for a in range(1, assemblies + 1)}
    fails = Counter(t.attrs["assembly"] for t in failable(problem))
    assert fails == {f"A{a}": 4 for a in range(1, assemblies + 1)}
    for t in problem.tasks:
        assert 1 <= len(t.durations) <= 2
        assert sum(a in ROBOTS for a in t.durations) <= 1
    for t in failable(problem):
        ((robot, p),) = t.failure.items()
        assert robot in ROBOTS and 0.10 <= p <= 0.20
        assert "H1" in t.durations, "a failable task can be prevented by the human"
        assert t.attrs["recovery"] >= round_half_up(1.5 * 10)


def test_failure_probabilities_cover_the_range():
    ps = [
        p
        for s in range(20)
        for t in failable(domain(seed=s).generate())
        for p in t.failure.values()
    ]
    assert min(ps) < 0.11 and max(ps) > 0.19


def test_a_robot_fails_early_and_the_human_never_fails():
    d = domain()
    problem = d.generate()
    t = failable(problem)[0]
    ((robot, p),) = t.failure.items()
    state = State.initial(problem)
    nominal = t.durations[robot]
    assert d.outcomes(state, t.id, robot) == (
        Outcome(SUCCESS, 1.0 - p, nominal),
        Outcome(FAILURE, p, round_half_up(0.5 * nominal)),
    )
    assert [o.label for o in d.outcomes(state, t.id, "H1")] == [SUCCESS]
    late = domain(failure_fraction=0.8)
    assert late.outcomes(state, t.id, robot)[1].duration == round_half_up(0.8 * nominal)


def fail(d, state, task, agent):
    """Start ``task`` on ``agent`` and let it fail."""
    started = apply_action(state, make_action([(task, agent)]), check=False)
    (failure,) = [o for o in d.outcomes(started, task, agent) if not o.nominal]
    nxt, _ = advance(started, d, {task: failure})
    return nxt


def test_a_failure_adds_recovery_then_redo_before_the_successors_and_incapacitates():
    d = domain()
    problem = d.generate()
    t = failable(problem)[0]
    (robot,) = t.failure
    after = fail(d, State.initial(problem), t.id, robot)
    grown = after.problem
    recover, redo = grown.task(f"{t.id}/recover"), grown.task(f"{t.id}/redo")
    assert set(recover.durations) == {"H1"} and recover.durations["H1"] == t.attrs["recovery"]
    assert recover.kind == "recovery" and redo.kind == "redo"
    assert redo.durations == t.durations and redo.failure == t.failure
    pairs = precedence_pairs(grown.htn)
    assert (t.id, recover.id) in pairs and (recover.id, redo.id) in pairs
    for succ in problem.successors[t.id]:
        assert (redo.id, succ) in pairs
    assert grown.releases == ((robot, recover.id),)
    assert after.agent_status(robot) is AgentStatus.UNAVAILABLE
    assert recover.id in after.ready
    # the robot is available again when the recovery ends
    started = apply_action(after, make_action([(recover.id, "H1")]))
    done, _ = advance(started, d, {recover.id: d.planned_outcome(started, recover.id, "H1")})
    assert done.agent_status(robot) is AgentStatus.IDLE


def test_a_failed_redo_nests_its_contingency_tasks():
    d = domain()
    problem = d.generate()
    t = failable(problem)[0]
    (robot,) = t.failure
    state = fail(d, State.initial(problem), t.id, robot)
    # the recovery done, the redo fails too
    started = apply_action(state, make_action([(f"{t.id}/recover", "H1")]))
    recover = d.planned_outcome(started, f"{t.id}/recover", "H1")
    state, _ = advance(started, d, {f"{t.id}/recover": recover})
    state = fail(d, state, f"{t.id}/redo", robot)
    assert {f"{t.id}/redo/recover", f"{t.id}/redo/redo"} <= set(state.problem.task_index)


def test_redos_can_be_made_safe():
    d = domain(redo_can_fail=False)
    problem = d.generate()
    t = failable(problem)[0]
    after = fail(d, State.initial(problem), t.id, next(iter(t.failure)))
    assert not after.problem.task(f"{t.id}/redo").failure


def test_draws_decide_failures_and_the_human_prevents_them():
    d = domain()
    problem = d.generate()
    t = failable(problem)[0]
    ((robot, p),) = t.failure.items()
    state = State.initial(problem)
    unlucky = Scenario(0, {t.id: p / 2})
    assert d.realize(state, t.id, robot, unlucky).label == FAILURE
    assert d.realize(state, t.id, "H1", unlucky).label == SUCCESS
    assert d.realize(state, t.id, robot, Scenario(0, {t.id: p + 0.01})).label == SUCCESS


def test_anticipated_failures_give_feasible_plans_with_the_same_contingency_tasks():
    d = domain()
    problem = d.generate()
    root = State.initial(problem)
    attempts = frozenset((t.id, next(iter(t.failure))) for t in failable(problem)[:2])
    anticipated = d.anticipate(root, attempts)
    assert len(anticipated.tasks) == len(problem.tasks) + 4
    # the robot is down from its failing attempt's end until recovered (not from time 0)
    assert set(anticipated.releases) == {(a, f"{t}/recover", t) for t, a in attempts}
    sp = determinize(root, d, attempts)
    assert len(sp.blocks) == 2 and not sp.releases
    schedule = CpSatSolver({"time_limit_s": 0.5}).solve(sp)
    assert_valid(sp, schedule)
    plan = Planner(d, DispatchSolver()).plan(root, failing=attempts)
    assert plan is not None
    final = plan.trajectory.final
    assert final.is_goal
    assert {t.id for t in final.problem.tasks} == {t.id for t in anticipated.tasks}
    # the replay applies the real contingencies: the triples became release pairs
    assert set(final.problem.releases) == {(a, f"{t}/recover") for t, a in attempts}


def test_contingencies_are_cached_per_problem():
    d = domain()
    problem = d.generate()
    t = failable(problem)[0]
    (robot,) = t.failure
    one = fail(d, State.initial(problem), t.id, robot).problem
    two = fail(d, State.initial(problem), t.id, robot).problem
    assert one is two


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (
            {"failure_range": (0.1, 1.5)},
            r"failure_range\.1: Input should be less than or equal to 1",
        ),
        ({"failure_range": (-0.1, 0.2)}, r"failure_range\.0"),
        ({"failure_range": (0.3, 0.2)}, r"failure_range \[0.3, 0.2\] is empty"),
        ({"failure_fraction": 0}, "failure_fraction"),
        ({"assemblies": 4, "tasks": 30}, "fewer than the 32 that 4 assemblies keep at least"),
        ({"human_only": 20, "failable": 10}, "fewer than the 30 with designated roles"),
    ],
)
def test_bad_options_are_refused(options, message):
    with pytest.raises(ConfigError, match=message):
        IncapacitatedDomain(options)


def test_removing_tasks_keeps_the_designated_tasks_per_assembly():
    problem = domain(assemblies=4, tasks=40).generate()
    assert len(problem.tasks) == 40
    assert Counter(t.attrs["assembly"] for t in failable(problem)) == {
        f"A{a}": 4 for a in range(1, 5)
    }


def test_a_failure_foreseen_in_hindsight_only_adds_the_release_when_it_happens():
    d = domain()
    problem = d.generate()
    t = failable(problem)[0]
    (robot,) = t.failure
    root = State.initial(problem)
    anticipated = root.with_problem(d.anticipate(root, {(t.id, robot)}))
    after = fail(d, anticipated, t.id, robot)
    assert len(after.problem.tasks) == len(anticipated.problem.tasks)
    assert after.problem.releases == ((robot, f"{t.id}/recover"),)
