"""A controller's events applied to an MMDP state (paper Sec. III-C), refusing contradictions.

``start`` puts a pending, ready task on an idle agent able to do it; ``end``
completes a task the agent runs with the nominal outcome, ``fail`` with a
contingency outcome, after which the domain's contingency function F adds its
tasks (:func:`hindsched.core.dynamics.complete`, as the simulator does). The
vocabulary is that of ``plan --state`` files. Time never goes back. Every
check names the event's contradiction in one line; the state is immutable, so a
refused event changes nothing.
"""

from __future__ import annotations

from collections.abc import Sequence

from hindsched.core.domain import Domain, Outcome
from hindsched.core.dynamics import Event, complete
from hindsched.core.errors import HindschedError
from hindsched.core.state import SUCCESS, AgentStatus, Phase, State, TaskState
from hindsched.service.models import EventIn

__all__ = ["EventRefused", "apply_event", "replay"]

FAILURE = "failure"


class EventRefused(HindschedError):
    """An event the cell cannot take; ``status`` is the HTTP status that says why."""

    def __init__(self, message: str, status: int = 409) -> None:
        super().__init__(message)
        self.status = status


def apply_event(state: State, event: EventIn, domain: Domain) -> State:
    """The state after ``event``; :class:`EventRefused` if it contradicts ``state``."""
    problem = state.problem
    if event.task not in problem.task_index:
        raise EventRefused(f"unknown task {event.task}", 422)
    if event.agent not in problem.agent_index:
        raise EventRefused(f"unknown agent {event.agent}", 422)
    if event.time < state.time:
        raise EventRefused(f"{event.type} at {event.time} is before the cell's time {state.time}")
    if event.type == "start":
        return _start(state, event)
    return _finish(state, event, domain)


def _start(state: State, e: EventIn) -> State:
    problem = state.problem
    if e.agent not in problem.task(e.task).durations:
        raise EventRefused(f"{e.agent} cannot do {e.task}", 422)
    ts = state.of(e.task)
    if ts.phase is not Phase.PENDING:
        what = "runs on " + str(ts.agent) if ts.phase is Phase.RUNNING else "is done"
        raise EventRefused(f"{e.task} already {what}")
    at = state.with_updates({}, time=e.time)
    waiting = [p for p in problem.predecessors[e.task] if not at.is_done(p)]
    if waiting:
        raise EventRefused(f"{e.task} starts before its predecessor {waiting[0]} has ended")
    status = at.agent_status(e.agent)
    if status is AgentStatus.BUSY:
        busy = next(t for t, a, _ in at.running if a == e.agent)
        raise EventRefused(f"{e.agent} already runs {busy}")
    if status is AgentStatus.UNAVAILABLE:
        until = [r[1] for r in problem.releases if r[0] == e.agent and not at.is_done(r[1])]
        raise EventRefused(f"{e.agent} is down until {until[0] if until else '?'} has ended")
    return at.with_updates({e.task: TaskState(Phase.RUNNING, e.agent, e.time)})


def _finish(state: State, e: EventIn, domain: Domain) -> State:
    ts = state.of(e.task)
    if ts.phase is not Phase.RUNNING:
        what = "is done" if ts.phase is Phase.DONE else "has not started"
        raise EventRefused(f"{e.task} {what}: it cannot {e.type}")
    if ts.agent != e.agent:
        raise EventRefused(f"{e.task} runs on {ts.agent}, not {e.agent}")
    assert ts.start is not None
    if e.time < ts.start:
        raise EventRefused(f"{e.task} ends at {e.time}, before it started at {ts.start}")
    duration = e.time - ts.start
    if e.type == "end":
        if e.failed is not None:
            raise EventRefused("'failed' belongs to a fail event", 422)
        outcome = Outcome(SUCCESS, 1.0, duration)
    else:
        outcome = _failure(state, e, domain, duration)
    return complete(state, domain, e.time, [Event(e.task, e.agent, outcome)])


def _failure(state: State, e: EventIn, domain: Domain, duration: int) -> Outcome:
    """The domain's contingency outcome this fail names (by its failed tasks if several)."""
    options = [o for o in domain.outcomes(state, e.task, e.agent) if not o.nominal]
    if e.failed is not None:
        wanted = set(e.failed)
        options = [o for o in options if set(o.detail) == wanted]
        if not options:
            raise EventRefused(
                f"{e.task} has no contingency in which exactly {sorted(wanted)} failed", 422
            )
    if not options:
        # a failure the domain does not model: F decides what follows, as for a state file
        return Outcome(FAILURE, 1.0, duration)
    if len(options) > 1:
        raise EventRefused(
            f"{e.task} can fail in {len(options)} ways: name the failed tasks in 'failed'", 422
        )
    o = options[0]
    return Outcome(o.label, 1.0, duration, o.detail)


def replay(state: State, events: Sequence[EventIn], domain: Domain) -> State:
    """The state after every event in order (stored events were all accepted once)."""
    for event in events:
        state = apply_event(state, event, domain)
    return state
