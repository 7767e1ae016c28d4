"""Checks for domain authors: the contract a :class:`~hindsched.core.domain.Domain` must keep,
and an executed-run checker that also knows each outcome's duration.

Run :func:`check_domain` on your domain in your own tests (it returns a list of
problems, empty when the domain keeps the contract)::

    from hindsched.testing import check_domain

    def test_my_domain_keeps_the_contract():
        assert check_domain(MyDomain({"seed": 3})) == []

What it checks, the same for built-in and third-party domains:

- generation: the same seed gives the same problem; a problem file written and read
  back is the same problem;
- T (``outcomes``): every attempt of every task has outcomes whose probabilities sum to 1,
  with non-negative durations and at most one nominal; ``planned_outcome`` and
  ``realize`` return one of them;
- F (``contingency``): after each contingency outcome of a ready task the problem keeps
  every task it had and stays a valid problem, and the failed task stays before the
  contingency work it adds;
- anticipation (mitigation, eq. 13): knowing an attempt fails in hindsight gives a
  problem holding the original tasks, whose determinization is feasible and schedules
  validly (through :func:`~hindsched.core.schedule.check_schedule`);
- execution: simulated runs (reactive replanning and dispatching by default) over a few
  random scenarios and the predefined ones, if the domain has them, finish, pass
  :func:`check_run`, and are the same when repeated; a domain instance survives pickling
  (the process executor sends it to workers).

A domain whose failures end early says when through a method
``failure_duration(nominal) -> int``; :func:`check_run` uses it for failed attempts.

This module does not import pytest: it is safe to import anywhere.
"""

from __future__ import annotations

import math
import pickle
import tempfile
from pathlib import Path

from hindsched.core.domain import Domain, Scenario
from hindsched.core.dynamics import Event, apply_action, complete, make_action
from hindsched.core.htn import Leaf, Node, Par, Seq
from hindsched.core.model import Problem, Task
from hindsched.core.plugins import get_plugin
from hindsched.core.problem_file import read_problem, write_problem
from hindsched.core.schedule import check_schedule
from hindsched.core.scheduling import determinize
from hindsched.core.search import Search
from hindsched.core.simulator import RunResult, check_execution, simulate
from hindsched.core.solver import Solver
from hindsched.core.state import SUCCESS, State
from hindsched.domains.scenarios import random_scenarios

__all__ = [
    "check_domain",
    "check_run",
    "expected_draw_failure",
    "failure_duration",
    "lowest_groups",
    "run_checked",
    "same_run",
    "sequential_groups",
]


# -- HTN shape ------------------------------------------------------------------------------------
def lowest_groups(node: Node) -> list[Seq | Par]:
    """Inner nodes whose children are all leaves (the template's lowest groups)."""
    if isinstance(node, Leaf):
        return []
    if all(isinstance(c, Leaf) for c in node.children):
        return [node]
    return [g for c in node.children for g in lowest_groups(c)]


def sequential_groups(node: Node) -> int:
    """How many lowest groups are sequential."""
    return sum(isinstance(g, Seq) for g in lowest_groups(node))


# -- executed runs --------------------------------------------------------------------------------
def check_run(result: RunResult, domain: Domain) -> list[str]:
    """check_execution, plus: every task of the final problem done, and each executed task
    lasting its nominal duration when it succeeded, or the failure duration when it failed."""
    errors = check_execution(result)
    problem = result.final_problem
    if problem is None:
        return errors
    done = {e.task for e in result.schedule}
    errors += [f"{t.id} not done" for t in problem.tasks if t.id not in done]
    for e in result.schedule:
        t = problem.task(e.task)
        if e.outcome == SUCCESS:
            want = t.durations[e.agent]
        else:
            want = failure_duration(domain, t.durations[e.agent])
        if e.end - e.start != want:
            errors.append(f"{e.task} on {e.agent} lasted {e.end - e.start}, not {want}")
    return errors


def failure_duration(domain: Domain, nominal: int) -> int:
    """How long a failed attempt lasts: the domain's ``failure_duration`` if it has one,
    else the nominal duration."""
    fn = getattr(domain, "failure_duration", None)
    return nominal if fn is None else int(fn(nominal))


def same_run(a: RunResult, b: RunResult) -> bool:
    """Equal runs up to wall-clock planning times."""
    one, two = a.to_json(), b.to_json()
    for d in (one, two):
        d.pop("planning_time_s")
        d.pop("stats")
    return one == two


def expected_draw_failure(scenario: Scenario, task: Task, agent: str) -> bool:
    """Whether the scenario's draw fails ``agent`` doing ``task`` (common random numbers)."""
    return scenario.draw(task.id) < task.failure_prob(agent)


def run_checked(
    problem: Problem,
    domain: Domain,
    scenario: Scenario,
    search: Search | None = None,
    solver: Solver | None = None,
) -> tuple[RunResult, list[str]]:
    """Simulate ``search`` (default: reactive) with ``solver`` (default: dispatching) on one
    scenario; the run and what :func:`check_run` found wrong with it."""
    search = search or get_plugin("search", "reactive")()
    solver = solver or get_plugin("solver", "dispatch")()
    result = simulate(problem, domain, search, solver, scenario)
    return result, check_run(result, domain)


