"""The determinized problem M_d a low-level solver sees (paper Sec. IV-A).

Extracted from a state: the incomplete tasks (eq. sets T, T_curr), each with its
modes ``(agent, duration)`` (N_tau, p[i,k]), the precedence pairs P among them,
running tasks fixed to their agent at time 0 with their remaining duration
(eq. 10), and release pairs (an agent idle until a task ends). Times are relative
to the state's time. Everything is index-based and hashable, so identical
determinized problems can be solved once.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from functools import cached_property

from hindsched.core.domain import Attempt, Domain, Outcome
from hindsched.core.dynamics import possible_outcomes
from hindsched.core.model import Task
from hindsched.core.state import Phase, State

__all__ = ["SchedulingProblem", "determinize"]

_DEFAULT_DOMAIN = Domain()
_TASKS_KEPT = 65536  # tasks whose static modes a domain remembers


@dataclass(frozen=True)
class SchedulingProblem:
    """A deterministic multi-agent scheduling problem (a flexible job shop with an HTN order).

    ``modes[i]`` lists ``(agent index, duration)`` for task ``i``; ``precedence``
    holds ``(i, j)``: task i ends before task j starts; ``running`` lists tasks that
    must start at 0 (their only mode is the agent doing them, with the remaining
    time); ``releases`` holds ``(k, i)``: agent k starts nothing before task i ends;
    ``blocks`` holds ``(k, a, i)``: agent k does nothing between the end of task a and
    the end of task i (a failure foreseen in hindsight, its recovery pending).
    """

    agents: tuple[str, ...]
    tasks: tuple[str, ...]
    modes: tuple[tuple[tuple[int, int], ...], ...]
    precedence: tuple[tuple[int, int], ...] = ()
    running: tuple[int, ...] = ()
    releases: tuple[tuple[int, int], ...] = ()
    blocks: tuple[tuple[int, int, int], ...] = ()
    name: str = field(default="", compare=False)
    forbidden: tuple[Attempt, ...] = field(default=(), compare=False)

    @cached_property
    def task_index(self) -> dict[str, int]:
        """Position of each task id."""
        return {t: i for i, t in enumerate(self.tasks)}

    @cached_property
    def agent_index(self) -> dict[str, int]:
        """Position of each agent id."""
        return {a: i for i, a in enumerate(self.agents)}

    @cached_property
    def durations(self) -> tuple[dict[int, int], ...]:
        """Per task, ``{agent index: duration}``."""
        return tuple(dict(m) for m in self.modes)

    @cached_property
    def predecessors(self) -> tuple[tuple[int, ...], ...]:
        """Per task, the tasks that must end before it starts."""
        preds: list[list[int]] = [[] for _ in self.tasks]
        for i, j in self.precedence:
            preds[j].append(i)
        return tuple(tuple(p) for p in preds)

    @cached_property
    def successors(self) -> tuple[tuple[int, ...], ...]:
        """Per task, the tasks that must start after it ends."""
        succ: list[list[int]] = [[] for _ in self.tasks]
        for i, j in self.precedence:
            succ[i].append(j)
        return tuple(tuple(s) for s in succ)

    @property
    def indegrees(self) -> list[int]:
        """Per task, how many precedence pairs end at it (a new list each time)."""
        indeg = [0] * len(self.tasks)
        for _, j in self.precedence:
            indeg[j] += 1
        return indeg

    @cached_property
    def topological_order(self) -> tuple[int, ...] | None:
        """Tasks in an order respecting precedence, or None if precedence has a cycle."""
        indeg = self.indegrees
        stack = [i for i, d in enumerate(indeg) if d == 0]
        order: list[int] = []
        while stack:
            i = stack.pop()
            order.append(i)
            for j in self.successors[i]:
                indeg[j] -= 1
                if indeg[j] == 0:
                    stack.append(j)
        return tuple(order) if len(order) == len(self.tasks) else None

    def infeasibility(self) -> str | None:
        """Why the problem obviously has no schedule, or None."""
        for i, m in enumerate(self.modes):
            if not m:
                return f"task {self.tasks[i]} has no allowed agent"
        if self.topological_order is None:
            return "the precedence constraints form a cycle"
        busy: dict[int, int] = {}
        for i in self.running:
            if len(self.modes[i]) != 1:
                return f"running task {self.tasks[i]} must have exactly one mode"
            k = self.modes[i][0][0]
            if k in busy:
                return f"agent {self.agents[k]} runs two tasks at once"
            busy[k] = i
        return None

    def horizon(self) -> int:
        """A makespan every feasible left-shifted schedule stays within: the sum of the
        longest mode of every task."""
        return sum(max(d for _, d in m) for m in self.modes if m)

    def lower_bound(self) -> int:
        """A simple bound: the longest precedence chain at fastest modes, and the total
        fastest work shared among all agents."""
        order = self.topological_order
        if not self.tasks or order is None or any(not m for m in self.modes):
            return 0
        fastest = [min(d for _, d in m) for m in self.modes]
        tail = [0] * len(self.tasks)
        for i in reversed(order):
            tail[i] = fastest[i] + max((tail[j] for j in self.successors[i]), default=0)
        chain = max(tail)
        load = -(-sum(fastest) // max(1, len(self.agents)))
        return max(chain, load)


def _running_outcome(
    state: State, domain: Domain, task: str, agent: str, start: int, failing: frozenset[Attempt]
) -> Outcome:
    """How a running attempt ends in this determinization: the domain's planned outcome
    knowing ``failing`` (a running attempt known to fail ends at its failure time, eq. 13)
    when it can still happen, else the most likely outcome still possible."""
    options = possible_outcomes(state, domain, task, agent, start)
    if failing:
        planned = domain.planned_outcome(state, task, agent, failing)
        for o in options:
            if (o.label, o.duration, o.detail) == (planned.label, planned.duration, planned.detail):
                return o
    return max(options, key=lambda o: (o.probability, o.nominal))


@dataclass(frozen=True, slots=True)
class _Layout:
    """What every determinization of one problem's states shares (by task index): ids,
    precedence and releases, and the modes the domain plans the same in every state
    (None for a task whose planned durations depend on the state)."""

    agents: tuple[str, ...]
    ids: tuple[str, ...]
    modes: tuple[tuple[tuple[int, int], ...] | None, ...]
    edges: tuple[tuple[int, int], ...]
    releases: tuple[tuple[int, int, tuple[int, ...]], ...]


def _planned_modes(state: State, domain: Domain, task: Task) -> tuple[tuple[int, int], ...]:
    """Every mode of a pending ``task`` as determinized: ``(agent index, planned duration)``."""
    agent_index = state.problem.agent_index
    none: frozenset[Attempt] = frozenset()
    plan = domain.planned_duration
    return tuple((agent_index[a], plan(state, task.id, a, none)) for a in task.durations)


def _layout(state: State, domain: Domain) -> _Layout:
    problem = state.problem
    index = problem.task_index
    agent_index = problem.agent_index
    # a contingency's problem keeps its parent's agents and tasks (the same objects):
    # their static modes are remembered per task, so a new problem plans only new tasks
    known = domain._memo("_static_modes", _TASKS_KEPT)
    agents = problem.agents
    modes: list[tuple[tuple[int, int], ...] | None] = []
    for t in problem.tasks:
        entry = known.find(t)
        if entry is None or entry[0] is not agents:
            static = _planned_modes(state, domain, t) if domain.planned_is_static(t) else None
            entry = known.put(t, (agents, static))
        modes.append(entry[1])
    return _Layout(
        agents=tuple(a.id for a in agents),
        ids=tuple(t.id for t in problem.tasks),
        modes=tuple(modes),
        edges=tuple((index[a], index[b]) for a, b in problem.edges),
        releases=tuple(
            (agent_index[r[0]], index[r[1]], tuple(index[a] for a in r[2:]))
            for r in problem.releases
        ),
    )


def determinize(
    state: State,
    domain: Domain | None = None,
    failing: Iterable[Attempt] = (),
    forbidden: Iterable[Attempt] = (),
) -> SchedulingProblem:
    """M_d for ``state``: most-likely outcomes, except attempts in ``failing``, which fail
    (their contingency tasks added ahead of time and the task pinned to that agent,
    eq. 13), and without the ``forbidden`` attempts (eq. 14)."""
    domain = domain or _DEFAULT_DOMAIN
    failing = frozenset(failing)
    forbidden = frozenset(forbidden)
    if not failing and not forbidden:
        return _determinize_plain(state, domain)
    if failing:
        state = state.with_problem(domain.anticipate(state, failing))
    problem = state.problem
    pinned = {t: a for t, a in failing if t in problem.task_index}
    pending = [
        (t, ts)
        for t, ts in zip(problem.tasks, state.tasks, strict=True)
        if ts.phase is not Phase.DONE
    ]
    ids = [t.id for t, _ in pending]
    index = {t: i for i, t in enumerate(ids)}
    agents = tuple(a.id for a in problem.agents)
    agent_index = problem.agent_index
    planned = domain.planned_duration
    modes: list[tuple[tuple[int, int], ...]] = []
    running: list[int] = []
    for i, (task, ts) in enumerate(pending):
        task_id = task.id
        if ts.phase is Phase.RUNNING:
            assert ts.agent is not None and ts.start is not None
            best = _running_outcome(state, domain, task_id, ts.agent, ts.start, failing)
            remaining = ts.start + best.duration - state.time
            modes.append(((agent_index[ts.agent], remaining),))
            running.append(i)
            continue
        allowed = [pinned[task_id]] if task_id in pinned else list(task.durations)
        if forbidden:
            allowed = [a for a in allowed if (task_id, a) not in forbidden]
        modes.append(tuple((agent_index[a], planned(state, task_id, a, failing)) for a in allowed))
    precedence = tuple((index[a], index[b]) for a, b in problem.edges if a in index and b in index)
    releases: list[tuple[int, int]] = []
    blocks: list[tuple[int, int, int]] = []
    for release in problem.releases:
        agent, until, after = release[0], release[1], release[2:]
        if until not in index:
            continue  # the release task is done: the agent is free
        pending_after = [a for a in after if a in index]
        if pending_after:
            blocks.append((agent_index[agent], index[pending_after[0]], index[until]))
        else:
            releases.append((agent_index[agent], index[until]))
    return SchedulingProblem(
        agents=agents,
        tasks=tuple(ids),
        modes=tuple(modes),
        precedence=precedence,
        running=tuple(running),
        releases=tuple(releases),
        blocks=tuple(blocks),
        name=problem.name,
        forbidden=tuple(sorted(forbidden)),
    )


def _determinize_plain(state: State, domain: Domain) -> SchedulingProblem:
    """:func:`determinize` with no failing or forbidden attempt (the estimator's hot path):
    the same problem, from the problem's :class:`_Layout`, made once."""
    problem = state.problem
    layout = domain._memo("_layouts").get(problem, lambda: _layout(state, domain))
    done = Phase.DONE
    keep = [i for i, ts in enumerate(state.tasks) if ts.phase is not done]
    position = [-1] * len(layout.ids)
    for new, old in enumerate(keep):
        position[old] = new
    agent_index = problem.agent_index
    none: frozenset[Attempt] = frozenset()
    modes: list[tuple[tuple[int, int], ...]] = []
    running: list[int] = []
    for new, old in enumerate(keep):
        ts = state.tasks[old]
        if ts.phase is Phase.RUNNING:
            assert ts.agent is not None and ts.start is not None
            task_id = layout.ids[old]
            best = _running_outcome(state, domain, task_id, ts.agent, ts.start, none)
            modes.append(((agent_index[ts.agent], ts.start + best.duration - state.time),))
            running.append(new)
            continue
        static = layout.modes[old]
        modes.append(
            static if static is not None else _planned_modes(state, domain, problem.tasks[old])
        )
    precedence = tuple(
        (position[a], position[b]) for a, b in layout.edges if position[a] >= 0 and position[b] >= 0
    )
    releases: list[tuple[int, int]] = []
    blocks: list[tuple[int, int, int]] = []
    for agent, until, after in layout.releases:
        if position[until] < 0:
            continue  # the release task is done: the agent is free
        pending_after = [a for a in after if position[a] >= 0]
        if pending_after:
            blocks.append((agent, position[pending_after[0]], position[until]))
        else:
            releases.append((agent, position[until]))
    return SchedulingProblem(
        agents=layout.agents,
        tasks=tuple(layout.ids[i] for i in keep),
        modes=tuple(modes),
        precedence=precedence,
        running=tuple(running),
        releases=tuple(releases),
        blocks=tuple(blocks),
        name=problem.name,
        forbidden=(),
    )
