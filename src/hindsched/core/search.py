"""The high-level search interface: a state in, a joint action for the idle agents out.

A search plugin subclasses :class:`Search`. It sees the domain and the solver
only through their interfaces, so any domain and any solver plugin mix.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar

from hindsched.core.domain import Domain
from hindsched.core.dynamics import Action
from hindsched.core.options import PluginOptions, coerce_options
from hindsched.core.solver import Solver
from hindsched.core.state import State

__all__ = ["WALL_CLOCK_STATS", "Decision", "Search"]

WALL_CLOCK_STATS = ("used_s", "setup_s", "tail_s", "solver_s", "collection_s")
"""Keys of a decision's stats that report wall-clock time: the only ones that differ between
two runs of the same config and seed (under call or work budgets). ``solver_s`` is the
low-level calls' own time, summed over the workers that ran them; ``collection_s``, which
the simulator adds, the garbage collection made up for after the decision
(:mod:`hindsched.core.collection`)."""


@dataclass(frozen=True)
class Decision:
    """What a search chose and what it expects: the joint action, the expected makespan
    (absolute time), and statistics (tree size, low-level calls, cache hits, ...)."""

    action: Action
    expected_makespan: float | None = None
    stats: Mapping[str, Any] = field(default_factory=dict)
    wall_time_s: float = 0.0


class Search:
    """Base class of high-level search plugins."""

    name: ClassVar[str] = ""
    Options: ClassVar[type[PluginOptions]] = PluginOptions

    def __init__(self, options: PluginOptions | Mapping[str, Any] | None = None) -> None:
        self.options = coerce_options(self.Options, options, f"search {self.name}")

    @classmethod
    def check_solver(
        cls, options: PluginOptions, solver: type[Solver], solver_options: PluginOptions
    ) -> None:
        """Raise an input error if ``options`` cannot run with this solver (called when a
        configuration is loaded, before anything runs); every pairing is fine by default."""

    def reset(self, seed: int = 0) -> None:
        """Forget what earlier runs learnt; called before every simulated run."""

    def decide(self, state: State, domain: Domain, solver: Solver) -> Decision:
        """The joint action to start now (only idle agents, ready tasks)."""
        raise NotImplementedError