# -- the domain contract --------------------------------------------------------------------------
def check_domain(
    domain: Domain,
    problem: Problem | None = None,
    scenarios: int = 3,
    seed: int = 0,
    search: Search | None = None,
    solver: Solver | None = None,
) -> list[str]:
    """Everything ``domain`` breaks of the contract (see the module docstring); ``problem``
    defaults to the domain's generated instance."""
    errors: list[str] = []
    if problem is None:
        problem = domain.generate()
        again = type(domain)(domain.options).generate()
        if again != problem:
            errors.append("generate: the same options and seed gave two different problems")
    errors += _round_trip(problem)
    root = State.initial(problem)
    errors += _transitions(domain, root)
    errors += _contingencies(domain, root)
    errors += _anticipation(domain, root, solver)
    errors += _runs(domain, problem, scenarios, seed, search, solver)
    try:
        pickle.loads(pickle.dumps(domain))
    except Exception as err:  # the process executor needs it; report, do not crash
        errors.append(f"pickling the domain failed: {type(err).__name__}: {err}")
    return errors


def _round_trip(problem: Problem) -> list[str]:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "problem.yaml"
        write_problem(problem, path)
        back = read_problem(path)
    return [] if back == problem else ["problem file: written and read back, it differs"]


def _transitions(domain: Domain, state: State) -> list[str]:
    errors = []
    for task in state.problem.tasks:
        for agent in task.durations:
            where = f"outcomes({task.id}, {agent})"
            options = domain.outcomes(state, task.id, agent)
            if not options:
                errors.append(f"{where}: no outcome")
                continue
            total = math.fsum(o.probability for o in options)
            if abs(total - 1.0) > 1e-9:
                errors.append(f"{where}: probabilities sum to {total:.6g}, not 1")
            if any(o.duration < 0 or o.probability < 0 for o in options):
                errors.append(f"{where}: a negative duration or probability")
            if sum(o.nominal for o in options) > 1:
                errors.append(f"{where}: more than one nominal outcome")
            if domain.planned_outcome(state, task.id, agent) not in options:
                errors.append(f"planned_outcome({task.id}, {agent}) is not one of its outcomes")
            for u in (0.0, 0.5, 0.999999):
                scenario = Scenario(0, {task.id: u})
                if domain.realize(state, task.id, agent, scenario) not in options:
                    errors.append(f"realize({task.id}, {agent}) at draw {u}: not an outcome")
    return errors


def _contingencies(domain: Domain, root: State) -> list[str]:
    """F after every contingency outcome of every attempt of a ready task."""
    errors = []
    for task in root.ready:
        for agent in root.problem.task(task).durations:
            started = apply_action(root, make_action([(task, agent)]), check=False)
            for outcome in domain.outcomes(started, task, agent):
                if outcome.nominal:
                    continue
                where = f"contingency({task}, {agent}, {outcome.label})"
                try:
                    after = complete(
                        started, domain, outcome.duration, [Event(task, agent, outcome)]
                    )
                except Exception as err:  # a domain bug: report it as one line
                    errors.append(f"{where}: {type(err).__name__}: {err}")
                    continue
                grown = after.problem
                lost = {t.id for t in root.problem.tasks} - set(grown.task_index)
                if lost:
                    errors.append(f"{where}: tasks {sorted(lost)} disappeared")
                added = set(grown.task_index) - set(root.problem.task_index)
                for new in added:
                    if task in grown.successors.get(new, ()):
                        errors.append(f"{where}: {new} comes before the failed task")
    return errors


def _anticipation(domain: Domain, root: State, solver: Solver | None) -> list[str]:
    """Mitigation (eq. 13) knowing each failable attempt fails, one at a time."""
    errors = []
    solver = solver or get_plugin("solver", "dispatch")()
    for task in root.problem.tasks:
        for agent, p in task.failure.items():
            if p <= 0.0:
                continue
            failing = frozenset({(task.id, agent)})
            where = f"anticipate({task.id}, {agent})"
            anticipated = domain.anticipate(root, failing)
            lost = set(root.problem.task_index) - set(anticipated.task_index)
            if lost:
                errors.append(f"{where}: tasks {sorted(lost)} disappeared")
            sp = determinize(root, domain, failing)
            reason = sp.infeasibility()
            if reason is not None:
                errors.append(f"{where}: the determinization is infeasible: {reason}")
                continue
            schedule = solver.solve(sp)
            if not schedule.has_solution:
                errors.append(f"{where}: {solver.name} found no schedule")
                continue
            errors += [f"{where}: {e}" for e in check_schedule(sp, schedule)]
    return errors


def _runs(
    domain: Domain,
    problem: Problem,
    count: int,
    seed: int,
    search: Search | None,
    solver: Solver | None,
) -> list[str]:
    scenarios = list(random_scenarios(seed, count))
    predefined = getattr(domain, "predefined_scenarios", None)
    if predefined is not None:
        scenarios += list(predefined(problem, seed))
    errors = []
    for scenario in scenarios:
        try:
            result, found = run_checked(problem, domain, scenario, search, solver)
            again, _ = run_checked(problem, domain, scenario, search, solver)
        except Exception as err:  # a domain bug: report it as one line
            errors.append(f"run {scenario.name}: {type(err).__name__}: {err}")
            continue
        errors += [f"run {scenario.name}: {e}" for e in found]
        if not same_run(result, again):
            errors.append(f"run {scenario.name}: repeated, it differs")
    return errors
