"""Large neighbourhood search (LNS) around CP-SAT, for problems too large to solve whole.

The incumbent is a semi-active schedule: an agent per task and an order of tasks
per agent, every task starting as early as that order, its predecessors and its
agent's releases allow (running tasks stay at 0 on their agent). One step frees a
neighbourhood of tasks, whose agent and position become choices again; every
other task keeps its agent and its order on it. Tasks starting before the
earliest freed one become constants, and kept tasks starting after every freed
one has ended are summed up by their tails, so the submodel CP-SAT solves is
small. Its makespan is at most the incumbent's, so a step never makes things
worse; equal makespans are taken, so the search moves along plateaus.

Per step (:class:`_Lns`): pick a neighbourhood kind, more often the ones that
improved more per unit of work; skip a neighbourhood that a longest path avoids
(:func:`skeleton_bound`, no CP-SAT call needed); adapt each kind's size so that
about half of its submodels are solved to optimality within the step's limit, as
CP-SAT's own LNS does. Every random choice comes from the budget's seed and, with
a work limit, every limit is work, so one thread gives the same answer every time.
Threads share a :class:`Pool` holding the best schedule and bound.

Releases (an agent idle until a task ends) and blocks (an agent down from the end
of its failing attempt until its reset ends: the mitigation problems of eq. 13) are
kept as the checker reads them. In a semi-active schedule a block's side is the
order: tasks after the failing attempt on its agent wait for the reset; in a
submodel every task that may take the agent chooses its side, as in the whole
model, and the suffix left out starts after the blocks it does not contain.
"""

from __future__ import annotations

import itertools
import random
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from ortools.sat.python import cp_model

from hindsched.core.schedule import Assignment
from hindsched.core.scheduling import SchedulingProblem

__all__ = [
    "Incumbent",
    "LnsBudget",
    "LnsStats",
    "Pool",
    "improve",
    "incumbent_of",
    "mode_literals",
]


@dataclass(frozen=True)
class Incumbent:
    """A semi-active schedule: per task its agent and start, and the makespan."""

    agent: tuple[int, ...]
    start: tuple[int, ...]
    end: tuple[int, ...]
    makespan: int
    tail: tuple[int, ...]
    """Per task, the longest path from its start to the end of the schedule."""

    def duration(self, problem: SchedulingProblem, i: int) -> int:
        """Task ``i``'s duration on its agent."""
        return problem.durations[i][self.agent[i]]

    def critical(self) -> list[int]:
        """Tasks on a longest path (start + tail = makespan), by start."""
        tasks = range(len(self.start))
        on_path = (i for i in tasks if self.start[i] + self.tail[i] == self.makespan)
        return sorted(on_path, key=lambda i: (self.start[i], self.end[i], i))

    def sequences(self, n_agents: int) -> list[list[int]]:
        """Per agent, its tasks in start order."""
        seqs: list[list[int]] = [[] for _ in range(n_agents)]
        for i in sorted(range(len(self.start)), key=lambda i: (self.start[i], self.end[i], i)):
            seqs[self.agent[i]].append(i)
        return seqs

    def assignments(self, problem: SchedulingProblem) -> list[Assignment]:
        """The schedule as assignments."""
        return [
            Assignment(t, problem.agents[self.agent[i]], self.start[i], self.end[i])
            for i, t in enumerate(problem.tasks)
        ]


def incumbent_of(
    problem: SchedulingProblem, agent: Sequence[int], start: Sequence[int]
) -> Incumbent | None:
    """The semi-active schedule keeping ``agent`` and the per-agent order of ``start``
    (ties broken by end, then index); None if that order contradicts precedence."""
    n = len(problem.tasks)
    dur = [problem.durations[i][agent[i]] for i in range(n)]
    seqs: list[list[int]] = [[] for _ in problem.agents]
    for i in sorted(range(n), key=lambda i: (start[i], start[i] + dur[i], i)):
        seqs[agent[i]].append(i)
    succ = [list(s) for s in problem.successors]
    for seq in seqs:
        for a, b in itertools.pairwise(seq):
            succ[a].append(b)
    # a release (k, i) holds every other task of agent k until i ends
    for k, i in problem.releases:
        succ[i].extend(t for t in seqs[k] if t != i)
    ends = [start[i] + dur[i] for i in range(n)]
    before = _block_arcs(problem, agent, seqs, ends, succ)
    found = _longest_paths(dur, succ)
    if found is None:
        return None
    est, order = found
    if any(est[i] != 0 for i in problem.running):
        return None
    if any(est[x] + dur[x] > est[a] + dur[a] for x, a in before):
        return None
    tail = [0] * n
    for i in reversed(order):
        tail[i] = dur[i] + max((tail[j] for j in succ[i]), default=0)
    makespan = max((est[i] + dur[i] for i in range(n)), default=0)
    end = tuple(est[i] + dur[i] for i in range(n))
    return Incumbent(tuple(agent), tuple(est), end, makespan, tuple(tail))


