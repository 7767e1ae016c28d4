"""Setting up runs from a run configuration: planning one decision, simulating many.

Used by ``hindsched plan`` and ``hindsched simulate``: the problem comes from
the domain's generator or a problem file, every search named in the config runs
on the same scenarios (common random numbers), and each finished run is
appended to ``runs.jsonl`` at once, so an interruption loses only the run in
flight.
"""

from __future__ import annotations

import json
import math
import statistics
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hindsched.core.config import LoadedRun, ResolvedPlugin, load_run_config
from hindsched.core.domain import Domain, Scenario
from hindsched.core.errors import ConfigError
from hindsched.core.model import Problem
from hindsched.core.search import Decision, Search
from hindsched.core.simulator import RunResult
from hindsched.core.solver import Solver
from hindsched.core.state import State

__all__ = ["Setup", "prepare", "record", "scenarios", "summarize"]


@dataclass
class Setup:
    """What a run configuration resolves to: the problem, the domain, the solver and the
    searches (by their labels)."""

    config: LoadedRun
    problem: Problem
    domain: Domain
    solver: Solver
    searches: dict[str, ResolvedPlugin]

    def search(self, label: str) -> Search:
        """A fresh instance of one configured search."""
        created: Search = self.searches[label].create()
        return created


def prepare(path: str | Path, load_problem: Callable[[Path], Problem]) -> Setup:
    """Read a run configuration and build its problem, domain and solver."""
    loaded = load_run_config(path)
    domain: Domain = loaded.domain.create() if loaded.domain is not None else Domain()
    if loaded.problem_path is not None:
        problem = load_problem(loaded.problem_path)
    elif loaded.domain is not None:
        problem = domain.generate()
    else:
        raise ConfigError(f"{path}: give a domain or a problem to run")
    loaded.solver.cls.ensure_available()
    solver: Solver = loaded.solver.create()
    searches = {s.label or s.name: s for s in loaded.searches}
    return Setup(loaded, problem, domain, solver, searches)


def decision_json(decision: Decision) -> dict[str, Any]:
    """A decision as the CLI prints it."""
    return {
        "action": [{"task": t, "agent": a} for t, a in decision.action],
        "expected_makespan": decision.expected_makespan,
        "wall_time_s": round(decision.wall_time_s, 4),
        "stats": dict(decision.stats),
    }


def scenarios(setup: Setup, runs: int, seed: int) -> list[Scenario]:
    """The scenarios every search faces: ``seed + i`` for run ``i``, or the domain's
    predefined set when the config asks for it."""
    if setup.config.config.simulation.scenarios == "predefined":
        make = getattr(setup.domain, "predefined_scenarios", None)
        if make is None:
            raise ConfigError(f"domain {setup.domain.name} has no predefined scenarios")
        return list(make(setup.problem))[:runs]
    return [Scenario(seed + i, name=f"seed-{seed + i}") for i in range(runs)]


def record(
    setup: Setup, label: str, run: int, scenario: Scenario, result: RunResult
) -> dict[str, Any]:
    """One line of ``runs.jsonl``."""
    times = result.planning_time_s
    calls = sum(int(s.get("solver_calls", 0)) for s in result.stats)
    hits = sum(int(s.get("cache_hits", 0)) for s in result.stats)
    return {
        "method": label,
        "search": setup.searches[label].name,
        "run": run,
        "seed": scenario.seed,
        "scenario": scenario.name,
        "domain": setup.domain.name,
        "problem": setup.problem.name,
        "tasks": len(setup.problem.tasks),
        "makespan": result.makespan,
        "failures": [f"{f.task}@{f.agent}" for f in result.failures],
        "n_failures": len(result.failures),
        "contingency_tasks": result.contingency_tasks,
        "decisions": result.decisions,
        "planning_time_s": round(math.fsum(times), 4),
        "planning_time_mean_s": round(statistics.fmean(times), 4) if times else 0.0,
        "planning_time_median_s": round(statistics.median(times), 4) if times else 0.0,
        "planning_time_max_s": round(max(times), 4) if times else 0.0,
        "solver_calls": calls,
        "cache_hits": hits,
        "schedule": [
            {
                "task": e.task,
                "agent": e.agent,
                "start": e.start,
                "end": e.end,
                "outcome": e.outcome,
                "kind": e.kind,
            }
            for e in result.schedule
        ],
    }


def summarize(records: Iterable[dict[str, Any]]) -> dict[str, dict[str, float]]:
    """Mean makespan, its standard error and the run count per method."""
    by_method: dict[str, list[dict[str, Any]]] = {}
    for r in records:
        by_method.setdefault(r["method"], []).append(r)
    out = {}
    for method, rows in by_method.items():
        ms = [float(r["makespan"]) for r in rows]
        sd = statistics.stdev(ms) if len(ms) > 1 else 0.0
        per_decision = [r["planning_time_mean_s"] for r in rows]
        out[method] = {
            "mean": round(statistics.fmean(ms), 4),
            "stderr": round(sd / math.sqrt(len(ms)), 4),
            "n": len(ms),
            "mean_failures": round(statistics.fmean(r["n_failures"] for r in rows), 4),
            "planning_time_per_decision_s": round(statistics.fmean(per_decision), 4),
        }
    return out


def close(searches: Sequence[Search]) -> None:
    """Stop any worker processes the searches started."""
    for s in searches:
        closer = getattr(s, "close", None)
        if closer is not None:
            closer()


def write_json_line(fh: Any, row: dict[str, Any]) -> None:
    """Append one JSON line and push it to disk."""
    fh.write(json.dumps(row, separators=(",", ":")) + "\n")
    fh.flush()


def initial_state(setup: Setup, state_path: str | None) -> State:
    """The state to plan for: the problem's start, or the cell as a state file describes it."""
    if state_path is None:
        return State.initial(setup.problem)
    from hindsched.core.state_file import read_state

    return read_state(state_path, setup.problem, setup.domain)
