"""The MILP of a determinized problem, written once for every MILP backend.

Paper Sec. IV-A states the low-level problem as a constraint program (eqs. 3-11);
this module linearises it into plain arrays: columns with bounds and integrality,
rows ``lower <= a . v <= upper`` grouped into named families. The two MILP
solvers only load it: ``highs`` passes the arrays to highspy in one call (the fast
route), ``pyomo`` turns each family into one indexed Pyomo constraint for any
Pyomo MILP solver (the swappable route). The formulation's meaning lives here
alone, so the two cannot drift apart.

Columns, with ``H`` the makespan of a valid schedule (so some optimum is <= H):

- ``s[i]`` continuous start, in ``[head_i, H - tail_i - p_min_i]``;
- ``x[i,k]`` binary, task i on agent k (eq. 9), only for tasks left with two or
  more modes: a task with one mode has its agent as a constant;
- ``y[i,j]`` binary (i < j), i before j, only for pairs that could meet on an agent;
- ``z[b,i]`` binary, task i ends before block b begins rather than starting after it
  ends, only where the HTN leaves both possible;
- ``C`` integer makespan in ``[LB, H]`` (eq. 3 minimises it).

The end of a task is the expression ``s[i] + sum_k p[i,k] x[i,k]``: eqs. (4), (5)
and (11) are substituted rather than given variables of their own.

Why this linearisation (each point is a choice against a textbook alternative):

1. *Disjunctive, not time-indexed.* Durations of 10-25 over horizons of hundreds
   would need ``tasks x agents x H`` binaries time-indexed; big-M disjunctions need
   one binary per mode and per pair that could collide.
2. *One sequencing binary per task pair, not per pair and agent.* A task occupies
   a single agent, so the order of i and j matters only on the agent both took;
   each shared agent gets its two rows, switched off by ``x`` unless both tasks are
   on it, all driven by the same ``y[i,j]``.
3. *Only pairs that could meet.* Pairs the HTN orders (transitive closure of the
   precedence pairs) never overlap; nor do pairs whose time windows on an agent
   cannot intersect. Neither gets a ``y``.
4. *A big-M per row, from the bounds, from a good horizon.* ``H`` is the best of a
   dispatching-rule schedule and a valid warm start, the start windows follow from
   it with precedence heads and tails, and each row's M is the least value that
   relaxes it, ``p[i,k] + ub(s_i) - lb(s_j)``, not one global constant: a smaller M
   gives a tighter LP relaxation. Modes that cannot finish within H are dropped.
5. *Only C is integer.* With the binaries fixed, what is left is a system of
   difference constraints with integer right-hand sides: its vertices are integral,
   so integer starts come for free, and an integer objective lets the solver round
   its dual bound up.
6. *Redundant agent-load rows.* ``C >= t + sum_{i: head_i >= t} p[i,k] x[i,k] + min
   tail`` per agent and threshold t (and the same from the tails' side, and after
   a release) are implied by no-overlap, but the LP relaxation of big-M
   disjunctions cannot see them; they give the bound its assignment part and cut
   the solve time of 40-task assembly problems several-fold (measured).

Blocks (an agent idle from the end of one task until another ends) get one more
disjunction per task that could fall into them, written the same way.

What a backend does around the model is shared too: :class:`MilpOptions` (threads, gap,
hint, redundant rows, log) and :class:`MilpSolver`, which builds the model from the best
known start and leaves a subclass only the solve of a model that needs one.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from pydantic import Field

from hindsched.core.schedule import Assignment, Schedule, Status, check_schedule
from hindsched.core.scheduling import SchedulingProblem
from hindsched.core.solver import Solver, SolverOptions
from hindsched.solvers.dispatch import dispatch_schedule

__all__ = [
    "FAMILIES",
    "MilpModel",
    "MilpOptions",
    "MilpSolver",
    "Start",
    "build_milp",
    "describe",
    "milp_result",
    "starting_point",
]

FAMILIES: dict[str, str] = {
    "assign": "eq. (9): exactly one agent per task",
    "precedence": "eq. (6): HTN order, s[j] >= end(i)",
    "makespan": "eq. (7): C >= end(i) + the fastest chain after i",
    "no_overlap": "eq. (8): i before j or j before i on an agent both took",
    "running": "eq. (10): nothing starts on an agent before its running task ends",
    "release": "an agent starts nothing before its release task ends",
    "block": "an agent does nothing from the end of task a until task u ends",
    "agent_load": "redundant: C >= the work given to each agent",
}
"""Row families, in the order their rows appear, with what each enforces."""

_INF = math.inf
_MIN_TIME_S = 0.01
"""The least time limit a backend's solve is given."""


