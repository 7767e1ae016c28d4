"""The clairvoyant bound of latent failures (failure_testing, Sec. III-D): hand-computed
cases, and no search executes below it."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hindsched.core.domain import Scenario
from hindsched.core.frozen import FrozenMap
from hindsched.core.htn import Leaf, Par, Seq
from hindsched.core.model import Agent, Problem, Task
from hindsched.core.scheduling import determinize
from hindsched.core.simulator import check_execution, simulate
from hindsched.core.state import State
from hindsched.domains.failure_testing import FailureTestingDomain
from hindsched.experiments.clairvoyant import clairvoyant_bound, clairvoyant_cases
from hindsched.searches.ho import HindsightOptimization
from hindsched.searches.lookahead import Lookahead
from hindsched.searches.mcts import MCTS
from hindsched.searches.reactive import Reactive
from hindsched.solvers.cpsat import CpSatSolver

from reference import optimal_makespan

AGENTS = (
    Agent("Tester", "tester"),
    Agent("Rework", "rework"),
    Agent("R1", "robot"),
    Agent("H1", "human"),
)


def solver() -> CpSatSolver:
    return CpSatSolver({"workers": 1, "time_limit_s": 10})


def scenario(**draws: float) -> Scenario:
    return Scenario(0, FrozenMap({k.replace("__", "/"): v for k, v in draws.items()}))


def one_task(human: int) -> Problem:
    """A: 10 on R1 (fails with p 0.2), ``human`` on H1 (p 0.05); then test X: 5 on the
    Tester, covering A, whose rework takes 4."""
    a = Task("A", {"R1": 10, "H1": human}, {"R1": 0.2, "H1": 0.05})
    x = Task("X", {"Tester": 5}, kind="test", attrs={"covers": ("A",), "rework": 4})
    return Problem("latent", AGENTS, (a, x), Seq((Leaf("A"), Leaf("X"))))


@pytest.mark.parametrize(
    ("human", "draws", "expected", "failing", "cases"),
    [
        # nothing fails: R1's 10, the test's 5
        (15, {"A": 0.9}, 15, (), 1),
        # A fails on R1 only: 10 + 5 + rework 4 + redo on R1 10 + retest 5 = 34, but
        # H1's draw passes: 15 + 5 = 20
        (15, {"A": 0.1, "A__redo": 0.9}, 20, (), 2),
        # ... unless H1 is slow: 30 + 5 = 35 > 34, the clairvoyant lets R1 fail
        (30, {"A": 0.1, "A__redo": 0.9}, 34, (("A", "R1"),), 2),
        # A fails with either agent: R1's failure (34) beats H1's (15 + 5 + 4 + 10 + 5 = 39)
        (15, {"A": 0.01, "A__redo": 0.9}, 34, (("A", "R1"),), 3),
        # the copy fails on R1 too (a third case): R1 twice 10+5+4+10+5+4+10+5 = 53, the
        # copy to H1 10+5+4+15+5 = 39, A to H1 (its draw passes) 15+5 = 20
        (15, {"A": 0.1, "A__redo": 0.1, "A__redo__redo": 0.9}, 20, (), 3),
        # slow human, the copy fails on R1: R1 fails twice 10+5+4+10+5+4+10+5 = 53,
        # the copy to H1: 10+5+4+30+5 = 54, A to H1: 35 -> 35
        (30, {"A": 0.1, "A__redo": 0.1, "A__redo__redo": 0.9}, 35, (), 3),
    ],
)  # fmt: skip
def test_hand_computed_latent_bounds(human, draws, expected, failing, cases):
    problem = one_task(human)
    b = clairvoyant_bound(problem, FailureTestingDomain(), solver(), scenario(**draws))
    assert (b.makespan, b.lower_bound, b.failing, b.cases) == (expected, expected, failing, cases)


def test_a_failing_attempt_is_reworked_after_its_covering_test():
    """The anticipated problem of a failing attempt is the test, its rework, the copy and
    the re-test in sequence; its optimum by exhaustive enumeration is the hand value."""
    problem = one_task(30)
    domain = FailureTestingDomain()
    d = determinize(State.initial(problem), domain, {("A", "R1")})
    assert set(d.tasks) == {"A", "X", "X/rework", "A/redo", "X/retest"}
    assert optimal_makespan(d) == 10 + 5 + 4 + 10 + 5


def two_covered() -> Problem:
    """A (R1 8 / H1 12) and B (R1 6 / H1 9) in parallel, both failable, one test X (3)
    covering both (rework 7)."""
    a = Task("A", {"R1": 8, "H1": 12}, {"R1": 0.2, "H1": 0.05})
    b = Task("B", {"R1": 6, "H1": 9}, {"R1": 0.2, "H1": 0.05})
    x = Task("X", {"Tester": 3}, kind="test", attrs={"covers": ("A", "B"), "rework": 7})
    return Problem("two", AGENTS, (a, b, x), Seq((Par((Leaf("A"), Leaf("B"))), Leaf("X"))))


def test_one_rework_repairs_every_failed_task_a_test_finds():
    """Both fail on R1 only. By hand: A and B on the human in some order is 21 + 3 = 24;
    A on R1 (fails), B on H1: 9 | 8 -> test 9-12, rework 7, copy A/redo on R1 8,
    retest 3 = 30; B on R1 (fails) and A on H1: 12 + 3 + 7 + 6 + 3 = 31; both on R1, one
    rework: 14 + 3 + 7 + copies in parallel (R1 8, H1 9) 9 + 3 = 36. Best: 24."""
    problem = two_covered()
    s = scenario(A=0.1, B=0.1, A__redo=0.9, B__redo=0.9)
    domain = FailureTestingDomain()
    root = State.initial(problem)
    values = {
        tuple(sorted(f)): optimal_makespan(determinize(root, domain, f, a))
        for f, a in clairvoyant_cases(problem, domain, s)
    }
    assert values == {
        (): 24,
        (("A", "R1"),): 30,
        (("B", "R1"),): 31,
        (("A", "R1"), ("B", "R1")): 36,
    }
    b = clairvoyant_bound(problem, domain, solver(), s)
    assert (b.makespan, b.lower_bound, b.failing) == (24, 24, ())


def random_problem(data) -> Problem:
    """A small random failure-testing cell: k assembly tasks, then a test covering them."""
    k = data.draw(st.integers(1, 3), "tasks")
    tasks, ids = [], []
    for i in range(k):
        robot = data.draw(st.integers(3, 12), f"r{i}")
        human = data.draw(st.integers(robot, 18), f"h{i}")
        p = data.draw(st.sampled_from([0.0, 0.25, 0.45]), f"p{i}")  # (the domain: <= 0.2)
        failure = {"R1": p, "H1": p / 4} if p else {}
        tasks.append(Task(f"T{i}", {"R1": robot, "H1": human}, failure))
        ids.append(f"T{i}")
    covers = tuple(t.id for t in tasks if t.failure)
    rework = data.draw(st.integers(1, 8), "rework")
    test = Task("X", {"Tester": 3}, kind="test", attrs={"covers": covers, "rework": rework})
    group = (
        Par(tuple(Leaf(i) for i in ids))
        if data.draw(st.booleans(), "par")
        else Seq(tuple(Leaf(i) for i in ids))
    )
    return Problem("rand", AGENTS, (*tasks, test), Seq((group, Leaf("X"))))


SEARCHES = (
    lambda: Reactive(),
    lambda: HindsightOptimization({"exploration_calls": 3, "exploitation_calls": 4}),
    lambda: Lookahead(),
    lambda: MCTS({"iterations": 30, "seed": 1}),
)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data(), seed=st.integers(0, 10_000))
def test_no_search_executes_below_the_latent_bound(data, seed):
    problem = random_problem(data)
    domain = FailureTestingDomain()
    s = Scenario(seed)
    b = clairvoyant_bound(problem, domain, solver(), s)
    assert b.optimal
    make = data.draw(st.sampled_from(SEARCHES), "search")
    result = simulate(problem, domain, make(), solver(), s)
    assert check_execution(result) == []
    assert result.makespan >= b.lower_bound


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_generated_cells_are_never_executed_below_their_bound(seed):
    domain = FailureTestingDomain(
        {"assemblies": 1, "tasks": 12, "seed": 5, "robot_success": (0.5, 0.6)}
    )
    problem = domain.generate()
    s = Scenario(seed)
    b = clairvoyant_bound(problem, domain, solver(), s)
    assert b.optimal
    free = solver().solve(determinize(State.initial(problem), domain)).makespan
    assert b.lower_bound >= free  # failures never help
    result = simulate(problem, domain, Reactive(), solver(), s)
    assert check_execution(result) == []
    assert result.makespan >= b.lower_bound
