"""``mcts``: centralised Monte-Carlo tree search (UCT) over the MMDP (the paper's MCTS baseline).

Decision epochs are tree levels; to keep the joint-action branching tractable a
joint action is chosen one idle agent at a time (sequential per-agent
assignment): each agent in turn takes a ready task or waits, so a level
branches over at most |ready tasks| + 1 choices instead of their product.
Waiting is a real choice: the rollout below it keeps that agent idle for the
epoch, so delaying a risky task is valued. After the last agent, a chance node
samples the next epoch from the exact transition distribution. Leaves are
valued by a rollout to the goal (``rollout.py``: failure-aware dispatching by
default, which may route a risky task to a safe agent), and children are picked
by a lower confidence bound (makespan is minimised): UCB1 (Auer, Cesa-Bianchi &
Fischer 2002; UCT, Kocsis & Szepesvari 2006),

    mean(child) - c * spread(node) * sqrt(ln N(node) / N(child)),

where ``spread`` is the range of the returns seen through the node — returns
normalised to [0, 1] per node, so the search is invariant to shifting or scaling
time (``exploration: mean`` is the earlier 0.3 x the node's mean). The joint
action returned follows the most visited choices from the root; with
``reuse_tree`` the subtree of the state reached is kept for the next decision
(its statistics carry over; each decision still runs ``iterations`` new ones).

Anytime (issue 13): under ``max_time_s`` the search begins no iteration that the
longest one so far would carry past the budget (the first always runs) and returns
the most visited action so far; stats report ``budget_s``, ``used_s`` and
``unexplored`` (iterations left), and ``alternatives`` lists the root joint actions
compared, chosen first.
"""

from __future__ import annotations

import math
import random
import time
from collections.abc import Mapping
from typing import Any, Literal

from pydantic import Field

from hindsched.core.domain import Domain
from hindsched.core.dynamics import apply_action, make_action, transitions
from hindsched.core.options import PluginOptions
from hindsched.core.search import Decision, Search
from hindsched.core.solver import Solver
from hindsched.core.state import State
from hindsched.searches.rollout import greedy_action, policy_action, rollout

__all__ = ["MCTS", "MCTSOptions"]

WAIT = None
UCB1_C = math.sqrt(2.0)  # UCB1's constant for returns in [0, 1] (Auer et al. 2002)
MAX_ALTERNATIVES = 20


class MCTSOptions(PluginOptions):
    """Options of Monte-Carlo tree search. Defaults are the full-strength search; the
    earlier one is ``{exploration: mean, ucb_c: 0.3, rollout: dispatch, reuse_tree: false}``."""

    iterations: int = Field(default=300, ge=1, description="new simulations per decision")
    max_time_s: float | None = Field(
        default=None, gt=0, description="wall-time budget per decision (None: iterations only)"
    )
    exploration: Literal["spread", "mean"] = Field(
        default="spread",
        description="scale of the exploration term: the range of returns seen at the node "
        "(returns normalised to [0, 1]) or the node's mean return",
    )
    ucb_c: float | None = Field(
        default=None,
        ge=0,
        description="exploration constant (default: sqrt(2), UCB1's, with spread; 0.3 with mean)",
    )
    rollout: Literal["safe", "dispatch", "random"] = Field(
        default="safe",
        description="rollout policy: failure-aware earliest expected finish, most work "
        "remaining to the fastest idle agent, or random",
    )
    reuse_tree: bool = Field(
        default=True, description="keep the subtree of the state reached for the next decision"
    )
    seed: int = Field(default=0, ge=0, description="random seed")


