from __future__ import annotations

import pytest

from hindsched.core.schedule import Assignment, Schedule, Status, check_schedule, left_shift
from hindsched.core.scheduling import SchedulingProblem, determinize
from hindsched.core.state import State


def sched(*rows):
    return Schedule.from_assignments(Status.FEASIBLE, [Assignment(*r) for r in rows])


GOOD = [
    ("a", "R1", 0, 4),
    ("b", "R2", 0, 3),
    ("c", "R2", 4, 6),
    ("d", "H1", 6, 11),
    ("e", "R1", 6, 9),
]


def test_a_valid_schedule_passes(tiny):
    assert check_schedule(determinize(State.initial(tiny)), sched(*GOOD)) == []


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({0: ("a", "R2", 0, 4)}, "may not do it"),
        ({0: ("a", "R1", 0, 5)}, "lasts 5, not 4"),
        ({2: ("c", "R2", 3, 5)}, "before a ends"),
        ({4: ("e", "H1", 6, 10)}, "overlaps"),
        ({1: ("a", "R1", 0, 4)}, "scheduled twice"),
        ({0: ("a", "R1", -1, 3)}, "< 0"),
    ],
)
def test_each_violation_is_reported(tiny, change, message):
    rows = [change.get(i, r) for i, r in enumerate(GOOD)]
    errors = check_schedule(determinize(State.initial(tiny)), sched(*rows))
    assert any(message in e for e in errors), errors


def test_missing_task_and_wrong_makespan_are_reported(tiny):
    s = Schedule(Status.FEASIBLE, tuple(Assignment(*r) for r in GOOD[:-1]), makespan=99)
    errors = check_schedule(determinize(State.initial(tiny)), s)
    assert any("e not scheduled" in e for e in errors)
    assert any("stated makespan 99" in e for e in errors)


def test_release_pairs_are_checked():
    p = SchedulingProblem(
        ("R1", "H1"), ("reset", "job"), (((1, 5),), ((0, 3),)), releases=((0, 0),)
    )
    assert check_schedule(p, sched(("reset", "H1", 0, 5), ("job", "R1", 5, 8))) == []
    errors = check_schedule(p, sched(("reset", "H1", 0, 5), ("job", "R1", 2, 5)))
    assert any("before its release" in e for e in errors)


def test_left_shift_closes_gaps_and_keeps_validity(tiny):
    sp = determinize(State.initial(tiny))
    loose = sched(
        ("a", "R1", 2, 6),
        ("b", "R2", 1, 4),
        ("c", "R2", 9, 11),
        ("d", "H1", 12, 17),
        ("e", "R1", 11, 14),
    )
    assert check_schedule(sp, loose) == []
    tight = left_shift(sp, loose)
    assert check_schedule(sp, tight) == []
    assert tight.makespan == 11
    assert tight.by_task()["c"].start == 4


def test_json_round_trip(tiny):
    s = sched(*GOOD)
    back = Schedule.from_json(s.to_json())
    assert back.assignments == s.assignments and back.makespan == s.makespan
