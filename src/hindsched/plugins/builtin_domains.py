"""Registers the built-in domains."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from hindsched.core.hookspecs import hookimpl


@hookimpl
def register_domains(register: Callable[[type[Any]], None]) -> None:
    """static (problem files: failed tasks are redone), assembly, incapacitated, failure_testing."""
    from hindsched.core.domain import Domain
    from hindsched.domains.assembly import AssemblyDomain
    from hindsched.domains.failure_testing import FailureTestingDomain
    from hindsched.domains.incapacitated import IncapacitatedDomain

    register(Domain)
    register(AssemblyDomain)
    register(IncapacitatedDomain)
    register(FailureTestingDomain)