class _Expr:
    """A linear expression over column indices plus a constant."""

    __slots__ = ("const", "terms")

    def __init__(self, terms: dict[int, float] | None = None, const: float = 0.0) -> None:
        self.terms = terms if terms is not None else {}
        self.const = const

    def __add__(self, other: _Expr | float) -> _Expr:
        if not isinstance(other, _Expr):
            return _Expr(dict(self.terms), self.const + other)
        terms = dict(self.terms)
        for c, v in other.terms.items():
            terms[c] = terms.get(c, 0.0) + v
        return _Expr(terms, self.const + other.const)

    __radd__ = __add__

    def __mul__(self, factor: float) -> _Expr:
        return _Expr({c: v * factor for c, v in self.terms.items()}, self.const * factor)

    __rmul__ = __mul__

    def __neg__(self) -> _Expr:
        return self * -1.0

    def __sub__(self, other: _Expr | float) -> _Expr:
        return self + (-other)

    def __rsub__(self, other: float) -> _Expr:
        return (-self) + other


@dataclass(frozen=True)
class Start:
    """What a MILP solve starts from: the best valid schedule known and the horizon H."""

    incumbent: Schedule | None
    horizon: int


def starting_point(
    problem: SchedulingProblem, warm_start: Schedule | None, dispatch: bool = True
) -> Start:
    """The better of a dispatching-rule schedule (unless ``dispatch`` is off) and a
    complete, valid warm start.

    Its makespan is H, the horizon every bound and big-M is derived from; without
    either (the dispatcher fails on infeasible problems, and on some with blocks)
    H is the problem's trivial horizon, the sum of the longest modes.
    """
    candidates = [dispatch_schedule(problem)] if dispatch else []
    if warm_start is not None and warm_start.has_solution:
        candidates.append(Schedule.from_assignments(Status.FEASIBLE, warm_start.assignments))
    valid = [s for s in candidates if s.has_solution and not check_schedule(problem, s)]
    if not valid:
        return Start(None, problem.horizon())
    best = min(valid, key=lambda s: s.makespan or 0)
    return Start(best, int(best.makespan or 0))


