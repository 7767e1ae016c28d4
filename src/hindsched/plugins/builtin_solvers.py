"""Registers the built-in low-level solvers."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from hindsched.core.hookspecs import hookimpl


@hookimpl
def register_solvers(register: Callable[[type[Any]], None]) -> None:
    """cpsat, highs, pyomo and dispatch."""
    from hindsched.solvers.cpsat import CpSatSolver
    from hindsched.solvers.dispatch import DispatchSolver
    from hindsched.solvers.highs import HighsSolver
    from hindsched.solvers.pyomo import PyomoSolver

    register(CpSatSolver)
    register(HighsSolver)
    register(PyomoSolver)
    register(DispatchSolver)
