"""The project's problem file (YAML, or JSON) to and from :class:`Problem`.

```yaml
name: example
agents:
  - {id: R1, kind: robot}
  - {id: H1, kind: human}
tasks:
  - {id: A1.S1.T1, durations: {R1: 12, H1: 18}, failure: {R1: 0.15}}
  - {id: A1.S1.T2, durations: {R1: 10}}
htn: {seq: [A1.S1.T1, A1.S1.T2]}   # a node is a task id, {seq: [nodes]} or {par: [nodes]}
```
Optional per task: ``kind`` and ``attrs`` (free-form, for domains). Optional at
the top: ``releases`` (``[[agent, task], ...]``: the agent may start nothing until
the task has ended; ``[agent, task, after]``: only from the end of ``after`` on).
Without ``htn`` all tasks are in parallel.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ConfigDict, Field, StrictInt, ValidationError

from hindsched.core.config import read_yaml
from hindsched.core.errors import InputError, ProblemError
from hindsched.core.htn import Leaf, Par, dump_htn, parse_htn
from hindsched.core.model import Agent, Problem, Task
from hindsched.core.options import format_validation_error

__all__ = ["dump_problem", "parse_problem", "read_problem", "write_atomic", "write_problem"]


class _In(BaseModel):
    model_config = ConfigDict(extra="forbid")


class _AgentIn(_In):
    id: str
    kind: str = "robot"


class _TaskIn(_In):
    id: str
    durations: dict[str, StrictInt]
    failure: dict[str, float] = Field(default_factory=dict)
    kind: str = "task"
    attrs: dict[str, Any] = Field(default_factory=dict)


class _ProblemIn(_In):
    name: str | None = None
    agents: list[_AgentIn]
    tasks: list[_TaskIn]
    htn: Any = None
    releases: list[list[str]] = Field(default_factory=list)


def parse_problem(data: Any, where: str = "problem", default_name: str = "problem") -> Problem:
    """Build a problem from its parsed file form; errors name ``where`` and the key."""
    if not isinstance(data, dict):
        raise ProblemError(f"{where}: a problem file is a mapping with agents, tasks and htn")
    try:
        spec = _ProblemIn.model_validate(data)
    except ValidationError as err:
        raise ProblemError(f"{where}: {format_validation_error(err)}") from None
    for n, t in enumerate(spec.tasks):
        for agent, d in t.durations.items():
            if d <= 0:
                raise ProblemError(
                    f"{where}: tasks[{n}] ({t.id}): duration for {agent} must be positive, got {d}"
                )
    try:
        agents = [Agent(a.id, a.kind) for a in spec.agents]
        tasks = [Task(t.id, t.durations, t.failure, t.kind, _hashable(t.attrs)) for t in spec.tasks]
        htn = Par(tuple(Leaf(t.id) for t in tasks)) if spec.htn is None else parse_htn(spec.htn)
        return Problem(
            spec.name or default_name,
            tuple(agents),
            tuple(tasks),
            htn,
            tuple(tuple(r) for r in spec.releases),
        )
    except ProblemError as err:
        raise ProblemError(f"{where}: {err}") from None


def read_problem(path: str | Path) -> Problem:
    """Read a problem file (``.yaml``, ``.yml`` or ``.json``)."""
    path = Path(path)
    if path.suffix.lower() == ".json":
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise InputError(f"{path}: no such file") from None
        except (OSError, UnicodeDecodeError) as err:
            raise InputError(f"{path}: cannot read: {err}") from None
        except json.JSONDecodeError as err:
            raise InputError(f"{path}:{err.lineno}: malformed JSON: {err.msg}") from None
    else:
        data = read_yaml(path)
    return parse_problem(data, str(path), default_name=path.stem)


def dump_problem(problem: Problem) -> dict[str, Any]:
    """The file form of a problem."""
    tasks = []
    for t in problem.tasks:
        row: dict[str, Any] = {"id": t.id, "durations": dict(t.durations)}
        if t.failure:
            row["failure"] = {a: round(float(p), 6) for a, p in t.failure.items()}
        if t.kind != "task":
            row["kind"] = t.kind
        if t.attrs:
            row["attrs"] = _plain(dict(t.attrs))
        tasks.append(row)
    out: dict[str, Any] = {
        "name": problem.name,
        "agents": [{"id": a.id, "kind": a.kind} for a in problem.agents],
        "tasks": tasks,
        "htn": dump_htn(problem.htn),
    }
    if problem.releases:
        out["releases"] = [list(r) for r in problem.releases]
    return out


def write_problem(problem: Problem, path: str | Path) -> None:
    """Write a problem file (JSON if the name ends in ``.json``, else YAML), atomically."""
    path = Path(path)
    data = dump_problem(problem)
    if path.suffix.lower() == ".json":
        text = json.dumps(data, indent=2) + "\n"
    else:
        text = yaml.safe_dump(data, sort_keys=False, default_flow_style=None, width=100)
    write_atomic(path, text)


def write_atomic(path: str | Path, text: str) -> None:
    """Write ``text`` to ``path`` so that readers never see half a file."""
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except OSError as err:
        raise InputError(f"{path}: cannot write: {err.strerror or err}") from None


def _hashable(value: Any) -> Any:
    if isinstance(value, dict):
        return tuple(sorted((str(k), _hashable(v)) for k, v in value.items()))
    if isinstance(value, list | tuple):
        return tuple(_hashable(v) for v in value)
    return value


def _plain(value: Any) -> Any:
    if isinstance(value, tuple):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    return value
