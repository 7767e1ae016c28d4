"""Registers the built-in high-level searches."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from hindsched.core.hookspecs import hookimpl


@hookimpl
def register_searches(register: Callable[[type[Any]], None]) -> None:
    """reactive, ho, lookahead and mcts."""
    from hindsched.searches.ho import HindsightOptimization
    from hindsched.searches.lookahead import Lookahead
    from hindsched.searches.mcts import MCTS
    from hindsched.searches.reactive import Reactive

    register(Reactive)
    register(HindsightOptimization)
    register(Lookahead)
    register(MCTS)