@dataclass
class MilpModel:
    """The columns and rows of one problem's MILP (see the module docstring).

    Rows are stored compressed by row: the entries of row ``r`` are
    ``index[starts[r]:starts[r+1]]`` with coefficients ``value[...]``.
    """

    problem: SchedulingProblem
    horizon: int
    lower: int
    """A lower bound on the makespan, known before solving."""
    columns: list[tuple[str, tuple[int, ...]]]
    """``(kind, key)`` per column: ``("s", (i,))``, ``("x", (i, k))``, ``("y", (i, j))``,
    ``("z", (b, i))``, ``("C", ())``."""
    col_lower: np.ndarray
    col_upper: np.ndarray
    integer: np.ndarray
    makespan: int
    s: list[int]
    x: list[dict[int, int]]
    """Per task, agent -> column of x; empty when one mode is left."""
    modes: list[dict[int, int]]
    """Per task, the modes left (agent -> duration) after the horizon cut."""
    y: dict[tuple[int, int], int]
    z: dict[tuple[int, int], int]
    row_family: list[str]
    row_lower: np.ndarray
    row_upper: np.ndarray
    starts: np.ndarray
    index: np.ndarray
    value: np.ndarray
    infeasible: str | None = None
    """Why no schedule within the horizon exists, when that is known without solving."""

    @property
    def num_rows(self) -> int:
        return len(self.row_family)

    def rows_of(self, family: str) -> Iterator[int]:
        """The row numbers of one family."""
        return (r for r, f in enumerate(self.row_family) if f == family)

    def row(self, r: int) -> tuple[np.ndarray, np.ndarray]:
        """Column indices and coefficients of row ``r``."""
        lo, hi = self.starts[r], self.starts[r + 1]
        return self.index[lo:hi], self.value[lo:hi]

    def violations(self, values: np.ndarray, tol: float = 1e-6) -> list[str]:
        """Every bound and row ``values`` violates (for tests and debugging)."""
        out = []
        for c, (kind, key) in enumerate(self.columns):
            v = values[c]
            if v < self.col_lower[c] - tol or v > self.col_upper[c] + tol:
                out.append(f"{kind}{key} = {v} outside [{self.col_lower[c]}, {self.col_upper[c]}]")
        for r in range(self.num_rows):
            idx, coef = self.row(r)
            act = float(coef @ values[idx])
            if act < self.row_lower[r] - tol or act > self.row_upper[r] + tol:
                out.append(
                    f"{self.row_family[r]} row {r}: {act} outside "
                    f"[{self.row_lower[r]}, {self.row_upper[r]}]"
                )
        return out

    def column_values(self, schedule: Schedule) -> np.ndarray | None:
        """Column values of a complete schedule of makespan <= H, or None if it does
        not fit this model (then it cannot seed the solver)."""
        p = self.problem
        by_task = schedule.by_task()
        values = np.zeros(len(self.columns))
        start = [0] * len(p.tasks)
        for i, task in enumerate(p.tasks):
            a = by_task.get(task)
            k = p.agent_index.get(a.agent, -1) if a is not None else -1
            if a is None or k not in self.modes[i]:
                return None
            start[i] = a.start
            values[self.s[i]] = a.start
            for kk, col in self.x[i].items():
                values[col] = 1.0 if kk == k else 0.0
        for (i, j), col in self.y.items():
            values[col] = 1.0 if (start[i], i) < (start[j], j) else 0.0
        end = [start[i] + by_task[t].end - by_task[t].start for i, t in enumerate(p.tasks)]
        for (b, i), col in self.z.items():
            values[col] = 1.0 if end[i] <= end[p.blocks[b][1]] else 0.0
        values[self.makespan] = schedule.makespan or 0
        if (schedule.makespan or 0) > self.horizon:
            return None
        return values

    def read(self, values: np.ndarray) -> list[Assignment]:
        """The schedule of a solver's column values.

        Each task gets the agent its x picks; tasks are then placed, in the order of
        their (floating-point) starts, as early as predecessors, agent and releases
        allow. Precedence, no-overlap and releases all separate starts by at least a
        positive duration, so that order is consistent even within the solver's
        tolerances, and the placement is valid and never later than the solver's.
        """
        p = self.problem
        agent = []
        for i in range(len(p.tasks)):
            cols = self.x[i]
            if cols:
                agent.append(max(cols, key=lambda k: values[cols[k]]))
            else:
                agent.append(next(iter(self.modes[i])))
        raw = [float(values[self.s[i]]) for i in range(len(p.tasks))]
        order = sorted(range(len(p.tasks)), key=lambda i: (raw[i], i))
        placed = _place(p, order, agent, raw)
        if p.blocks and check_schedule(p, Schedule.from_assignments(Status.FEASIBLE, placed)):
            # moving a block's first task earlier moved the block under a task: keep the
            # solver's own starts
            placed = [
                Assignment(a.task, a.agent, s, s + a.end - a.start)
                for a, s in zip(placed, (round(raw[i]) for i in order), strict=True)
            ]
        return placed


