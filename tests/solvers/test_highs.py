"""HiGHS specifics; behaviour shared by every solver lives in test_all_solvers.py."""

from __future__ import annotations

import re

import pytest

from hindsched.core.errors import ConfigError
from hindsched.core.schedule import Status
from hindsched.core.scheduling import determinize
from hindsched.core.state import State
from hindsched.domains.fjs import read_fjs
from hindsched.solvers.dispatch import dispatch_schedule
from hindsched.solvers.highs import HighsSolver

from conftest import FJSP_DIR, assert_valid


def kacem(n: int):
    return determinize(State.initial(read_fjs(FJSP_DIR / "kacem" / f"kacem{n}.fjs")))


def test_nothing_is_printed_unless_asked(capfd):
    result = HighsSolver().solve(kacem(1))
    assert result.status is Status.OPTIMAL
    out, err = capfd.readouterr()
    assert (out, err) == ("", "")


def _start_accepted(out: str, value: int | None = None) -> bool:
    """Whether HiGHS's log says it accepted the MIP start: before 1.16.1 it printed "MIP start
    solution is feasible, objective value is V"; 1.16.1 prints "Assessing feasibility of MIP
    solution using ... tolerances of 1e-06: feasible" (without the value)."""
    if "MIP start solution is feasible" in out:
        return value is None or f"objective value is {value}" in out
    return re.search(r"Assessing feasibility of MIP solution[^\n]*: feasible", out) is not None


def test_the_log_shows_the_dispatch_schedule_handed_over(capfd):
    problem = kacem(1)
    result = HighsSolver({"log": True}).solve(problem)
    assert_valid(problem, result)
    out = capfd.readouterr().out
    assert _start_accepted(out)


def test_a_valid_warm_start_becomes_the_incumbent(capfd):
    problem = kacem(1)
    given = dispatch_schedule(problem, "spt")
    HighsSolver({"log": True, "hint": False}).solve(problem, warm_start=given)
    out = capfd.readouterr().out
    assert _start_accepted(out, given.makespan)


def test_the_thread_count_may_change_between_solves():
    problem = kacem(1)
    for threads in (1, 2, 1):
        result = HighsSolver({"threads": threads}).solve(problem)
        assert_valid(problem, result)
        assert result.status is Status.OPTIMAL


def test_highs_options_pass_through_and_bad_ones_are_one_error(tiny):
    problem = determinize(State.initial(tiny))
    result = HighsSolver({"parameters": {"presolve": "off", "mip_heuristic_effort": 0.1}}).solve(
        problem
    )
    assert_valid(problem, result)
    with pytest.raises(ConfigError, match="HiGHS option no_such_option"):
        HighsSolver({"parameters": {"no_such_option": 1}}).solve(kacem(1))
    with pytest.raises(ConfigError, match="HiGHS option presolve"):
        HighsSolver({"parameters": {"presolve": [1]}}).solve(kacem(1))


def test_a_large_gap_still_gives_a_valid_schedule_and_an_honest_status():
    problem = kacem(2)
    result = HighsSolver({"mip_gap": 0.5}).solve(problem)
    assert_valid(problem, result)
    assert result.lower_bound is not None and result.lower_bound <= result.makespan
    assert (result.status is Status.OPTIMAL) == (result.lower_bound == result.makespan)
