"""What the service tests share: the served config, the server as a process
(:class:`hindsched.service.process.ServerProcess`), checkers and comparisons.

Cells are driven like a cell controller by :class:`hindsched.service.client.CellDriver`
(``Driver`` here), through the test client or over loopback with the package's client.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from hindsched.core.domain import Domain
from hindsched.core.dynamics import apply_action, check_action, make_action
from hindsched.core.plugins import get_plugin
from hindsched.core.problem_file import read_problem
from hindsched.core.schedule import Assignment, Schedule, Status, check_schedule
from hindsched.core.scheduling import determinize
from hindsched.core.search import WALL_CLOCK_STATS
from hindsched.core.simulator import RunResult, check_execution
from hindsched.core.state import State
from hindsched.service.client import CellDriver as Driver
from hindsched.service.process import ServerProcess as Server

ROOT = Path(__file__).resolve().parents[2]
CELL = ROOT / "examples" / "cell.yaml"

CONFIG = """\
problem: CELL
solver: {name: cpsat, time_limit_s: 5, workers: 1, max_deterministic_time: 0.3}
searches:
  - {name: ho, exploration_calls: 2, exploitation_calls: 4}
"""


def write_config(tmp_path: Path, text: str = CONFIG) -> Path:
    """A run config in ``tmp_path`` naming the bundled example cell."""
    path = tmp_path / "serve.yaml"
    path.write_text(text.replace("CELL", str(CELL)))
    return path


def check_planned(schedule: dict[str, Any], state: State, domain: Domain) -> list[str]:
    """The checker's verdict on the running and planned part of a ``/schedule`` answer, as a
    schedule of the determinized problem from ``state`` with the planned first moves started."""
    t0 = schedule["time"]
    rows = [r for r in schedule["assignments"] if r["phase"] != "done"]
    first = [(r["task"], r["agent"]) for r in rows if r["phase"] == "planned" and r["start"] == t0]
    started = {t for t, _ in first}
    decided = [(t, a) for t, a in first if state.of(t).phase.name == "PENDING" and t in started]
    s = apply_action(state, make_action(decided)) if decided else state
    assignments = [Assignment(r["task"], r["agent"], r["start"] - t0, r["end"] - t0) for r in rows]
    sched = Schedule.from_assignments(Status.FEASIBLE, assignments)
    return check_schedule(determinize(s, domain), sched)


def check_first_answer(client: Any, cell: int, answer: dict[str, Any]) -> None:
    """A first ``next`` answer of a cell of the example problem is a valid action there,
    and the cell's planned schedule passes the checker (raises or asserts otherwise)."""
    state = State.initial(read_problem(CELL))
    pairs = [(a["task"], a["agent"]) for a in answer["assignments"]]
    check_action(state, make_action(pairs))
    schedule = client.get(f"/cells/{cell}/schedule").json()
    assert check_planned(schedule, state, Domain()) == []


def plugin(kind: str, spec: dict[str, Any]) -> Any:
    """The plugin a run-config mapping (``{"name": ..., options}``) names."""
    return get_plugin(kind, spec["name"])({k: v for k, v in spec.items() if k != "name"})


def executed(run: RunResult) -> list[tuple[str, str, int, int]]:
    """A run's executed tasks as (task, agent, start, end), in order."""
    return [(e.task, e.agent, e.start, e.end) for e in run.schedule]


def assert_same_decision(got: dict[str, Any], expected: dict[str, Any]) -> None:
    """Two ``next`` answers decide alike: the action, its expected makespan and the search's
    stats but its wall clock (``WALL_CLOCK_STATS``)."""
    assert got["assignments"] == expected["assignments"]
    assert got["expected_makespan"] == expected["expected_makespan"]
    assert {k: v for k, v in got["stats"].items() if k not in WALL_CLOCK_STATS} == {
        k: v for k, v in expected["stats"].items() if k not in WALL_CLOCK_STATS
    }


__all__ = [
    "CELL",
    "CONFIG",
    "ROOT",
    "Driver",
    "Server",
    "assert_same_decision",
    "check_execution",
    "check_first_answer",
    "check_planned",
    "executed",
    "plugin",
    "write_config",
]
