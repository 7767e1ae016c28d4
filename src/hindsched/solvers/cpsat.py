"""The CP-SAT low-level solver: the paper's flexible-job-shop constraint program (eqs. 3-11).

One optional interval per (task, agent) on the task's start variable, exactly one
chosen per task (eq. 9), no overlap per agent (eq. 8), HTN precedence (eq. 6),
running tasks fixed at 0 on their agent (eq. 10), makespan minimised (eqs. 3, 7).
Strengthened beyond the paper with variable domains cut to a dispatching-rule
horizon, a lower bound on the makespan, a redundant cumulative over all tasks,
a first solution as hint, and a mitigation problem's blocks (a robot down from
the end of its failing attempt until its reset ends) as intervals.

On a problem of at least ``lns_min_tasks`` tasks that the whole model does not
solve within its probe (a share of the limits), the best schedule is improved by
the large neighbourhood search of :mod:`hindsched.solvers.cpsat_lns`, one thread
per worker; once it stalls, the whole model runs again from its best schedule,
which may still prove it optimal (blocks and releases included: mitigation
problems get the LNS too). Small problems, the searches' hundreds of short
solves, never leave the whole model; a work limit with one worker keeps the
answer reproducible on either path.
"""

from __future__ import annotations

import math
import threading
import time
from typing import Any

from ortools.sat.python import cp_model
from pydantic import Field

from hindsched.core.errors import ConfigError
from hindsched.core.schedule import Assignment, Schedule, Status, check_schedule
from hindsched.core.scheduling import SchedulingProblem
from hindsched.core.solver import Solver, SolverOptions
from hindsched.solvers.cpsat_lns import (
    Incumbent,
    LnsBudget,
    LnsStats,
    Pool,
    improve,
    incumbent_of,
    mode_literals,
)
from hindsched.solvers.dispatch import dispatch_schedule

__all__ = ["CpSatOptions", "CpSatSolver"]

_STATUS = {
    cp_model.OPTIMAL: Status.OPTIMAL,
    cp_model.FEASIBLE: Status.FEASIBLE,
    cp_model.INFEASIBLE: Status.INFEASIBLE,
}


class CpSatOptions(SolverOptions):
    """Options of the CP-SAT solver."""

    workers: int = Field(default=1, ge=1, description="CP-SAT workers (1 is reproducible)")
    max_deterministic_time: float | None = Field(
        default=None, gt=0, description="work limit; with 1 worker, same answer every time"
    )
    redundant: bool = Field(default=True, description="add the redundant cumulative")
    block_intervals: bool = Field(
        default=True,
        description="state a mitigation block as one interval in its agent's no overlap "
        "(false: one disjunction per task that may take the agent)",
    )
    hint: bool = Field(
        default=True, description="hint a dispatching-rule schedule if no warm start"
    )
    log: bool = Field(default=False, description="print CP-SAT's search log")
    parameters: dict[str, Any] = Field(
        default_factory=dict, description="further CP-SAT parameters, by their field name"
    )
    lns: bool = Field(
        default=True,
        description="when the whole model is not solved in its share of the limits, "
        "improve its best schedule by large neighbourhood search",
    )
    lns_min_tasks: int = Field(
        default=30, ge=1, description="fewest tasks (not running) a problem needs for the LNS"
    )
    lns_probe: float | None = Field(
        default=None,
        gt=0,
        le=1,
        description="share of the time (and work) limit the whole model has alone first "
        "(default: 0.5 with one worker, 0.1 with more; 1 turns the LNS off)",
    )
    lns_threads: int = Field(
        default=4,
        ge=1,
        description="most LNS threads, one per worker; further workers run the whole model "
        "beside them",
    )
    lns_step_time_s: float = Field(
        default=1.0, gt=0, description="wall-clock limit of one LNS submodel (a safety net)"
    )
    lns_step_deterministic_time: float = Field(
        default=0.02, gt=0, description="work limit of one LNS submodel"
    )