def _place(
    problem: SchedulingProblem, order: list[int], agent: list[int], raw: list[float]
) -> list[Assignment]:
    released_by: dict[int, list[int]] = {}
    for k, r in problem.releases:
        released_by.setdefault(k, []).append(r)
    end: dict[int, int] = {}
    free = [0] * len(problem.agents)
    out = []
    for i in order:
        k = agent[i]
        # a task the solver put after a block's end stays after it
        waits = [
            u
            for kk, a, u in problem.blocks
            if kk == k
            and i not in (a, u)
            and raw[i] + 1e-3 >= raw[u] + problem.durations[u][agent[u]]
        ]
        start = max(
            [free[k]]
            + [end.get(q, 0) for q in problem.predecessors[i]]
            + [end.get(r, 0) for r in released_by.get(k, ()) if r != i]
            + [end.get(u, 0) for u in waits]
        )
        d = problem.durations[i][k]
        end[i] = free[k] = start + d
        out.append(Assignment(problem.tasks[i], problem.agents[k], start, start + d))
    return out


def build_milp(problem: SchedulingProblem, horizon: int, redundant: bool = True) -> MilpModel:
    """The MILP of ``problem`` restricted to makespans <= ``horizon``."""
    return _Builder(problem, horizon, redundant).model()


class _Builder:
    """Collects columns and rows; one row family per method, named as in FAMILIES."""

    def __init__(self, problem: SchedulingProblem, horizon: int, redundant: bool) -> None:
        self.p = problem
        self.H = horizon
        self.redundant = redundant
        self.running = set(problem.running)
        self.infeasible: str | None = None
        self.avail = [0] * len(problem.agents)  # when the running task of each agent ends
        for i in problem.running:
            k, d = problem.modes[i][0]
            self.avail[k] = d
        self._cut_modes()
        self._bounds()
        self.columns: list[tuple[str, tuple[int, ...]]] = []
        self.col_lower: list[float] = []
        self.col_upper: list[float] = []
        self.integer: list[bool] = []
        self.row_family: list[str] = []
        self.row_lower: list[float] = []
        self.row_upper: list[float] = []
        self.starts: list[int] = [0]
        self.index: list[int] = []
        self.value: list[float] = []

    # ---- preprocessing: modes, heads, tails, windows -------------------------------

    def _cut_modes(self) -> None:
        """Drop modes no schedule of makespan <= H uses: an agent doing the task that
        releases it, and modes too long to fit between the task's head and tail."""
        p = self.p
        blocked = {(r, k) for k, r in p.releases}
        self.modes = [
            dict(m) if i in self.running else {k: d for k, d in m if (i, k) not in blocked}
            for i, m in enumerate(p.modes)
        ]
        for _ in range(2):  # cutting modes lengthens heads and tails: cut once more
            if not self._heads_and_tails():
                return
            for i, m in enumerate(self.modes):
                if i in self.running:
                    continue
                fits = {
                    k: d
                    for k, d in m.items()
                    if max(self.ready[i], self.avail[k]) + d + self.tail[i] <= self.H
                }
                if not fits:
                    self.infeasible = f"task {p.tasks[i]} fits no agent within {self.H}"
                    return
                self.modes[i] = fits
        self._heads_and_tails()

    def _heads_and_tails(self) -> bool:
        """Earliest starts (by precedence and the running tasks) and the fastest work
        every task must still be followed by; False when a task has no mode left."""
        p = self.p
        order = p.topological_order or ()
        n = len(p.tasks)
        for i, m in enumerate(self.modes):
            if not m:
                self.infeasible = f"task {p.tasks[i]} has no agent it may use"
                return False
        self.ready = [0] * n  # all predecessors have ended
        self.head = [0] * n
        earliest_end = [0] * n
        for i in order:
            ready = max((earliest_end[q] for q in p.predecessors[i]), default=0)
            self.ready[i] = ready
            if i in self.running:
                earliest_end[i] = next(iter(self.modes[i].values()))
                continue
            self.head[i] = min(max(ready, self.avail[k]) for k in self.modes[i])
            earliest_end[i] = min(max(ready, self.avail[k]) + d for k, d in self.modes[i].items())
        self.tail = [0] * n
        for i in reversed(order):
            self.tail[i] = max(
                (min(self.modes[j].values()) + self.tail[j] for j in p.successors[i]), default=0
            )
        return True

    def _bounds(self) -> None:
        """Start windows and the makespan's lower bound."""
        p = self.p
        n = len(p.tasks)
        if self.infeasible is not None:
            self.lo, self.hi = [0] * n, [0] * n
            self.lower = min(p.lower_bound(), self.H)
            return
        self.pmin = [min(m.values()) for m in self.modes]
        self.pmax = [max(m.values()) for m in self.modes]
        self.lo = [0 if i in self.running else self.head[i] for i in range(n)]
        self.hi = [
            0 if i in self.running else self.H - self.tail[i] - self.pmin[i] for i in range(n)
        ]
        for i in range(n):
            if self.lo[i] > self.hi[i]:
                self.infeasible = f"task {p.tasks[i]} cannot start within the horizon {self.H}"
        chains = max((self.head[i] + self.pmin[i] + self.tail[i] for i in range(n)), default=0)
        self.lower = min(max(p.lower_bound(), chains), self.H)

    @property
    def reach(self) -> list[int]:
        if not hasattr(self, "_reach"):
            self._reach = self._ordered()
        return self._reach

    def _ordered(self) -> list[int]:
        """Per task, the bitset of tasks the HTN forces after it (transitive closure)."""
        reach = [0] * len(self.p.tasks)
        for i in reversed(self.p.topological_order or ()):
            for j in self.p.successors[i]:
                reach[i] |= (1 << j) | reach[j]
        return reach

    # ---- columns and expressions ---------------------------------------------------

    def _column(self, kind: str, key: tuple[int, ...], lo: float, hi: float, integer: bool) -> int:
        self.columns.append((kind, key))
        self.col_lower.append(lo)
        self.col_upper.append(hi)
        self.integer.append(integer)
        return len(self.columns) - 1

    def _make_columns(self) -> None:
        n = len(self.p.tasks)
        self.s = [self._column("s", (i,), self.lo[i], self.hi[i], False) for i in range(n)]
        self.x: list[dict[int, int]] = []
        for i, m in enumerate(self.modes):
            cols = {}
            if len(m) > 1:
                cols = {k: self._column("x", (i, k), 0, 1, True) for k in sorted(m)}
            self.x.append(cols)
        self.y: dict[tuple[int, int], int] = {}
        self.pairs = self._pairs()
        for i, j in self.pairs:
            self.y[i, j] = self._column("y", (i, j), 0, 1, True)
        self.z: dict[tuple[int, int], int] = {}
        self.block_sides = self._block_sides()
        for (b, i), sides in self.block_sides.items():
            if sides == (True, True):
                self.z[b, i] = self._column("z", (b, i), 0, 1, True)
        self.C = self._column("C", (), self.lower, self.H, True)

    def _pairs(self) -> dict[tuple[int, int], list[int]]:
        """Unordered task pairs that could overlap on a shared agent, with those agents."""
        reach = self.reach
        on: list[list[int]] = [[] for _ in self.p.agents]
        for i, m in enumerate(self.modes):
            if i not in self.running:
                for k in m:
                    on[k].append(i)
        pairs: dict[tuple[int, int], list[int]] = {}
        for k, tasks in enumerate(on):
            for a, i in enumerate(tasks):
                for j in tasks[a + 1 :]:
                    if (reach[i] >> j) & 1 or (reach[j] >> i) & 1:
                        continue
                    pi, pj = self.modes[i][k], self.modes[j][k]
                    if self.hi[i] + pi <= self.lo[j] or self.hi[j] + pj <= self.lo[i]:
                        continue  # their windows on k cannot intersect
                    pairs.setdefault((i, j), []).append(k)
        return pairs

    def start(self, i: int) -> _Expr:
        return _Expr({self.s[i]: 1.0})

    def on(self, i: int, k: int) -> _Expr:
        """1 when task i is on agent k (a constant for a task with one mode left)."""
        if k not in self.modes[i]:
            return _Expr()
        if not self.x[i]:
            return _Expr(const=1.0)
        return _Expr({self.x[i][k]: 1.0})

    def duration(self, i: int) -> _Expr:
        """p_i = sum_k p[i,k] x[i,k] (eqs. 4, 5, 11)."""
        if not self.x[i]:
            return _Expr(const=float(next(iter(self.modes[i].values()))))
        return _Expr({self.x[i][k]: float(d) for k, d in self.modes[i].items()})

    def end(self, i: int) -> _Expr:
        return self.start(i) + self.duration(i)

    def _ge(self, family: str, expr: _Expr, rhs: float) -> None:
        """Add the row ``expr >= rhs``."""
        self._row(family, expr, rhs - expr.const, _INF)

    def _eq(self, family: str, expr: _Expr, rhs: float) -> None:
        self._row(family, expr, rhs - expr.const, rhs - expr.const)

    def _row(self, family: str, expr: _Expr, lo: float, hi: float) -> None:
        terms = [(c, v) for c, v in expr.terms.items() if v != 0.0]
        self.row_family.append(family)
        self.row_lower.append(lo)
        self.row_upper.append(hi)
        self.index.extend(c for c, _ in terms)
        self.value.extend(v for _, v in terms)
        self.starts.append(len(self.index))

    # ---- row families --------------------------------------------------------------

    def _assign(self) -> None:
        """Eq. (9): exactly one agent per task."""
        for cols in self.x:
            if cols:
                self._eq("assign", _Expr(dict.fromkeys(cols.values(), 1.0)), 1.0)

    def _precedence(self) -> None:
        """Eq. (6): s[j] >= end(i) for every HTN pair."""
        for i, j in self.p.precedence:
            self._ge("precedence", self.start(j) - self.end(i), 0.0)

    def _makespan(self) -> None:
        """Eq. (7), with the fastest chain after each task: C >= end(i) + tail_i."""
        C = _Expr({self.C: 1.0})
        for i in range(len(self.p.tasks)):
            self._ge("makespan", C - self.end(i), float(self.tail[i]))

    def _no_overlap(self) -> None:
        """Eq. (8): on each agent k both could take, i before j (y = 1) or j before i.

        ``i before j``: ``s[j] - s[i] + M (1 - y) + M (2 - x[i,k] - x[j,k]) >= p[i,k]``
        and ``j before i``: ``s[i] - s[j] + M' y + M' (2 - x[i,k] - x[j,k]) >= p[j,k]``,
        with M = p[i,k] + ub(s[i]) - lb(s[j]) the least value relaxing the first. This
        family is most of the model, so its rows are written out term by term.
        """
        for (i, j), agents in self.pairs.items():
            y = self.y[i, j]
            si, sj = self.s[i], self.s[j]
            for k in agents:
                xi, xj = self.x[i].get(k), self.x[j].get(k)
                singles = (xi is None) + (xj is None)  # their x is the constant 1
                for a, sa, b, sb, y_coef in ((i, si, j, sj, -1.0), (j, sj, i, si, 1.0)):
                    p = self.modes[a][k]
                    big_m = float(p + self.hi[a] - self.lo[b])
                    terms = {sb: 1.0, sa: -1.0, y: y_coef * big_m}
                    for x in (xi, xj):
                        if x is not None:
                            terms[x] = -big_m
                    # constants: M (1 - y) brings M, y-coefficient -M; M' y brings none
                    const = (big_m if y_coef < 0 else 0.0) + big_m * (2 - singles)
                    self._ge("no_overlap", _Expr(terms, const), float(p))

    def _running(self) -> None:
        """Eq. (10): a task on the agent of a running task starts after it."""
        for i in self.p.running:
            k, d = self.p.modes[i][0]
            for j, m in enumerate(self.modes):
                if j != i and k in m and self.lo[j] < d:
                    self._ge("running", self.start(j) - d * self.on(j, k), 0.0)

    def _releases(self) -> None:
        """Agent k starts nothing before its release task r ends (if it takes the task)."""
        for k, r in self.p.releases:
            latest_end = self.hi[r] + self.pmax[r]
            for j, m in enumerate(self.modes):
                if j == r or k not in m:
                    continue
                big_m = float(latest_end - self.lo[j])
                if big_m <= 0:
                    continue
                expr = self.start(j) - self.end(r) + big_m * (1.0 - self.on(j, k))
                self._ge("release", expr, 0.0)

    def _block_sides(self) -> dict[tuple[int, int], tuple[bool, bool]]:
        """Per block b = (k, a, u) and task i that could be on k: whether i may end
        before the block begins, and whether it may start after the block ends. Only
        pairs the HTN does not settle already (i before a, or u before i) are kept."""
        reach = self.reach
        sides = {}
        for b, (k, a, u) in enumerate(self.p.blocks):
            for i, m in enumerate(self.modes):
                if i in (a, u) or k not in m:
                    continue
                if (reach[i] >> a) & 1 or (reach[u] >> i) & 1:
                    continue
                before = not (reach[a] >> i) & 1  # a before i: i ends after a ends
                after = not (reach[i] >> u) & 1  # i before u: i starts before u ends
                sides[b, i] = (before, after)
        return sides

    def _blocks(self) -> None:
        """Block b = (k, a, u): a task on k ends by end(a) (z = 1) or starts at end(u)."""
        for (b, i), (before, after) in self.block_sides.items():
            k, a, u = self.p.blocks[b]
            off = 1.0 - self.on(i, k)
            m_before = float(max(0, self.hi[i] + self.pmax[i] - self.lo[a] - self.pmin[a]))
            m_after = float(max(0, self.hi[u] + self.pmax[u] - self.lo[i]))
            if not before and not after:
                self._ge("block", -self.on(i, k), 0.0)  # i cannot be on k at all
                continue
            if before:
                side = off if not after else off + (1.0 - _Expr({self.z[b, i]: 1.0}))
                self._ge("block", self.end(a) - self.end(i) + m_before * side, 0.0)
            if after:
                side = off if not before else off + _Expr({self.z[b, i]: 1.0})
                self._ge("block", self.start(i) - self.end(u) + m_after * side, 0.0)

    def _load(self) -> None:
        """Redundant: an agent's work fits before C, after its running task or release.

        Per agent k and each threshold t among the heads of its tasks, the tasks that
        cannot start before t run one after the other on k, and the fastest tail of
        them follows: ``C >= max(t, avail_k) + work_k(t) + min tail``; and the same
        from the tails' side, with thresholds on the tails.
        """
        C = _Expr({self.C: 1.0})
        for k in range(len(self.p.agents)):
            tasks = [j for j, m in enumerate(self.modes) if j not in self.running and k in m]
            if not tasks:
                continue
            for t in sorted({self.lo[j] for j in tasks}):
                group = [j for j in tasks if self.lo[j] >= t]
                self._ge(
                    "agent_load",
                    C - self._work(group, k),
                    float(max(t, self.avail[k]) + min(self.tail[j] for j in group)),
                )
            for q in sorted({self.tail[j] for j in tasks})[1:]:
                group = [j for j in tasks if self.tail[j] >= q]
                first = max(min(self.lo[j] for j in group), self.avail[k])
                self._ge("agent_load", C - self._work(group, k), float(first + q))
        for k, r in self.p.releases:
            work = self.end(r)
            for j, m in enumerate(self.modes):
                if j != r and j not in self.running and k in m:
                    work = work + m[k] * self.on(j, k)
            self._ge("agent_load", C - work, 0.0)

    def _work(self, tasks: list[int], k: int) -> _Expr:
        work = _Expr()
        for j in tasks:
            work = work + self.modes[j][k] * self.on(j, k)
        return work

    def model(self) -> MilpModel:
        if self.infeasible is None:
            self._make_columns()
            self._assign()
            self._precedence()
            self._makespan()
            self._no_overlap()
            self._running()
            self._releases()
            self._blocks()
            if self.redundant:
                self._load()
        else:
            self.s, self.x, self.y, self.z = [], [], {}, {}
            self.C = -1
        return MilpModel(
            problem=self.p,
            horizon=self.H,
            lower=self.lower,
            columns=self.columns,
            col_lower=np.array(self.col_lower, dtype=np.float64),
            col_upper=np.array(self.col_upper, dtype=np.float64),
            integer=np.array(self.integer, dtype=bool),
            makespan=self.C,
            s=self.s,
            x=self.x,
            modes=self.modes,
            y=self.y,
            z=self.z,
            row_family=self.row_family,
            row_lower=np.array(self.row_lower, dtype=np.float64),
            row_upper=np.array(self.row_upper, dtype=np.float64),
            starts=np.array(self.starts, dtype=np.int32),
            index=np.array(self.index, dtype=np.int32),
            value=np.array(self.value, dtype=np.float64),
            infeasible=self.infeasible,
        )


