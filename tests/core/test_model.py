from __future__ import annotations

import pickle

import pytest

from hindsched.core.errors import ProblemError
from hindsched.core.htn import Leaf, Par, Seq
from hindsched.core.model import Agent, Problem, Task


def test_problem_derives_predecessors_from_the_htn(tiny):
    assert set(tiny.predecessors["c"]) == {"a", "b"}
    assert tiny.predecessors["a"] == ()
    assert set(tiny.successors["c"]) == {"d", "e"}


def test_problems_are_hashable_and_survive_pickling(tiny):
    other = pickle.loads(pickle.dumps(tiny))
    assert other == tiny and hash(other) == hash(tiny)
    assert {tiny: 1}[other] == 1


@pytest.mark.parametrize(
    ("tasks", "htn", "message"),
    [
        ([Task("a", {"R1": 1})], Leaf("b"), "unknown task b"),
        ([Task("a", {"R1": 1})], Seq((Leaf("a"), Leaf("a"))), "appears twice"),
        ([Task("a", {"R1": 1}), Task("b", {"R1": 1})], Leaf("a"), "b is not in the htn"),
        ([Task("a", {"R9": 1})], Leaf("a"), "unknown agent R9"),
        ([Task("a", {"R1": 1}), Task("a", {"R1": 2})], Leaf("a"), "listed twice"),
    ],
)
def test_inconsistent_problems_are_refused(tasks, htn, message):
    with pytest.raises(ProblemError, match=message):
        Problem("p", (Agent("R1"),), tuple(tasks), htn)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"durations": {}}, "no capable agent"),
        ({"durations": {"R1": -1}}, "non-negative"),
        ({"durations": {"R1": 2.5}}, "non-negative"),
        ({"durations": {"R1": 2}, "failure": {"R1": 1.5}}, r"in \[0, 1\]"),
        ({"durations": {"R1": 2}, "failure": {"H1": 0.1}}, "cannot do it"),
    ],
)
def test_bad_tasks_are_refused(kwargs, message):
    with pytest.raises(ProblemError, match=message):
        Task("t", **kwargs)


def test_build_without_htn_puts_tasks_in_parallel():
    p = Problem.build("p", [Agent("R1")], [Task("a", {"R1": 1}), Task("b", {"R1": 1})])
    assert p.htn == Par((Leaf("a"), Leaf("b")))
    assert p.edges == ()