class CpSatSolver(Solver):
    """OR-Tools CP-SAT on the flexible-job-shop constraint program (paper eqs. 3-11), with
    a large neighbourhood search (:mod:`hindsched.solvers.cpsat_lns`) on problems the
    whole model does not solve quickly."""

    name = "cpsat"
    Options = CpSatOptions
    options: CpSatOptions

    def _solve(
        self, problem: SchedulingProblem, warm_start: Schedule | None, time_limit_s: float
    ) -> Schedule:
        deadline = time.perf_counter() + time_limit_s
        work = self.options.max_deterministic_time
        model, starts = self._whole_model(problem, warm_start)
        if not self._lns_applies(problem):
            return self._solve_whole(model, time_limit_s, work)
        # the probe: the whole model alone, with every worker, for a share of the limits
        share = self._probe_share()
        solver = self._cp_solver(time_limit_s * share, None if work is None else work * share)
        status = self._run(solver, model)
        if status in (Status.OPTIMAL, Status.INFEASIBLE):
            return self._solve_whole_result(solver, model, status)
        bound = problem.lower_bound()
        if status is Status.FEASIBLE:
            starts = [Schedule.from_assignments(status, model.read(solver)), *starts]
            bound = max(bound, round(solver.best_objective_bound))
        work_left = None if work is None else max(1e-3, work - solver.deterministic_time)
        pool = _start_pool(problem, starts, bound)
        if pool is None:
            # nothing to start an LNS from: the whole model keeps the rest of the limits
            return self._solve_whole(model, max(0.01, deadline - time.perf_counter()), work_left)
        self._search(problem, pool, deadline, work_left)
        return self._pool_result(problem, pool)

    def _probe_share(self) -> float:
        if self.options.lns_probe is not None:
            return self.options.lns_probe
        # one worker is how the searches solve their many small problems, which the
        # whole model often proves: give it half; with more workers (large problems,
        # the command line, the benchmark) the LNS is where the time pays
        return 0.5 if self.options.workers == 1 else 0.1

    def _whole_model(
        self, problem: SchedulingProblem, warm_start: Schedule | None
    ) -> tuple[_Model, list[Schedule]]:
        """The whole model, hinted, and the complete schedules known before solving."""
        initial = dispatch_schedule(problem)
        complete = warm_start is not None and not check_schedule(problem, warm_start)
        hint = warm_start if warm_start is not None and warm_start.has_solution else None
        if hint is None and self.options.hint and initial.has_solution:
            hint = initial
        # a valid schedule bounds the optimum; a partial or stale one only guides the search
        starts = [s for s in (initial, warm_start if complete else None) if s is not None]
        starts = [s for s in starts if s.has_solution and s.makespan is not None]
        horizon = min([problem.horizon()] + [s.makespan or 0 for s in starts])
        model = _Model(problem, horizon, self.options.redundant, self.options.block_intervals)
        if hint is not None:
            model.hint(hint, with_makespan=hint is initial or complete)
        return model, starts

    def _lns_applies(self, problem: SchedulingProblem) -> bool:
        """Never on the small problems the searches solve by the hundred (the whole
        model is best there), nor when the whole model gets the whole limit."""
        movable = len(problem.tasks) - len(problem.running)
        return (
            self.options.lns and self._probe_share() < 1 and movable >= self.options.lns_min_tasks
        )

    def _solve_whole(self, model: _Model, time_limit_s: float, work: float | None) -> Schedule:
        """The whole model alone, as in the paper."""
        solver = self._cp_solver(time_limit_s, work)
        return self._solve_whole_result(solver, model, self._run(solver, model))

    def _search(
        self, problem: SchedulingProblem, pool: Pool, deadline: float, work: float | None
    ) -> None:
        """The LNS in one thread per worker (up to ``lns_threads``), the whole model with
        the remaining workers beside it; once every LNS thread stalls, the whole model
        (again, from the pool's best) gets what is left: it may prove the schedule
        optimal. With one worker and a work limit this is deterministic."""
        workers = self.options.workers
        threads = min(workers, self.options.lns_threads)
        whole = None
        if workers > threads:
            whole = _WholeModelRun(self, problem, pool, workers - threads, deadline, work)
            whole.start()
        stats = [LnsStats() for _ in range(threads)]
        helpers = [
            threading.Thread(
                target=improve,
                args=(problem, pool, self._budget(deadline, work, t), stats[t]),
                daemon=True,
            )
            for t in range(1, threads)
        ]
        try:
            for h in helpers:
                h.start()
            improve(problem, pool, self._budget(deadline, work, 0), stats[0])
        except BaseException:
            # Ctrl-C: no CP-SAT thread may outlive the interpreter
            pool.closed = True
            if whole is not None:
                whole.stop()
            raise
        finally:
            for h in helpers:
                if h.is_alive():
                    h.join()
        if self.options.log:
            for t, st in enumerate(stats):
                print(f"cpsat LNS thread {t}: {st.summary()}; best {pool.incumbent.makespan}")
        stalled = all(s.stalled for s in stats) and not pool.finished()
        if whole is not None:
            if stalled:
                whole.wait(deadline)
            whole.stop()
            return
        left = None if work is None else work - max(s.deterministic_time for s in stats)
        if stalled and deadline - time.perf_counter() > 0.01 and (left is None or left > 0):
            _WholeModelRun(self, problem, pool, workers, deadline, left).run()

    def _budget(self, deadline: float, work: float | None, thread: int) -> LnsBudget:
        """The LNS limits of one thread; each thread has its own seed."""
        return LnsBudget(
            stop_when_stalled=True,
            deadline=deadline,
            deterministic_time=work,
            step_time_s=self.options.lns_step_time_s,
            step_deterministic_time=self.options.lns_step_deterministic_time,
            seed=self.options.seed + 7919 * thread,
            parameters=self._user_parameters,
        )

    def _run(self, solver: cp_model.CpSolver, model: _Model) -> Status:
        code = solver.solve(model.model)
        if code == cp_model.MODEL_INVALID:
            raise ConfigError(f"solver cpsat: CP-SAT refused the model: {solver.solution_info()}")
        return _STATUS.get(code, Status.UNKNOWN)

    def _solve_whole_result(
        self, solver: cp_model.CpSolver, model: _Model, status: Status
    ) -> Schedule:
        if status not in (Status.OPTIMAL, Status.FEASIBLE):
            return Schedule(status, solver=self.name)
        bound = round(solver.best_objective_bound)
        return Schedule.from_assignments(status, model.read(solver), bound, self.name)

    def _pool_result(self, problem: SchedulingProblem, pool: Pool) -> Schedule:
        best = pool.incumbent
        status = Status.OPTIMAL if best.makespan <= pool.lower_bound else Status.FEASIBLE
        return Schedule.from_assignments(
            status, best.assignments(problem), pool.lower_bound, self.name
        )

    def _cp_solver(self, time_limit_s: float, work: float | None) -> cp_model.CpSolver:
        """A CP-SAT solver with this solver's options."""
        solver = cp_model.CpSolver()
        params = solver.parameters
        params.max_time_in_seconds = time_limit_s
        params.num_workers = self.options.workers
        params.random_seed = self.options.seed
        if work is not None:
            params.max_deterministic_time = work
        params.log_search_progress = self.options.log
        # Ctrl-C is Python's: CP-SAT's own handler would end the search early and return
        # as if its limit was hit (often with no schedule), so the caller reported a
        # missing schedule instead of an interruption; now KeyboardInterrupt is raised
        # once the current solve returns (running it in a thread to stop it at once
        # made the interpreter abort at exit now and then)
        params.catch_sigint_signal = False
        self._user_parameters(params)
        return solver

    def _user_parameters(self, params: Any) -> None:
        for key, value in self.options.parameters.items():
            _set_parameter(params, key, value)