def _block_arcs(
    problem: SchedulingProblem,
    agent: Sequence[int],
    seqs: Sequence[Sequence[int]],
    ends: Sequence[int],
    succ: list[list[int]],
) -> list[tuple[int, int]]:
    """Block (k, a, u) as the checker reads it: every task x of agent k (but a and u)
    ends by the end of a or starts once u has ended. With a on agent k, the side is the
    order: tasks after a wait for u (an arc u -> x added to ``succ``), tasks before it
    end before a starts. Otherwise the side is read from ``ends`` (the schedule the
    order comes from); the pairs (x, a) returned must still be checked: x ends by a."""
    before: list[tuple[int, int]] = []
    for k, a, u in problem.blocks:
        seq = seqs[k]
        if agent[a] == k:
            at = seq.index(a)
            succ[u].extend(x for x in seq[at + 1 :] if x != u)
            continue
        for x in seq:
            if x in (a, u):
                continue
            if ends[x] <= ends[a]:
                before.append((x, a))
            else:
                succ[u].append(x)
    return before


def _longest_paths(
    dur: Sequence[int], succ: Sequence[Sequence[int]]
) -> tuple[list[int], list[int]] | None:
    """Earliest starts in the graph ``succ`` and a topological order, or None on a cycle."""
    n = len(dur)
    indeg = [0] * n
    for s in succ:
        for j in s:
            indeg[j] += 1
    est = [0] * n
    stack = [i for i in range(n) if indeg[i] == 0]
    order: list[int] = []
    while stack:
        i = stack.pop()
        order.append(i)
        e = est[i] + dur[i]
        for j in succ[i]:
            if est[j] < e:
                est[j] = e
            indeg[j] -= 1
            if indeg[j] == 0:
                stack.append(j)
    return (est, order) if len(order) == n else None


def skeleton_bound(problem: SchedulingProblem, inc: Incumbent, freed: set[int]) -> int:
    """A lower bound on the makespan of a neighbourhood's submodel: the longest path
    through what it keeps (kept tasks in their order, precedence, releases), freed tasks
    at their shortest duration and on no agent. When it equals the incumbent's makespan,
    a longest path avoids the neighbourhood and solving it cannot help."""
    n = len(problem.tasks)
    dur = [
        min(d for _, d in problem.modes[i]) if i in freed else inc.duration(problem, i)
        for i in range(n)
    ]
    succ = [list(s) for s in problem.successors]
    firsts: dict[int, list[int]] = {}
    for k, seq in enumerate(inc.sequences(len(problem.agents))):
        kept = [i for i in seq if i not in freed]
        for a, b in itertools.pairwise(kept):
            succ[a].append(b)
        firsts[k] = kept
    for k, i in problem.releases:
        succ[i].extend(t for t in firsts[k] if t != i)
    # a block whose failing task a is kept on its agent: the kept tasks after it wait
    for k, a, u in problem.blocks:
        if a not in freed and inc.agent[a] == k:
            kept = firsts[k]
            succ[u].extend(x for x in kept[kept.index(a) + 1 :] if x != u)
    found = _longest_paths(dur, succ)
    if found is None:
        return 0
    est = found[0]
    return max((est[i] + dur[i] for i in range(n)), default=0)


