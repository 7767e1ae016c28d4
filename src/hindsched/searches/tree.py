"""The policy tree of hindsight optimization (paper Sec. VI, Fig. 4, Alg. 2).

State nodes hold MMDP states; action nodes hold the joint actions trajectories
took there. When a trajectory adds a new (state, action) pair, every possible
outcome state of that action becomes a child — the one the trajectory reached,
and the alternative contingency states as unexplored leaves, each with its
transition probability and its path probability from the root. Costs follow
the Bellman backup of eq. (15): an action costs the probability-normalised mean
of its explored children, a state the minimum over its actions, a goal state its
time (the scenario's makespan).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from hindsched.core.domain import Attempt, Domain
from hindsched.core.dynamics import Action, Event, apply_action, transitions
from hindsched.core.schedule import Schedule
from hindsched.core.state import State
from hindsched.core.trajectory import Trajectory

__all__ = ["ActionNode", "Integration", "PolicyTree", "StateNode"]


class StateNode:
    """A state reached with probability ``prob`` from its parent action (path: ``path_prob``)."""

    __slots__ = (
        "best_leaf",
        "calls",
        "children",
        "cost",
        "dead",
        "events",
        "held",
        "parent",
        "path_prob",
        "prob",
        "raw_estimate",
        "state",
        "visits",
        "weight",
    )

    def __init__(
        self,
        state: State,
        parent: ActionNode | None = None,
        prob: float = 1.0,
        events: tuple[Event, ...] = (),
    ) -> None:
        self.state = state
        self.parent = parent
        self.prob = prob
        self.path_prob: float = prob * (parent.parent.path_prob if parent is not None else 1.0)
        self.events = events
        self.children: dict[Action, ActionNode] = {}
        self.visits = 0
        self.cost: float | None = float(state.time) if state.is_goal else None
        self.dead = False
        self.held = False  # selected, its call not yet integrated: not selected again
        self.best_leaf: StateNode | None = None
        self.raw_estimate: float | None = None
        self.weight = 1.0  # how much this outcome moves its action's value (leaf priority)
        self.calls: dict[str, int] | None = None  # trajectories through it, by mechanism

    @property
    def priority(self) -> float:
        """Selection priority of this node as a leaf: its path probability, times its
        outcome's weight when the tree weighs outcomes by their impact."""
        return self.path_prob * self.weight

    @property
    def explored(self) -> bool:
        """Whether a trajectory went through it (goal states count as explored)."""
        return self.visits > 0 or self.cost is not None or self.dead

    def failing(self, domain: Domain) -> frozenset[Attempt]:
        """The failed attempts revealed on the path from the root to this node."""
        found: set[Attempt] = set()
        node: StateNode | None = self
        while node is not None and node.parent is not None:
            before = node.parent.parent.state
            for e in node.events:
                if not e.outcome.nominal:
                    found.update(domain.culprits(before, e.task, e.agent, e.outcome))
            node = node.parent.parent
        return frozenset(found)

    def __repr__(self) -> str:
        return (
            f"StateNode(t={self.state.time}, p={self.path_prob:.3g}, n={self.visits}, "
            f"C={self.cost})"
        )


class ActionNode:
    """A joint action at a state, with its possible outcome states as children."""

    __slots__ = ("action", "best_leaf", "children", "cost", "parent", "schedule", "visits")

    def __init__(self, action: Action, parent: StateNode, schedule: Schedule | None) -> None:
        self.action = action
        self.parent = parent
        self.schedule = schedule
        self.children: dict[State, StateNode] = {}
        self.visits = 0
        self.cost: float | None = None
        self.best_leaf: StateNode | None = None


@dataclass(frozen=True)
class Integration:
    """What merging one trajectory did: new action nodes, steps that followed existing
    nodes, and the goal node it reached."""

    new_actions: int
    shared_steps: int
    leaf: StateNode

    @property
    def merged(self) -> bool:
        """Whether the whole trajectory already existed in the tree."""
        return self.new_actions == 0


