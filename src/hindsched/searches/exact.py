"""``exact``: the optimal policy of the MMDP, by exhaustive expectimax (small cells only).

Every search here acts without knowing the draws, in the same decision model (the
simulator's: decisions at the epochs where a task ends, a joint action for the idle
agents, waiting included). ``exact`` computes the policy that minimises the expected
makespan over that model, with no approximation: the value of a state is the minimum,
over every joint action that leaves something running, of the expectation over every
next epoch (``transitions``) of the value there. It uses no solver. What it is for:

- a **policy bound**: no non-clairvoyant search can beat its expected makespan, so the
  share of the room it captures (:mod:`hindsched.experiments.room`) is the most any
  search can capture on that cell; the clairvoyant bound is lower, out of reach of any
  policy that does not know the draws;
- a reference for the other searches on cells small enough for it (about 15 tasks and
  four agents in the built-in domains; ``max_states`` stops it on larger ones with a
  one-line error). The MMDP must be finite: a domain whose redos can fail again nests
  contingencies without end, and ``max_epochs`` stops it (incapacitated: ``redo_can_fail:
  false``).

Values are kept by a state's *future key*: its problem, each done task's outcome (and
agent, if the domain's ``done_agents_matter``), each running task's agent and how long it
has run. Two states with the same key have the same future up to a shift in time, so the
value kept is the expected time still to go. This assumes, as every built-in domain does,
that outcomes and contingencies depend on the problem and on which tasks are done or
running and how, not on when a done task ran. Values depend on the problem alone, not on
what a run learnt, so they are kept between runs on the same domain and options, in this
process (at most :data:`_KEPT_TABLES` domains' tables and ``max_states`` values in all: the
oldest tables are dropped first, so a long-lived process such as the service stays bounded).

Each decision's stats: ``expected_makespan`` (exact), ``states`` (values kept),
``new_states`` (computed for this decision).
"""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Hashable, Iterator

from pydantic import Field

from hindsched.core.domain import Domain
from hindsched.core.dynamics import Action, apply_action, transitions
from hindsched.core.errors import ProblemError
from hindsched.core.options import PluginOptions
from hindsched.core.search import Decision, Search
from hindsched.core.solver import Solver
from hindsched.core.state import Phase, State

__all__ = ["Exact", "ExactOptions", "joint_actions"]

_TIE = 1e-9
"""Values within this of the best count as equal; the first such action is chosen."""

_KEPT_TABLES = 8
_TABLES: dict[tuple[str, str], dict[Hashable, float]] = {}
"""Tables of values by domain name and options, kept between runs (oldest dropped first)."""


class ExactOptions(PluginOptions):
    """Options of the exact search."""

    max_states: int = Field(
        default=2_000_000,
        ge=1,
        description="values kept at most; a cell that needs more is refused with an error",
    )
    max_epochs: int = Field(
        default=200,
        ge=1,
        le=2000,
        description="decision epochs ahead at most; deeper is refused with an error (an "
        "infinite MMDP: contingencies that can nest without end)",
    )


