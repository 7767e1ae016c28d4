"""Request and response bodies of the planning service.

Where the CLI has a file format, the body is its model: a cell's problem is a
problem file (:mod:`hindsched.core.problem_file`), plugins are named as in a run
configuration (:class:`hindsched.core.config.PluginSpec`), and a cell's state
has the keys of a ``plan --state`` file (:mod:`hindsched.core.state_file`), so
what ``GET /cells/{id}`` returns can be saved and planned from on the command line.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from hindsched.core.config import PluginSpec
from hindsched.core.problem_file import _ProblemIn
from hindsched.core.state_file import _StateIn

__all__ = [
    "Alternative",
    "AssignmentOut",
    "CellCreate",
    "CellCreated",
    "CellState",
    "CellSummary",
    "ErrorOut",
    "EventIn",
    "EventOut",
    "NextAction",
    "ProblemFile",
    "ScheduleOut",
    "ScheduledTask",
]


class _In(BaseModel):
    model_config = ConfigDict(extra="forbid")


class ErrorOut(BaseModel):
    """A refused request: why, in one line."""

    detail: str = Field(description="what is wrong, in one line")


class ProblemFile(_ProblemIn):
    """A problem file's content (agents, tasks, htn, releases), as ``hindsched solve`` reads it."""


class CellCreate(_In):
    """A new cell: a problem and/or a domain generating one; search and solver in the run
    configuration's vocabulary. What is left out comes from the served configuration."""

    problem: ProblemFile | None = Field(
        default=None, description="the cell's problem (a problem file as JSON)"
    )
    domain: PluginSpec | None = Field(
        default=None,
        description="a domain plugin and its options: generates the problem when none is given, "
        "and gives the transitions and contingencies (default: the generic domain)",
    )
    search: PluginSpec | None = Field(
        default=None, description="the search and its options (default: the config's first)"
    )
    solver: PluginSpec | None = Field(
        default=None, description="the low-level solver and its options (default: the config's)"
    )
    seed: int = Field(default=0, ge=0, description="seed the search is reset with")


class CellCreated(BaseModel):
    """The id of a new cell."""

    id: int = Field(description="the cell's id, for every other request")


class EventIn(_In):
    """Something that happened in the cell, as a ``plan --state`` file records it: a task
    started, ended, or ended in a contingency (``fail``) at an integer time."""

    type: Literal["start", "end", "fail"] = Field(description="what happened")
    task: str = Field(description="task id (contingency tasks included, once they exist)")
    agent: str = Field(description="agent id")
    time: int = Field(ge=0, description="when, in the problem's time unit")
    failed: list[str] | None = Field(
        default=None,
        description="for a fail with several possible contingencies (a failed test): the "
        "tasks it revealed as failed",
    )


class EventOut(BaseModel):
    """An acknowledged event: stored, and the cell's state moved on."""

    cell: int = Field(description="the cell's id")
    seq: int = Field(description="how many events the cell has now")
    time: int = Field(description="the cell's time after the event")
    added_tasks: list[str] = Field(description="contingency tasks the event added")


class CellState(_StateIn):
    """The cell as it stands: ``time``, ``done`` and ``running`` are a ``plan --state`` file."""

    model_config = ConfigDict(extra="forbid")
    id: int = Field(description="the cell's id")
    problem: str = Field(description="the problem's name")
    seq: int = Field(description="events so far")
    idle_agents: list[str] = Field(description="agents free to start a task now")
    ready: list[str] = Field(description="pending tasks whose predecessors are done")
    pending: list[str] = Field(description="tasks not started yet")
    complete: bool = Field(description="whether every task is done")
    search: str = Field(description="the cell's search")
    solver: str = Field(description="the cell's solver")
    last_decision: NextAction | None = Field(
        default=None, description="the latest joint action the search chose"
    )


class CellSummary(BaseModel):
    """One line of the cell list."""

    id: int
    problem: str
    seq: int
    created: str


class AssignmentOut(BaseModel):
    """Agent ``agent`` starts ``task`` now."""

    task: str
    agent: str


class Alternative(BaseModel):
    """A root joint action the search weighed, with the makespan it expected of it."""

    assignments: list[AssignmentOut]
    expected_makespan: float | None


class NextAction(BaseModel):
    """The joint action to start now and what the search expects."""

    cell: int = Field(description="the cell's id")
    seq: int = Field(description="the events the decision saw (the state it answers for)")
    time: int = Field(description="the cell's time")
    assignments: list[AssignmentOut] = Field(description="the joint action: start these now")
    expected_makespan: float | None = Field(description="expected makespan (absolute time)")
    alternatives: list[Alternative] = Field(
        description="the root actions the search weighed, best first (the chosen one alone "
        "when the search does not report them)"
    )
    reason: str | None = Field(
        default=None, description="why there is nothing to start, when there is nothing"
    )
    budget_s: float | None = Field(
        description="the request's wall-clock budget, counted from its arrival to the reply"
    )
    search_budget_s: float | None = Field(
        default=None,
        description="what the search had of it (max_time_s): budget_s less the request's "
        "time before the search and the measured allowance for the work after it",
    )
    before_search_s: float | None = Field(
        default=None,
        description="the request's time from its arrival to its search's start (waiting "
        "for the cell, storing the previous snapshot)",
    )
    wall_time_s: float = Field(description="planning time")
    stats: dict[str, Any] = Field(description="the search's statistics")


class ScheduledTask(BaseModel):
    """One bar of the Gantt chart."""

    task: str
    agent: str
    start: int
    end: int
    phase: Literal["done", "running", "planned"]
    outcome: str | None = Field(description="a done task's outcome label")
    kind: str = Field(description="the task's kind")
    contingency: bool = Field(description="whether a contingency added the task")


class ScheduleOut(BaseModel):
    """The executed and planned schedule: the schedule JSON of ``hindsched solve``, each
    assignment with its phase. Planned = the decided action (when the search decided at
    this state) and the solver's schedule of the most likely rest (paper Sec. IV-A)."""

    problem: str
    status: str = Field(description="the planned part's solver status")
    makespan: int | None
    lower_bound: int | None
    solver: str
    wall_time_s: float
    time: int
    seq: int
    agents: list[str]
    assignments: list[ScheduledTask]


CellState.model_rebuild()