class PolicyTree:
    """The search tree over one root state."""

    def __init__(
        self,
        root: State,
        domain: Domain,
        backup: str = "min",
        estimator: Callable[[State], float | None] | None = None,
        min_path_prob: float = 0.0,
        leaf_priority: str = "probability",
    ) -> None:
        self.domain = domain
        self.backup_rule = backup
        self.estimator = estimator
        self.min_path_prob = min_path_prob
        self.leaf_priority = leaf_priority
        self.floor = min_path_prob
        self.root = StateNode(root)
        self.state_nodes = 1
        self.action_nodes = 0

    @classmethod
    def rerooted(cls, old: PolicyTree, node: StateNode) -> PolicyTree:
        """The subtree of ``node`` as a tree of its own (the rest is the past)."""
        tree = cls.__new__(cls)
        tree.domain = old.domain
        tree.backup_rule = old.backup_rule
        tree.estimator = old.estimator
        tree.min_path_prob = old.min_path_prob
        tree.leaf_priority = old.leaf_priority
        tree.floor = old.min_path_prob * node.path_prob  # path probabilities stay absolute
        tree.root = node
        node.parent = None
        tree.state_nodes, tree.action_nodes = _count(node)
        tree._refresh(node)
        return tree

    def inherited(self) -> dict[str, int]:
        """Trajectories through the root, by mechanism, integrated before it became the root
        (a reused subtree; at a fresh root nothing)."""
        return dict(self.root.calls or {})

    def _refresh(self, node: StateNode) -> None:
        """Recompute the best leaves of a subtree (after the floor moved), children first."""
        order: list[StateNode] = []
        stack = [node]
        while stack:
            n = stack.pop()
            order.append(n)
            for a in n.children.values():
                stack.extend(a.children.values())
        for n in reversed(order):
            for a in n.children.values():
                _update_action(a, self.floor)
            _update_state(n, self.backup_rule)

    def integrate(
        self, start: StateNode, trajectory: Trajectory, schedule: Schedule, kind: str | None = None
    ) -> Integration:
        """Merge a trajectory that begins at ``start``'s state into the tree (shared prefixes
        are followed, new pairs expanded) and back the goal's cost up to the root. With
        ``kind`` (the mechanism that made it), every state node it went through counts it
        in ``calls`` (what a reused subtree already cost: :attr:`PolicyTree.inherited`)."""
        start.held = False
        node = start
        visited: list[StateNode | ActionNode] = [node]
        new = shared = 0
        for step in trajectory.steps:
            act = node.children.get(step.action)
            if act is None:
                act = self._expand(node, step.action, schedule)
                new += 1
            else:
                shared += 1
            child = act.children.get(step.next_state)
            if child is None:  # an outcome transitions() did not list: keep it, weightless
                child = StateNode(step.next_state, act, 0.0, step.events)
                act.children[step.next_state] = child
                self.state_nodes += 1
            node = child
            visited += [act, node]
        up = start.parent
        while up is not None:  # the ancestors of a recovery start were visited too
            visited += [up, up.parent]
            up = up.parent.parent
        for n in visited:
            n.visits += 1
            if kind is not None and isinstance(n, StateNode):
                if n.calls is None:
                    n.calls = {}
                n.calls[kind] = n.calls.get(kind, 0) + 1
        if node.cost is None:
            node.cost = float(node.state.time)
        self.backup(node)
        return Integration(new, shared, node)

    def _expand(self, node: StateNode, action: Action, schedule: Schedule) -> ActionNode:
        act = ActionNode(action, node, schedule)
        node.children[action] = act
        self.action_nodes += 1
        started = apply_action(node.state, action, check=False)
        options = transitions(started, self.domain)
        for tr in options:
            child = StateNode(tr.state, act, tr.probability, tr.events)
            if self.estimator is not None and len(options) > 1:
                child.raw_estimate = self.estimator(tr.state)
            act.children[tr.state] = child
            self.state_nodes += 1
        if self.leaf_priority == "impact":
            _weigh(act)
        return act

    def mark_dead(self, node: StateNode) -> None:
        """A state the solver found no plan from: never select it again. A state with
        actions already is no dead end (a reused root whose call found nothing): kept."""
        if node.children:
            return
        node.dead = True
        node.held = False
        self.backup(node)

    def hold(self, node: StateNode) -> None:
        """Take a selected leaf out of selection until its plan is integrated (or it is
        released), so that the next :meth:`select` picks another: several leaves solved
        together. Costs are untouched; only best leaves move."""
        node.held = True
        self.backup(node)

    def release(self, node: StateNode) -> None:
        """Back into selection (integrating a plan or marking it dead does this too)."""
        if node.held:
            node.held = False
            self.backup(node)

    def backup(self, node: StateNode) -> None:
        """Recompute costs and best leaves from ``node`` up to the root (eq. 15)."""
        current: StateNode | None = node
        while current is not None:
            _update_state(current, self.backup_rule)
            act = current.parent
            if act is None:
                break
            _update_action(act, self.floor)
            current = act.parent

    def select(self, c: float, relative: bool = True) -> StateNode | None:
        """SELECTNODE (Alg. 2, lines 19-27): descend by the lower confidence bound at state
        nodes and toward the most probable unexplored leaf at action nodes; None when
        every leaf is explored. ``relative`` scales ``c`` by the root's cost (else the
        paper's unscaled term)."""
        v = self.root
        scale = abs(self.root.cost) if self.root.cost and relative else 1.0
        while True:
            if not v.explored:
                return None if v.held else v
            options = [a for a in v.children.values() if a.best_leaf is not None]
            if not options:
                return None
            log_n = math.log(max(v.visits, 1))
            a = min(options, key=lambda a: _lower_bound(a, log_n, c * scale))
            v = max(a.children.values(), key=_leaf_priority)

    def unexplored(self) -> int:
        """Unexplored, selectable contingency states (above the probability floor)."""
        count = 0
        stack = [self.root]
        while stack:
            n = stack.pop()
            if not n.explored:
                count += n.path_prob >= self.floor
                continue
            for a in n.children.values():
                stack.extend(a.children.values())
        return count

    def best_action(self) -> ActionNode | None:
        """The root action of lowest cost (more visits break ties)."""
        options = [a for a in self.root.children.values() if a.cost is not None]
        if not options:
            return None
        return min(options, key=lambda a: (a.cost, -a.visits))