@dataclass(frozen=True)
class LnsBudget:
    """How long the LNS may run and how each submodel is solved."""

    deadline: float
    """``time.perf_counter()`` value at which to stop."""
    deterministic_time: float | None = None
    """Total CP-SAT work limit of all submodels; with one worker, same answer every time."""
    step_time_s: float = 1.0
    """Wall-clock limit of one submodel."""
    step_deterministic_time: float = 0.02
    """Work limit of one submodel."""
    seed: int = 0
    """Seed of every random choice of the thread, and of its CP-SAT runs."""
    workers: int = 1
    """CP-SAT workers per submodel."""
    parameters: Callable[[Any], None] | None = None
    """Applies the user's further CP-SAT parameters to a submodel's parameters."""
    kinds: tuple[str, ...] = ("window", "critical", "agents", "random")
    """Neighbourhood kinds to draw from (keys of :data:`NEIGHBOURHOODS`)."""
    size0: float = 20.0
    """Tasks freed by a first step of each kind."""
    growth: float = 1.15
    """Factor by which a kind's size grows after an optimal step, shrinks after a timeout."""
    skip_hopeless: bool = True
    """Skip neighbourhoods a longest path avoids (off only to measure what it saves)."""
    adaptive: bool = True
    """Draw kinds by improvements per unit of work (off: uniformly, to measure)."""
    compress: bool = True
    """Leave the suffix out of submodels (off only to measure what it saves)."""
    stop_when_stalled: bool = False
    """Stop once the time (or work) since the last improvement is at least what came
    before it and a quarter of the budget: the caller has a better use for the rest."""


@dataclass
class LnsStats:
    """What the LNS did: per neighbourhood kind [steps, improving, solved optimally]."""

    steps: dict[str, list[int]] = field(default_factory=dict)
    deterministic_time: float = 0.0
    stalled: bool = False

    def record(self, kind: str, improved: bool, optimal: bool) -> None:
        """Count one step."""
        row = self.steps.setdefault(kind, [0, 0, 0])
        row[0] += 1
        row[1] += improved
        row[2] += optimal

    def summary(self) -> str:
        """One line for a log."""
        kinds = ", ".join(f"{k} {n}/{i}/{o}" for k, (n, i, o) in sorted(self.steps.items()))
        stall = ", stalled" if self.stalled else ""
        return f"work {self.deterministic_time:.3f}{stall}; steps/improving/optimal: {kinds}"


Neighbourhood = Callable[[SchedulingProblem, Incumbent, int, random.Random], set[int]]


def _window(problem: SchedulingProblem, inc: Incumbent, k: int, rng: random.Random) -> set[int]:
    """``k`` tasks consecutive in start time, on every agent."""
    order = _movable_by_start(problem, inc)
    a = rng.randrange(max(1, len(order) - k + 1))
    return set(order[a : a + k])


