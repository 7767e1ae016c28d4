"""A constructive scheduler by priority dispatching rules; answers in milliseconds.

Serial list scheduling: repeatedly take a task whose predecessors are all
scheduled and put it on one of its agents as early as that agent, its
predecessors and the agent's releases allow. The rule picks which task:

- ``eft``: the (task, agent) pair finishing earliest;
- ``mwkr``: among tasks that can start earliest, the most work remaining after it;
- ``spt``: among tasks that can start earliest, the shortest;
- ``best``: run every rule and keep the shortest schedule.

It respects everything the exact solvers do (running tasks at 0, releases, and
blocks: a task either ends before a block begins or waits until it is over),
gives them a horizon and a first solution, and gives searches a scheduler for
rollouts and large problems.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field

from hindsched.core.schedule import Assignment, Schedule, Status, check_schedule
from hindsched.core.scheduling import SchedulingProblem
from hindsched.core.solver import Solver, SolverOptions

__all__ = ["RULES", "DispatchOptions", "DispatchSolver", "dispatch_schedule"]

Rule = Literal["eft", "mwkr", "spt"]
RULES: tuple[Rule, ...] = ("eft", "mwkr", "spt")


class DispatchOptions(SolverOptions):
    """Options of the dispatching-rule scheduler."""

    rule: Literal["eft", "mwkr", "spt", "best"] = Field(default="best", description="priority rule")


class DispatchSolver(Solver):
    """Priority dispatching rules (most work remaining, shortest time, earliest finish)."""

    name = "dispatch"
    Options = DispatchOptions
    options: DispatchOptions

    def _solve(
        self, problem: SchedulingProblem, warm_start: Schedule | None, time_limit_s: float
    ) -> Schedule:
        return dispatch_schedule(problem, self.options.rule)

    def makespan(self, problem: SchedulingProblem, time_limit_s: float | None = None) -> int | None:
        """:meth:`solve`'s makespan without building its schedule where the rule's placements
        are left-shifted already: no blocks and no zero-length task (each task then starts
        at the latest end of its predecessors, its agent's previous task and its agent's
        releases, where the left shift would put it)."""
        if not problem.tasks or problem.blocks or problem.infeasibility() is not None:
            return super().makespan(problem, time_limit_s)
        rule = self.options.rule
        best: int | None = None
        for r in RULES if rule == "best" else (rule,):
            if r == "eft":
                makespan = _eft_makespan(problem)
                if makespan is _INSTANT:
                    return super().makespan(problem, time_limit_s)
                if makespan is None:
                    continue
            else:
                placed = _place(problem, r)
                if placed is None:
                    continue
                if any(start == end for _, _, start, end in placed):
                    return super().makespan(problem, time_limit_s)
                makespan = max(end for _, _, _, end in placed)
            if best is None or makespan < best:
                best = makespan
        return best


def dispatch_schedule(problem: SchedulingProblem, rule: str = "best") -> Schedule:
    """A schedule of ``problem`` built by ``rule`` (or the best of all rules)."""
    rules = RULES if rule == "best" else (rule,)
    best: Schedule | None = None
    for r in rules:
        result = _dispatch(problem, r)
        if result.has_solution and (best is None or (result.makespan or 0) < (best.makespan or 0)):
            best = result
    if best is None:
        return Schedule(Status.UNKNOWN, solver="dispatch")
    lb = problem.lower_bound()
    status = Status.OPTIMAL if best.makespan == lb else Status.FEASIBLE
    return Schedule(status, best.assignments, best.makespan, lb, "dispatch")


def _tails(problem: SchedulingProblem) -> list[int]:
    """Longest fastest-mode work from each task to the end (for most-work-remaining)."""
    order = problem.topological_order or tuple(range(len(problem.tasks)))
    fastest = [m[0][1] if len(m) == 1 else min((d for _, d in m), default=0) for m in problem.modes]
    succs = problem.successors
    tail = [0] * len(problem.tasks)
    for i in reversed(order):
        after = succs[i]
        if not after:
            tail[i] = fastest[i]
        elif len(after) == 1:  # most HTN order is a chain
            tail[i] = fastest[i] + tail[after[0]]
        else:
            tail[i] = fastest[i] + max([tail[j] for j in after])
    return tail


def _dispatch(problem: SchedulingProblem, rule: str) -> Schedule:
    placed = _place(problem, rule)
    if placed is None:
        return Schedule(Status.UNKNOWN, solver="dispatch")
    tasks, agents = problem.tasks, problem.agents
    out = [Assignment(tasks[i], agents[k], start, end) for i, k, start, end in placed]
    result = Schedule.from_assignments(Status.FEASIBLE, out, solver="dispatch")
    if problem.blocks and check_schedule(problem, result):
        # a block's first task on another agent ended before a running task: no repair
        return Schedule(Status.UNKNOWN, solver="dispatch")
    return result


_INSTANT: Any = object()  # a zero-length task was placed: its left shift may differ


def _eft_makespan(problem: SchedulingProblem) -> int | None:
    """The makespan of :func:`_place`'s ``eft`` placements for a problem without blocks
    (the estimator's hot path, thousands of times per decision): the same choices,
    without building the placement list or a key tuple per candidate. None when it gets
    stuck; ``_INSTANT`` when it placed a zero-length task."""
    n = len(problem.tasks)
    modes = problem.modes
    succs = problem.successors
    tail = _tails(problem)
    agent_free = [0] * len(problem.agents)
    blockers = [0] * len(problem.agents)
    release_end = [0] * len(problem.agents)
    releases_of: dict[int, list[int]] = {}
    for k, i in problem.releases:
        blockers[k] += 1
        releases_of.setdefault(i, []).append(k)
    ready = [0] * n
    missing = problem.indegrees
    placed = makespan = 0
    instant = False
    order: list[tuple[int, int, int, int]] = []
    for i in problem.running:
        k, d = modes[i][0]
        if any(r != i for kk, r in problem.releases if kk == k):
            return None  # busy while it is down
        order.append((i, k, 0, d))
    running = set(problem.running)
    eligible = {i for i in range(n) if missing[i] == 0 and i not in running}
    while True:
        for i, k, start, d in order:  # place: as _place's place()
            finish = start + d
            instant = instant or d == 0
            placed += 1
            if finish > makespan:
                makespan = finish
            if finish > agent_free[k]:
                agent_free[k] = finish
            for j in succs[i]:
                missing[j] -= 1
                if finish > ready[j]:
                    ready[j] = finish
            for b in releases_of.get(i, ()):
                blockers[b] -= 1
                if finish > release_end[b]:
                    release_end[b] = finish
            eligible.discard(i)
            eligible.update(j for j in succs[i] if missing[j] == 0)
        if not eligible:
            break
        # the (task, agent) finishing earliest; ties: the most work after it, then the
        # lower task, then agent (_place's key (finish, -tail, task, agent))
        best_f = -1
        best_t = best_i = best_k = best_s = best_d = 0
        for i in eligible:
            r = ready[i]
            t = -tail[i]
            for k, d in modes[i]:
                if blockers[k]:
                    continue
                start = agent_free[k]
                if start < r:
                    start = r
                if start < release_end[k]:
                    start = release_end[k]
                f = start + d
                if (
                    best_f < 0
                    or f < best_f
                    or (f == best_f and (t, i, k) < (best_t, best_i, best_k))
                ):
                    best_f, best_t, best_i, best_k, best_s, best_d = f, t, i, k, start, d
        if best_f < 0:
            return None
        order = [(best_i, best_k, best_s, best_d)]
    if placed < n:
        return None
    return _INSTANT if instant else makespan


def _place(problem: SchedulingProblem, rule: str) -> list[tuple[int, int, int, int]] | None:
    """Serial list scheduling by ``rule``: ``(task, agent, start, end)`` in the order placed,
    or None when it gets stuck."""
    n = len(problem.tasks)
    modes = problem.modes
    succs = problem.successors
    tail = _tails(problem)
    agent_free = [0] * len(problem.agents)
    blockers = [0] * len(problem.agents)  # release tasks not yet scheduled, per agent
    release_end = [0] * len(problem.agents)
    releases_of: dict[int, list[int]] = {}
    for k, i in problem.releases:
        blockers[k] += 1
        releases_of.setdefault(i, []).append(k)
    end = [-1] * n
    ready = [0] * n  # the latest end of a task's predecessors placed so far
    missing = [len(p) for p in problem.predecessors]
    out: list[tuple[int, int, int, int]] = []
    blocks = problem.blocks
    blocks_on: list[list[tuple[int, int]]] = [[] for _ in problem.agents]
    for k, a, u in blocks:
        blocks_on[k].append((a, u))
    placed_on: list[list[int]] = [[] for _ in problem.agents]
    start_of = [0] * n

    def fit(i: int, k: int, start: int, d: int) -> int | None:
        """The earliest start from ``start`` outside k's blocks [end(a), end(u)); None
        while a block has begun and its end is not known yet."""
        moved = True
        while moved:
            moved = False
            for a, u in blocks_on[k]:
                if i in (a, u) or end[a] < 0 or start + d <= end[a] or start >= end[u] >= 0:
                    continue
                if end[u] < 0:
                    return None
                start, moved = end[u], True
        return start

    def first_of_blocks(i: int, start: int, d: int) -> int:
        """A block's first task ends no earlier than the tasks its agent already has
        before the block ends (they must not fall inside it)."""
        for k, a, u in blocks:
            if a == i:
                for x in placed_on[k]:
                    if x != u and not (end[u] >= 0 and start_of[x] >= end[u]):
                        start = max(start, end[x] - d)
        return start

    def place(i: int, k: int, start: int, d: int) -> None:
        finish = start + d
        end[i] = finish
        start_of[i] = start
        if finish > agent_free[k]:
            agent_free[k] = finish
        placed_on[k].append(i)
        out.append((i, k, start, finish))
        for j in succs[i]:
            missing[j] -= 1
            if finish > ready[j]:
                ready[j] = finish
        for b in releases_of.get(i, ()):
            blockers[b] -= 1
            release_end[b] = max(release_end[b], finish)

    running = set(problem.running)
    for i in problem.running:
        k, d = modes[i][0]
        if any(r != i for kk, r in problem.releases if kk == k):
            return None  # busy while it is down
        place(i, k, 0, d)
    eligible = {i for i in range(n) if missing[i] == 0 and i not in running}
    eft = rule == "eft"
    while eligible:
        # the best (task, agent) by the rule's key, ties to the lower task, then agent
        best: tuple[int, ...] | None = None
        choice = (-1, -1, 0, 0)
        candidates: list[tuple[int, int, int, int]] = []
        for i in eligible:
            r = ready[i]
            for k, d in modes[i]:
                if blockers[k]:
                    continue
                start = agent_free[k]
                if start < r:
                    start = r
                if start < release_end[k]:
                    start = release_end[k]
                if blocks:
                    fitted = fit(i, k, first_of_blocks(i, start, d), d)
                    if fitted is None:
                        continue
                    start = fitted
                if eft:
                    key = (start + d, -tail[i], i, k)
                    if best is None or key < best:
                        best = key
                        choice = (i, k, start, d)
                else:
                    candidates.append((i, k, start, d))
        if not eft:
            if not candidates:
                return None
            earliest = min(c[2] for c in candidates)
            for i, k, start, d in candidates:
                if start != earliest:
                    continue
                key = (-tail[i], start + d, i, k) if rule == "mwkr" else (d, start + d, i, k)
                if best is None or key < best:
                    best, choice = key, (i, k, start, d)
        if best is None:
            return None
        i, k, start, d = choice
        place(i, k, start, d)
        eligible.discard(i)
        eligible.update(j for j in succs[i] if missing[j] == 0)
    if len(out) < n:
        return None
    return out
