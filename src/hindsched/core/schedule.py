"""Schedules a low-level solver returns, the independent checker, and left-shifting.

Having no solution is a status, not an exception: a schedule with status
``infeasible`` or ``unknown`` carries no assignments.
"""

from __future__ import annotations

import itertools
import json
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, replace
from enum import StrEnum
from typing import Any

from hindsched.core.errors import InputError
from hindsched.core.scheduling import SchedulingProblem

__all__ = ["Assignment", "Schedule", "Status", "check_schedule", "left_shift"]


class Status(StrEnum):
    """What a solver could say about its answer."""

    OPTIMAL = "optimal"
    FEASIBLE = "feasible"
    INFEASIBLE = "infeasible"
    UNKNOWN = "unknown"


@dataclass(frozen=True, slots=True)
class Assignment:
    """Task done by agent from ``start`` to ``end``."""

    task: str
    agent: str
    start: int
    end: int


@dataclass(frozen=True)
class Schedule:
    """A solver's answer: assignments (when it has a solution), makespan, bound, status."""

    status: Status
    assignments: tuple[Assignment, ...] = ()
    makespan: int | None = None
    lower_bound: int | None = None
    solver: str = ""
    wall_time_s: float = 0.0

    @property
    def has_solution(self) -> bool:
        """Whether the schedule carries assignments."""
        return self.status in (Status.OPTIMAL, Status.FEASIBLE)

    def by_task(self) -> dict[str, Assignment]:
        """Assignments keyed by task id."""
        return {a.task: a for a in self.assignments}

    @classmethod
    def from_assignments(
        cls,
        status: Status,
        assignments: Iterable[Assignment],
        lower_bound: int | None = None,
        solver: str = "",
        wall_time_s: float = 0.0,
    ) -> Schedule:
        """A schedule with assignments sorted by (start, agent) and the makespan they give."""
        items = tuple(sorted(assignments, key=lambda a: (a.start, a.agent, a.task)))
        makespan = max((a.end for a in items), default=0)
        return cls(status, items, makespan, lower_bound, solver, wall_time_s)

    def shifted(self, offset: int) -> Schedule:
        """The same schedule ``offset`` time units later (negative: earlier)."""
        items = tuple(
            Assignment(a.task, a.agent, a.start + offset, a.end + offset) for a in self.assignments
        )
        makespan = None if self.makespan is None else self.makespan + offset
        return replace(self, assignments=items, makespan=makespan)

    def to_json(self) -> dict[str, Any]:
        """The CLI's JSON form."""
        return {
            "status": str(self.status),
            "makespan": self.makespan,
            "lower_bound": self.lower_bound,
            "solver": self.solver,
            "wall_time_s": round(self.wall_time_s, 4),
            "assignments": [
                {"task": a.task, "agent": a.agent, "start": a.start, "end": a.end}
                for a in self.assignments
            ],
        }

    @classmethod
    def from_json(cls, data: Any, where: str = "schedule") -> Schedule:
        """Read the JSON form back; raise :class:`InputError` when it is malformed."""
        if not isinstance(data, Mapping):
            raise InputError(f"{where}: expected a JSON object")
        try:
            status = Status(data.get("status", "feasible"))
        except ValueError:
            raise InputError(f"{where}: unknown status {data.get('status')!r}") from None
        rows = data.get("assignments", [])
        if not isinstance(rows, list):
            raise InputError(f"{where}: assignments must be a list")
        items = []
        for n, row in enumerate(rows):
            try:
                task, agent = str(row["task"]), str(row["agent"])
                start, end = row["start"], row["end"]
            except (KeyError, TypeError):
                raise InputError(
                    f"{where}: assignments[{n}] needs task, agent, start and end"
                ) from None
            if not all(isinstance(x, int) and not isinstance(x, bool) for x in (start, end)):
                raise InputError(f"{where}: assignments[{n}]: start and end must be integers")
            items.append(Assignment(task, agent, start, end))
        makespan = data.get("makespan")
        lb = data.get("lower_bound")
        return cls(
            status,
            tuple(items),
            makespan,
            lb,
            str(data.get("solver", "")),
            float(data.get("wall_time_s", 0.0)),
        )

    @classmethod
    def load(cls, path: str) -> Schedule:
        """Read a schedule JSON file."""
        try:
            with open(path, encoding="utf-8") as fh:
                data = json.load(fh)
        except FileNotFoundError:
            raise InputError(f"{path}: no such file") from None
        except (OSError, UnicodeDecodeError) as err:
            raise InputError(f"{path}: cannot read: {err}") from None
        except json.JSONDecodeError as err:
            raise InputError(f"{path}:{err.lineno}: malformed JSON: {err.msg}") from None
        return cls.from_json(data, path)


