"""The cell description: agents, tasks with per-agent durations, and the HTN.

These are plain frozen dataclasses that validate themselves on construction,
so a :class:`Problem` that exists is consistent. Search trees key on problems,
so they are hashable and cache their hash.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

from hindsched.core.errors import ProblemError
from hindsched.core.frozen import FrozenMap
from hindsched.core.htn import Leaf, Node, Par, leaves, precedence_edges

__all__ = ["Agent", "Problem", "Task"]


@dataclass(frozen=True, slots=True)
class Agent:
    """A robot, a human or a machine of the cell."""

    id: str
    kind: str = "robot"


@dataclass(frozen=True)
class Task:
    """An atomic task: processing time ``p[i,k]`` per capable agent, optional failure odds.

    ``kind`` and ``attrs`` are free for domains (e.g. ``kind="test"``,
    ``attrs={"assembly": "A1"}``); solvers never read them.
    """

    id: str
    durations: Mapping[str, int]
    failure: Mapping[str, float] = field(default_factory=FrozenMap)
    kind: str = "task"
    attrs: Mapping[str, Any] = field(default_factory=FrozenMap)

    def __post_init__(self) -> None:
        for name in ("durations", "failure", "attrs"):
            value = getattr(self, name)
            if not isinstance(value, FrozenMap):
                object.__setattr__(self, name, FrozenMap(value))
        if not isinstance(self.id, str) or not self.id:
            raise ProblemError(f"task id must be a non-empty string, got {self.id!r}")
        if not self.durations:
            raise ProblemError(f"task {self.id}: no capable agent (durations is empty)")
        for agent, d in self.durations.items():
            # zero is allowed for benchmark instances (Hurink orb7); problem files require > 0
            if isinstance(d, bool) or not isinstance(d, int) or d < 0:
                raise ProblemError(
                    f"task {self.id}: duration for {agent} must be a non-negative integer, "
                    f"got {d!r}"
                )
        for agent, p in self.failure.items():
            if agent not in self.durations:
                raise ProblemError(f"task {self.id}: failure given for {agent}, who cannot do it")
            if isinstance(p, bool) or not isinstance(p, int | float) or not 0.0 <= p <= 1.0:
                raise ProblemError(
                    f"task {self.id}: failure probability for {agent} must be in [0, 1], got {p!r}"
                )

    def __hash__(self) -> int:
        # made once (problems hash their tasks, and a contingency's problem shares them)
        known: int | None = self.__dict__.get("_hash")
        if known is None:
            known = hash((self.id, self.durations, self.failure, self.kind, self.attrs))
            object.__setattr__(self, "_hash", known)
        return known

    def __getstate__(self) -> dict[str, Any]:
        # the hash holds string hashes, which differ between processes: never pickle it
        return {k: v for k, v in self.__dict__.items() if k != "_hash"}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)

    @property
    def agents(self) -> tuple[str, ...]:
        """The agents able to do this task."""
        return tuple(self.durations)

    def failure_prob(self, agent: str) -> float:
        """Probability that ``agent`` fails this task (0 when not given)."""
        return float(self.failure.get(agent, 0.0))


@dataclass(frozen=True, eq=False)
class Problem:
    """A cell: agents, tasks and the HTN ordering them.

    ``releases`` holds pairs ``(agent, task)``: the agent may start nothing until
    that task has ended (an incapacitated robot waiting for its reset); a triple
    ``(agent, task, after)`` blocks the agent only from the end of ``after`` (a
    failure foreseen in hindsight) until ``task`` ends.
    """

    name: str
    agents: tuple[Agent, ...]
    tasks: tuple[Task, ...]
    htn: Node
    releases: tuple[tuple[str, ...], ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "agents", tuple(self.agents))
        object.__setattr__(self, "tasks", tuple(self.tasks))
        object.__setattr__(self, "releases", tuple(tuple(r) for r in self.releases))
        self._validate()

    @classmethod
    def build(
        cls,
        name: str,
        agents: Iterable[Agent],
        tasks: Iterable[Task],
        htn: Node | None = None,
        releases: Iterable[tuple[str, ...]] = (),
    ) -> Problem:
        """A problem; without an HTN all tasks are in parallel."""
        items = tuple(tasks)
        node = htn if htn is not None else Par(tuple(Leaf(t.id) for t in items))
        return cls(name, tuple(agents), items, node, tuple(releases))

    def _validate(self) -> None:
        # set sizes first (contingencies build problems often); the loops find the culprit
        agent_ids = [a.id for a in self.agents]
        if not agent_ids:
            raise ProblemError(f"problem {self.name}: no agents")
        known = set(agent_ids)
        if len(known) != len(agent_ids):
            raise ProblemError(
                f"problem {self.name}: agent {_first_duplicate(agent_ids)} is listed twice"
            )
        task_ids = [t.id for t in self.tasks]
        tasks = set(task_ids)
        if len(tasks) != len(task_ids):
            raise ProblemError(
                f"problem {self.name}: task {_first_duplicate(task_ids)} is listed twice"
            )
        for t in self.tasks:
            if not known.issuperset(t.durations.keys()):
                agent = next(a for a in t.durations if a not in known)
                raise ProblemError(f"task {t.id}: unknown agent {agent}")
        in_htn = tuple(leaves(self.htn))
        placed = set(in_htn)
        if len(placed) != len(in_htn):
            raise ProblemError(f"htn: task {_first_duplicate(in_htn)} appears twice")
        if placed != tasks:
            for leaf in in_htn:
                if leaf not in tasks:
                    raise ProblemError(f"htn: unknown task {leaf}")
            missing = [t for t in task_ids if t not in placed]
            raise ProblemError(f"htn: task {missing[0]} is not in the htn")
        for release in self.releases:
            if len(release) not in (2, 3):
                raise ProblemError(
                    f"release {release}: expected [agent, task] or [agent, task, after]"
                )
            agent, *rel_tasks = release
            if agent not in known or any(t not in tasks for t in rel_tasks):
                raise ProblemError(f"release {list(release)}: unknown agent or task")

    # -- lookups (cached: problems are immutable) -------------------------------------------
    @cached_property
    def task_index(self) -> dict[str, int]:
        """Position of each task id in :attr:`tasks`."""
        return {t.id: i for i, t in enumerate(self.tasks)}

    @cached_property
    def agent_index(self) -> dict[str, int]:
        """Position of each agent id in :attr:`agents`."""
        return {a.id: i for i, a in enumerate(self.agents)}

    def task(self, task_id: str) -> Task:
        """The task with this id."""
        try:
            return self.tasks[self.task_index[task_id]]
        except KeyError:
            raise ProblemError(f"problem {self.name}: unknown task {task_id}") from None

    def agent(self, agent_id: str) -> Agent:
        """The agent with this id."""
        try:
            return self.agents[self.agent_index[agent_id]]
        except KeyError:
            raise ProblemError(f"problem {self.name}: unknown agent {agent_id}") from None

    @cached_property
    def edges(self) -> tuple[tuple[str, str], ...]:
        """Precedence edges derived from the HTN (transitively reduced form)."""
        return tuple(dict.fromkeys(precedence_edges(self.htn)))

    @cached_property
    def predecessors(self) -> dict[str, tuple[str, ...]]:
        """Direct predecessors of each task along :attr:`edges`."""
        preds: dict[str, list[str]] = {t.id: [] for t in self.tasks}
        for a, b in self.edges:
            preds[b].append(a)
        return {k: tuple(v) for k, v in preds.items()}

    @cached_property
    def successors(self) -> dict[str, tuple[str, ...]]:
        """Direct successors of each task along :attr:`edges`."""
        succ: dict[str, list[str]] = {t.id: [] for t in self.tasks}
        for a, b in self.edges:
            succ[a].append(b)
        return {k: tuple(v) for k, v in succ.items()}

    @cached_property
    def _key(self) -> tuple[Any, ...]:
        return (self.name, self.agents, self.tasks, self.htn, self.releases)

    def __hash__(self) -> int:
        return self._hash

    @cached_property
    def _hash(self) -> int:
        return hash(self._key)

    def __eq__(self, other: object) -> bool:
        if self is other:
            return True
        if not isinstance(other, Problem):
            return NotImplemented
        return self._hash == other._hash and self._key == other._key

    _FIELDS = ("name", "agents", "tasks", "htn", "releases")

    def __getstate__(self) -> dict[str, Any]:
        # cached lookups hold string hashes, which differ between processes: never pickle them
        return {f: self.__dict__[f] for f in self._FIELDS}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)

    def replace(self, **changes: Any) -> Problem:
        """A copy with some fields changed (validated again)."""
        fields: dict[str, Any] = {
            "name": self.name,
            "agents": self.agents,
            "tasks": self.tasks,
            "htn": self.htn,
            "releases": self.releases,
        }
        fields.update(changes)
        return Problem(**fields)

    def __repr__(self) -> str:
        return f"Problem({self.name!r}, {len(self.agents)} agents, {len(self.tasks)} tasks)"

    def horizon(self) -> int:
        """A trivial makespan bound: all tasks one after the other at their slowest."""
        return sum(max(t.durations.values()) for t in self.tasks)

    def min_work(self) -> float:
        """Total work at each task's fastest agent (for load bounds)."""
        return math.fsum(min(t.durations.values()) for t in self.tasks)


def _first_duplicate(items: Iterable[str]) -> str | None:
    seen: set[str] = set()
    for x in items:
        if x in seen:
            return x
        seen.add(x)
    return None
