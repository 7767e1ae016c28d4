"""The ``pyomo`` solver: the MILP of :mod:`hindsched.solvers.milp` as a Pyomo model.

The swappable MILP route: the rows built once in :mod:`hindsched.solvers.milp`
become a Pyomo model, one indexed constraint per row family (``model.precedence``,
``model.no_overlap``, ...) over variables ``s``, ``x``, ``y``, ``z`` and ``C`` (the makespan), and
any installed Pyomo MILP solver solves it (option ``solver_name``, default HiGHS
through Pyomo's current ``highs`` interface). Solvers of Pyomo's current interface
(``pyomo.contrib.solver``) get ``threads``, ``mip_gap`` and the time limit through
its common options; legacy ones (``glpk``, ``cbc``, ``appsi_highs``, ...) get the
time limit as ``timelimit`` and everything else through ``solver_options``.

Warm start: a valid warm start (or the dispatching-rule schedule) always bounds
the makespan and the big-Ms; it is also loaded as initial values for the solvers
that read them (legacy solvers that say they are warm-start capable, and current
ones with ``warmstart_discrete_vars``). Pyomo's HiGHS interface does not read them.
"""

from __future__ import annotations

import importlib.util
import io
import logging
import math
from functools import cache
from typing import Any

import numpy as np
from pydantic import Field

from hindsched.core.errors import SolverUnavailableError
from hindsched.core.schedule import Schedule
from hindsched.solvers.milp import (
    FAMILIES,
    MilpModel,
    MilpOptions,
    MilpSolver,
    Start,
    milp_result,
    seconds_left,
)

__all__ = ["PyomoOptions", "PyomoSolver", "pyomo_model"]

_HIGHS_NAMES = ("highs", "appsi_highs")


class PyomoOptions(MilpOptions):
    """Options of the Pyomo MILP solver."""

    solver_name: str = Field(
        default="highs", min_length=1, description="the Pyomo solver (any installed MILP solver)"
    )
    threads: int = Field(default=1, ge=1, description="solver threads (current interface)")
    solver_options: dict[str, Any] = Field(
        default_factory=dict, description="options passed to the solver, by its own names"
    )


class PyomoSolver(MilpSolver):
    """The linearised flexible-job-shop MILP as a Pyomo model, for any Pyomo MILP solver."""

    name = "pyomo"
    Options = PyomoOptions
    options: PyomoOptions

    def __init__(self, options: Any = None) -> None:
        super().__init__(options)
        if self.available():
            _check(self.options.solver_name)  # a missing solver is an error now, not later

    @classmethod
    def available(cls) -> bool:
        return importlib.util.find_spec("pyomo") is not None

    def _solve_model(self, model: MilpModel, start: Start, deadline: float) -> Schedule:
        m, variables = pyomo_model(model)
        known = start.incumbent
        initial = model.column_values(known) if known is not None else None
        if initial is not None:
            for var, v in zip(variables, initial, strict=True):
                var.set_value(round(v) if var.is_integer() else float(v), skip_validation=True)
        seconds = seconds_left(deadline)
        solver, current = _open(self.options.solver_name)
        if current:
            outcome = self._current(solver, m, seconds, initial is not None)
        else:
            outcome = self._legacy(solver, m, seconds, initial is not None)
        loaded, bound, infeasible = outcome
        values = np.array([_value(v) for v in variables]) if loaded else None
        return milp_result(model, start, values, bound, infeasible, self.name)

    def _current(
        self, solver: Any, m: Any, seconds: float, warm: bool
    ) -> tuple[bool, float | None, bool]:
        """Solve through ``pyomo.contrib.solver``: (solution loaded, bound, infeasible)."""
        from pyomo.contrib.solver.common.results import SolutionStatus, TerminationCondition

        options = dict(self.options.solver_options)
        name = self.options.solver_name
        if name in _HIGHS_NAMES:
            from hindsched.solvers.highs import use_highs_threads

            use_highs_threads(self.options.threads)
            options.setdefault("random_seed", self.options.seed)
            options.setdefault("mip_abs_gap", 1 - 1e-6)  # the objective is an integer
        config: dict[str, Any] = {
            "tee": self.options.log,
            "load_solutions": False,
            "raise_exception_on_nonoptimal_result": False,
            "time_limit": seconds,
            "threads": self.options.threads,
            "solver_options": options,
        }
        if "rel_gap" in solver.config:
            config["rel_gap"] = self.options.mip_gap
        if warm and "warmstart_discrete_vars" in solver.config:
            config["warmstart_discrete_vars"] = True
        results = solver.solve(m, **config)
        loaded = results.solution_status in (SolutionStatus.optimal, SolutionStatus.feasible)
        if loaded:
            results.solution_loader.load_vars()
        infeasible = results.termination_condition in (
            TerminationCondition.provenInfeasible,
            TerminationCondition.infeasibleOrUnbounded,
        )
        bound = results.objective_bound
        return loaded, None if bound is None else float(bound), infeasible

    def _legacy(
        self, solver: Any, m: Any, seconds: float, warm: bool
    ) -> tuple[bool, float | None, bool]:
        """Solve through Pyomo's legacy solver interface: (loaded, bound, infeasible)."""
        from pyomo.common.log import LoggingIntercept
        from pyomo.opt import SolutionStatus, TerminationCondition

        if self.options.solver_name in _HIGHS_NAMES:
            from hindsched.solvers.highs import use_highs_threads

            use_highs_threads(self.options.threads)
        kwargs: dict[str, Any] = {"tee": self.options.log, "load_solutions": False}
        kwargs["timelimit"] = seconds
        if warm and solver.warm_start_capable():
            kwargs["warmstart"] = True
        if self.options.solver_options:
            kwargs["options"] = dict(self.options.solver_options)
        results = solver.solve(m, **kwargs)
        condition = results.solver.termination_condition
        loaded = False
        if len(results.solution) > 0 and results.solution(0).status in (
            SolutionStatus.optimal,
            SolutionStatus.feasible,
            SolutionStatus.stoppedByLimit,
            SolutionStatus.bestSoFar,
        ):
            # a solution stopped by the time limit is what we want, not a warning
            with LoggingIntercept(io.StringIO(), "pyomo.core", logging.WARNING):
                m.solutions.load_from(results)
            loaded = True
        bound = _number(getattr(results.problem, "lower_bound", None))
        infeasible = condition in (
            TerminationCondition.infeasible,
            TerminationCondition.infeasibleOrUnbounded,
        )
        return loaded, bound, infeasible