class _WholeModelRun(cp_model.CpSolverSolutionCallback):
    """The whole model restarted from the pool's best schedule, below its makespan and
    above its bound; its solutions and bounds go to the pool, and it stops once the
    pool is proven optimal. Runs here or in a background thread."""

    def __init__(
        self,
        owner: CpSatSolver,
        problem: SchedulingProblem,
        pool: Pool,
        workers: int,
        deadline: float,
        work: float | None,
    ) -> None:
        super().__init__()
        self.pool = pool
        best = pool.incumbent
        opts = owner.options
        self.m = _Model(problem, best.makespan, opts.redundant, opts.block_intervals)
        self.m.hint(Schedule.from_assignments(Status.FEASIBLE, best.assignments(problem)), True)
        self.m.model.add(self.m.makespan >= pool.lower_bound)
        self.solver = owner._cp_solver(max(0.01, deadline - time.perf_counter()), work)
        self.solver.parameters.num_workers = workers
        self.solver.best_bound_callback = lambda b: pool.raise_bound(math.ceil(b - 1e-6))
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.code: Any = cp_model.UNKNOWN

    def start(self) -> None:
        """Solve in a background thread."""
        self.thread.start()

    def wait(self, deadline: float) -> None:
        """Wait for the background solve to end on its own, at most until ``deadline``."""
        self.thread.join(max(0.0, deadline - time.perf_counter()))

    def stop(self) -> None:
        """Stop solving and wait for the thread."""
        self.solver.stop_search()
        self.thread.join()

    def run(self) -> None:
        """Solve; a proof of optimality closes the pool."""
        self.code = self.solver.solve(self.m.model, self)
        if self.code == cp_model.MODEL_INVALID:
            return  # the probe solved the same model: only a broken restart lands here
        if self.code in (cp_model.OPTIMAL, cp_model.FEASIBLE):
            self.pool.raise_bound(round(self.solver.best_objective_bound))
        if self.code in (cp_model.OPTIMAL, cp_model.INFEASIBLE):
            # infeasible below the pool's makespan and above its bound: the pool is optimal
            self.pool.closed = True

    def on_solution_callback(self) -> None:
        """Offer the solution to the pool."""
        agent = [
            next(iter(lits))
            if len(lits) == 1
            else next(k for k, x in lits.items() if self.boolean_value(x))
            for lits in self.m.chosen
        ]
        start = [self.value(s) for s in self.m.start]
        found = incumbent_of(self.m.p, agent, start)
        if found is not None:
            self.pool.offer(found)
        if self.pool.finished():
            self.stop_search()


