"""The clairvoyant bound: hand-computed cases, and never above what any search executes."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from hindsched.core.domain import Scenario
from hindsched.core.frozen import FrozenMap
from hindsched.core.htn import Leaf, Par
from hindsched.core.model import Agent, Problem, Task
from hindsched.core.scheduling import determinize
from hindsched.core.simulator import check_execution, simulate
from hindsched.core.state import State
from hindsched.domains.incapacitated import IncapacitatedDomain
from hindsched.experiments.clairvoyant import clairvoyant_bound, clairvoyant_cases
from hindsched.searches.ho import HindsightOptimization
from hindsched.searches.reactive import Reactive
from hindsched.solvers.cpsat import CpSatSolver

from reference import optimal_makespan

ROOT = Path(__file__).resolve().parents[2]


def solver() -> CpSatSolver:
    return CpSatSolver({"workers": 1, "time_limit_s": 10})


def one_task(human: int) -> Problem:
    """A: 10 on robot R1 (fails with p 0.5, at 5), ``human`` on H1; a reset takes H1 4."""
    agents = (Agent("R1", "robot"), Agent("H1", "human"))
    task = Task("A", {"R1": 10, "H1": human}, {"R1": 0.5}, attrs={"recovery": 4})
    return Problem("one", agents, (task,), Leaf("A"))


def scenario(**draws: float) -> Scenario:
    return Scenario(0, FrozenMap({k.replace("__", "/"): v for k, v in draws.items()}))


@pytest.mark.parametrize(
    ("human", "draws", "expected", "failing", "cases"),
    [
        # nothing fails: the robot's 10
        (30, {"A": 0.9}, 10, (), 1),
        # A fails on R1: fail at 5, reset 4, redo on R1 10 = 19 beats H1's 30
        (30, {"A": 0.1, "A__redo": 0.9}, 19, (("A", "R1"),), 2),
        # ... but H1's 14 beats 19: the clairvoyant gives A to the human
        (14, {"A": 0.1, "A__redo": 0.9}, 14, (), 2),
        # the redo fails too: 5 + 4 + 5 + 4 + 10 = 28 beats 5 + 4 + 30 and H1's 30
        (30, {"A": 0.1, "A__redo": 0.1, "A__redo__redo": 0.9}, 28,
         (("A", "R1"), ("A/redo", "R1")), 3),
    ],
)  # fmt: skip
def test_hand_computed_bounds(human, draws, expected, failing, cases):
    problem = one_task(human)
    b = clairvoyant_bound(problem, IncapacitatedDomain(), solver(), scenario(**draws))
    assert (b.makespan, b.lower_bound, b.failing, b.cases) == (expected, expected, failing, cases)
    assert b.optimal


def test_cases_decide_every_failing_attempt_once():
    problem = one_task(30)
    s = scenario(A=0.1, A__redo=0.1, A__redo__redo=0.9)
    cases = list(clairvoyant_cases(problem, IncapacitatedDomain(), s))
    assert sorted((sorted(f), sorted(a)) for f, a in cases) == [
        ([], [("A", "R1")]),
        ([("A", "R1")], [("A/redo", "R1")]),
        ([("A", "R1"), ("A/redo", "R1")], []),
    ]


def test_without_failures_the_bound_is_the_deterministic_optimum():
    domain = IncapacitatedDomain({"assemblies": 1, "seed": 3, "failure_range": (0.0, 0.0)})
    problem = domain.generate()
    b = clairvoyant_bound(problem, domain, solver(), Scenario(5))
    deterministic = solver().solve(determinize(State.initial(problem), domain))
    assert b.cases == 1 and b.failing == ()
    assert b.makespan == b.lower_bound == deterministic.makespan


def test_small_case_agrees_with_exhaustive_enumeration():
    """Two tasks on two robots and a human; every case's optimum by enumeration."""
    agents = (Agent("R1", "robot"), Agent("R2", "robot"), Agent("H1", "human"))
    tasks = (
        Task("A", {"R1": 6, "H1": 12}, {"R1": 0.3}, attrs={"recovery": 3}),
        Task("B", {"R2": 8, "H1": 9}, {"R2": 0.3}, attrs={"recovery": 5}),
    )
    problem = Problem("two", agents, tasks, Par((Leaf("A"), Leaf("B"))))
    domain = IncapacitatedDomain()
    s = scenario(A=0.1, B=0.1, A__redo=0.9, B__redo=0.9)
    root = State.initial(problem)
    by_enumeration = min(
        m
        for f, a in clairvoyant_cases(problem, domain, s)
        if (m := optimal_makespan(determinize(root, domain, f, a))) is not None
    )
    assert clairvoyant_bound(problem, domain, solver(), s).makespan == by_enumeration


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_no_search_executes_below_the_bound(seed):
    domain = IncapacitatedDomain(
        {"assemblies": 1, "seed": 11, "failure_range": (0.3, 0.5), "tasks": 14}
    )
    problem = domain.generate()
    s = Scenario(seed)
    b = clairvoyant_bound(problem, domain, solver(), s)
    assert b.optimal and b.cases > 1  # the scenario fails some attempt
    for search in (
        Reactive(),
        HindsightOptimization({"exploration_calls": 4, "exploitation_calls": 6}),
    ):
        result = simulate(problem, domain, search, solver(), s)
        assert check_execution(result) == []
        assert result.makespan >= b.lower_bound