def pyomo_model(model: MilpModel) -> tuple[Any, list[Any]]:
    """The Pyomo model of ``model``'s rows, and its variables in column order."""
    import pyomo.environ as pyo

    m = pyo.ConcreteModel(name=model.problem.name or "hindsched")
    keys: dict[str, list[tuple[int, ...]]] = {"s": [], "x": [], "y": [], "z": []}
    for kind, key in model.columns:
        if kind in keys:
            keys[kind].append(key)
    lo, hi = model.col_lower, model.col_upper
    m.s = pyo.Var([k[0] for k in keys["s"]], within=pyo.NonNegativeReals)
    m.x = pyo.Var(keys["x"], within=pyo.Binary)
    m.y = pyo.Var(keys["y"], within=pyo.Binary)
    m.z = pyo.Var(keys["z"], within=pyo.Binary)
    m.C = pyo.Var(within=pyo.Integers)  # the makespan
    variables = []
    for kind, key in model.columns:
        var = m.C if kind == "C" else getattr(m, kind)[key[0] if kind == "s" else key]
        variables.append(var)
    for c, var in enumerate(variables):
        var.setlb(float(lo[c]))
        var.setub(float(hi[c]))
    for family, doc in FAMILIES.items():
        rows = list(model.rows_of(family))
        if rows:
            setattr(m, family, pyo.Constraint(range(len(rows)), rule=_rule(model, rows, variables)))
            getattr(m, family).doc = doc
    m.objective = pyo.Objective(expr=m.C, sense=pyo.minimize)  # eq. (3)
    return m, variables


def _rule(model: MilpModel, rows: list[int], variables: list[Any]) -> Any:
    from pyomo.core.expr.numeric_expr import LinearExpression

    def rule(_: Any, n: int) -> Any:
        r = rows[n]
        idx, coef = model.row(r)
        body = LinearExpression(
            constant=0.0, linear_coefs=coef.tolist(), linear_vars=[variables[c] for c in idx]
        )
        lower, upper = float(model.row_lower[r]), float(model.row_upper[r])
        return (lower, body, None if math.isinf(upper) else upper)

    return rule


def _value(var: Any) -> float:
    v = var.value
    return float("nan") if v is None else float(v)


def _number(x: Any) -> float | None:
    try:
        v = float(x)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def _open(name: str) -> tuple[Any, bool]:
    """A fresh instance of the Pyomo solver ``name``, and whether it is of the current
    interface (``pyomo.contrib.solver``) rather than the legacy one."""
    import pyomo.environ as pyo
    from pyomo.contrib.solver.common.factory import SolverFactory as CurrentFactory

    current = _check(name)
    return (CurrentFactory(name) if current else pyo.SolverFactory(name)), current


@cache
def _check(name: str) -> bool:
    """Whether ``name`` is a current-interface solver; a :class:`SolverUnavailableError`
    naming it when Pyomo does not know it or it is not installed (looked up once)."""
    import pyomo.environ as pyo
    from pyomo.contrib.solver.common.factory import SolverFactory as CurrentFactory

    if name in CurrentFactory:
        if not CurrentFactory(name).available():
            raise SolverUnavailableError(
                f"solver pyomo: Pyomo solver '{name}' is not installed here"
            )
        return True
    if name not in pyo.SolverFactory:
        raise SolverUnavailableError(f"solver pyomo: Pyomo knows no solver named '{name}'")
    if not pyo.SolverFactory(name).available(exception_flag=False):
        raise SolverUnavailableError(f"solver pyomo: Pyomo solver '{name}' is not installed here")
    return False
