"""Shared checks for the domain tests: HTN shape helpers and an executed-schedule checker
that also knows each outcome's duration."""

from __future__ import annotations

from hindsched.core.domain import Domain, Scenario
from hindsched.core.htn import Leaf, Node, Par, Seq
from hindsched.core.simulator import RunResult, check_execution
from hindsched.core.state import SUCCESS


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


def check_run(result: RunResult, domain: Domain) -> list[str]:
    """check_execution, plus: every task of the final problem done, and each executed task
    lasting its nominal duration when it succeeded, or the failure duration when it failed."""
    errors = check_execution(result)
    problem = result.final_problem
    assert problem is not None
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
    fn = getattr(domain, "failure_duration", None)
    return nominal if fn is None else int(fn(nominal))


def same_run(a: RunResult, b: RunResult) -> bool:
    """Equal runs up to wall-clock planning times."""
    one, two = a.to_json(), b.to_json()
    for d in (one, two):
        d.pop("planning_time_s")
        d.pop("stats")
    return one == two


def expected_draw_failure(scenario: Scenario, task, agent: str) -> bool:
    """Whether the scenario's draw fails ``agent`` doing ``task`` (common random numbers)."""
    return scenario.draw(task.id) < task.failure_prob(agent)
