"""Problems for the cross-solver tests: hypothesis strategies and known optima."""

from __future__ import annotations

import csv
from dataclasses import replace

from hypothesis import strategies as st

from hindsched.core.htn import Leaf, Node, Par, Seq
from hindsched.core.model import Agent, Problem, Task
from hindsched.core.scheduling import SchedulingProblem

from conftest import FJSP_DIR


def known_optimum(instance: str) -> int:
    """The proven optimal makespan of a .fjs instance, from bks.csv."""
    with open(FJSP_DIR / "bks.csv", newline="") as fh:
        for row in csv.DictReader(fh):
            if row["instance"] == instance:
                assert row["optimal"] == "yes"
                return int(row["ub"])
    raise KeyError(instance)


@st.composite
def htns(draw: st.DrawFn, ids: list[str]) -> Node:
    """A random HTN over ``ids``: each node a Seq or Par of 2-3 consecutive groups."""
    if len(ids) == 1:
        return Leaf(ids[0])
    parts = draw(st.integers(2, min(3, len(ids))))
    cuts = sorted(
        draw(
            st.lists(
                st.integers(1, len(ids) - 1), min_size=parts - 1, max_size=parts - 1, unique=True
            )
        )
    )
    groups = [ids[a:b] for a, b in zip([0, *cuts], [*cuts, len(ids)], strict=True)]
    kind = draw(st.sampled_from([Seq, Par]))
    return kind(tuple(draw(htns(g)) for g in groups))


@st.composite
def htn_problems(draw: st.DrawFn, max_tasks: int = 6, max_agents: int = 3) -> Problem:
    """A random cell: robots and humans, tasks with 1-3 capable agents, a random HTN."""
    n_agents = draw(st.integers(1, max_agents))
    agents = tuple(
        Agent(f"A{k}", draw(st.sampled_from(["robot", "human"]))) for k in range(n_agents)
    )
    n = draw(st.integers(1, max_tasks))
    ids = [f"t{i}" for i in range(n)]
    tasks = []
    for t in ids:
        who = draw(
            st.lists(
                st.sampled_from([a.id for a in agents]),
                min_size=1,
                max_size=min(3, n_agents),
                unique=True,
            )
        )
        tasks.append(Task(t, {a: draw(st.integers(1, 9)) for a in who}))
    return Problem("random", agents, tuple(tasks), draw(htns(ids)))


@st.composite
def scheduling_problems(draw: st.DrawFn, max_tasks: int = 6, max_agents: int = 3):
    """A random determinized problem with running tasks and releases.

    Releases ``(k, r)`` only where task r cannot be done by agent k and no task runs on
    k: there the checker, the reference scheduler and the solvers read them alike.
    """
    m = draw(st.integers(1, max_agents))
    n = draw(st.integers(1, max_tasks))
    precedence = sorted(
        {(i, j) for i in range(n) for j in range(i + 1, n) if draw(st.integers(0, 3)) == 0}
    )
    has_pred = {j for _, j in precedence}
    free_agents = list(range(m))
    running: list[int] = []
    modes: list[tuple[tuple[int, int], ...]] = []
    for i in range(n):
        if i not in has_pred and free_agents and draw(st.integers(0, 3)) == 0:
            k = free_agents.pop(draw(st.integers(0, len(free_agents) - 1)))
            running.append(i)
            modes.append(((k, draw(st.integers(1, 6))),))
            continue
        agents = draw(st.lists(st.integers(0, m - 1), min_size=1, max_size=3, unique=True))
        modes.append(tuple((k, draw(st.integers(1, 9))) for k in sorted(agents)))
    busy = {modes[i][0][0] for i in running}
    releases = []
    for k in range(m):
        if k in busy:
            continue
        options = [r for r in range(n) if all(kk != k for kk, _ in modes[r])]
        if options and draw(st.integers(0, 2)) == 0:
            releases.append((k, draw(st.sampled_from(options))))
    return SchedulingProblem(
        agents=tuple(f"A{k}" for k in range(m)),
        tasks=tuple(f"t{i}" for i in range(n)),
        modes=tuple(modes),
        precedence=tuple(precedence),
        running=tuple(running),
        releases=tuple(releases),
    )


