"""The ``highs`` solver: the MILP of :mod:`hindsched.solvers.milp` on HiGHS, via highspy.

The fast MILP route: the model's arrays go to HiGHS in a single ``passModel``
call, the best known schedule (a valid warm start or a dispatching-rule schedule)
is handed over with ``setSolution``, and HiGHS' dual bound becomes the schedule's
``lower_bound``. The formulation itself is in :mod:`hindsched.solvers.milp`,
shared with the ``pyomo`` solver.
"""

from __future__ import annotations

import importlib.util
import threading
from typing import Any

import numpy as np
from pydantic import Field

from hindsched.core.errors import ConfigError
from hindsched.core.schedule import Schedule
from hindsched.solvers.milp import (
    MilpModel,
    MilpOptions,
    MilpSolver,
    Start,
    milp_result,
    seconds_left,
)

__all__ = ["HighsOptions", "HighsSolver", "use_highs_threads"]

_lock = threading.Lock()
_pool_threads: int | None = None


class HighsOptions(MilpOptions):
    """Options of the HiGHS MILP solver."""

    parameters: dict[str, Any] = Field(
        default_factory=dict, description="further HiGHS options, by their name"
    )


class HighsSolver(MilpSolver):
    """HiGHS (through highspy) on the linearised flexible-job-shop MILP (paper eqs. 3-11)."""

    name = "highs"
    Options = HighsOptions
    options: HighsOptions

    @classmethod
    def available(cls) -> bool:
        return importlib.util.find_spec("highspy") is not None

    def _solve_model(self, model: MilpModel, start: Start, deadline: float) -> Schedule:
        highs = self._highs(model, seconds_left(deadline))
        known = start.incumbent
        if known is not None:
            values = model.column_values(known)
            if values is not None:
                highs.setSolution(len(values), np.arange(len(values), dtype=np.int32), values)
        _run(highs, self.options.threads)
        return _result(highs, model, start, self.name)

    def _highs(self, model: MilpModel, seconds: float) -> Any:
        import highspy
        from highspy._core import _Highs

        # highspy.Highs sets up a Python log callback, which prints HiGHS' banner to
        # stdout before any option can silence it (and the CLI writes JSON there); the
        # compiled class it extends has the same methods without that callback
        highs = _Highs()
        _option(highs, "output_flag", self.options.log)
        _option(highs, "time_limit", seconds)
        _option(highs, "threads", self.options.threads)
        _option(highs, "random_seed", self.options.seed)
        _option(highs, "mip_rel_gap", self.options.mip_gap)
        # the objective is the integer C: a gap below 1 is no gap at all
        _option(highs, "mip_abs_gap", 1 - 1e-6)
        for key, value in self.options.parameters.items():
            _option(highs, key, value)
        status = highs.passModel(
            len(model.columns),
            model.num_rows,
            len(model.index),
            int(highspy.MatrixFormat.kRowwise),
            int(highspy.ObjSense.kMinimize),
            0.0,
            _unit(len(model.columns), model.makespan),
            model.col_lower,
            model.col_upper,
            model.row_lower,
            model.row_upper,
            model.starts[:-1],
            model.index,
            model.value,
            model.integer.astype(np.int32),
        )
        if status == highspy.HighsStatus.kError:
            raise ConfigError(f"solver {HighsSolver.name}: HiGHS refused the model")
        return highs


def _unit(n: int, column: int) -> np.ndarray:
    cost = np.zeros(n)
    cost[column] = 1.0
    return cost


def _option(highs: Any, key: str, value: Any) -> None:
    import highspy

    try:
        status = highs.setOptionValue(key, value)
    except TypeError:  # a value of a type no HiGHS option has
        status = highspy.HighsStatus.kError
    if status != highspy.HighsStatus.kOk:
        raise ConfigError(f"solver {HighsSolver.name}: HiGHS option {key}={value!r} is invalid")


def use_highs_threads(threads: int) -> None:
    """Prepare HiGHS' process-wide thread pool for a solve with ``threads`` threads.

    HiGHS sizes one global pool at the first solve of the process; a later solve
    asking for a different size fails unless the pool is reset first.
    """
    from highspy._core import _Highs

    global _pool_threads
    with _lock:
        if _pool_threads is not None and _pool_threads != threads:
            _Highs.resetGlobalScheduler(True)
        _pool_threads = threads


def _run(highs: Any, threads: int) -> None:
    import highspy
    from highspy._core import _Highs

    use_highs_threads(threads)
    if highs.run() == highspy.HighsStatus.kError and highs.getModelStatus() == (
        highspy.HighsModelStatus.kNotset
    ):
        # someone else (another library in this process) sized the pool differently
        _Highs.resetGlobalScheduler(True)
        highs.run()


def _result(highs: Any, model: MilpModel, start: Start, name: str) -> Schedule:
    import highspy

    code = highs.getModelStatus()
    info = highs.getInfo()
    values = None
    if info.primal_solution_status == highspy.kSolutionStatusFeasible:
        values = np.asarray(highs.getSolution().col_value)
    infeasible = code in (
        highspy.HighsModelStatus.kInfeasible,
        highspy.HighsModelStatus.kUnboundedOrInfeasible,
    )
    bound = float(info.mip_dual_bound) if code != highspy.HighsModelStatus.kNotset else None
    return milp_result(model, start, values, bound, infeasible, name)
