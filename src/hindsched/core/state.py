"""MMDP states (paper Sec. III-C): task phases, agent availability, current time.

A task is pending (unattempted), running (agent, start) or done (agent, start,
end, outcome label); agents are idle, busy or unavailable, which follows from the
task states and the problem's release pairs. States are frozen and hashable;
search trees and caches key on them.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from enum import IntEnum, StrEnum
from functools import cached_property
from typing import Any

from hindsched.core.model import Problem

__all__ = ["SUCCESS", "AgentStatus", "Phase", "State", "TaskState"]

SUCCESS = "success"
"""Outcome label of a nominal completion; any other label is a contingency."""


class Phase(IntEnum):
    """Where a task is in its life."""

    PENDING = 0
    RUNNING = 1
    DONE = 2


class AgentStatus(StrEnum):
    """What an agent is doing."""

    IDLE = "idle"
    BUSY = "busy"
    UNAVAILABLE = "unavailable"


@dataclass(frozen=True, slots=True)
class TaskState:
    """The state of one task; ``outcome`` is the label of a done task's completion."""

    phase: Phase = Phase.PENDING
    agent: str | None = None
    start: int | None = None
    end: int | None = None
    outcome: str | None = None


_PENDING = TaskState()
_MASK = (1 << 64) - 1