def test_the_benchmark_refuses_a_missing_config_in_one_line(tmp_path):
    out = tmp_path / "bounds.jsonl"
    proc = subprocess.run(
        [sys.executable, str(ROOT / "benchmarks" / "clairvoyant.py"), str(tmp_path / "no.yaml"),
         "--output", str(out)],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert proc.returncode == 2
    assert len(proc.stderr.strip().splitlines()) == 1 and "no.yaml" in proc.stderr
    assert not out.exists()


def test_the_benchmark_bounds_a_small_experiment_and_resumes(tmp_path):
    config = tmp_path / "exp.yaml"
    config.write_text(
        "name: cv\n"
        "solver: {name: cpsat, workers: 1, time_limit_s: 10}\n"
        "cases:\n"
        "  - {label: small, domain: {name: incapacitated, seed: 11, tasks: 14,\n"
        "     failure_range: [0.3, 0.5]}, instances: 2}\n"
        "searches: [{name: reactive}]\n"
        "runs: 3\n"
    )
    out = tmp_path / "bounds.jsonl"
    cmd = [sys.executable, str(ROOT / "benchmarks" / "clairvoyant.py"), str(config),
           "--output", str(out), "--workers", "1"]  # fmt: skip
    first = subprocess.run([*cmd, "--runs", "2"], capture_output=True, text=True, check=False)
    assert first.returncode == 0, first.stderr
    assert len(out.read_text().splitlines()) == 2
    other = {"case": "small", "run": 2, "seed": 2, "problem": "p", "instance": "another"}
    with out.open("a") as f:
        f.write(json.dumps({**other, "bound": 1}) + "\n")  # another experiment's run 2
        f.write('{"case": "small", "ru')  # killed while writing the next line
    again = subprocess.run(cmd, capture_output=True, text=True, check=False)
    assert again.returncode == 0, again.stderr
    lines = out.read_text().splitlines()
    assert len(lines) == 4 and "[1/1]" in again.stderr  # only the missing run was solved
    assert all(json.loads(line) for line in lines)  # the broken line is gone
    assert "case small: 3 runs" in again.stdout


def test_an_unproven_solver_gives_a_weaker_but_valid_bound():
    """A dispatch rule proves nothing: its bound falls back to each case's simple bound."""
    from hindsched.solvers.dispatch import DispatchSolver

    domain = IncapacitatedDomain(
        {"assemblies": 1, "seed": 11, "failure_range": (0.3, 0.5), "tasks": 14}
    )
    problem = domain.generate()
    exact = clairvoyant_bound(problem, domain, solver(), Scenario(0))
    rough = clairvoyant_bound(problem, domain, DispatchSolver(), Scenario(0))
    assert not rough.optimal
    assert rough.lower_bound <= exact.lower_bound == exact.makespan <= rough.makespan