class Exact(Search):
    """The optimal non-anticipative policy, by expectimax over every action and outcome."""

    name = "exact"
    Options = ExactOptions
    options: ExactOptions

    def __init__(self, options: ExactOptions | dict | None = None) -> None:
        super().__init__(options)
        self._togo: dict[Hashable, float] = {}
        self._depth = 0

    def decide(self, state: State, domain: Domain, solver: Solver) -> Decision:
        self._togo = _table(domain, self.options.max_states)
        before = len(self._togo)
        self._depth = 0
        limit = sys.getrecursionlimit()
        sys.setrecursionlimit(max(limit, 4 * self.options.max_epochs + 1000))  # 3 frames an epoch
        try:
            action, togo = self._best(state, domain)
        finally:
            sys.setrecursionlimit(limit)
        return Decision(
            action,
            expected_makespan=state.time + togo,
            stats={
                "expected_makespan": state.time + togo,
                "states": len(self._togo),
                "new_states": len(self._togo) - before,
            },
        )

    # -- expectimax ---------------------------------------------------------------------------
    def _best(self, state: State, domain: Domain) -> tuple[Action, float]:
        """The best joint action now and the expected time still to go after it."""
        best: tuple[Action, float] | None = None
        for action in joint_actions(state):
            after = apply_action(state, action, check=False)
            if not after.running:
                continue
            value = math.fsum(
                tr.probability * (tr.state.time - state.time + self._value(tr.state, domain))
                for tr in transitions(after, domain)
            )
            if best is None or value < best[1] - _TIE:
                best = (action, value)
        if best is None:
            raise ProblemError(
                f"exact: at t={state.time} no action starts anything and nothing runs"
            )
        return best

    def _value(self, state: State, domain: Domain) -> float:
        """The expected time from ``state`` to the end under the optimal policy."""
        if state.is_goal:
            return 0.0
        key = future_key(state, domain)
        value = self._togo.get(key)
        if value is None:
            if self._depth >= self.options.max_epochs:
                raise ProblemError(
                    f"exact: more than {self.options.max_epochs} decision epochs ahead of "
                    f"t={state.time} (problem {state.problem.name}): contingencies that nest "
                    "without end (a redo that can fail again) make the MMDP infinite; the "
                    "exact search needs a finite one"
                )
            if len(self._togo) >= self.options.max_states:
                self._togo.clear()
                raise ProblemError(
                    f"exact: the cell needs more than {self.options.max_states} states "
                    f"(problem {state.problem.name}, {len(state.problem.tasks)} tasks); "
                    "the exact search is for small cells, or raise max_states"
                )
            self._depth += 1
            try:
                value = self._togo[key] = self._best(state, domain)[1]
            finally:
                self._depth -= 1
        return value


def _table(domain: Domain, max_states: int) -> dict[Hashable, float]:
    """The domain's table of values, the newest; older tables dropped while there are more
    than :data:`_KEPT_TABLES` or more than ``max_states`` values in all."""
    key = (domain.name, json.dumps(domain.options.model_dump(mode="json"), sort_keys=True))
    table = _TABLES.pop(key, None)
    if table is None:
        table = {}
    while _TABLES and (
        len(_TABLES) >= _KEPT_TABLES
        or len(table) + sum(len(t) for t in _TABLES.values()) > max_states
    ):
        del _TABLES[next(iter(_TABLES))]
    _TABLES[key] = table  # the newest last
    return table


def future_key(state: State, domain: Domain) -> Hashable:
    """What a state's future depends on (see the module docstring), not its absolute time."""
    now = state.time
    agents = domain.done_agents_matter
    running, done = Phase.RUNNING, Phase.DONE
    parts = []
    for ts in state.tasks:
        if ts.phase is running:
            parts.append((ts.agent, now - ts.start))  # type: ignore[operator]
        elif ts.phase is done:
            parts.append((ts.agent if agents else None, ts.outcome))
        else:
            parts.append(None)
    return (state.problem, tuple(parts))


def joint_actions(state: State) -> Iterator[Action]:
    """Every joint action at ``state``: each subset of ready tasks matched to distinct idle
    agents able to do them, the empty action (wait) first; in the canonical form of
    :func:`~hindsched.core.dynamics.make_action` (sorted by agent)."""
    idle = state.idle_agents
    problem = state.problem
    options = []
    for task in state.ready:
        able = tuple(a for a in idle if a in problem.task(task).durations)
        if able:
            options.append((task, able))
    chosen: list[tuple[str, str]] = []
    used: set[str] = set()

    def extend(i: int) -> Iterator[Action]:
        if i == len(options):
            yield tuple(sorted(chosen, key=lambda p: (p[1], p[0])))
            return
        yield from extend(i + 1)
        task, able = options[i]
        for agent in able:
            if agent not in used:
                used.add(agent)
                chosen.append((task, agent))
                yield from extend(i + 1)
                chosen.pop()
                used.discard(agent)

    yield from extend(0)
