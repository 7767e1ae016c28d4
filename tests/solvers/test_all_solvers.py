"""Behaviour every registered solver must have (parametrised over ``solver_name``).

A third-party solver installed through the entry point runs through these too
(as a heuristic: valid schedules, never below the optimum). Optimal makespans are
checked against the exhaustive reference scheduler, a brute force over start
times, or a proven optimum from bks.csv, never a number typed in.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hindsched.cli import main
from hindsched.core.domain import Domain, Outcome
from hindsched.core.dynamics import advance, apply_action, make_action
from hindsched.core.hookspecs import hookimpl
from hindsched.core.model import Agent, Problem, Task
from hindsched.core.plugins import plugin_manager, registry
from hindsched.core.schedule import Assignment, Schedule, Status, check_schedule
from hindsched.core.scheduling import SchedulingProblem, determinize
from hindsched.core.solver import Solver
from hindsched.core.state import SUCCESS, State
from hindsched.domains.fjs import read_fjs
from hindsched.solvers.cpsat import _interval_blocks
from hindsched.solvers.dispatch import dispatch_schedule
from solvers.cases import (
    blocked_problems,
    htn_problems,
    known_optimum,
    mitigation_problem,
    pinned_blocked_problems,
    released,
    scheduling_problems,
)

from conftest import FJSP_DIR, SOLVER_TEST_OPTIONS, assert_valid, solver_names
from reference import optimal_makespan

EXACT = {"cpsat", "highs", "pyomo"}
"""Solvers that prove optimality on small problems: they must all find the optimum."""
HEURISTIC = {"dispatch"}
"""Solvers that only promise valid schedules, never below the optimum."""


def make(name: str, **options: object) -> Solver:
    cls = registry()["solver"][name].cls
    solver: Solver = cls({**SOLVER_TEST_OPTIONS.get(name, {}), **options})
    return solver


def assert_no_solution(result: Schedule) -> None:
    assert result.status in (Status.INFEASIBLE, Status.UNKNOWN)
    assert result.assignments == ()


# ---- the suite covers every plugin --------------------------------------------------


def test_every_built_in_solver_is_classified_and_runs_here():
    built_in = {
        name
        for name, info in registry()["solver"].items()
        if info.plugin == "hindsched.plugins.builtin_solvers"
    }
    assert built_in == EXACT | HEURISTIC, "classify a new built-in solver as exact or heuristic"
    # every backend is installed here: none of them is silently left out of the suite
    assert built_in <= set(solver_names())


def test_every_registered_available_solver_is_parametrised():
    registered = {n for n, info in registry()["solver"].items() if info.cls.available()}
    assert set(solver_names()) == registered


class _ThirdParty(Solver):
    """A solver from outside hindsched: the earliest-finish rule."""

    name = "third-party-eft"

    def _solve(self, problem, warm_start, time_limit_s):
        return dispatch_schedule(problem, "eft")


class _ThirdPartyPlugin:
    @hookimpl
    def register_solvers(self, register):
        register(_ThirdParty)


def test_a_solver_registered_by_a_plugin_joins_the_suite():
    pm = plugin_manager()
    pm.register(_ThirdPartyPlugin(), "third-party-plugin")
    try:
        assert "third-party-eft" in solver_names()
    finally:
        pm.unregister(name="third-party-plugin")
    assert "third-party-eft" not in solver_names()


# ---- small HTN problems and tiny .fjs files --------------------------------------------


def test_tiny_htn_problem(solver, solver_name, tiny):
    problem = determinize(State.initial(tiny))
    result = solver.solve(problem)
    assert_valid(problem, result)
    best = optimal_makespan(problem)
    assert result.makespan >= best
    if solver_name in EXACT:
        assert result.status is Status.OPTIMAL and result.makespan == best
    assert result.lower_bound is None or result.lower_bound <= best


@pytest.mark.parametrize(
    "instance", ["fattahi/fattahi1", "fattahi/fattahi2", "fattahi/fattahi5", "kacem/kacem1"]
)
def test_small_fjs_instances(solver, solver_name, instance):
    problem = determinize(State.initial(read_fjs(FJSP_DIR / f"{instance}.fjs")))
    result = solver.solve(problem)
    assert_valid(problem, result)
    best = known_optimum(instance)
    assert result.makespan >= best
    if solver_name in EXACT:
        assert result.status is Status.OPTIMAL and result.makespan == best
        assert result.lower_bound == best
    assert result.lower_bound is None or result.lower_bound <= best


def test_exact_solvers_agree_on_small_assembly_problems():
    from hindsched.domains.assembly import AssemblyDomain

    domain = AssemblyDomain({"tasks": 9, "robots": 3, "humans": 1})
    for seed in range(3):
        problem = determinize(State.initial(domain.generate(seed)))
        best = optimal_makespan(problem)
        for name in sorted(set(solver_names()) & EXACT):
            result = make(name).solve(problem)
            assert_valid(problem, result)
            assert (result.status, result.makespan) == (Status.OPTIMAL, best), (name, seed)


# ---- what every solver must honour ---------------------------------------------------


def test_in_progress_tasks_stay_on_their_agent_at_zero(solver, solver_name, tiny):
    domain = Domain()
    s = apply_action(State.initial(tiny), make_action([("a", "H1"), ("b", "R2")]))
    s, _ = advance(s, domain, {"a": Outcome(SUCCESS, 1, 6), "b": Outcome(SUCCESS, 1, 3)})
    problem = determinize(s, domain)
    result = solver.solve(problem)
    assert_valid(problem, result)
    a = result.by_task()["a"]
    assert (a.agent, a.start, a.end) == ("H1", 0, 3)
    if solver_name in EXACT:
        assert result.makespan == optimal_makespan(problem)


def test_forbidden_pairs_are_honoured(solver, solver_name, tiny):
    problem = determinize(State.initial(tiny), forbidden=[("b", "R2"), ("e", "R1")])
    result = solver.solve(problem)
    assert_valid(problem, result)
    assert result.by_task()["b"].agent != "R2"
    assert result.by_task()["e"].agent != "R1"
    if solver_name in EXACT:
        assert result.makespan == optimal_makespan(problem)


def test_forbidding_every_agent_of_a_task_leaves_no_schedule(solver, tiny):
    problem = determinize(State.initial(tiny), forbidden=[("d", "H1")])
    assert_no_solution(solver.solve(problem))


def test_a_release_keeps_the_agent_idle_until_the_reset_ends(solver, solver_name):
    # R1 is down until the human's reset ends; the job R1 does best must wait or move
    agents = (Agent("R1"), Agent("H1", "human"))
    tasks = (Task("reset", {"H1": 5}), Task("job", {"R1": 3, "H1": 10}), Task("other", {"R1": 4}))
    cell = Problem.build("released", agents, tasks, releases=[("R1", "reset")])
    problem = determinize(State.initial(cell))
    assert problem.releases
    result = solver.solve(problem)
    assert_valid(problem, result)
    assert all(a.start >= 5 for a in result.assignments if a.agent == "R1")
    if solver_name in EXACT:
        assert result.makespan == optimal_makespan(problem)


def test_no_feasible_schedule_is_a_status(solver):
    # the reset can only be done by the robot it releases: never possible
    p = SchedulingProblem(("R1",), ("reset", "job"), (((0, 2),), ((0, 1),)), releases=((0, 0),))
    assert_no_solution(solver.solve(p))


def test_empty_problem_is_trivially_optimal(solver):
    result = solver.solve(SchedulingProblem(("R1",), (), ()))
    assert result.status is Status.OPTIMAL and result.makespan == 0


def _brute_force_makespan(problem: SchedulingProblem, horizon: int) -> int | None:
    """Every mode and every integer start below ``horizon``, pruned by the checker."""
    order = problem.topological_order or ()
    chosen: dict[int, Assignment] = {}
    best: list[int | None] = [None]

    def partial_errors() -> list[str]:
        s = Schedule.from_assignments(Status.FEASIBLE, chosen.values())
        return [e for e in check_schedule(problem, s) if "not scheduled" not in e]

    def rec(pos: int, makespan: int) -> None:
        if best[0] is not None and makespan >= best[0]:
            return
        if pos == len(order):
            best[0] = makespan
            return
        i = order[pos]
        for k, d in problem.modes[i]:
            for start in range(horizon - d + 1):
                chosen[i] = Assignment(problem.tasks[i], problem.agents[k], start, start + d)
                if not partial_errors():
                    rec(pos + 1, max(makespan, start + d))
                del chosen[i]

    rec(0, 0)
    return best[0]


# R1 will fail t, a human recovers it and R1 redoes it; R1 does nothing in between
BLOCKED = SchedulingProblem(
    ("R1", "H1"),
    ("t", "recover", "redo", "x", "y"),
    (((0, 4),), ((1, 6),), ((0, 4),), ((0, 3), (1, 9)), ((0, 5), (1, 2))),
    precedence=((0, 1), (1, 2)),
    blocks=((0, 0, 1),),
)


def test_blocks_are_honoured(solver, solver_name):
    result = solver.solve(BLOCKED)
    assert_valid(BLOCKED, result)
    if solver_name in EXACT:
        given = dispatch_schedule(BLOCKED)
        assert result.makespan == _brute_force_makespan(BLOCKED, given.makespan)


LNS_OPTIONS = {"cpsat": {"max_deterministic_time": 0.3, "lns_min_tasks": 1, "lns_probe": 0.05}}
"""cpsat at a work limit whose probe leaves the 54-56-task problems below to the LNS."""


@pytest.fixture(scope="module")
def large_blocked() -> dict[str, SchedulingProblem]:
    blocked = mitigation_problem(seed=102)  # two blocks on one robot
    return {"blocks": blocked, "releases": released(blocked)}


@pytest.mark.parametrize("kind", ["blocks", "releases"])
def test_large_blocked_and_released_problems(solver_name, kind, large_blocked):
    # mitigation problems at the size where cpsat hands over to its LNS: every solver's
    # schedule keeps the blocks (releases), none beats a proven bound, and the LNS path
    # does at least as well as the dispatching rule it may start from
    problem = large_blocked[kind]
    bound = make("cpsat", max_deterministic_time=0.5, lns=False).solve(problem).lower_bound
    options = {"time_limit_s": 5.0, **LNS_OPTIONS.get(solver_name, {})}
    result = make(solver_name, **options).solve(problem)
    if not result.has_solution:
        assert solver_name not in ("cpsat", "dispatch") and result.status is Status.UNKNOWN
        return
    assert_valid(problem, result)
    assert result.makespan >= bound
    if solver_name == "cpsat":
        assert result.makespan <= dispatch_schedule(problem).makespan


# ---- warm starts -----------------------------------------------------------------------


def test_warm_start_is_never_worse_than_given(solver):
    problem = determinize(State.initial(read_fjs(FJSP_DIR / "kacem" / "kacem2.fjs")))
    given = dispatch_schedule(problem, "spt")
    result = solver.solve(problem, warm_start=given, time_limit_s=0.5)
    assert_valid(problem, result)
    assert result.makespan <= given.makespan


def test_an_optimal_warm_start_comes_back_optimal(solver, solver_name, tiny):
    problem = determinize(State.initial(tiny))
    best = make("cpsat").solve(problem)
    assert best.makespan == optimal_makespan(problem)
    result = solver.solve(problem, warm_start=best)
    assert_valid(problem, result)
    assert result.makespan == best.makespan
    if solver_name in EXACT:
        assert result.status is Status.OPTIMAL


def test_partial_and_stale_warm_starts_are_harmless(solver, solver_name, tiny):
    problem = determinize(State.initial(tiny))
    best = optimal_makespan(problem)
    schedule = make("dispatch").solve(problem)
    partial = Schedule(Status.FEASIBLE, schedule.assignments[:2])
    stale = schedule.shifted(-1)  # starts below 0: not a schedule of this problem
    wrong = Schedule(
        Status.FEASIBLE,
        tuple(Assignment(a.task, "nobody", a.start, a.end) for a in schedule.assignments),
    )
    for warm in (partial, stale, wrong):
        result = solver.solve(problem, warm_start=warm)
        assert_valid(problem, result)
        if solver_name in EXACT:
            assert result.makespan == best


# ---- time limits -----------------------------------------------------------------------


def test_a_short_time_limit_gives_a_valid_schedule_or_none(solver_name):
    problem = determinize(State.initial(read_fjs(FJSP_DIR / "brandimarte" / "mk01.fjs")))
    best = known_optimum("brandimarte/mk01")
    options = (
        {"hint": False}
        if "hint" in registry()["solver"][solver_name].cls.Options.model_fields
        else {}
    )
    for extra in ({}, options):
        result = make(solver_name, **extra).solve(problem, time_limit_s=0.2)
        if result.has_solution:
            assert_valid(problem, result)
            assert result.makespan >= best
            assert result.lower_bound is None or result.lower_bound <= best
        else:
            assert result.status is Status.UNKNOWN and result.assignments == ()


# ---- random problems (hypothesis) --------------------------------------------------------


def _solve_everywhere(problem: SchedulingProblem) -> None:
    """All solvers give valid schedules exactly when one exists; exact ones the optimum."""
    best = optimal_makespan(problem)
    for name in solver_names():
        result = make(name).solve(problem)
        if best is None:
            assert_no_solution(result)
            continue
        assert_valid(problem, result)
        assert result.makespan >= best, name
        assert result.lower_bound is None or result.lower_bound <= best, name
        if name in EXACT:
            assert (result.status, result.makespan) == (Status.OPTIMAL, best), name


@settings(max_examples=25, deadline=None)
@given(htn_problems(max_tasks=7), st.data())
def test_random_htns_all_solvers_feasible_exact_ones_agree(cell, data):
    attempts = [(t.id, a) for t in cell.tasks for a in t.durations]
    forbidden = data.draw(st.lists(st.sampled_from(attempts), max_size=2, unique=True))
    _solve_everywhere(determinize(State.initial(cell), forbidden=forbidden))


@settings(max_examples=25, deadline=None)
@given(scheduling_problems(max_tasks=7))
def test_random_problems_with_running_tasks_and_releases(problem):
    _solve_everywhere(problem)


@settings(max_examples=20, deadline=None)
@given(blocked_problems(max_tasks=6))
def test_random_problems_with_blocks(problem):
    _exact_solvers_agree(problem)


@settings(max_examples=20, deadline=None)
@given(pinned_blocked_problems(max_tasks=6))
def test_random_problems_with_mitigation_blocks(problem):
    # the blocks cpsat states as intervals in the agent's no overlap: the exact solvers,
    # two of which state every block as a disjunction per task, agree on the optimum
    assert _interval_blocks(problem) == frozenset(range(len(problem.blocks)))
    _exact_solvers_agree(problem)


def _exact_solvers_agree(problem: SchedulingProblem) -> None:
    results = {}
    for name in solver_names():
        result = make(name).solve(problem)
        if result.has_solution:
            assert_valid(problem, result)
        else:
            assert_no_solution(result)
        results[name] = result
    exact = {n: r for n, r in results.items() if n in EXACT}
    if any(r.has_solution for r in results.values()):
        assert {(r.status, r.makespan) for r in exact.values()} == {
            (Status.OPTIMAL, min(r.makespan for r in exact.values()))
        }
        best = min(r.makespan for r in exact.values())
        assert all(r.makespan >= best for r in results.values() if r.has_solution)


# ---- the command line ------------------------------------------------------------------


def test_cli_solve_with_every_solver(solver_name, tmp_path, capfd):
    instance = FJSP_DIR / "kacem" / "kacem1.fjs"
    fields = registry()["solver"][solver_name].cls.Options.model_fields
    args = ["solve", str(instance), "--solver", solver_name, "--time-limit", "10"]
    if "workers" in fields or "threads" in fields:
        args += ["--workers", "1"]
    assert main(args) == 0
    out = capfd.readouterr().out
    data = json.loads(out)  # nothing but the JSON on stdout (no solver banner)
    assert data["solver"] == solver_name and data["status"] in ("optimal", "feasible")
    problem = determinize(State.initial(read_fjs(instance)))
    assert not check_schedule(problem, Schedule.from_json(data))
    if solver_name in EXACT:
        assert data["makespan"] == known_optimum("kacem/kacem1")


def test_the_searches_run_on_every_solver(solver_name, tmp_path, capsys):
    # the high-level search does not know which solver it calls
    cell = Path(__file__).resolve().parents[2] / "examples" / "cell.yaml"
    options = {"name": solver_name, **SOLVER_TEST_OPTIONS.get(solver_name, {})}
    config = tmp_path / "run.yaml"
    config.write_text(
        f"problem: {cell}\nsolver: {json.dumps(options)}\nsearches:\n"
        "  - {name: reactive}\n  - {name: ho, exploration_calls: 2, exploitation_calls: 4}\n"
    )
    assert main(["plan", str(config)]) == 0
    out = json.loads(capsys.readouterr().out)
    for decision in out["searches"].values():
        agents = [a["agent"] for a in decision["action"]]
        assert len(agents) == len(set(agents)) and set(agents) <= set(out["idle_agents"])


def test_cli_plugins_lists_every_built_in_solver(capfd):
    assert main(["plugins", "--json"]) == 0
    rows = json.loads(capfd.readouterr().out)
    assert {r["name"] for r in rows if r["kind"] == "solver"} >= EXACT | HEURISTIC