def check_schedule(problem: SchedulingProblem, schedule: Schedule) -> list[str]:
    """Every way ``schedule`` violates ``problem``; empty when it is valid.

    Checks: each task exactly once, an allowed agent, the mode's duration, start
    >= 0, running tasks at 0, precedence, no overlap per agent, releases, and the
    stated makespan.
    """
    errors: list[str] = []
    if not schedule.has_solution:
        if schedule.assignments:
            errors.append(f"status {schedule.status} but assignments given")
        return errors
    seen: dict[str, Assignment] = {}
    for a in schedule.assignments:
        if a.task in seen:
            errors.append(f"task {a.task} scheduled twice")
        seen[a.task] = a
    for task in problem.tasks:
        if task not in seen:
            errors.append(f"task {task} not scheduled")
    for a in schedule.assignments:
        i = problem.task_index.get(a.task)
        if i is None:
            errors.append(f"unknown task {a.task}")
            continue
        k = problem.agent_index.get(a.agent)
        modes = problem.durations[i]
        if k is None or k not in modes:
            errors.append(f"task {a.task} given to {a.agent}, who may not do it")
            continue
        if a.end - a.start != modes[k]:
            errors.append(f"task {a.task} on {a.agent} lasts {a.end - a.start}, not {modes[k]}")
        if a.start < 0:
            errors.append(f"task {a.task} starts at {a.start} < 0")
    for i in problem.running:
        run = seen.get(problem.tasks[i])
        if run is not None and run.start != 0:
            errors.append(f"running task {run.task} must continue at 0, starts at {run.start}")
    for i, j in problem.precedence:
        first, then = seen.get(problem.tasks[i]), seen.get(problem.tasks[j])
        if first is not None and then is not None and then.start < first.end:
            errors.append(
                f"{then.task} starts at {then.start} before {first.task} ends at {first.end}"
            )
    by_agent: dict[str, list[Assignment]] = {}
    for a in seen.values():
        by_agent.setdefault(a.agent, []).append(a)
    for agent, items in by_agent.items():
        items.sort(key=lambda a: (a.start, a.end))
        for x, y in itertools.pairwise(items):
            if y.start < x.end:
                errors.append(
                    f"{agent} overlaps {x.task} [{x.start},{x.end}) and "
                    f"{y.task} [{y.start},{y.end})"
                )
    for k, i in problem.releases:
        agent, release = problem.agents[k], seen.get(problem.tasks[i])
        if release is None:
            continue
        for a in by_agent.get(agent, []):
            if a.task != release.task and a.start < release.end:
                errors.append(
                    f"{agent} starts {a.task} at {a.start} before its release "
                    f"{release.task} ends at {release.end}"
                )
    errors += _block_violations(problem, seen)
    makespan = max((a.end for a in schedule.assignments), default=0)
    if schedule.makespan is not None and schedule.makespan != makespan:
        errors.append(f"stated makespan {schedule.makespan} but tasks end at {makespan}")
    return errors


def _block_violations(problem: SchedulingProblem, by_task: dict[str, Assignment]) -> list[str]:
    """Tasks an agent runs inside one of its blocks ``[end(after), end(until))``."""
    errors = []
    for k, a, u in problem.blocks:
        agent = problem.agents[k]
        after, until = by_task.get(problem.tasks[a]), by_task.get(problem.tasks[u])
        if after is None or until is None:
            continue
        for x in by_task.values():
            if (
                x.agent == agent
                and x.task not in (after.task, until.task)
                and (x.start < until.end and x.end > after.end)
            ):
                errors.append(
                    f"{agent} runs {x.task} [{x.start},{x.end}) while down from the end of "
                    f"{after.task} ({after.end}) until {until.task} ends ({until.end})"
                )
    return errors


def left_shift(problem: SchedulingProblem, schedule: Schedule) -> Schedule:
    """Start every task as early as its predecessors, agent and release allow, keeping
    the order of tasks on each agent; the makespan never grows. After this every
    start is 0 or some task's end, which trajectory extraction relies on."""
    if not schedule.has_solution:
        return schedule
    order = sorted(schedule.assignments, key=lambda a: (a.start, a.end, a.task))
    index = problem.task_index
    end_of: dict[int, int] = {}
    agent_free: dict[str, int] = {}
    released_at: dict[int, list[int]] = {}
    for k, i in problem.releases:
        released_at.setdefault(k, []).append(i)
    original = {index[a.task]: a for a in schedule.assignments}
    out = []
    for a in order:
        i = index[a.task]
        k = problem.agent_index[a.agent]
        # a task that came after a block's end keeps coming after it
        waits = [
            u
            for kk, _, u in problem.blocks
            if kk == k and u != i and u in original and original[u].end <= a.start
        ]
        start = max(
            [0, agent_free.get(a.agent, 0)]
            + [end_of[p] for p in problem.predecessors[i] if p in end_of]
            + [end_of[r] for r in released_at.get(k, ()) if r in end_of and r != i]
            + [end_of[u] for u in waits if u in end_of]
        )
        end = start + (a.end - a.start)
        end_of[i] = end
        agent_free[a.agent] = end
        out.append(Assignment(a.task, a.agent, start, end))
    if problem.blocks and _block_violations(problem, {x.task: x for x in out}):
        return schedule  # shifting moved a block's start past a task: keep the original
    return Schedule.from_assignments(
        schedule.status, out, schedule.lower_bound, schedule.solver, schedule.wall_time_s
    )