def milp_result(
    model: MilpModel,
    start: Start,
    values: np.ndarray | None,
    bound: float | None,
    proven_infeasible: bool,
    solver: str,
) -> Schedule:
    """The schedule a MILP backend reports, the same way for every backend.

    ``values`` are the solver's best column values (None without a solution),
    ``bound`` its dual bound. The better of that solution and the incumbent is
    returned, ``optimal`` when the bound (rounded up: the makespan is an integer)
    reaches it; with neither, ``infeasible`` if the solver proved it, else ``unknown``.
    """
    best = start.incumbent
    if values is not None:
        found = Schedule.from_assignments(Status.FEASIBLE, model.read(values), solver=solver)
        if not check_schedule(model.problem, found) and (
            best is None or (found.makespan or 0) <= (best.makespan or 0)
        ):
            best = found
    if best is None:
        status = Status.INFEASIBLE if proven_infeasible else Status.UNKNOWN
        return Schedule(status, solver=solver)
    makespan = int(best.makespan or 0)
    lb = model.lower
    # "infeasible" although the incumbent fits the model means numerical trouble: trust
    # neither that verdict nor the bound that came with it
    if bound is not None and math.isfinite(bound) and not proven_infeasible:
        lb = max(lb, math.ceil(bound - 1e-6))
    lb = min(lb, makespan)
    status = Status.OPTIMAL if lb >= makespan else Status.FEASIBLE
    return Schedule(status, best.assignments, makespan, lb, solver)