@st.composite
def blocked_problems(draw: st.DrawFn, max_tasks: int = 6, max_agents: int = 3):
    """:func:`scheduling_problems` with 1-2 random blocks ``(k, a, u)``: agent k idle from
    the end of task a until task u ends."""
    p = draw(scheduling_problems(max_tasks=max_tasks, max_agents=max_agents))
    if len(p.tasks) < 2:
        return p
    blocks = []
    for _ in range(draw(st.integers(1, 2))):
        a, u = draw(st.lists(st.integers(0, len(p.tasks) - 1), min_size=2, max_size=2, unique=True))
        blocks.append((draw(st.integers(0, len(p.agents) - 1)), a, u))
    return replace(p, blocks=tuple(blocks))


@st.composite
def pinned_blocked_problems(draw: st.DrawFn, max_tasks: int = 6, max_agents: int = 3):
    """:func:`scheduling_problems` with 1-2 blocks shaped as mitigation's: a task a pinned
    to agent k, and a new task u after it that k cannot do; k idle from the end of a
    until u ends (cpsat states these as intervals, the others as disjunctions)."""
    p = draw(scheduling_problems(max_tasks=max_tasks, max_agents=max(2, max_agents)))
    m = len(p.agents)
    modes, precedence, blocks = list(p.modes), list(p.precedence), []
    released = {(k, r) for k, r in p.releases}
    for _ in range(draw(st.integers(1, 2))):
        k = draw(st.integers(0, m - 1))
        options = [
            i
            for i in range(len(p.tasks))
            if i not in p.running and (k, i) not in released and all(i != a for _, a, _ in blocks)
        ]
        if m < 2 or not options:
            break
        a = draw(st.sampled_from(options))
        modes[a] = ((k, draw(st.integers(1, 9))),)
        others = [kk for kk in range(m) if kk != k]
        who = draw(st.lists(st.sampled_from(others), min_size=1, max_size=2, unique=True))
        u = len(modes)
        modes.append(tuple((kk, draw(st.integers(1, 9))) for kk in sorted(who)))
        precedence.append((a, u))
        blocks.append((k, a, u))
    return replace(
        p,
        tasks=tuple(f"t{i}" for i in range(len(modes))),
        modes=tuple(modes),
        precedence=tuple(precedence),
        blocks=tuple(blocks),
    )


def mitigation_problem(assemblies: int = 2, seed: int = 100, failing: int = 2) -> SchedulingProblem:
    """An incapacitated-robot mitigation problem (eq. 13): ``failing`` seeded failable
    attempts fail, so each robot is blocked from the end of its failing attempt until
    the human's reset ends; 56 tasks at two assemblies, large enough for the LNS."""
    import random

    from hindsched.core.plugins import get_plugin
    from hindsched.core.scheduling import determinize
    from hindsched.core.state import State

    domain = get_plugin("domain", "incapacitated")({"assemblies": assemblies, "seed": seed})
    cell = domain.generate()
    attempts = sorted((t.id, a) for t in cell.tasks for a in t.failure)
    chosen = random.Random(seed).sample(attempts, failing)
    problem = determinize(State.initial(cell), domain, failing=chosen)
    assert len(problem.blocks) == failing
    return problem


def released(problem: SchedulingProblem) -> SchedulingProblem:
    """``problem`` once its failing attempts are over: each block (k, a, u) becomes the
    release (k, u) and task a is gone (the robot waits for its reset from time 0)."""
    gone = {a for _, a, _ in problem.blocks}
    keep = [i for i in range(len(problem.tasks)) if i not in gone]
    at = {i: n for n, i in enumerate(keep)}
    return SchedulingProblem(
        agents=problem.agents,
        tasks=tuple(problem.tasks[i] for i in keep),
        modes=tuple(problem.modes[i] for i in keep),
        precedence=tuple((at[i], at[j]) for i, j in problem.precedence if i in at and j in at),
        running=tuple(at[i] for i in problem.running if i in at),
        releases=tuple((k, at[u]) for k, _, u in problem.blocks),
        name=problem.name,
    )
