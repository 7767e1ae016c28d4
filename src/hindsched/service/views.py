"""What the service answers about a cell: its state, its schedule, a decision.

The state has the keys of a ``plan --state`` file. The schedule is the schedule
JSON of ``hindsched solve`` with a phase per assignment: the executed tasks, the
running ones, and the planned rest — the decided action (when the search decided
at this state) started now, then the solver's schedule of the most likely
determinization from there (paper Sec. IV-A). A decision carries the root actions
the search weighed (``Decision.stats["alternatives"]``, the convention the
searches share), else the chosen action alone.
"""

from __future__ import annotations

import json
from typing import TYPE_CHECKING, Any

from hindsched.core.dynamics import apply_action, make_action, possible_outcomes
from hindsched.core.scheduling import determinize
from hindsched.core.search import Decision
from hindsched.core.state import Phase, State

if TYPE_CHECKING:
    from hindsched.service.cells import Cell

__all__ = [
    "can_assign",
    "decision_record",
    "nothing_to_decide",
    "schedule_json",
    "state_json",
]


def state_json(
    cell: Cell, state: State, seq: int, last_decision: dict[str, Any] | None
) -> dict[str, Any]:
    """The cell's state (see :class:`hindsched.service.models.CellState`)."""
    cell_id = cell.id
    done, running = [], []
    for task, ts in state.history():
        if ts.phase is Phase.DONE:
            done.append(
                {"task": task, "agent": ts.agent, "start": ts.start, "end": ts.end}
                | {"outcome": ts.outcome}
            )
        else:
            running.append({"task": task, "agent": ts.agent, "start": ts.start})
    return {
        "id": cell_id,
        "problem": state.problem.name,
        "time": state.time,
        "seq": seq,
        "done": sorted(done, key=lambda d: (d["end"], d["task"])),
        "running": sorted(running, key=lambda r: (r["start"], r["task"])),
        "idle_agents": list(state.idle_agents),
        "ready": list(state.ready),
        "pending": list(state.pending),
        "complete": state.is_goal,
        "search": cell.spec["search"].get("label") or cell.spec["search"]["name"],
        "solver": cell.spec["solver"]["name"],
        "last_decision": last_decision,
    }


def schedule_json(
    cell: Cell, state: State, seq: int, decision: dict[str, Any] | None
) -> dict[str, Any]:
    """Executed, running and planned tasks (see :class:`hindsched.service.models.ScheduleOut`)."""
    original = cell.original_tasks
    problem = state.problem
    rows: list[dict[str, Any]] = []

    def row(task: str, agent: str, start: int, end: int, phase: str, outcome: Any) -> None:
        kind = problem.task(task).kind
        rows.append(
            {"task": task, "agent": agent, "start": start, "end": end, "phase": phase}
            | {"outcome": outcome, "kind": kind, "contingency": task not in original}
        )

    for task, ts in state.history():
        if ts.phase is Phase.DONE:
            row(task, str(ts.agent), int(ts.start or 0), int(ts.end or 0), "done", ts.outcome)
    planned_from = state
    pairs = [(a["task"], a["agent"]) for a in (decision or {}).get("assignments", [])]
    if pairs:
        planned_from = apply_action(state, make_action(pairs))
    decided = {t for t, _ in pairs}
    schedule = cell.schedule_solver.solve(determinize(planned_from, cell.domain))
    by_task = schedule.by_task() if schedule.has_solution else {}
    for task, agent, start in state.running:
        a = by_task.get(task)
        if a is not None:
            end = a.end + state.time
        else:
            best = possible_outcomes(state, cell.domain, task, agent, start)[0]
            end = start + best.duration
        row(task, agent, start, end, "running", None)
    for a in schedule.assignments if schedule.has_solution else ():
        if a.task in decided or state.of(a.task).phase is Phase.PENDING:
            row(a.task, a.agent, a.start + state.time, a.end + state.time, "planned", None)
    makespan = max((r["end"] for r in rows), default=state.time)
    return {
        "problem": problem.name,
        "status": str(schedule.status),
        "makespan": makespan if schedule.has_solution or state.is_goal else None,
        "lower_bound": None if schedule.lower_bound is None else schedule.lower_bound + state.time,
        "solver": schedule.solver,
        "wall_time_s": round(schedule.wall_time_s, 4),
        "time": state.time,
        "seq": seq,
        "agents": [a.id for a in problem.agents],
        "assignments": rows,
    }


def _plain(value: Any) -> Any:
    return json.loads(json.dumps(value, default=str))


def _assignments(pairs: Any) -> list[dict[str, str]]:
    return [{"task": str(t), "agent": str(a)} for t, a in pairs]


def decision_record(
    decision: Decision,
    state: State,
    seq: int,
    budget_s: float | None,
    search_budget_s: float | None = None,
    before_s: float | None = None,
) -> dict:
    """A decision as the service answers it (``Decision.stats["alternatives"]`` by the
    convention the searches share, else the chosen action alone), under the request's
    ``budget_s`` of which the search had ``search_budget_s``, after ``before_s`` of the
    request's own work."""
    stats = dict(decision.stats)
    chosen = _assignments(decision.action)
    expected = decision.expected_makespan
    raw = stats.pop("alternatives", None)
    alternatives = (
        [
            {
                "assignments": _assignments(a["action"]),
                "expected_makespan": a.get("expected_makespan"),
            }
            for a in raw
        ]
        if isinstance(raw, list) and raw
        else [{"assignments": chosen, "expected_makespan": expected}]
    )
    return _plain(
        {
            "seq": seq,
            "time": state.time,
            "assignments": chosen,
            "expected_makespan": expected,
            "alternatives": alternatives,
            "reason": None,
            "budget_s": budget_s,
            "search_budget_s": search_budget_s,
            "before_search_s": None if before_s is None else round(before_s, 4),
            "wall_time_s": round(decision.wall_time_s, 4),
            "stats": stats,
        }
    )


def can_assign(state: State) -> bool:
    """Whether an idle agent could start a ready task (a decision epoch)."""
    idle = set(state.idle_agents)
    return any(a in idle for t in state.ready for a in state.problem.task(t).durations)


def nothing_to_decide(state: State, seq: int, budget_s: float | None) -> dict | None:
    """The answer when no idle agent can start a ready task (no decision epoch), or None."""
    if can_assign(state):
        return None
    done = state.is_goal
    return {
        "seq": seq,
        "time": state.time,
        "assignments": [],
        "expected_makespan": state.time if done else None,
        "alternatives": [],
        "reason": "every task is done"
        if done
        else "no idle agent can start a ready task: wait for the next end",
        "budget_s": budget_s,
        "search_budget_s": None,
        "before_search_s": None,
        "wall_time_s": 0.0,
        "stats": {},
    }