class MilpOptions(SolverOptions):
    """Options every MILP backend takes."""

    threads: int = Field(default=1, ge=1, description="solver threads")
    mip_gap: float = Field(
        default=0.0, ge=0, description="stop at this relative gap (0: prove optimality)"
    )
    hint: bool = Field(
        default=True,
        description="start from a dispatching-rule schedule; its makespan also sets the big-Ms",
    )
    redundant: bool = Field(default=True, description="add the redundant agent-load rows")
    log: bool = Field(default=False, description="print the solver's log")


class MilpSolver(Solver):
    """A backend of this module's MILP: the model is built from the best known start
    (:func:`starting_point`); a subclass solves it when there is something to solve."""

    Options = MilpOptions
    options: MilpOptions

    def _solve(
        self, problem: SchedulingProblem, warm_start: Schedule | None, time_limit_s: float
    ) -> Schedule:
        deadline = time.perf_counter() + time_limit_s
        start = starting_point(problem, warm_start, self.options.hint)
        model = build_milp(problem, start.horizon, self.options.redundant)
        known = start.incumbent
        if model.infeasible is not None or (
            known is not None and (known.makespan or 0) <= model.lower
        ):  # no schedule exists, or the start already meets the lower bound
            return milp_result(model, start, None, None, model.infeasible is not None, self.name)
        return self._solve_model(model, start, deadline)

    def _solve_model(self, model: MilpModel, start: Start, deadline: float) -> Schedule:
        """The schedule of ``model`` from ``start`` (:func:`milp_result`), the solve ending
        by ``deadline`` (a ``time.perf_counter`` reading; see :func:`seconds_left`)."""
        raise NotImplementedError


def seconds_left(deadline: float) -> float:
    """The time limit a solve that must end by ``deadline`` gets now (at least 0.01 s)."""
    return max(_MIN_TIME_S, deadline - time.perf_counter())


def describe(model: MilpModel) -> Mapping[str, Any]:
    """Sizes of the model, for logs and benchmarks."""
    kinds: dict[str, int] = {}
    for kind, _ in model.columns:
        kinds[kind] = kinds.get(kind, 0) + 1
    rows: dict[str, int] = {}
    for f in model.row_family:
        rows[f] = rows.get(f, 0) + 1
    return {"columns": kinds, "rows": rows, "nonzeros": len(model.index)}