def _start_pool(problem: SchedulingProblem, schedules: list[Schedule], bound: int) -> Pool | None:
    """A pool holding the best of the given complete schedules, made semi-active."""
    best: Incumbent | None = None
    for s in schedules:
        by = s.by_task()
        agent = [problem.agent_index[by[t].agent] for t in problem.tasks]
        found = incumbent_of(problem, agent, [by[t].start for t in problem.tasks])
        if found is not None and (best is None or found.makespan < best.makespan):
            best = found
    return None if best is None else Pool(best, bound)


def _by_agent(releases: Any, end: Any) -> dict[int, list[Any]]:
    """The ends of each agent's release tasks."""
    out: dict[int, list[Any]] = {}
    for k, i in releases:
        out.setdefault(k, []).append(end[i])
    return out


def _set_parameter(params: Any, key: str, value: Any) -> None:
    if key.startswith("_") or not hasattr(params, key):
        raise ConfigError(f"solver cpsat: unknown CP-SAT parameter {key}")
    try:
        current = getattr(params, key)
        if hasattr(current, "append") and not isinstance(current, str):
            for item in value if isinstance(value, list) else [value]:
                current.append(item)
        else:
            setattr(params, key, value)
    except (TypeError, ValueError) as err:
        raise ConfigError(f"solver cpsat: parameter {key}: {err}") from None


