"""Schedules to state-action trajectories of decision epochs (paper Alg. 1, ExtractTraj).

The schedule is replayed through the MMDP dynamics: at each epoch the joint
action is the set of scheduled tasks starting then (a no-op when none), and the
next epoch is where the next task ends under the determinized outcomes. A
contingency on the way grows the problem; scheduled contingency tasks (planned
ahead in hindsight) start once they exist.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from hindsched.core.domain import Attempt, Domain, Outcome
from hindsched.core.dynamics import (
    Action,
    Event,
    advance,
    apply_action,
    make_action,
    possible_outcomes,
)
from hindsched.core.errors import InvalidActionError
from hindsched.core.schedule import Assignment, Schedule
from hindsched.core.state import Phase, State

__all__ = ["Step", "Trajectory", "extract_trajectory"]


@dataclass(frozen=True, slots=True)
class Step:
    """One decision epoch: the state, the joint action taken, what ended next, the next state."""

    state: State
    action: Action
    events: tuple[Event, ...]
    next_state: State


@dataclass(frozen=True)
class Trajectory:
    """``[s_0:t+1, a_0:t]``: the steps from a start state to a goal state."""

    start: State
    steps: tuple[Step, ...]

    @property
    def final(self) -> State:
        """The last state (a goal state when the schedule covered every task)."""
        return self.steps[-1].next_state if self.steps else self.start

    @property
    def makespan(self) -> int:
        """Time of the final state."""
        return self.final.time

    @property
    def actions(self) -> tuple[Action, ...]:
        """The joint actions in order."""
        return tuple(s.action for s in self.steps)


def extract_trajectory(
    state: State,
    schedule: Schedule,
    domain: Domain | None = None,
    failing: Iterable[Attempt] = (),
) -> Trajectory:
    """Replay a schedule (times relative to ``state.time``) from ``state`` to the goal.

    Outcomes follow the determinization the schedule was made for: the most
    likely one, except attempts in ``failing``.
    """
    domain = domain or Domain()
    failing = frozenset(failing)
    origin = state.time
    plan = sorted(schedule.assignments, key=lambda a: (a.start, a.agent, a.task))
    steps: list[Step] = []
    current = state
    while not current.is_goal:
        action = _action_at(current, plan, origin)
        started = apply_action(current, action)
        if not started.running:
            raise InvalidActionError(
                f"the schedule leaves the cell stuck at t={current.time}: "
                f"tasks {', '.join(current.ready[:3]) or '(none ready)'} never start"
            )
        planned = {t: _planned(started, domain, t, a, failing) for t, a, _ in started.running}
        nxt, events = advance(started, domain, planned)
        steps.append(Step(current, action, events, nxt))
        current = nxt
    return Trajectory(state, tuple(steps))


def _action_at(state: State, plan: list[Assignment], origin: int) -> Action:
    """Scheduled tasks due by now whose agent is idle and predecessors done."""
    idle = set(state.idle_agents)
    ready = set(state.ready)
    chosen = []
    now = state.time - origin
    for a in plan:
        if a.start > now:
            break
        if a.agent in idle and a.task in ready:
            idle.discard(a.agent)
            ready.discard(a.task)
            chosen.append((a.task, a.agent))
    if not chosen and not state.running:
        # nothing due and nothing running: the schedule waits for nothing; start what is next
        for a in plan:
            if (
                a.agent in idle
                and a.task in ready
                and a.agent in state.problem.task(a.task).durations
            ):
                idle.discard(a.agent)
                ready.discard(a.task)
                chosen.append((a.task, a.agent))
                break
    return make_action(chosen)


def _planned(
    state: State, domain: Domain, task: str, agent: str, failing: frozenset[Attempt]
) -> Outcome:
    ts = state.of(task)
    assert ts.phase is Phase.RUNNING and ts.start is not None
    outcome = domain.planned_outcome(state, task, agent, failing)
    if ts.start + outcome.duration > state.time or outcome.duration == 0:
        return outcome
    options = possible_outcomes(state, domain, task, agent, ts.start)
    return max(options, key=lambda o: (o.probability, o.nominal))
