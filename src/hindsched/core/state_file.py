"""A cell's current state from a file, so ``hindsched plan`` answers for the cell as it is.

```yaml
time: 40
done:                                   # finished tasks; outcome defaults to success
  - {task: frame.place, agent: R1, start: 0, end: 12}
  - {task: battery.insert, agent: R2, start: 8, end: 15, outcome: failure}
running:                                # tasks under way
  - {task: harness.route, agent: H1, start: 20}
```
Completions are replayed in time order through the domain, so a contingency
outcome adds its contingency tasks (which later entries may then name).
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from hindsched.core.config import read_yaml
from hindsched.core.domain import Domain, Outcome
from hindsched.core.errors import InputError, ProblemError
from hindsched.core.model import Problem
from hindsched.core.options import format_validation_error
from hindsched.core.state import SUCCESS, Phase, State, TaskState

__all__ = ["parse_state", "read_state"]


class _In(BaseModel):
    model_config = ConfigDict(extra="forbid")


class _Done(_In):
    task: str
    agent: str
    start: int = Field(ge=0)
    end: int = Field(ge=0)
    outcome: str = SUCCESS


class _Running(_In):
    task: str
    agent: str
    start: int = Field(ge=0)


class _StateIn(_In):
    time: int = Field(ge=0)
    done: list[_Done] = Field(default_factory=list)
    running: list[_Running] = Field(default_factory=list)


def read_state(path: str, problem: Problem, domain: Domain) -> State:
    """Read a state file for ``problem``; inconsistencies name the file and the entry."""
    return parse_state(read_yaml(path), problem, domain, path)


def parse_state(data: Any, problem: Problem, domain: Domain, where: str = "state") -> State:
    """Build the state the file describes (see the module docstring)."""
    if not isinstance(data, dict):
        raise InputError(f"{where}: a state file is a mapping with time, done and running")
    try:
        spec = _StateIn.model_validate(data)
    except ValidationError as err:
        raise InputError(f"{where}: {format_validation_error(err)}") from None
    state = State(spec.time, problem, State.initial(problem).tasks)
    for n, d in sorted(enumerate(spec.done), key=lambda x: (x[1].end, x[0])):
        label = f"{where}: done[{n}] ({d.task})"
        _check(state, d.task, d.agent, d.start, label)
        if not d.start <= d.end <= spec.time:
            raise ProblemError(f"{label}: needs start <= end <= time {spec.time}")
        update = TaskState(Phase.DONE, d.agent, d.start, d.end, d.outcome)
        state = state.with_updates({d.task: update})
        if d.outcome != SUCCESS:
            outcome = Outcome(d.outcome, 1.0, d.end - d.start)
            state = state.with_problem(domain.contingency(state, d.task, d.agent, outcome))
    busy: dict[str, str] = {}
    for n, r in enumerate(spec.running):
        label = f"{where}: running[{n}] ({r.task})"
        _check(state, r.task, r.agent, r.start, label)
        if r.start > spec.time:
            raise ProblemError(f"{label}: starts after time {spec.time}")
        if r.agent in busy:
            raise ProblemError(f"{label}: {r.agent} already runs {busy[r.agent]}")
        busy[r.agent] = r.task
        state = state.with_updates({r.task: TaskState(Phase.RUNNING, r.agent, r.start)})
    return state


def _check(state: State, task: str, agent: str, start: int, label: str) -> None:
    problem = state.problem
    if task not in problem.task_index:
        raise ProblemError(f"{label}: unknown task")
    if state.of(task).phase is not Phase.PENDING:
        raise ProblemError(f"{label}: listed twice")
    if agent not in problem.task(task).durations:
        raise ProblemError(f"{label}: {agent} cannot do it")
    for p in problem.predecessors[task]:
        ps = state.of(p)
        if ps.phase is not Phase.DONE or (ps.end or 0) > start:
            raise ProblemError(f"{label}: starts before its predecessor {p} is done")
