"""Garbage collection held off while a search decides, and made up for after it."""

import gc
import weakref

from hindsched.core import collection
from hindsched.core.domain import Scenario
from hindsched.core.search import Decision, Search
from hindsched.core.simulator import check_execution, simulate
from hindsched.searches.reactive import Reactive
from hindsched.solvers.dispatch import DispatchSolver
from searches.toy import Stall, prevention_problem


class _Node:
    """An object in a reference cycle: only the collector frees it."""

    def __init__(self) -> None:
        self.me = self


def _cycles(n: int) -> weakref.ref:
    """``n`` cyclic garbage objects; a weak reference to the first."""
    nodes = [_Node() for _ in range(n)]
    first = weakref.ref(nodes[0])
    del nodes
    return first


def test_no_automatic_collection_inside_and_the_due_one_after():
    gc.collect()
    assert gc.isenabled()
    first, second, third = gc.get_threshold()
    with collection.held() as hold:
        assert not gc.isenabled()
        alive = _cycles(first * second * third)  # a full collection's worth of allocations
        keep = [[i] for i in range(first * second * third)]  # net allocations stay counted
        assert alive() is not None  # nothing collected inside
    assert gc.isenabled()
    assert alive() is None  # collected at the block's end
    assert hold.catch_up_s > 0
    del keep


def test_nothing_made_up_for_after_a_small_block():
    gc.collect()
    with collection.held() as hold:
        alive = _cycles(10)
    assert hold.catch_up_s == 0.0
    assert alive() is not None  # left to the automatic collector, as without the hold
    gc.collect()
    assert alive() is None


def test_collection_off_for_the_process_stays_off():
    gc.disable()
    try:
        with collection.held() as hold:
            alive = _cycles(100_000)
        assert not gc.isenabled()
        assert hold.catch_up_s == 0.0 and alive() is not None
    finally:
        gc.enable()
        gc.collect()


class _Watching(Search):
    """Reactive replanning that notes whether automatic collection was on as it decided."""

    name = "watching"

    def __init__(self) -> None:
        super().__init__()
        self.inner = Reactive()
        self.seen: list[bool] = []

    def decide(self, state, domain, solver) -> Decision:
        self.seen.append(gc.isenabled())
        return self.inner.decide(state, domain, solver)


def test_the_simulator_decides_with_collection_held_and_reports_the_catch_up():
    search = _Watching()
    problem = prevention_problem(0.3)
    result = simulate(problem, Stall(), search, DispatchSolver(), Scenario(0, {"X": 0.1}))
    assert check_execution(result) == []
    assert search.seen and not any(search.seen)
    assert gc.isenabled()
    assert all(s["collection_s"] >= 0.0 for s in result.stats)
    assert len(result.stats) == result.decisions == len(search.seen)