class _Node:
    """A decision node: the epoch's state, the assignments chosen so far, the agents that
    chose to wait, agents still to decide. With no agent left it is a chance node whose
    children are sampled epochs."""

    __slots__ = ("agents", "assigned", "children", "hi", "lo", "state", "total", "visits", "waited")

    def __init__(
        self,
        state: State,
        assigned: tuple[tuple[str, str], ...],
        agents: tuple[str, ...],
        waited: tuple[str, ...] = (),
    ) -> None:
        self.state = state
        self.assigned = assigned
        self.agents = agents
        self.waited = waited
        self.children: dict[Any, _Node] = {}
        self.visits = 0
        self.total = 0.0
        self.lo = math.inf
        self.hi = -math.inf

    @property
    def mean(self) -> float:
        return self.total / self.visits if self.visits else 0.0

    def add(self, value: float) -> None:
        self.visits += 1
        self.total += value
        if math.isfinite(value):
            self.lo = min(self.lo, value)
            self.hi = max(self.hi, value)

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
        o = self.options
        self._c = o.ucb_c if o.ucb_c is not None else (UCB1_C if o.exploration == "spread" else 0.3)
        self.reset()

    def reset(self, seed: int = 0) -> None:
        self._rng = random.Random(self.options.seed * 1_000_003 + seed)
        self._last: tuple[Domain, _Node] | None = None  # the chance node of the last action
        self._costs: dict = {}  # the safe rollout's expected costs, per run

    def decide(self, state: State, domain: Domain, solver: Solver) -> Decision:
        began = time.perf_counter()
        budget = self.options.max_time_s
        deadline = None if budget is None else began + budget
        root = self._root_for(state, domain)
        carried = root.visits
        done = 0
        longest = 0.0  # the longest iteration so far: one that cannot end in time is not begun
        while done < self.options.iterations:
            start = time.perf_counter()
            if done and deadline is not None and start + longest > deadline:
                break
            self._iterate(root, domain)
            done += 1
            longest = max(longest, time.perf_counter() - start)
        chosen = self._best(root)
        self._last = (domain, chosen) if self.options.reuse_tree else None
        action = make_action(chosen.assigned)
        if chosen.agents:
            # the search stopped at a choice it never expanded: that node's value is its
            # rollout's, whose policy decides for the agents left
            action = policy_action(
                state,
                domain,
                self._rng,
                self.options.rollout,
                chosen.assigned,
                chosen.waited,
                self._costs,
            )
        if not action and not state.running:
            action = greedy_action(state)  # as a rollout does: the cell never idles
        expected = chosen.mean if chosen.visits else root.mean
        used = time.perf_counter() - began
        stats = {
            "iterations": done,
            "reused_visits": carried,
            "root_visits": root.visits,
            "root_mean": round(root.mean, 3),
            "budget_s": budget,
            "used_s": round(used, 6),
            "unexplored": self.options.iterations - done,
            "alternatives": _alternatives(root, chosen),
        }
        return Decision(action, expected, stats, used)

    def _root_for(self, state: State, domain: Domain) -> _Node:
        """The kept subtree's node of ``state`` when the tree is reused, else a new root."""
        last = self._last
        if last is not None and last[0] is domain:
            frontier, seen = [last[1]], 0
            while frontier and seen < 64:  # epochs where nobody could decide are chance nodes
                node = frontier.pop()
                seen += 1
                found = node.children.get(state)
                if found is not None and found.agents == _deciders(state) and not found.assigned:
                    return found
                frontier += [c for c in node.children.values() if not c.agents and not c.assigned]
        return _Node(state, (), _deciders(state))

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
            n.add(value)

    def _child(self, node: _Node, choice: str | None) -> _Node:
        agent = node.agents[0]
        if choice is None:
            child = _Node(node.state, node.assigned, node.agents[1:], (*node.waited, agent))
        else:
            child = _Node(
                node.state, (*node.assigned, (choice, agent)), node.agents[1:], node.waited
            )
        node.children[choice] = child
        return child

    def _pick(self, node: _Node, options: list[str | None]) -> _Node:
        """The child of lowest confidence bound (eq. in the module docstring)."""
        if self.options.exploration == "spread":
            spread = node.hi - node.lo if node.hi >= node.lo else 0.0
            # a zero spread (all returns equal) still breaks ties towards the least visited
            scale = self._c * max(spread, 1e-9)
        else:
            scale = max(abs(node.mean), 1.0) * self._c
        log_n = math.log(max(node.visits, 1))
        return min(
            (node.children[c] for c in options),
            key=lambda ch: ch.mean - scale * math.sqrt(log_n / max(ch.visits, 1)),
        )

    def _rollout(self, node: _Node, domain: Domain) -> float:
        if node.state.is_goal:
            return float(node.state.time)
        return float(
            rollout(
                node.state,
                domain,
                self._rng,
                self.options.rollout,
                first=node.assigned,
                waiting=node.waited,
                cache=self._costs,
            )
        )

    def _best(self, root: _Node) -> _Node:
        """Follow the most visited choice of each agent from the root."""
        node = root
        while node.agents and node.children:
            node = max(node.children.values(), key=lambda ch: (ch.visits, -ch.mean))
        return node


def _alternatives(root: _Node, chosen: _Node) -> list[dict[str, Any]]:
    """Root joint actions the search compared (complete per-agent paths), chosen first,
    then by mean return."""
    found: list[_Node] = []
    stack = [root]
    while stack:
        node = stack.pop()
        if not node.agents:
            if node.visits and node is not chosen:
                found.append(node)
            continue
        stack += node.children.values()
    found.sort(key=lambda n: (n.mean, -n.visits, make_action(n.assigned)))
    ranked = ([chosen] if chosen.visits else []) + found
    return [
        {
            "action": [list(p) for p in make_action(n.assigned)],
            "expected_makespan": round(n.mean, 3),
            "visits": n.visits,
        }
        for n in ranked[:MAX_ALTERNATIVES]
    ]


def _sample(options: list[Any], rng: random.Random) -> Any:
    u = rng.random()
    acc = 0.0
    for tr in options:
        acc += tr.probability
        if u < acc:
            return tr
    return options[-1]