def _count(node: StateNode) -> tuple[int, int]:
    states, actions = 1, 0
    stack = [node]
    while stack:
        n = stack.pop()
        for a in n.children.values():
            actions += 1
            states += len(a.children)
            stack.extend(a.children.values())
    return states, actions


def _lower_bound(a: ActionNode, log_n: float, c: float) -> float:
    cost = a.cost if a.cost is not None else 0.0
    return cost - c * math.sqrt(log_n / max(a.visits, 1))


def _leaf_priority(child: StateNode) -> float:
    if not child.explored:
        return -1.0 if child.held else child.priority
    return child.best_leaf.priority if child.best_leaf is not None else -1.0


MIN_WEIGHT = 1.0
"""The weight of an outcome whose estimate is its action's mean (one time unit): an
outcome that changes nothing is still explored, after those that change more."""


def _weigh(act: ActionNode) -> None:
    """Weigh each outcome of ``act`` by how far its estimated makespan lies from the
    probability-weighted mean of its siblings' estimates: a failure off the critical path
    (estimated like success) cannot change which action is best; one that delays the
    goal can. ``prob × weight`` is the outcome's share of the action's spread, so the
    calls go to outcomes that can change the decision (issue 11: probability × value
    gap), not to the merely likely ones. Without estimates the weights stay 1
    (probability alone)."""
    known = [c for c in act.children.values() if c.raw_estimate is not None]
    if len(known) < 2:
        return
    total = math.fsum(c.prob for c in known)
    if total <= 0:
        return
    mean = math.fsum(c.prob * c.raw_estimate for c in known) / total  # type: ignore[operator]
    for c in known:
        c.weight = max(MIN_WEIGHT, abs(c.raw_estimate - mean))  # type: ignore[operator]


def _update_state(node: StateNode, backup: str) -> None:
    if node.state.is_goal:
        node.cost = float(node.state.time)
    else:
        acts = [a for a in node.children.values() if a.cost is not None]
        if acts and backup == "visits" and node.parent is not None:
            # the action explored most: less optimistic than a minimum over noisy estimates
            node.cost = max(acts, key=lambda a: (a.visits, -a.cost)).cost  # type: ignore[operator]
        elif acts:
            node.cost = min(a.cost for a in acts)  # type: ignore[type-var]
    leaves = [a.best_leaf for a in node.children.values() if a.best_leaf is not None]
    node.best_leaf = max(leaves, key=lambda n: n.priority) if leaves else None


def _estimated(act: ActionNode) -> list[tuple[float, float]]:
    """Unexplored outcomes valued by the estimator, scaled by how far it was off on the
    most probable explored sibling (its estimate against its backed-up cost)."""
    known = [c for c in act.children.values() if c.cost is not None and c.raw_estimate]
    guess = [
        c
        for c in act.children.values()
        if c.cost is None and not c.dead and c.raw_estimate is not None
    ]
    if not guess:
        return []
    ratio = 1.0
    if known:
        ref = max(known, key=lambda c: c.prob)
        ratio = ref.cost / ref.raw_estimate  # type: ignore[operator]
    return [(c.prob, c.raw_estimate * ratio) for c in guess]  # type: ignore[operator]


def _update_action(act: ActionNode, floor: float = 0.0) -> None:
    # eq. (15): the probability-normalised mean over the explored outcome states,
    # plus, with an estimator, calibrated estimates of the unexplored ones
    explored = [(c.prob, c.cost) for c in act.children.values() if c.cost is not None]
    explored += _estimated(act)
    if explored:
        weight = math.fsum(p for p, _ in explored)
        if weight > 0:
            act.cost = math.fsum(p * cost for p, cost in explored) / weight
        else:
            act.cost = math.fsum(cost for _, cost in explored) / len(explored)
    best: StateNode | None = None
    for c in act.children.values():
        candidate = c if not c.explored else c.best_leaf
        if candidate is None or candidate.held or candidate.path_prob < floor:
            continue  # held, or too unlikely to spend a solver call on
        if best is None or candidate.priority > best.priority:
            best = candidate
    act.best_leaf = best
