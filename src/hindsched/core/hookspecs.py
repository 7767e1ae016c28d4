"""The hooks plugins implement. Each receives ``register`` and calls it once per class."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import pluggy

__all__ = ["hookimpl", "hookspec"]

hookspec = pluggy.HookspecMarker("hindsched")
hookimpl = pluggy.HookimplMarker("hindsched")


@hookspec
def register_domains(register: Callable[[type[Any]], None]) -> None:
    """Register domain classes (subclasses of hindsched.Domain)."""


@hookspec
def register_solvers(register: Callable[[type[Any]], None]) -> None:
    """Register low-level solver classes (subclasses of hindsched.Solver)."""


@hookspec
def register_searches(register: Callable[[type[Any]], None]) -> None:
    """Register high-level search classes (subclasses of hindsched.Search)."""
