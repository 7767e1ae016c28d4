"""Registers the built-in high-level searches."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from hindsched.core.hookspecs import hookimpl


@hookimpl
def register_searches(register: Callable[[type[Any]], None]) -> None:
    """reactive, ho, lookahead, mcts, expectation, consensus, regret, prevent-all, static-hedge,
    exact."""
    from hindsched.searches.ho import HindsightOptimization
    from hindsched.searches.lookahead import Lookahead
    from hindsched.searches.mcts import MCTS
    from hindsched.searches.reactive import Reactive

    register(Reactive)
    register(HindsightOptimization)
    register(Lookahead)
    register(MCTS)

    # online stochastic optimization and the hedges (issue 11.2, 11.4)
    from hindsched.searches.hedge import PreventAll, StaticHedge
    from hindsched.searches.osco import Consensus, Expectation, Regret

    register(Expectation)
    register(Consensus)
    register(Regret)
    register(PreventAll)
    register(StaticHedge)

    # the optimal policy on small cells: the policy bound of room accounting
    from hindsched.searches.exact import Exact

    register(Exact)
