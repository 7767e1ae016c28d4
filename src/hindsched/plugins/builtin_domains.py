"""Registers the built-in domains."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from hindsched.core.hookspecs import hookimpl


@hookimpl
def register_domains(register: Callable[[type[Any]], None]) -> None:
    """static (problem files: failed tasks are redone)."""
    from hindsched.core.domain import Domain

    register(Domain)
