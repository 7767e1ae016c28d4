"""MMDP dynamics: applying joint actions and advancing to the next decision epoch.

The next epoch is the earliest end among running tasks. A running task's end
depends on its outcome (an incapacitating failure ends early); outcomes that
would already have ended by the state's time are ruled out and the rest
renormalised. Completing a task with a contingency outcome applies the domain's
contingency function F.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from hindsched.core.domain import Domain, Outcome
from hindsched.core.errors import InvalidActionError
from hindsched.core.state import AgentStatus, Phase, State, TaskState

__all__ = [
    "Action",
    "Event",
    "Transition",
    "advance",
    "apply_action",
    "check_action",
    "complete",
    "make_action",
    "possible_outcomes",
    "transitions",
]

Action = tuple[tuple[str, str], ...]
"""A joint action: ``(task, agent)`` assignments, sorted by agent; ``()`` is a no-op."""


def make_action(pairs: Iterable[tuple[str, str]]) -> Action:
    """The canonical form of a set of assignments."""
    return tuple(sorted(((t, a) for t, a in pairs), key=lambda p: (p[1], p[0])))


@dataclass(frozen=True, slots=True)
class Event:
    """A task that ended at an epoch, with its outcome."""

    task: str
    agent: str
    outcome: Outcome


@dataclass(frozen=True, slots=True)
class Transition:
    """One possible next epoch: its probability, the tasks that ended, the state."""

    probability: float
    events: tuple[Event, ...]
    state: State


def check_action(state: State, action: Action) -> None:
    """Raise :class:`InvalidActionError` naming the first assignment the state forbids."""
    agents: set[str] = set()
    tasks: set[str] = set()
    ready = set(state.ready)
    problem = state.problem
    for task, agent in action:
        if task not in problem.task_index:
            raise InvalidActionError(f"action assigns unknown task {task}")
        if agent not in problem.agent_index:
            raise InvalidActionError(f"action assigns unknown agent {agent}")
        if agent in agents:
            raise InvalidActionError(f"action assigns agent {agent} twice")
        if task in tasks:
            raise InvalidActionError(f"action assigns task {task} twice")
        agents.add(agent)
        tasks.add(task)
        status = state.agent_status(agent)
        if status is AgentStatus.BUSY:
            raise InvalidActionError(f"action assigns busy agent {agent} to {task}")
        if status is AgentStatus.UNAVAILABLE:
            raise InvalidActionError(f"action assigns unavailable agent {agent} to {task}")
        if agent not in problem.task(task).durations:
            raise InvalidActionError(f"action assigns {task} to {agent}, who cannot do it")
        phase = state.of(task).phase
        if phase is not Phase.PENDING:
            raise InvalidActionError(
                f"action assigns {task}, which is already {phase.name.lower()}"
            )
        if task not in ready:
            waiting = [p for p in problem.predecessors[task] if not state.is_done(p)]
            raise InvalidActionError(f"action assigns {task} before its predecessor {waiting[0]}")


def apply_action(state: State, action: Action, check: bool = True) -> State:
    """The state with the action's tasks started now."""
    if check:
        check_action(state, action)
    if not action:
        return state
    updates = {t: TaskState(Phase.RUNNING, a, state.time) for t, a in action}
    return state.with_updates(updates)


def possible_outcomes(
    state: State, domain: Domain, task: str, agent: str, start: int
) -> list[Outcome]:
    """Outcomes a running task can still have at ``state.time``, renormalised."""
    options = [
        o for o in domain.outcomes(state, task, agent) if _can_end(start, o.duration, state.time)
    ]
    if not options:
        # every modelled outcome should have ended already; keep the longest
        longest = max(domain.outcomes(state, task, agent), key=lambda o: o.duration)
        return [Outcome(longest.label, 1.0, state.time - start, longest.detail)]
    total = math.fsum(o.probability for o in options)
    if total <= 0.0:
        return [Outcome(o.label, 1.0 / len(options), o.duration, o.detail) for o in options]
    if abs(total - 1.0) < 1e-12:
        return options
    return [Outcome(o.label, o.probability / total, o.duration, o.detail) for o in options]


def _can_end(start: int, duration: int, now: int) -> bool:
    """Whether a task started at ``start`` may still end after ``duration``, seen at ``now``:
    ending at ``now`` would have ended it already, except for a zero-length task just begun."""
    return start + duration > now or (duration == 0 and start == now)


def complete(state: State, domain: Domain, time: int, finished: Iterable[Event]) -> State:
    """The state at ``time`` after the given tasks ended; contingencies applied in task order."""
    events = sorted(finished, key=lambda e: e.task)
    updates = {
        e.task: TaskState(Phase.DONE, e.agent, state.of(e.task).start, time, e.outcome.label)
        for e in events
    }
    current = state.with_updates(updates, time=time)
    for e in events:
        if not e.outcome.nominal:
            current = current.with_problem(domain.contingency(current, e.task, e.agent, e.outcome))
    return current


def advance(
    state: State, domain: Domain, planned: Mapping[str, Outcome]
) -> tuple[State, tuple[Event, ...]]:
    """Move to the next epoch given each running task's outcome (``planned[task]``)."""
    running = state.running
    if not running:
        raise InvalidActionError(
            f"no task is running at t={state.time} and nothing was started: the cell is stuck"
        )
    ends = {t: start + planned[t].duration for t, _, start in running}
    t_next = min(ends.values())
    if t_next < state.time:
        raise InvalidActionError(f"a planned outcome ends at {t_next}, before t={state.time}")
    events = tuple(Event(t, a, planned[t]) for t, a, _ in running if ends[t] == t_next)
    return complete(state, domain, t_next, events), events


def transitions(state: State, domain: Domain) -> list[Transition]:
    """The distribution over next epochs, most likely first (T(s, a, s') of the MMDP)."""
    running = state.running
    if not running:
        raise InvalidActionError(f"no task is running at t={state.time}: no transition")
    options = [possible_outcomes(state, domain, t, a, s) for t, a, s in running]
    grouped: dict[tuple[int, tuple[Event, ...]], float] = {}
    for combo in itertools.product(*options):
        ends = [s + o.duration for (_, _, s), o in zip(running, combo, strict=True)]
        t_next = min(ends)
        events = tuple(
            Event(t, a, o)
            for (t, a, _), o, e in zip(running, combo, ends, strict=True)
            if e == t_next
        )
        key = (t_next, _canon(events))
        grouped[key] = grouped.get(key, 0.0) + math.prod(o.probability for o in combo)
    result = [
        Transition(p, events, complete(state, domain, t_next, events))
        for (t_next, events), p in grouped.items()
    ]
    result.sort(key=lambda tr: (-tr.probability, tr.state.time))
    return result


def _canon(events: tuple[Event, ...]) -> tuple[Event, ...]:
    # the probability of an event depends on the other tasks; identity does not
    return tuple(
        Event(e.task, e.agent, Outcome(e.outcome.label, 1.0, e.outcome.duration, e.outcome.detail))
        for e in sorted(events, key=lambda e: e.task)
    )
