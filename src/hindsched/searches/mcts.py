"""``mcts``: centralised Monte-Carlo tree search (UCT) over the MMDP.

Decision epochs are tree levels; to keep the joint-action branching tractable a
joint action is chosen one idle agent at a time (sequential per-agent
assignment): each agent in turn takes a ready task or waits, so a level
branches over at most |ready tasks| + 1 choices instead of their product. After
the last agent, a chance node samples the next epoch from the exact transition
distribution. Leaves are valued by a rollout to the goal (greedy
most-work-remaining dispatching, or random), and the lower confidence bound
picks children (makespan is minimised). The joint action returned follows the
most visited choices from the root.
"""

from __future__ import annotations

import math
import random
import time
from collections.abc import Mapping
from typing import Any, Literal

from pydantic import Field

from hindsched.core.domain import Domain
from hindsched.core.dynamics import Action, apply_action, make_action, transitions
from hindsched.core.options import PluginOptions
from hindsched.core.search import Decision, Search
from hindsched.core.solver import Solver
from hindsched.core.state import State
from hindsched.searches.rollout import rollout

__all__ = ["MCTS", "MCTSOptions"]

WAIT = None


class MCTSOptions(PluginOptions):
    """Options of Monte-Carlo tree search."""

    iterations: int = Field(default=300, ge=1, description="simulations per decision")
    max_time_s: float | None = Field(default=None, gt=0, description="wall-time cap per decision")
    ucb_c: float = Field(default=0.3, ge=0, description="exploration constant, relative scale")
    rollout: Literal["dispatch", "random"] = Field(default="dispatch", description="rollout policy")
    seed: int = Field(default=0, ge=0, description="random seed")


class _Node:
    """A decision node: the epoch's state, the assignments chosen so far, agents still to
    decide. With no agent left it is a chance node whose children are sampled epochs."""

    __slots__ = ("agents", "assigned", "children", "state", "total", "visits")

    def __init__(
        self, state: State, assigned: tuple[tuple[str, str], ...], agents: tuple[str, ...]
    ) -> None:
        self.state = state
        self.assigned = assigned
        self.agents = agents
        self.children: dict[Any, _Node] = {}
        self.visits = 0
        self.total = 0.0

    @property
    def mean(self) -> float:
        return self.total / self.visits if self.visits else 0.0

    def choices(self) -> list[str | None]:
        """Ready tasks the next agent can take, and waiting (unless that would stall)."""
        agent = self.agents[0]
        used = {t for t, _ in self.assigned}
        problem = self.state.problem
        tasks = [
            t for t in self.state.ready if t not in used and agent in problem.task(t).durations
        ]
        stall = len(self.agents) == 1 and not self.assigned and not self.state.running
        options: list[str | None] = list(tasks)
        if not (stall and tasks):
            options.append(WAIT)
        return options


def _deciders(state: State) -> tuple[str, ...]:
    """Idle agents able to take some ready task now."""
    problem = state.problem
    return tuple(
        a for a in state.idle_agents if any(a in problem.task(t).durations for t in state.ready)
    )


class MCTS(Search):
    """UCT over decision epochs with sequential per-agent assignment and rollouts."""

    name = "mcts"
    Options = MCTSOptions
    options: MCTSOptions

    def __init__(self, options: MCTSOptions | Mapping[str, Any] | None = None) -> None:
        super().__init__(options)
        self.reset()

    def reset(self, seed: int = 0) -> None:
        self._rng = random.Random(self.options.seed * 1_000_003 + seed)

    def decide(self, state: State, domain: Domain, solver: Solver) -> Decision:
        began = time.perf_counter()
        root = _Node(state, (), _deciders(state))
        deadline = None if self.options.max_time_s is None else began + self.options.max_time_s
        done = 0
        for done in range(1, self.options.iterations + 1):  # noqa: B007
            self._iterate(root, domain)
            if deadline is not None and time.perf_counter() > deadline:
                break
        action = self._best(root)
        stats = {"iterations": done, "root_visits": root.visits, "root_mean": round(root.mean, 3)}
        return Decision(action, root.mean, stats, time.perf_counter() - began)

    def _iterate(self, root: _Node, domain: Domain) -> None:
        rng, path, node = self._rng, [root], root
        value: float | None = None
        while value is None:
            if node.state.is_goal:
                value = float(node.state.time)
            elif node.agents:
                options = node.choices()
                untried = [c for c in options if c not in node.children]
                if untried:
                    choice = untried[rng.randrange(len(untried))]
                    node = self._child(node, choice)
                    path.append(node)
                    value = self._rollout(node, domain)
                else:
                    node = self._pick(node, options)
                    path.append(node)
            else:
                started = apply_action(node.state, make_action(node.assigned), check=False)
                if not started.running:  # every agent waited: nothing can happen
                    value = math.inf
                    break
                tr = _sample(transitions(started, domain), rng)
                child = node.children.get(tr.state)
                if child is None:
                    child = _Node(tr.state, (), _deciders(tr.state))
                    node.children[tr.state] = child
                    path.append(child)
                    value = self._rollout(child, domain)
                else:
                    node = child
                    path.append(node)
        for n in path:
            n.visits += 1
            n.total += value

    def _child(self, node: _Node, choice: str | None) -> _Node:
        assigned = node.assigned if choice is None else (*node.assigned, (choice, node.agents[0]))
        child = _Node(node.state, assigned, node.agents[1:])
        node.children[choice] = child
        return child

    def _pick(self, node: _Node, options: list[str | None]) -> _Node:
        scale = max(abs(node.mean), 1.0) * self.options.ucb_c
        log_n = math.log(max(node.visits, 1))
        return min(
            (node.children[c] for c in options),
            key=lambda ch: ch.mean - scale * math.sqrt(log_n / max(ch.visits, 1)),
        )

    def _rollout(self, node: _Node, domain: Domain) -> float:
        if node.state.is_goal:
            return float(node.state.time)
        return float(
            rollout(node.state, domain, self._rng, self.options.rollout, first=node.assigned)
        )

    def _best(self, root: _Node) -> Action:
        node = root
        while node.agents and node.children:
            node = max(node.children.values(), key=lambda ch: (ch.visits, -ch.mean))
        return make_action(node.assigned)


def _sample(options: list[Any], rng: random.Random) -> Any:
    u = rng.random()
    acc = 0.0
    for tr in options:
        acc += tr.probability
        if u < acc:
            return tr
    return options[-1]
