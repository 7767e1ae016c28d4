"""Setting up one run configuration for ``hindsched plan``: problem, domain, solver, searches.

(Simulations of a run configuration go through the experiment runner: see
``hindsched.experiments``.)
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hindsched.core.config import LoadedRun, ResolvedPlugin, load_run_config
from hindsched.core.domain import Domain
from hindsched.core.errors import ConfigError
from hindsched.core.model import Problem
from hindsched.core.search import Decision, Search
from hindsched.core.solver import Solver
from hindsched.core.state import State
from hindsched.instances import load_instance

__all__ = ["Setup", "decision_json", "initial_state", "prepare"]


@dataclass
class Setup:
    """What a run configuration resolves to: the problem, the domain, the solver, the
    searches (by their labels) and the searches' own solvers."""

    config: LoadedRun
    problem: Problem
    domain: Domain
    solver: Solver
    searches: dict[str, ResolvedPlugin]
    solvers: dict[str, Solver] = field(default_factory=dict)

    def search(self, label: str) -> Search:
        """A fresh instance of one configured search."""
        created: Search = self.searches[label].create()
        return created

    def solver_for(self, label: str) -> Solver:
        """The solver one search uses: its own (``solver:`` in its entry) or the config's."""
        return self.solvers.get(label, self.solver)


def prepare(path: str | Path) -> Setup:
    """Read a run configuration and build its problem, domain and solver."""
    loaded = load_run_config(path)
    domain: Domain = loaded.domain.create() if loaded.domain is not None else Domain()
    if loaded.problem_path is not None:
        problem = load_instance(loaded.problem_path)
    elif loaded.domain is not None:
        problem = domain.generate()
    else:
        raise ConfigError(f"{path}: give a domain or a problem to run")
    loaded.solver.cls.ensure_available()
    solver: Solver = loaded.solver.create()
    searches = {s.label or s.name: s for s in loaded.searches}
    solvers: dict[str, Solver] = {}
    for label, s in searches.items():
        if s.solver is not None:
            s.solver.cls.ensure_available()
            solvers[label] = s.solver.create()
    return Setup(loaded, problem, domain, solver, searches, solvers)


def decision_json(decision: Decision) -> dict[str, Any]:
    """A decision as the CLI prints it."""
    return {
        "action": [{"task": t, "agent": a} for t, a in decision.action],
        "expected_makespan": decision.expected_makespan,
        "wall_time_s": round(decision.wall_time_s, 4),
        "stats": dict(decision.stats),
    }


def initial_state(setup: Setup, state_path: str | None) -> State:
    """The state to plan for: the problem's start, or the cell as a state file describes it."""
    if state_path is None:
        return State.initial(setup.problem)
    from hindsched.core.state_file import read_state

    return read_state(state_path, setup.problem, setup.domain)
