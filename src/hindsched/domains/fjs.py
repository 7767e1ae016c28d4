"""Standard flexible job shop files (``.fjs``, Brandimarte / Hurink format) as problems.

Job ``j``'s operation ``o`` becomes task ``J{j}.O{o}`` and machine ``m`` agent
``M{m}``, all 1-based as in the file; each job is a sequential HTN node and the
jobs run in parallel.
"""

from __future__ import annotations

from pathlib import Path

from hindsched.core.errors import InputError, ProblemError
from hindsched.core.htn import Leaf, Par, Seq
from hindsched.core.model import Agent, Problem, Task

__all__ = ["read_fjs"]


def read_fjs(path: str | Path) -> Problem:
    """Read a ``.fjs`` file; malformed content is an :class:`InputError` naming the line."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as err:
        raise InputError(f"{path}: cannot read: {err}") from None
    lines = [(n, ln.split()) for n, ln in enumerate(text.splitlines(), 1) if ln.strip()]
    if not lines:
        raise InputError(f"{path}: empty .fjs file")
    header_no, header = lines[0]
    if len(header) < 2:
        raise InputError(f"{path}:{header_no}: header must be 'jobs machines [flexibility]'")
    n_jobs, n_machines = (_int(path, header_no, x) for x in header[:2])
    if n_jobs < 1 or n_machines < 1:
        raise InputError(f"{path}:{header_no}: need at least one job and one machine")
    if len(lines) - 1 < n_jobs:
        raise InputError(f"{path}: header says {n_jobs} jobs, file has {len(lines) - 1} job lines")
    agents = tuple(Agent(f"M{m}", "machine") for m in range(1, n_machines + 1))
    tasks: list[Task] = []
    jobs = []
    for j, (line_no, tokens) in enumerate(lines[1 : n_jobs + 1], 1):
        ops = _job(path, line_no, [_int(path, line_no, x) for x in tokens], n_machines)
        ids = []
        for o, durations in enumerate(ops, 1):
            task_id = f"J{j}.O{o}"
            try:
                tasks.append(Task(task_id, durations, kind="operation", attrs={"job": j}))
            except ProblemError as err:
                raise InputError(f"{path}:{line_no}: {err}") from None
            ids.append(Leaf(task_id))
        jobs.append(Seq(tuple(ids)))
    return Problem(path.stem, agents, tuple(tasks), Par(tuple(jobs)))


def _int(path: Path, line_no: int, token: str) -> int:
    try:
        return int(token)
    except ValueError:
        raise InputError(f"{path}:{line_no}: expected an integer, got {token!r}") from None


def _job(path: Path, line_no: int, v: list[int], n_machines: int) -> list[dict[str, int]]:
    if not v or v[0] < 1:
        raise InputError(f"{path}:{line_no}: a job line starts with its operation count (>= 1)")
    ops: list[dict[str, int]] = []
    i = 1
    for o in range(v[0]):
        if i >= len(v):
            raise InputError(f"{path}:{line_no}: operation {o + 1} is missing")
        k = v[i]
        i += 1
        if k < 1 or i + 2 * k > len(v):
            raise InputError(
                f"{path}:{line_no}: operation {o + 1} needs {k} (machine, duration) pairs"
            )
        durations: dict[str, int] = {}
        for _ in range(k):
            m, d = v[i], v[i + 1]
            i += 2
            if not 1 <= m <= n_machines:
                raise InputError(f"{path}:{line_no}: machine {m} outside 1..{n_machines}")
            if d < 0:
                raise InputError(f"{path}:{line_no}: negative duration {d}")
            durations[f"M{m}"] = min(d, durations.get(f"M{m}", d))
        ops.append(durations)
    if i != len(v):
        raise InputError(f"{path}:{line_no}: {len(v) - i} numbers left after the last operation")
    return ops