@dataclass(frozen=True, eq=False)
class State:
    """A decision epoch: the cell problem as it stands, each task's state, and the time.

    ``tasks`` is aligned with ``problem.tasks``; contingencies grow the problem,
    and the new tasks start pending.
    """

    time: int
    problem: Problem
    tasks: tuple[TaskState, ...]

    @classmethod
    def initial(cls, problem: Problem, time: int = 0) -> State:
        """Every task pending, every agent idle (unless released later)."""
        return cls(time, problem, (_PENDING,) * len(problem.tasks))

    # -- task views ---------------------------------------------------------------------------
    def of(self, task_id: str) -> TaskState:
        """The state of one task."""
        return self.tasks[self.problem.task_index[task_id]]

    def is_done(self, task_id: str) -> bool:
        """Whether the task has completed (with any outcome)."""
        return self.of(task_id).phase is Phase.DONE

    @cached_property
    def _running_at(self) -> tuple[int, ...]:
        """Indices of the running tasks, in problem order (a derived state updates its
        parent's: :meth:`with_updates`)."""
        running = Phase.RUNNING
        return tuple(i for i, ts in enumerate(self.tasks) if ts.phase is running)

    @cached_property
    def _done_count(self) -> int:
        """How many tasks are done (updated like :attr:`_running_at`)."""
        done = Phase.DONE
        return sum(ts.phase is done for ts in self.tasks)

    @cached_property
    def running(self) -> tuple[tuple[str, str, int], ...]:
        """Running tasks as ``(task, agent, start)``."""
        tasks, states = self.problem.tasks, self.tasks
        return tuple(
            (tasks[i].id, states[i].agent, states[i].start)  # type: ignore[misc]
            for i in self._running_at
        )

    @cached_property
    def pending(self) -> tuple[str, ...]:
        """Ids of tasks not yet started."""
        return tuple(
            t.id
            for t, ts in zip(self.problem.tasks, self.tasks, strict=True)
            if ts.phase is Phase.PENDING
        )

    @cached_property
    def ready(self) -> tuple[str, ...]:
        """Pending tasks whose predecessors are all done."""
        preds = self.problem.predecessors
        return tuple(t for t in self.pending if all(self.is_done(p) for p in preds[t]))

    @cached_property
    def is_goal(self) -> bool:
        """Every task done (asked at every backup through a state's tree node)."""
        return self._done_count == len(self.tasks)

    # -- agent views --------------------------------------------------------------------------
    @cached_property
    def _agent_status(self) -> dict[str, AgentStatus]:
        status = {a.id: AgentStatus.IDLE for a in self.problem.agents}
        for agent, task, *after in self.problem.releases:
            if not self.is_done(task) and all(self.is_done(a) for a in after):
                status[agent] = AgentStatus.UNAVAILABLE
        for _, agent, _ in self.running:
            status[agent] = AgentStatus.BUSY
        return status

    def agent_status(self, agent: str) -> AgentStatus:
        """Idle, busy or unavailable."""
        return self._agent_status[agent]

    @cached_property
    def idle_agents(self) -> tuple[str, ...]:
        """Agents free to take a task now, in problem order."""
        return tuple(a for a, s in self._agent_status.items() if s is AgentStatus.IDLE)

    # -- derived states -----------------------------------------------------------------------
    def with_updates(self, updates: Mapping[str, TaskState], time: int | None = None) -> State:
        """A copy with some task states replaced (and optionally a new time)."""
        tasks = list(self.tasks)
        index = self.problem.task_index
        total = self._tasks_hash
        running = set(self._running_at)
        done = self._done_count
        for task_id, ts in updates.items():
            i = index[task_id]
            old = tasks[i]
            total += hash((i, ts)) - hash((i, old))
            done += (ts.phase is Phase.DONE) - (old.phase is Phase.DONE)
            if ts.phase is Phase.RUNNING:
                running.add(i)
            else:
                running.discard(i)
            tasks[i] = ts
        state = State(self.time if time is None else time, self.problem, tuple(tasks))
        # what the cached properties would give, in as many steps as tasks changed
        state.__dict__["_tasks_hash"] = total & _MASK
        state.__dict__["_running_at"] = tuple(sorted(running))
        state.__dict__["_done_count"] = done
        return state

    def with_problem(self, problem: Problem) -> State:
        """The same task states on a grown problem (new tasks pending)."""
        if problem is self.problem:
            return self
        before = self.problem.tasks
        if problem.tasks[: len(before)] == before:  # grown at the end, as contingencies do
            n = len(before)
            state = State(self.time, problem, self.tasks + (_PENDING,) * (len(problem.tasks) - n))
            total = self._tasks_hash + sum(hash((i, _PENDING)) for i in range(n, len(state.tasks)))
            state.__dict__["_tasks_hash"] = total & _MASK
            state.__dict__["_running_at"] = self._running_at
            state.__dict__["_done_count"] = self._done_count
            return state
        old = {t.id: ts for t, ts in zip(self.problem.tasks, self.tasks, strict=True)}
        return State(self.time, problem, tuple(old.get(t.id, _PENDING) for t in problem.tasks))

    def history(self) -> Iterable[tuple[str, TaskState]]:
        """Started tasks with their states, in problem order."""
        for t, ts in zip(self.problem.tasks, self.tasks, strict=True):
            if ts.phase is not Phase.PENDING:
                yield t.id, ts

    # -- identity -----------------------------------------------------------------------------
    @cached_property
    def _tasks_hash(self) -> int:
        """The task states' part of the hash: a sum over tasks, so that a state derived by
        changing a few tasks (:meth:`with_updates`) updates its parent's in their number
        of steps instead of hashing every task again."""
        return sum(hash(pair) for pair in enumerate(self.tasks)) & _MASK

    @cached_property
    def _hash(self) -> int:
        return hash((self.time, self.problem, self._tasks_hash))

    def __hash__(self) -> int:
        return self._hash

    def __eq__(self, other: object) -> bool:
        if self is other:
            return True
        if not isinstance(other, State):
            return NotImplemented
        return (
            self._hash == other._hash
            and self.time == other.time
            and self.tasks == other.tasks
            and self.problem == other.problem
        )

    def __getstate__(self) -> dict[str, Any]:
        # cached views hold string hashes, which differ between processes: never pickle them
        return {"time": self.time, "problem": self.problem, "tasks": self.tasks}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)

    def __repr__(self) -> str:
        done = sum(ts.phase is Phase.DONE for ts in self.tasks)
        return f"State(t={self.time}, {done}/{len(self.tasks)} done, running={self.running})"