def _critical_window(
    problem: SchedulingProblem, inc: Incumbent, k: int, rng: random.Random
) -> set[int]:
    """The ``k`` tasks starting nearest to a random critical task: only a change around
    a longest path can shorten the makespan."""
    critical = [i for i in inc.critical() if i not in problem.running]
    order = _movable_by_start(problem, inc)
    if not critical or not order:
        return _window(problem, inc, k, rng)
    c = rng.choice(critical)
    at = order.index(c)
    a = max(0, min(at - k // 2, len(order) - k))
    return set(order[a : a + k])


def _agents(problem: SchedulingProblem, inc: Incumbent, k: int, rng: random.Random) -> set[int]:
    """``k`` tasks consecutive in start time on a few random agents."""
    n_agents = len(problem.agents)
    chosen = set(rng.sample(range(n_agents), max(1, min(n_agents, rng.randint(2, 4)))))
    order = [i for i in _movable_by_start(problem, inc) if inc.agent[i] in chosen]
    a = rng.randrange(max(1, len(order) - k + 1))
    return set(order[a : a + k])


def _random(problem: SchedulingProblem, inc: Incumbent, k: int, rng: random.Random) -> set[int]:
    """``k`` tasks at random."""
    order = _movable_by_start(problem, inc)
    return set(rng.sample(order, min(k, len(order))))


NEIGHBOURHOODS: dict[str, Neighbourhood] = {
    "window": _window,
    "critical": _critical_window,
    "agents": _agents,
    "random": _random,
}


def _movable_by_start(problem: SchedulingProblem, inc: Incumbent) -> list[int]:
    running = set(problem.running)
    tasks = [i for i in range(len(problem.tasks)) if i not in running]
    return sorted(tasks, key=lambda i: (inc.start[i], i))


class Pool:
    """The best schedule and the best bound so far, shared by the threads of one solve."""

    def __init__(self, incumbent: Incumbent, lower_bound: int) -> None:
        self._lock = threading.Lock()
        self.incumbent = incumbent
        self.lower_bound = lower_bound
        self.closed = False
        """Set when no further search is wanted (the whole model proved its answer)."""
        self.improved_at = time.perf_counter()
        """When the makespan last went down (``time.perf_counter()``)."""

    def offer(self, candidate: Incumbent) -> bool:
        """Take ``candidate`` if it is no worse (equal makespans are taken, so the LNS
        can move along plateaus); whether it was taken."""
        with self._lock:
            if candidate.makespan > self.incumbent.makespan:
                return False
            if candidate.makespan < self.incumbent.makespan:
                self.improved_at = time.perf_counter()
            self.incumbent = candidate
            return True

    def raise_bound(self, bound: int) -> None:
        """A proven lower bound on the makespan."""
        with self._lock:
            self.lower_bound = max(self.lower_bound, bound)

    def finished(self) -> bool:
        """Whether the incumbent is proven optimal or the search was closed."""
        return self.closed or self.incumbent.makespan <= self.lower_bound


def improve(
    problem: SchedulingProblem, pool: Pool, budget: LnsBudget, stats: LnsStats | None = None
) -> None:
    """Improve the pool's incumbent by LNS steps until the budget is spent or the pool
    is finished."""
    _Lns(problem, pool, budget, stats if stats is not None else LnsStats()).run()


_STEP_WORK = 2e-3
"""Work charged per solved submodel beyond CP-SAT's own count (building it in Python)."""
_WORK_SCALE = 1.25
"""CP-SAT counts a submodel's work lighter than the whole model's for the same CPU
time (measured: 1.0-1.5 times on fattahi17-20, kacem4, the assembly domains); the
LNS charges more so that a work limit costs about as much time either way."""
_CHECK_WORK = 2e-4
"""Work charged per neighbourhood skipped as hopeless, so a work limit always ends."""


class _Lns:
    """The LNS loop of one thread: pick a neighbourhood kind (adaptively, by
    improvements per unit of work), size it, skip it if hopeless, solve it."""

    def __init__(
        self, problem: SchedulingProblem, pool: Pool, budget: LnsBudget, stats: LnsStats
    ) -> None:
        self.p, self.pool, self.budget, self.stats = problem, pool, budget, stats
        self.rng = random.Random(budget.seed)
        self.kinds = list(budget.kinds)
        self.size = dict.fromkeys(self.kinds, budget.size0)
        # optimistic start so that every kind is tried early
        self.gain = dict.fromkeys(self.kinds, 1.0)
        self.work = dict.fromkeys(self.kinds, budget.step_deterministic_time)
        self.movable = len(problem.tasks) - len(problem.running)
        self.spent = 0.0
        self.hopeless = 0
        self.began = self.last_gain_at = time.perf_counter()
        self.last_gain_work = 0.0

    def run(self) -> None:
        """Steps until the deadline, the work limit, a proven optimum or a stall."""
        while self.movable > 0 and not self.pool.finished():
            left = self.budget.deadline - time.perf_counter()
            work_left = (
                None
                if self.budget.deterministic_time is None
                else (self.budget.deterministic_time - self.spent)
            )
            if left <= 0.01 or (work_left is not None and work_left <= 0):
                break
            if self.budget.stop_when_stalled and self._stalled():
                self.stats.stalled = True
                break
            self._step(left, work_left)
        self.stats.deterministic_time += self.spent

    def _stalled(self) -> bool:
        # measured in work when there is a work limit, so the answer stays reproducible
        if self.budget.deterministic_time is not None:
            since, before = self.spent - self.last_gain_work, self.last_gain_work
            total = self.budget.deterministic_time
        else:
            # other threads share the pool: any improvement counts
            now, last = time.perf_counter(), max(self.last_gain_at, self.pool.improved_at)
            since, before = now - last, last - self.began
            total = self.budget.deadline - self.began
        return since >= max(before, 0.25 * total)

    def _pick(self) -> str:
        if not self.budget.adaptive:
            return self.kinds[self.rng.randrange(len(self.kinds))]
        rates = [self.gain[k] / self.work[k] for k in self.kinds]
        floor = 0.05 * max(rates)
        return self.rng.choices(self.kinds, [max(r, floor) for r in rates])[0]

    def _learn(self, kind: str, gain: float, work: float) -> None:
        self.gain[kind] = 0.8 * self.gain[kind] + 0.2 * gain
        self.work[kind] = 0.8 * self.work[kind] + 0.2 * work
        self.spent += work

    def _step(self, left: float, work_left: float | None) -> None:
        incumbent = self.pool.incumbent
        kind = self._pick()
        k = max(2, min(self.movable, round(self.size[kind])))
        freed = NEIGHBOURHOODS[kind](self.p, incumbent, k, self.rng)
        if not freed:
            self._learn(kind, 0.0, _CHECK_WORK)
            return
        floor = max(self.pool.lower_bound, skeleton_bound(self.p, incumbent, freed))
        if len(freed) == self.movable:
            # nothing kept: the skeleton bound holds for the whole problem
            self.pool.raise_bound(floor)
        if self.budget.skip_hopeless and floor >= incumbent.makespan:
            self.stats.record(kind + "-hopeless", False, True)
            self._learn(kind, 0.0, _CHECK_WORK)
            self.hopeless += 1
            if self.hopeless >= 10:
                self._resize(kind, grow=True)
                self.hopeless = 0
            return
        self.hopeless = 0
        sub = _SubModel(self.p, incumbent, freed, floor, self.budget.compress)
        solver = self._solver(left, work_left)
        code = solver.solve(sub.model)
        optimal = code == cp_model.OPTIMAL
        better = None
        if code in (cp_model.OPTIMAL, cp_model.FEASIBLE):
            better = incumbent_of(self.p, *sub.read(solver))
        improved = better is not None and better.makespan < incumbent.makespan
        self.stats.record(kind, improved, optimal)
        work = _WORK_SCALE * solver.deterministic_time + _STEP_WORK
        self._learn(kind, float(improved), work)
        if improved:
            self.last_gain_at, self.last_gain_work = time.perf_counter(), self.spent
        if better is not None:
            self.pool.offer(better)
            if optimal and len(freed) == self.movable:
                # every task was free: the submodel was the whole problem
                self.pool.raise_bound(better.makespan)
        # grow a neighbourhood the solver proves quickly, shrink one it cannot finish
        self._resize(kind, grow=optimal)

    def _resize(self, kind: str, grow: bool) -> None:
        g = self.budget.growth
        self.size[kind] = (
            min(float(self.movable), self.size[kind] * g) if grow else max(2.0, self.size[kind] / g)
        )

    def _solver(self, left: float, work_left: float | None) -> cp_model.CpSolver:
        """A CP-SAT solver for one submodel. With a work limit, only work limits it (the
        wall clock would make the answer depend on the machine's load)."""
        solver = cp_model.CpSolver()
        params = solver.parameters
        # the submodels are small and many: probing and symmetry detection cost more
        # than they save (measured on mk10: 1.6x faster steps, as many improvements)
        params.cp_model_probing_level = 0
        params.symmetry_level = 0
        params.catch_sigint_signal = False  # see cpsat.CpSatSolver._cp_solver
        if self.budget.parameters is not None:
            self.budget.parameters(params)
        params.num_workers = self.budget.workers
        params.random_seed = self.rng.randrange(1 << 30)
        step_work = self.budget.step_deterministic_time
        if work_left is None:
            params.max_time_in_seconds = min(self.budget.step_time_s, left)
            params.max_deterministic_time = step_work
        else:
            params.max_time_in_seconds = left
            params.max_deterministic_time = min(step_work, work_left)
        return solver


def mode_literals(
    model: cp_model.CpModel,
    i: int,
    start: Any,
    modes: Sequence[tuple[int, int]],
    per_agent: list[list[Any]],
) -> dict[int, Any]:
    """Task ``i``'s choice of agent: per mode ``(k, d)`` a literal and an optional
    interval of size d at ``start`` on agent k's list (the whole model shares this)."""
    lits: dict[int, Any] = {}
    for k, d in modes:
        x = model.new_bool_var(f"x{i}_{k}")
        per_agent[k].append(model.new_optional_fixed_size_interval_var(start, d, x, f"t{i}_{k}"))
        lits[k] = x
    return lits


class _SubModel:
    """CP-SAT model of one neighbourhood.

    Freed tasks choose their agent and position; kept tasks keep their agent and their
    order on it. Tasks starting before every freed one are constants. Kept tasks
    starting after every freed one ends (the suffix) are left out: with their order
    fixed, the longest path from a suffix task to the end is its incumbent tail, so an
    arc into the suffix becomes ``makespan >= end + tail`` (freed tasks then stay
    ahead of the suffix on their agent). This keeps the submodel to the tasks around
    the neighbourhood, which is what makes a step cheap.
    """

    def __init__(
        self,
        problem: SchedulingProblem,
        inc: Incumbent,
        freed: set[int],
        lower_bound: int,
        compress: bool = True,
    ) -> None:
        self.p = problem
        self.inc = inc
        self.model = cp_model.CpModel()
        self.freed = freed
        self.seqs = inc.sequences(len(problem.agents))
        t0 = min(inc.start[i] for i in freed)
        running = set(problem.running)
        n = len(problem.tasks)
        self.fixed = [i in running or (i not in freed and inc.start[i] < t0) for i in range(n)]
        self.suffix = self._suffix() if compress else [False] * n
        self.start: dict[int, Any] = {}
        self.end: dict[int, Any] = {}
        self.chosen: dict[int, dict[int, Any]] = {}
        self.per_agent: list[list[Any]] = [[] for _ in problem.agents]
        self.floor = lower_bound
        self._fixed_blocks()
        self._task_intervals()
        self._select_one_agent()
        self._precedence()
        self._kept_order()
        self._releases()
        self._blocks()
        self._no_overlap()
        self._into_suffix()
        self._makespan()
        self._hint()

    def _suffix(self) -> list[bool]:
        """Kept tasks starting once every freed task has ended; none if a release
        task would be among them (it holds an agent the freed tasks may move to)."""
        inc, n = self.inc, len(self.p.tasks)
        cut = self._block_cut(max(inc.end[i] for i in self.freed))
        suffix = [
            not self.fixed[i] and i not in self.freed and inc.start[i] >= cut for i in range(n)
        ]
        if any(suffix[i] for _, i in self.p.releases):
            return [False] * n
        # every arc out of the suffix must stay inside it (zero durations could break this)
        if any(suffix[i] and not suffix[j] for i, j in self.p.precedence):
            return [False] * n
        for seq in self.seqs:
            seen = False
            for i in seq:
                if seen and not suffix[i]:
                    return [False] * n
                seen = seen or suffix[i]
        return suffix

    def _block_cut(self, cut: int) -> int:
        """The suffix's start, moved past blocks so that each block (k, a, u) has a and
        u both in the suffix with a on agent k (its constraint is then the suffix's
        kept order) or neither, and every suffix task of agent k starting once a and u
        have ended (it waits for u, which the submodel states by u's end and a tail)."""
        inc = self.inc
        moved = True
        while moved:
            moved = False
            for k, a, u in self.p.blocks:
                inside = inc.agent[a] == k and inc.start[a] >= cut and inc.start[u] >= cut
                if inside:
                    continue
                # start + 1: a task of zero duration at the cut leaves the suffix too
                past = max(inc.end[a], inc.end[u], inc.start[a] + 1, inc.start[u] + 1)
                if past > cut:
                    cut, moved = past, True
        return cut

    def _fixed_blocks(self) -> None:
        """Fixed tasks as constant intervals, contiguous ones merged: free tasks may
        still use the gaps between them."""
        spans: list[list[tuple[int, int]]] = [[] for _ in self.p.agents]
        for i, fixed in enumerate(self.fixed):
            if fixed and self.inc.duration(self.p, i) > 0:
                spans[self.inc.agent[i]].append((self.inc.start[i], self.inc.end[i]))
        for k, items in enumerate(spans):
            merged: list[list[int]] = []
            for s, e in sorted(items):
                if merged and merged[-1][1] == s:
                    merged[-1][1] = e
                else:
                    merged.append([s, e])
            for s, e in merged:
                self.per_agent[k].append(
                    self.model.new_fixed_size_interval_var(s, e - s, f"fix{k}_{s}")
                )

    def _task_intervals(self) -> None:
        """A start per modelled task; a fixed agent and duration for kept tasks, an
        optional interval per allowed agent for freed ones (eqs. 4, 5, 11)."""
        m, horizon = self.model, self.inc.makespan
        for i, modes in enumerate(self.p.modes):
            if self.fixed[i] or self.suffix[i]:
                continue
            if i not in self.freed or len(modes) == 1:
                k = self.inc.agent[i] if i not in self.freed else modes[0][0]
                d = self.p.durations[i][k]
                s = m.new_int_var(0, max(0, horizon - d), f"s{i}")
                self.per_agent[k].append(m.new_fixed_size_interval_var(s, d, f"t{i}"))
                self.start[i], self.end[i] = s, s + d
                self.chosen[i] = {k: True}
                continue
            shortest = min(d for _, d in modes)
            s = m.new_int_var(0, max(0, horizon - shortest), f"s{i}")
            e = m.new_int_var(shortest, max(shortest, horizon), f"e{i}")
            lits = mode_literals(m, i, s, modes, self.per_agent)
            m.add(e == s + sum(d * lits[k] for k, d in modes))
            self.start[i], self.end[i], self.chosen[i] = s, e, lits

    def _select_one_agent(self) -> None:
        """Eq. (9): exactly one agent per freed task."""
        for lits in self.chosen.values():
            if len(lits) > 1:
                self.model.add_exactly_one(lits.values())

    def _precedence(self) -> None:
        """Eq. (6) among modelled tasks; a fixed task's end is a constant."""
        for i, j in self.p.precedence:
            if (self.fixed[i] and self.fixed[j]) or self.suffix[j]:
                continue
            self.model.add(self._start_of(j) >= self._end_of(i))

    def _kept_order(self) -> None:
        """Kept tasks stay in their incumbent order on their agent, after the agent's
        fixed tasks: this is what makes the submodel small to search."""
        for seq in self.seqs:
            prev: int | None = None
            for i in seq:
                if i in self.freed or self.suffix[i]:
                    continue
                if prev is not None and not (self.fixed[prev] and self.fixed[i]):
                    self.model.add(self._start_of(i) >= self._end_of(prev))
                prev = i

    def _releases(self) -> None:
        """An unavailable agent is blocked from 0 until its release tasks end (one
        interval up to the last of them: two intervals from 0 would overlap)."""
        per_agent: dict[int, list[int]] = {}
        for k, i in self.p.releases:
            per_agent.setdefault(k, []).append(i)
        m = self.model
        for k, tasks in per_agent.items():
            known = max((self.inc.end[i] for i in tasks if self.fixed[i]), default=0)
            ends = [self.end[i] for i in tasks if not self.fixed[i]]
            if not ends:
                if known > 0:
                    self.per_agent[k].append(m.new_fixed_size_interval_var(0, known, f"r{k}"))
                continue
            if len(ends) == 1 and known == 0:
                until = ends[0]
            else:
                until = m.new_int_var(known, max(known, self.inc.makespan), f"r{k}")
                m.add_max_equality(until, [*ends, known])
            self.per_agent[k].append(m.new_interval_var(0, until, until, f"r{k}"))

    def _blocks(self) -> None:
        """Block (k, a, u), as the checker reads it: a task on agent k other than a and
        u ends by the end of a or starts once u has ended. Stated for every modelled
        task that may take agent k and every fixed one on it (unless a and u are fixed
        too: the incumbent keeps it); suffix tasks wait for u (:meth:`_into_suffix`),
        or, with a and u in the suffix, come after every modelled task of agent k."""
        for b, (k, a, u) in enumerate(self.p.blocks):
            if self.suffix[a] and self.suffix[u]:
                continue
            ea, eu = self._end_of(a), self._end_of(u)
            settled = self.fixed[a] and self.fixed[u]
            for x in range(len(self.p.tasks)):
                if x in (a, u) or self.suffix[x]:
                    continue
                if self.fixed[x]:
                    if settled or self.inc.agent[x] != k:
                        continue
                    on: list[Any] = []
                else:
                    lits = self.chosen[x]
                    if k not in lits:
                        continue
                    on = [] if len(lits) == 1 else [lits[k]]
                self._either(on, (self._end_of(x), ea), (eu, self._start_of(x)), f"z{b}_{x}")

    def _either(
        self, on: list[Any], first: tuple[Any, Any], second: tuple[Any, Any], name: str
    ) -> None:
        """``first[0] <= first[1]`` or ``second[0] <= second[1]`` when every literal of
        ``on`` holds; a side between constants is decided here."""
        sides = []
        for lo, hi in (first, second):
            if isinstance(lo, int) and isinstance(hi, int):
                if lo <= hi:
                    return  # this side holds already
                continue
            sides.append((lo, hi))
        m = self.model
        if not sides:
            if on:
                m.add_bool_or([~x for x in on])  # neither side can hold: not on agent k
            else:
                never = m.new_bool_var(name)
                m.add_bool_or([never])
                m.add_bool_or([~never])
        elif len(sides) == 1:
            m.add(sides[0][0] <= sides[0][1]).only_enforce_if(on)
        else:
            z = m.new_bool_var(name)
            m.add(sides[0][0] <= sides[0][1]).only_enforce_if([*on, z])
            m.add(sides[1][0] <= sides[1][1]).only_enforce_if([*on, ~z])

    def _no_overlap(self) -> None:
        """Eq. (8): one task at a time per agent."""
        for intervals in self.per_agent:
            if len(intervals) > 1:
                self.model.add_no_overlap(intervals)

    def _into_suffix(self) -> None:
        """Every arc into the suffix, as ``makespan >= end + tail`` (constant when the
        arc starts at a fixed task, folded into the floor)."""
        self.makespan = self.model.new_int_var(0, self.inc.makespan, "makespan")
        tail, m = self.inc.tail, self.model
        for i, j in self.p.precedence:
            if self.suffix[j] and not self.suffix[i]:
                self._at_least(i, tail[j])
        for k, seq in enumerate(self.seqs):
            first = next((i for i in seq if self.suffix[i]), None)
            if first is None:
                continue
            before = [i for i in seq if not self.suffix[i] and i not in self.freed]
            if before:
                self._at_least(before[-1], tail[first])
            for i, lits in self.chosen.items():
                if i in self.freed and k in lits and len(lits) > 1:
                    d = self.p.durations[i][k]
                    m.add(self.makespan >= self.start[i] + d + tail[first]).only_enforce_if(lits[k])
                elif i in self.freed and k in lits:
                    self._at_least(i, tail[first])
            for kk, r in self.p.releases:
                if kk == k:
                    self._at_least(r, tail[first])
            for kk, _, u in self.p.blocks:
                # the suffix of a blocked agent starts once a and u have ended (_block_cut)
                if kk == k and not self.suffix[u]:
                    self._at_least(u, tail[first])

    def _at_least(self, i: int, tail: int) -> None:
        if self.fixed[i]:
            self.floor = max(self.floor, self.inc.end[i] + tail)
        else:
            self.model.add(self.makespan >= self.end[i] + tail)

    def _makespan(self) -> None:
        """Eqs. (3), (7), at most the incumbent's makespan (equal is accepted, so the
        search can move along plateaus)."""
        fixed_end = max((self.inc.end[i] for i, f in enumerate(self.fixed) if f), default=0)
        floor = min(max(self.floor, fixed_end), self.inc.makespan)
        self.model.add(self.makespan >= floor)
        for i in self.start:
            if not self.p.successors[i]:
                self.model.add(self.makespan >= self.end[i])
        self.model.minimize(self.makespan)

    def _hint(self) -> None:
        """The incumbent for the kept tasks only: placing the freed ones is left to
        CP-SAT, so a step that cannot shorten the makespan may still return a different
        schedule of the same makespan, and the search moves along plateaus (measured:
        mean gap 3.6% instead of 4.1% on mk05-07, mk10 at 10 s of one thread)."""
        m = self.model
        for i, s in self.start.items():
            if i not in self.freed:
                m.add_hint(s, self.inc.start[i])
        m.add_hint(self.makespan, self.inc.makespan)

    def _start_of(self, i: int) -> Any:
        return self.inc.start[i] if self.fixed[i] else self.start[i]

    def _end_of(self, i: int) -> Any:
        return self.inc.end[i] if self.fixed[i] else self.end[i]

    def read(self, solver: cp_model.CpSolver) -> tuple[list[int], list[int]]:
        """Agent and start per task in the solver's best solution; suffix tasks get
        their incumbent start pushed past the makespan, which keeps them last on their
        agent in the order the caller derives from these starts."""
        agent, start = list(self.inc.agent), list(self.inc.start)
        for i, flag in enumerate(self.suffix):
            if flag:
                start[i] += self.inc.makespan + 1
        for i, s in self.start.items():
            start[i] = int(solver.value(s))
            lits = self.chosen[i]
            if len(lits) > 1:
                agent[i] = next(k for k, x in lits.items() if solver.boolean_value(x))
            else:
                agent[i] = next(iter(lits))
        return agent, start
