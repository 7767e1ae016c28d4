"""The CP-SAT low-level solver: the paper's flexible-job-shop constraint program (eqs. 3-11).

One optional interval per (task, agent) on the task's start variable, exactly one
chosen per task (eq. 9), no overlap per agent (eq. 8), HTN precedence (eq. 6),
running tasks fixed at 0 on their agent (eq. 10), makespan minimised (eqs. 3, 7).
Strengthened beyond the paper with variable domains cut to a dispatching-rule
horizon, a lower bound on the makespan, a redundant cumulative over all tasks,
and a first solution as hint.
"""

from __future__ import annotations

from typing import Any

from ortools.sat.python import cp_model
from pydantic import Field

from hindsched.core.errors import ConfigError
from hindsched.core.schedule import Assignment, Schedule, Status, check_schedule
from hindsched.core.scheduling import SchedulingProblem
from hindsched.core.solver import Solver, SolverOptions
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
    hint: bool = Field(
        default=True, description="hint a dispatching-rule schedule if no warm start"
    )
    log: bool = Field(default=False, description="print CP-SAT's search log")
    parameters: dict[str, Any] = Field(
        default_factory=dict, description="further CP-SAT parameters, by their field name"
    )


class CpSatSolver(Solver):
    """OR-Tools CP-SAT on the flexible-job-shop constraint program (paper eqs. 3-11)."""

    name = "cpsat"
    Options = CpSatOptions
    options: CpSatOptions

    def _solve(
        self, problem: SchedulingProblem, warm_start: Schedule | None, time_limit_s: float
    ) -> Schedule:
        initial = dispatch_schedule(problem)
        complete = warm_start is not None and not check_schedule(problem, warm_start)
        hint = warm_start if warm_start is not None and warm_start.has_solution else None
        if hint is None and self.options.hint and initial.has_solution:
            hint = initial
        # a valid schedule bounds the optimum; a partial or stale one only guides the search
        horizon = problem.horizon()
        for s in (initial, warm_start if complete else None):
            if s is not None and s.has_solution and s.makespan is not None:
                horizon = min(horizon, s.makespan)
        model = _Model(problem, horizon, self.options.redundant)
        if hint is not None:
            model.hint(hint, with_makespan=hint is initial or complete)
        solver = cp_model.CpSolver()
        params = solver.parameters
        params.max_time_in_seconds = time_limit_s
        params.num_workers = self.options.workers
        params.random_seed = self.options.seed
        if self.options.max_deterministic_time is not None:
            params.max_deterministic_time = self.options.max_deterministic_time
        params.log_search_progress = self.options.log
        for key, value in self.options.parameters.items():
            _set_parameter(params, key, value)
        code = solver.solve(model.model)
        if code == cp_model.MODEL_INVALID:
            raise ConfigError(f"solver cpsat: CP-SAT refused the model: {solver.solution_info()}")
        status = _STATUS.get(code, Status.UNKNOWN)
        if status not in (Status.OPTIMAL, Status.FEASIBLE):
            return Schedule(status, solver=self.name)
        bound = round(solver.best_objective_bound)
        return Schedule.from_assignments(status, model.read(solver), bound, self.name)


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


class _Model:
    """The CP-SAT variables and constraints of one problem, one constraint family per method."""

    def __init__(self, problem: SchedulingProblem, horizon: int, redundant: bool) -> None:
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
                lits: dict[int, Any] = {}
                for k, d in modes:
                    x = m.new_bool_var(f"x{i}_{k}")
                    self.per_agent[k].append(
                        m.new_optional_fixed_size_interval_var(s, d, x, f"t{i}_{k}")
                    )
                    lits[k] = x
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
        """An unavailable agent is blocked from 0 until its release task ends."""
        for k, i in self.p.releases:
            block = self.model.new_interval_var(0, self.end[i], self.end[i], f"r{k}_{i}")
            self.per_agent[k].append(block)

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