def _interval_blocks(problem: SchedulingProblem) -> frozenset[int]:
    """The blocks (k, a, u) that are an interval ``[end a, end u)`` on agent k, as a
    mitigation problem's are: a is pinned to k and precedes u, u is never on k and
    takes time, no two of them on k start at the end of the same task, and every
    task k may do takes time. There, every task on k other than a and u avoids the
    interval exactly when it ends by the end of a or starts once u has ended (the
    checker's reading), and in every valid schedule the intervals of agent k overlap
    neither each other, its release interval nor a itself."""
    if not problem.blocks:
        return frozenset()
    precedence = set(problem.precedence)
    positive = {
        k
        for k in range(len(problem.agents))
        if all(d > 0 for m in problem.modes for kk, d in m if kk == k)
    }
    chosen: set[int] = set()
    seen: set[tuple[int, int]] = set()
    for b, (k, a, u) in enumerate(problem.blocks):
        pinned = len(problem.modes[a]) == 1 and problem.modes[a][0][0] == k
        if (
            pinned
            and k in positive
            and (a, u) in precedence
            and all(kk != k and d > 0 for kk, d in problem.modes[u])
            and (k, a) not in seen
        ):
            chosen.add(b)
            seen.add((k, a))
    return frozenset(chosen)


class _Model:
    """The CP-SAT variables and constraints of one problem, one constraint family per method."""

    def __init__(
        self, problem: SchedulingProblem, horizon: int, redundant: bool, intervals: bool = True
    ) -> None:
        self.p = problem
        self.model = cp_model.CpModel()
        self.horizon = horizon
        self.start: list[Any] = []
        self.end: list[Any] = []
        self.size: list[Any] = []
        self.main: list[Any] = []
        self.chosen: list[dict[int, Any]] = []
        self.per_agent: list[list[Any]] = [[] for _ in problem.agents]
        self._task_intervals()
        self._select_one_agent()
        self._precedence()
        self._releases()
        self._blocks(intervals)
        self._no_overlap()
        self._makespan()
        if redundant:
            self._redundant_cumulative()

    def _task_intervals(self) -> None:
        """Eqs. (4), (5), (10), (11): a start, an end and an optional interval per agent."""
        m, running = self.model, set(self.p.running)
        for i, modes in enumerate(self.p.modes):
            sizes = sorted({d for _, d in modes})
            latest = max(0, self.horizon - sizes[0])
            s = m.new_constant(0) if i in running else m.new_int_var(0, latest, f"s{i}")
            if len(modes) == 1:
                k, d = modes[0]
                size = m.new_constant(d)
                e = m.new_int_var(d, max(d, self.horizon), f"e{i}")
                iv = m.new_interval_var(s, size, e, f"t{i}")
                self.per_agent[k].append(iv)
                self.chosen.append({k: True})
            else:
                size = m.new_int_var_from_domain(cp_model.Domain.from_values(sizes), f"d{i}")
                e = m.new_int_var(sizes[0], max(sizes[0], self.horizon), f"e{i}")
                iv = m.new_interval_var(s, size, e, f"t{i}")
                lits = mode_literals(m, i, s, modes, self.per_agent)
                m.add(size == sum(d * lits[k] for k, d in modes))
                self.chosen.append(lits)
            self.start.append(s)
            self.end.append(e)
            self.size.append(size)
            self.main.append(iv)

    def _select_one_agent(self) -> None:
        """Eq. (9): exactly one agent per task."""
        for lits in self.chosen:
            if len(lits) > 1:
                self.model.add_exactly_one(lits.values())

    def _precedence(self) -> None:
        """Eq. (6): HTN order."""
        for i, j in self.p.precedence:
            self.model.add(self.start[j] >= self.end[i])

    def _releases(self) -> None:
        """An unavailable agent is blocked from 0 until its release tasks end (one
        interval up to the last of them: two intervals from 0 would overlap)."""
        for k, ends in _by_agent(self.p.releases, self.end).items():
            if len(ends) == 1:
                until = ends[0]
            else:
                until = self.model.new_int_var(0, self.horizon, f"r{k}")
                self.model.add_max_equality(until, ends)
            self.per_agent[k].append(self.model.new_interval_var(0, until, until, f"r{k}"))

    def _blocks(self, intervals: bool) -> None:
        """Block (k, a, u): a task on agent k (other than a and u) ends by the end of a
        or starts once u has ended, as the checker reads it (whatever the order of a
        and u). A mitigation block (:func:`_interval_blocks`) is one interval from the
        end of a to the end of u in agent k's no overlap, which admits the same
        schedules; any other, one disjunction per task that may take agent k (with
        those, 54-56-task mitigation problems took 8 times as long and three of 12
        went unproven within the studies' work limit, docs/solvers.md)."""
        m = self.model
        as_interval = _interval_blocks(self.p) if intervals else frozenset()
        for b, (k, a, u) in enumerate(self.p.blocks):
            if b in as_interval:
                size = m.new_int_var(0, self.horizon, f"bs{b}")
                down = m.new_interval_var(self.end[a], size, self.end[u], f"b{b}")
                self.per_agent[k].append(down)
                continue
            for i, lits in enumerate(self.chosen):
                if i in (a, u) or k not in lits:
                    continue
                on = [] if len(lits) == 1 else [lits[k]]
                before = m.new_bool_var(f"z{b}_{i}")
                m.add(self.end[i] <= self.end[a]).only_enforce_if([*on, before])
                m.add(self.start[i] >= self.end[u]).only_enforce_if([*on, ~before])

    def _no_overlap(self) -> None:
        """Eq. (8): one task at a time per agent."""
        for intervals in self.per_agent:
            if len(intervals) > 1:
                self.model.add_no_overlap(intervals)

    def _makespan(self) -> None:
        """Eqs. (3), (7): minimise the last end."""
        lb = min(self.p.lower_bound(), self.horizon)
        self.makespan = self.model.new_int_var(lb, max(lb, self.horizon), "makespan")
        for i in range(len(self.p.tasks)):
            if not self.p.successors[i]:
                self.model.add(self.makespan >= self.end[i])
        self.model.minimize(self.makespan)

    def _redundant_cumulative(self) -> None:
        """Every task holds one agent: at most |agents| tasks at any time."""
        n_agents = len(self.p.agents)
        if len(self.p.tasks) > n_agents > 1:
            self.model.add_cumulative(self.main, [1] * len(self.main), n_agents)

    def hint(self, schedule: Schedule, with_makespan: bool) -> None:
        """Solution hints from a (possibly partial) schedule of this problem."""
        m = self.model
        agent_index = self.p.agent_index
        for a in schedule.assignments:
            i = self.p.task_index.get(a.task)
            k = agent_index.get(a.agent)
            if i is None or k is None or k not in self.chosen[i]:
                continue
            if i not in self.p.running:
                m.add_hint(self.start[i], a.start)
            lits = self.chosen[i]
            if len(lits) > 1:
                for kk, x in lits.items():
                    m.add_hint(x, kk == k)
        if with_makespan and schedule.makespan is not None:
            m.add_hint(self.makespan, schedule.makespan)

    def read(self, solver: cp_model.CpSolver) -> list[Assignment]:
        """The assignments of the solver's best solution."""
        out = []
        for i, task in enumerate(self.p.tasks):
            lits = self.chosen[i]
            k = (
                next(iter(lits))
                if len(lits) == 1
                else next(kk for kk, x in lits.items() if solver.boolean_value(x))
            )
            start = int(solver.value(self.start[i]))
            d = self.p.durations[i][k]
            out.append(Assignment(task, self.p.agents[k], start, start + d))
        return out
