"""Exact expected makespans of tiny MMDPs by exhaustive expectimax: the independent route
to the best action of a state (every joint action, every outcome, optimal play after)."""

from __future__ import annotations

import itertools
import math

from hindsched.core.domain import Domain
from hindsched.core.dynamics import Action, apply_action, make_action, transitions
from hindsched.core.state import State
from searches.toy import Stall

SMALL_CELL = {
    "regime": "paper",
    "subassemblies": 2,
    "subassembly_tasks": 2,
    "external_tasks": 1,
    "robots": 2,
    "human_only": 1,
    "failable": 2,
    "redo_can_fail": False,
}
"""Options of an 8-task incapacitated cell whose MMDP is finite and small enough for
:class:`Expectimax` on whole states (a few seconds)."""


class SafeRedoStall(Stall):
    """``toy-stall`` with redos that cannot fail, so the MMDP is finite."""

    name = "toy-stall-safe-redo"

    def contingency(self, state, task, agent, outcome):
        problem = super().contingency(state, task, agent, outcome)
        redo = problem.task(f"{task}/redo")
        safe = redo.__class__(redo.id, redo.durations, {}, kind=redo.kind, attrs=redo.attrs)
        return problem.replace(tasks=tuple(safe if t.id == redo.id else t for t in problem.tasks))


def joint_actions(state: State) -> list[Action]:
    """Every joint action of the idle agents (each takes a distinct ready task or waits)
    that leaves something running."""
    problem = state.problem
    agents = [a for a in state.idle_agents]
    per_agent = [
        [None, *(t for t in state.ready if a in problem.task(t).durations)] for a in agents
    ]
    found = []
    for combo in itertools.product(*per_agent):
        tasks = [t for t in combo if t is not None]
        if len(tasks) != len(set(tasks)):
            continue
        action = make_action((t, a) for t, a in zip(combo, agents, strict=True) if t is not None)
        if not action and not state.running:
            continue
        found.append(action)
    return found


class Expectimax:
    """Optimal expected makespans, memoised on states."""

    def __init__(self, domain: Domain) -> None:
        self.domain = domain
        self._memo: dict[State, float] = {}

    def value(self, state: State) -> float:
        """The optimal expected makespan from ``state``."""
        if state.is_goal:
            return float(state.time)
        cached = self._memo.get(state)
        if cached is None:
            if not any(state.idle_agents) or not joint_actions(state):
                cached = self._expect(state)
            else:
                cached = min(self.q_values(state).values())
            self._memo[state] = cached
        return cached

    def q_values(self, state: State) -> dict[Action, float]:
        """The optimal expected makespan after each joint action of ``state``."""
        return {a: self._expect(apply_action(state, a)) for a in joint_actions(state)}

    def _expect(self, started: State) -> float:
        if not started.running:
            return math.inf
        return math.fsum(
            tr.probability * self.value(tr.state) for tr in transitions(started, self.domain)
        )
